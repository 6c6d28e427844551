"""The household success predicates, clause by clause, on scripted states (no robot runs).

For each task a scripted "done" state (items put where the task wants them and settled in the
physics, the trial log filled by trace samples) passes; each case then breaks exactly one clause
and the predicate fails naming it. Also: the impact log catches a real drop and not a careful
set-down, and the robot's contact log catches a real collision.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from collections.abc import Callable  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from lfd_bench.evaluation.success import _PREDICATES, wants_impacts  # noqa: E402
from lfd_bench.geometry import Pose, yaw_quat  # noqa: E402
from lfd_bench.sim.placement import sample_placement  # noqa: E402
from lfd_bench.sim.scene import Scene, scene_for  # noqa: E402
from lfd_bench.suites import load  # noqa: E402
from lfd_bench.suites.household import room  # noqa: E402

LAY = "household/lay-table-v1"
UNPACK = "household/unpack-groceries-v1"
SETTLE_STEPS = 250
SAMPLES = 3


def _sample(scene: Scene, n: int = SAMPLES) -> None:
    for _ in range(n):
        mujoco.mj_step(scene.model, scene.data, nstep=20)
        scene.track_impacts()
        scene.sample()


def _settle(scene: Scene) -> None:
    for _ in range(SETTLE_STEPS):
        mujoco.mj_step(scene.model, scene.data)
    scene._peak_force[:] = 0.0  # settling from the scripted poses is not part of the trial
    _sample(scene)


def _judge(scene: Scene) -> tuple[bool, str | None, dict[str, float]]:
    task = scene.task
    return _PREDICATES[task.success](scene, **task.success_params)


def _fresh(task_id: str, seed: int = 0) -> Scene:
    load("household")
    scene = scene_for(task_id)
    rng = np.random.default_rng(seed)
    scene.reset(sample_placement(scene.task, rng), rng)
    return scene


def _put(scene: Scene, name: str, xy: np.ndarray, z: float, yaw: float = 0.0) -> None:
    scene.set_object_pose(name, Pose(np.array([xy[0], xy[1], z + 0.0005]), yaw_quat(yaw)))


def _laid(scene: Scene, skip: str | None = None) -> None:
    """Every item at its place (``skip``: leave that one to the case), the cup on its saucer."""
    places = room.place_setting(scene.fixture_pose("table"))
    top = room.TABLE_TOP
    for item in ("plate", "saucer", "glass"):
        if item != skip:
            _put(scene, item, places[item], top)
    if skip != "cup":
        saucer = scene.object_pose("saucer")
        scene.set_object_pose("cup", scene.nest_pose(saucer, "saucer"))
    mujoco.mj_forward(scene.model, scene.data)
    _settle(scene)


def _plate_off(scene: Scene) -> None:
    _laid(scene, skip="plate")
    places = room.place_setting(scene.fixture_pose("table"))
    _put(scene, "plate", places["plate"] + np.array([0.04, 0.0]), room.TABLE_TOP)
    _settle(scene)


def _glass_over(scene: Scene) -> None:
    _laid(scene, skip="glass")
    places = room.place_setting(scene.fixture_pose("table"))
    lying = Pose(np.array([*places["glass"], room.TABLE_TOP + 0.036]),
                 np.array([np.sqrt(0.5), np.sqrt(0.5), 0.0, 0.0]))  # fmt: skip
    scene.set_object_pose("glass", lying)
    _settle(scene)


def _cup_beside(scene: Scene) -> None:
    _laid(scene, skip="cup")
    places = room.place_setting(scene.fixture_pose("table"))
    _put(scene, "cup", places["cup"] + np.array([0.0, -0.13]), room.TABLE_TOP)
    _settle(scene)


def _glass_was_on_the_floor(scene: Scene) -> None:
    _put(scene, "glass", np.array([0.5, 0.2]), 0.0)
    _settle(scene)
    _laid(scene)


def _cup_let_fall(scene: Scene) -> None:
    """Released 8 cm above its saucer: it lands there, but it fell (and hit it)."""
    _laid(scene, skip="cup")
    saucer = scene.object_pose("saucer")
    nest = scene.nest_pose(saucer, "saucer")
    scene.set_object_pose("cup", Pose(nest.pos + np.array([0.0, 0.0, 0.08]), nest.quat))
    mujoco.mj_forward(scene.model, scene.data)
    for _ in range(20):
        _sample(scene, 1)
    mujoco.mj_step(scene.model, scene.data, nstep=200)
    _sample(scene)


def _cup_knocked(scene: Scene) -> None:
    """A scripted trace: the log says the cup took 10 times its weight at some step."""
    _laid(scene)
    m = scene.model
    weight = float(m.body_subtreemass[scene.objects["cup"].body]) * 9.81
    scene.note_peak_force("cup", 10.0 * weight)


def _hand_closed(scene: Scene) -> None:
    _laid(scene)
    m, d = scene.model, scene.data
    for joint in scene.robot.hand.opening_joints:
        d.qpos[m.jnt_qposadr[m.joint(f"albert/hand/{joint}").id]] = 1.0
    mujoco.mj_forward(m, d)


def _robot_hit_the_counter(scene: Scene) -> None:
    """The platform driven into the counter's front (y = 1.4): a real contact in the physics."""
    (_laid if scene.task.id == LAY else _unpacked)(scene)
    scene.set_base_pose(Pose(np.array([0.8, 1.4 - 0.3 + 0.005, 0.0]), yaw_quat(0.0)))
    mujoco.mj_forward(scene.model, scene.data)
    scene.sample()


