"""The movement_primitives plug-in (``plugins/lfd-bench-movement-primitives``): two learners from
a published library, installed as a third party installs them and found through entry points.

Skipped unless the plug-in is installed (``pip install -e plugins/lfd-bench-movement-primitives``,
as ``.ci/run`` does after the main install).
"""

from __future__ import annotations

import importlib.util
import json
from importlib import metadata

import numpy as np
import pytest

from lfd_bench.cli import main
from lfd_bench.learners.base import learner_names
from lfd_bench.learners.movement_primitive import DiscreteDMP
from lfd_bench.learners.taught_steps import MotionStep

PLUGIN_LEARNERS = {"mp-dmp", "mp-promp"}
_installed = PLUGIN_LEARNERS <= {
    ep.name for ep in metadata.entry_points(group="lfd_bench.learners")
} and all(importlib.util.find_spec(m) for m in ("movement_primitives", "pytransform3d"))
pytestmark = pytest.mark.skipif(
    not _installed,
    reason="the movement_primitives plug-in is not installed (pip install -e "
    "plugins/lfd-bench-movement-primitives) or its dependencies movement_primitives "
    "and pytransform3d are missing",
)
PICK = "kinesthetic/pick-place-block-v1"


def test_the_plugin_learners_are_listed_and_ok_on_kinesthetic_tasks(capsys):
    assert PLUGIN_LEARNERS <= set(learner_names())
    assert main(["list"]) == 0
    assert "mp-dmp" in capsys.readouterr().out
    assert main(["list", "--matrix", "--json"]) == 0
    cells = json.loads(capsys.readouterr().out)["cells"]
    for name in PLUGIN_LEARNERS:
        assert cells[name][PICK]["status"] == "ok"
        assert cells[name]["oip/pour-cup-v1"]["cell"].startswith("n/a: needs ")


def _trials(run_dir):
    lines = (run_dir / "trials.jsonl").read_text().splitlines()
    return {(r["learner"], r["trial"]): r for r in map(json.loads, filter(None, lines))}


def test_fit_and_run_a_pick_place_trial_and_the_cell_agrees_with_a_single_run(tmp_path, capsys):
    """Both plug-in learners fit the kinesthetic demonstration and run a trial beside ``dmp``
    in ``compare``; the compare cell is the very trial a single ``run`` gives."""
    compare = tmp_path / "compare"
    args = ["--trials", "1", "--split", "fresh", "--seed", "5", "--workers", "1"]
    learners = "dmp,mp-dmp,mp-promp"
    assert main(["compare", PICK, "--learners", learners, *args, "--out", str(compare)]) == 0
    cmp_trials = _trials(compare)
    assert set(cmp_trials) == {("dmp", 0), ("mp-dmp", 0), ("mp-promp", 0)}
    for name in PLUGIN_LEARNERS:
        assert cmp_trials[(name, 0)]["metrics"].get("plan_found", 1) == 1, cmp_trials[(name, 0)]
        skill = json.loads((compare / "skills" / f"kinesthetic__pick-place-block-v1.{name}.json")
                           .read_text())  # fmt: skip
        assert skill["learner"] == name and skill["skill"]["entries"]
    single = tmp_path / "single"
    assert main(["run", PICK, "--learner", "mp-dmp", "--trials", "1", "--seed", "5",
                 "--workers", "1", "--out", str(single)]) == 0  # fmt: skip
    one = _trials(single)[("mp-dmp", 0)]
    both = cmp_trials[("mp-dmp", 0)]
    assert (one["seed"], one["success"], one["failure"]) == (both["seed"], both["success"],
                                                            both["failure"])  # fmt: skip
    capsys.readouterr()


def _span() -> tuple[MotionStep, np.ndarray]:
    """A 3-joint reach whose every joint moves about as far as it ranges (so our ``dmp``'s
    (g - x0) scaling applies to all of them), and a goal moved by 0.15-0.25 rad."""
    t = np.linspace(0.0, 3.0, 376)
    u = t / t[-1]
    s = u**3 * (10 - 15 * u + 6 * u * u)
    bump = np.sin(np.pi * u)
    q = np.stack([0.5 * s + 0.15 * bump, -0.4 * s + 0.1 * bump, 0.3 * s], axis=1)
    return MotionStep("reach", None, t, q, np.zeros((len(t), 7)), None), q[-1] + [0.25, -0.2, 0.15]


