"""Cost of the keyframe suite's motion capture and planning, the hot paths of
``lfd-bench reproduce keyframe`` besides localisation and physics.

Run with ``pytest benchmarks --benchmark-only -n 0 -k keyframe_mocap``. Two numbers:

* ``test_keyframe_mocap_record_one_take``: one action-layer take (a "large operation" arc)
  performed and captured -- the person's motion, the 8-camera visibility of the 18 markers
  against the body's capsules, noise, calibration and the hand fits; the action layer is 140 of
  them. Take 0 of each of the 14 primitives took 0.24 s of CPU each on average before the
  visibility test culled the rays by bounding spheres, 0.09 s after (loaded 2-core machine).
* ``test_keyframe_mocap_plan_item_picking``: the gmm-primitives planner on the picking task
  (skill time warp, PVT points, IK) from the demonstrated placement.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from lfd_bench.harness.pipeline import demo_count, demo_seed, record_demo
from lfd_bench.learners.base import PlanningContext, get_learner
from lfd_bench.sim.placement import demo_placement
from lfd_bench.sim.scene import scene_for
from lfd_bench.suites import load
from lfd_bench.suites.keyframe import action_layer
from lfd_bench.tasks import get_task

PICKING = "keyframe/item-picking-v1"


def test_keyframe_mocap_record_one_take(benchmark) -> None:
    spec = action_layer.load_action_script()
    p = spec.primitive_names.index("large operation/arc")
    demo = benchmark(action_layer.record_take, spec, p, 5)
    assert demo.meta["truth/primitive"] == "large operation/arc"


@cache
def _picking_skill():
    load("keyframe")
    task = get_task(PICKING)
    demos = [record_demo(task, demo_seed(777, k)) for k in range(demo_count(task))]
    return get_learner("gmm-primitives").fit(demos, task)


def test_keyframe_mocap_plan_item_picking(benchmark) -> None:
    skill = _picking_skill()
    task = get_task(PICKING)
    scene = scene_for(PICKING)
    scene.home()
    ctx = PlanningContext(task, scene.arm_q(), scene.model.opt.timestep, model=scene.model,
                          qpos=scene.data.qpos.copy(), table_z=scene.table_z)  # fmt: skip
    plan = benchmark(skill.plan, demo_placement(task), ctx, np.random.default_rng(0))
    assert plan.duration > 0