def _unpacked(scene: Scene, skip: str | None = None) -> None:
    for i, item in enumerate(("box", "can", "jar")):
        if item != skip:
            _put(scene, item, np.array([2.2, -1.05 + 0.22 * i]), room.SHELF_TOP)
    mujoco.mj_forward(scene.model, scene.data)
    _settle(scene)


def _can_left_in_the_tray(scene: Scene) -> None:
    _unpacked(scene, skip="can")


def _jar_over(scene: Scene) -> None:
    _unpacked(scene, skip="jar")
    lying = Pose(np.array([2.2, -0.61, room.SHELF_TOP + 0.043]),
                 np.array([np.sqrt(0.5), np.sqrt(0.5), 0.0, 0.0]))  # fmt: skip
    scene.set_object_pose("jar", lying)
    _settle(scene)


def _box_was_on_the_floor(scene: Scene) -> None:
    _put(scene, "box", np.array([0.5, 0.2]), 0.0)
    _settle(scene)
    _unpacked(scene)


def _hand_hit_a_chair(scene: Scene) -> None:
    """A scripted trace: the hand touched a chair (the table's or the counter's surface would be
    allowed: a fingertip under a plate's rim reaches the table as it lands)."""
    _laid(scene)
    scene.hand_touched.update({"table", "counter", "chair_e"})


Case = Callable[[Scene], None]
CASES: dict[str, tuple[Case, list[tuple[str, Case, str]]]] = {
    LAY: (
        _laid,
        [
            ("placed", _plate_off, "plate 4.0 cm from its place"),
            ("upright", _glass_over, "glass not upright"),
            ("cup on saucer", _cup_beside, "cup not on the saucer"),
            ("dropped", _glass_was_on_the_floor, "glass dropped on the floor"),
            ("let fall", _cup_let_fall, "cup dropped (fell"),
            ("unbroken", _cup_knocked, "(broken)"),
            ("let go of", _hand_closed, "hand never let go"),
            ("no collision", _robot_hit_the_counter, "robot collided with counter"),
            ("hand on a chair", _hand_hit_a_chair, "robot collided with chair_e"),
        ],
    ),
    UNPACK: (
        _unpacked,
        [
            ("on the shelf", _can_left_in_the_tray, "can not on the shelf"),
            ("upright", _jar_over, "jar not upright"),
            ("dropped", _box_was_on_the_floor, "box dropped on the floor"),
            ("no collision", _robot_hit_the_counter, "robot collided with counter"),
        ],
    ),
}


