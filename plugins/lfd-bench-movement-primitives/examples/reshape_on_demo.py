"""How dmp, mp-dmp and mp-promp reshape a real taught approach when the block moves.

On the recorded pick-place demonstration of a run folder: the approach span re-targeted on the
block moved by 4-5 cm, planned by each learner's skill; the peak joint deviation of each path
from the demonstration stretched to the new goal (on the joints that move more than 0.05 rad),
and between the planners.

    python plugins/lfd-bench-movement-primitives/examples/reshape_on_demo.py RUN_DIR

RUN_DIR: a run or compare folder of kinesthetic/pick-place-block-v1 (its demos/ are read).
"""

import sys

import numpy as np

from lfd_bench.demo.record import load_demonstration
from lfd_bench.geometry import Pose
from lfd_bench.learners.base import PlanningContext, get_learner
from lfd_bench.learners.taught_steps import MotionStep, taught_steps
from lfd_bench.planning.plan import ArmSegment
from lfd_bench.tasks import get_task

LEARNERS = ("dmp", "mp-dmp", "mp-promp")
task = get_task("kinesthetic/pick-place-block-v1")
demo = load_demonstration(f"{sys.argv[1]}/demos/kinesthetic__pick-place-block-v1.0.npz")
span = next(s for s in taught_steps(demo, task) if isinstance(s, MotionStep))
seen = {
    o.name: Pose.from_array(demo.stream(f"object/{o.name}/pose").x[0]) for o in task.rigid_objects
}
skills = {name: get_learner(name).fit([demo], task) for name in LEARNERS}
print(f"first span: {span.subskill} (target {span.target}), {span.t[-1]:.2f} s")
q, u = span.q, span.t / span.t[-1]
moving = np.abs(q[-1] - q[0]) > 0.05
for dx, dy in ((0.05, 0.0), (0.0, 0.05), (-0.04, 0.04)):
    estimates = dict(seen)
    estimates["block"] = Pose(seen["block"].pos + np.array([dx, dy, 0.0]), seen["block"].quat)
    ctx = PlanningContext(task, q[0].copy())
    paths = {}
    for name, skill in skills.items():
        plan = skill.plan(estimates, ctx, np.random.default_rng(0))
        seg = next(s for s in plan.segments if isinstance(s, ArmSegment))
        tn = seg.t / seg.t[-1]
        paths[name] = np.stack([np.interp(u, tn, seg.q[:, j]) for j in range(q.shape[1])], 1)
    goal = paths["dmp"][-1]
    ratio = (goal - q[0])[moving] / (q[-1] - q[0])[moving]
    stretched = q[0][moving] + (q - q[0])[:, moving] * ratio
    dev = {n: np.abs(p[:, moving] - stretched).max() for n, p in paths.items()}
    vs = {n: np.abs(paths[n] - paths["dmp"]).max() for n in LEARNERS[1:]}
    print(
        f"block moved ({dx:+.2f}, {dy:+.2f}) m, goal change {np.abs(goal - q[-1]).max():.3f} rad: "
        "peak deviation from the stretched demonstration "
        + ", ".join(f"{n} {d:.3f}" for n, d in dev.items())
        + "; against dmp "
        + ", ".join(f"{n} {d:.3f}" for n, d in vs.items())
        + " rad"
    )