def _peak_deviation(t, q, t_roll, y, goal) -> float:
    """Peak deviation (rad) of a rollout from the demonstration scaled to the new goal
    (each joint's excursion stretched by its new displacement over the old)."""
    scaled = q[0] + (q - q[0]) * (goal - q[0]) / (q[-1] - q[0])
    y = np.stack([np.interp(t, t_roll, y[:, j]) for j in range(q.shape[1])], axis=1)
    return float(np.abs(y - scaled).max())


def test_when_the_goal_moves_movement_primitives_dmp_reshapes_differently():
    """movement_primitives' DMP has no (g - x0) scaling of its forcing term: with the goal moved
    it keeps the demonstrated excursion and the spring bends the path, so the intermediate path is
    far from the demonstration scaled to the new goal; our ``dmp`` scales the shape with the goal
    and stays within its reproduction error of it."""
    from lfd_bench_movement_primitives.learners import MpDMPPrimitive, MpProMPPrimitive

    step, moved = _span()
    q, t = step.q, step.t
    ours = DiscreteDMP.fit(t, q)
    theirs = MpDMPPrimitive.fit([step])
    promp = MpProMPPrimitive.fit([step])
    tr, yr, _ = ours.rollout(x0=q[0], goal=q[-1], duration=3.0, dt=0.002)
    repro_ours = _peak_deviation(t, q, tr, yr, q[-1])
    tr, yr = theirs.rollout(q[0], q[-1], 0.002)
    repro_theirs = _peak_deviation(t, q, tr, yr, q[-1])
    assert repro_ours < 0.02 and repro_theirs < 0.02  # both reproduce the demonstration

    tr, yr, _ = ours.rollout(x0=q[0], goal=moved, duration=3.0, dt=0.002)
    dev_ours = _peak_deviation(t, q, tr, yr, moved)
    tr, yr = theirs.rollout(q[0], moved, 0.002)
    dev_theirs = _peak_deviation(t, q, tr, yr, moved)
    assert np.abs(yr[-1] - moved).max() < 0.005  # it does reach the new goal
    tr, yp = promp.rollout(q[0], moved, 0.002)
    dev_promp = _peak_deviation(t, q, tr, yp, moved)
    assert np.abs(yp[0] - q[0]).max() < 1e-3 and np.abs(yp[-1] - moved).max() < 1e-3
    # measured: ours 0.021 rad (its reproduction error), movement_primitives' DMP 0.19 rad,
    # the conditioned ProMP 0.099 rad (conditioning adds a smooth offset, it does not stretch)
    assert dev_ours < 0.03
    assert dev_theirs > 0.1 and dev_theirs > 5 * dev_ours
    assert dev_promp > 0.05


def test_skills_round_trip_through_json():
    from lfd_bench_movement_primitives.learners import MpDMPPrimitive, MpProMPPrimitive

    step, moved = _span()
    for cls in (MpDMPPrimitive, MpProMPPrimitive):
        prim = cls.fit([step])
        back = cls.from_dict(json.loads(json.dumps(prim.to_dict())))
        a = prim.rollout(step.q[0], moved, 0.002)[1]
        b = back.rollout(step.q[0], moved, 0.002)[1]
        assert np.allclose(a, b)


def test_a_promp_conditioned_on_a_shifted_start_and_goal_shifts_the_whole_path():
    """A span that returns where it began (a pour) started elsewhere keeps its shape there: the
    prior's shift term carries the offset through the middle instead of letting the path sag back
    to the demonstrated joints (where the glass was taught)."""
    from lfd_bench_movement_primitives.learners import MpProMPPrimitive

    t = np.linspace(0.0, 3.0, 376)
    bump = np.sin(np.pi * t / t[-1]) ** 2
    q = np.stack([0.8 * bump, 0.3 * bump, -0.5 * bump], axis=1) + [0.1, -1.0, 0.5]
    prim = MpProMPPrimitive.fit([MotionStep("pour", None, t, q, np.zeros((len(t), 7)), None)])
    shift = np.array([0.3, -0.2, 0.25])
    t_roll, y = prim.rollout(q[0] + shift, q[-1] + shift, 0.002)
    y = np.stack([np.interp(t, t_roll, y[:, j]) for j in range(3)], axis=1)
    assert np.abs(y - (q + shift)).max() < 0.05  # measured 0.023 rad