@pytest.mark.parametrize("task_id", list(CASES))
def test_the_scripted_done_state_passes(task_id: str) -> None:
    scene = _fresh(task_id)
    CASES[task_id][0](scene)
    ok, why, metrics = _judge(scene)
    assert ok, why
    assert all(np.isfinite(v) for v in metrics.values())


@pytest.mark.parametrize("task_id", list(CASES))
def test_the_start_state_fails(task_id: str) -> None:
    scene = _fresh(task_id)
    _sample(scene)
    ok, why, _ = _judge(scene)
    assert not ok and why


@pytest.mark.parametrize(
    ("task_id", "clause"), [(t, c[0]) for t, (_, cases) in CASES.items() for c in cases]
)
def test_one_clause_broken_fails_naming_it(task_id: str, clause: str) -> None:
    _, cases = CASES[task_id]
    _, breaker, reason = next(c for c in cases if c[0] == clause)
    scene = _fresh(task_id, seed=1)
    breaker(scene)
    ok, why, _ = _judge(scene)
    assert not ok
    assert why is not None and reason in why, why


def test_the_hand_may_touch_the_supports() -> None:
    scene = _fresh(LAY)
    _laid(scene)
    scene.hand_touched.update({"table", "counter"})
    ok, why, _ = _judge(scene)
    assert ok, why


def test_the_place_setting_moves_with_the_table() -> None:
    a, b = _fresh(LAY, seed=2), None
    places_a = room.place_setting(a.fixture_pose("table"))
    b = _fresh(LAY, seed=5)
    places_b = room.place_setting(b.fixture_pose("table"))
    assert np.linalg.norm(places_a["plate"] - places_b["plate"]) > 0.01
    # Laid at seed 5's table, judged there: passes; the same items judged against seed 2's
    # table position would be off.
    _laid(b)
    assert _judge(b)[0]


def test_impacts_are_logged_every_step_for_table_laid() -> None:
    """A careful set-down (from 2 mm) stays under the limit, a 3 cm drop does not."""
    assert wants_impacts("table_laid") and not wants_impacts("groceries_unpacked")
    from lfd_bench.suites.household.predicates import impact_g

    limit = _fresh(LAY).task.success_params["max_impact_g"]
    peaks = {}
    for height in (0.002, 0.03):
        scene = _fresh(LAY)
        _laid(scene, skip="glass")
        places = room.place_setting(scene.fixture_pose("table"))
        _put(scene, "glass", places["glass"], room.TABLE_TOP + height)
        mujoco.mj_forward(scene.model, scene.data)
        for _ in range(300):
            mujoco.mj_step(scene.model, scene.data)
            scene.track_impacts()
        peaks[height] = impact_g(scene, "glass")
    assert peaks[0.002] < limit < peaks[0.03], peaks


def test_a_stack_at_rest_loads_the_saucer_once_with_the_cup() -> None:
    """The saucer under its cup bears its own weight and the cup's from the table, and the
    cup's from the cup: one body at a time its peak is the table's push, (saucer + cup)
    weights. Summed over bodies the cup counted twice, and a cup set down with care read as
    a broken saucer."""
    scene = _fresh(LAY)
    _laid(scene)
    mujoco.mj_forward(scene.model, scene.data)
    for _ in range(SETTLE_STEPS):
        mujoco.mj_step(scene.model, scene.data)
    scene._peak_force[:] = 0.0  # the settling from the scripted poses
    for _ in range(50):
        mujoco.mj_step(scene.model, scene.data)
        scene.track_impacts()
    m, g = scene.model, -float(scene.model.opt.gravity[2])
    w_saucer = float(m.body_subtreemass[scene.objects["saucer"].body]) * g
    w_cup = float(m.body_subtreemass[scene.objects["cup"].body]) * g
    peak = scene.object_peak_force["saucer"]
    assert peak == pytest.approx(w_saucer + w_cup, rel=0.1), (peak, w_saucer, w_cup)
