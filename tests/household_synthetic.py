"""Synthetic glove demonstrations for the household analysis tests: pick-and-place actions with
known instants, written straight into the streams of ``lfd_bench.suites.household.streams``.

Not the suite's demonstrator (that one simulates a hand in MuJoCo): this is a small, fully
controlled generator so that each clause of the analysis can be tested where a recorded
demonstration cannot produce the case (a force blip without finger motion, a chosen grasp
type, an injected dynamic grasp). Each action: the hand reaches (minimum-jerk), the fingers close
onto the object over the reach's last 0.5 s (the grasp instant: they stop), the grip force
rises to a plateau, the object is carried, touches the table (a damped 12 Hz force oscillation),
rests, and the fingers open (the release instant: they start), the force falling as they do.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lfd_bench.demo.record import Demonstration, Stream
from lfd_bench.suites.household.learner.grasp_types import PROTOTYPES, prototype_angles
from lfd_bench.suites.household.streams import (
    CAMERA_HZ,
    FORCE_HZ,
    GLOVE_HZ,
    TRACKER_HZ,
    TRANSMITTER_META,
)

TABLE_Z = 0.75
WRIST_ABOVE_M = 0.09


@dataclass
class Action:
    """One pick-and-place of ``obj`` from ``start`` to ``goal`` (xyz of the object origin)."""

    obj: str
    grasp_type: str
    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    dynamic: bool = False


@dataclass
class SynthConfig:
    glove_noise: float = 0.005
    glove_offset: float = 0.03
    force_noise: float = 0.03
    grip_n: float = 3.0
    knock_n: float = 2.5
    tracker_noise: float = 0.0008
    distortion: float = 0.01
    camera_noise: float = 0.01
    camera_drop: float = 0.3
    object_noise: float = 0.004
    blips: list[float] = field(default_factory=list)
    """Times of force blips (0.3 s, 2 N on the index) without any finger motion."""


def _minjerk(s: np.ndarray) -> np.ndarray:
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10 - 15 * s + 6 * s**2)


OPEN = prototype_angles("platform") * 0.5


def make_demo(
    actions: list[Action],
    seed: int = 0,
    cfg: SynthConfig | None = None,
    objects: dict[str, tuple[float, float, float]] | None = None,
) -> Demonstration:
    """A demonstration of ``actions`` in order; ``objects`` adds still, never-touched objects."""
    cfg = cfg or SynthConfig()
    rng = np.random.default_rng(seed)
    reach, settle_grip, carry, rest, open_s, retreat = 1.4, 0.35, 1.6, 0.45, 0.5, 0.9
    t_cur = 0.8
    home = np.array([0.0, -0.3, 1.05])
    # key instants and wrist waypoints
    truth_actions = []
    way_t, way_p = [0.0, t_cur], [home, home]
    for a in actions:
        p0 = np.array(a.start) + [0, 0, WRIST_ABOVE_M]
        p1 = np.array(a.goal) + [0, 0, WRIST_ABOVE_M]
        tg = t_cur + reach
        tc = tg + settle_grip + carry
        tr = tc + rest
        truth_actions.append(
            {
                "object": a.obj,
                "grasp_type": a.grasp_type,
                "t_grasp": tg,
                "t_release": tr,
                "t_contact_table": tc,
            }  # fmt: skip
        )
        lift = (p0 + p1) / 2 + [0, 0, 0.15]
        way_t += [tg, tg + settle_grip, tg + settle_grip + carry / 2, tc, tr, tr + open_s]
        way_p += [p0, p0, lift, p1, p1, p1]
        t_cur = tr + open_s + retreat
        way_t.append(t_cur)
        way_p.append(home)
    t_end = t_cur + 0.8
    way_t.append(t_end)
    way_p.append(home)

    def wrist_at(t: np.ndarray) -> np.ndarray:
        out = np.empty((len(t), 3))
        wt = np.array(way_t)
        for i, tt in enumerate(t):
            k = int(np.clip(np.searchsorted(wt, tt, side="right") - 1, 0, len(wt) - 2))
            s = _minjerk(np.array((tt - wt[k]) / max(wt[k + 1] - wt[k], 1e-9)))
            out[i] = way_p[k] + s * (way_p[k + 1] - way_p[k])
        return out

    # glove
    tg_ = np.arange(0.0, t_end, 1.0 / GLOVE_HZ)
    glove = np.tile(OPEN, (len(tg_), 1))
    for a, ta in zip(actions, truth_actions, strict=True):
        closed = prototype_angles(a.grasp_type)
        s_close = _minjerk((tg_ - (ta["t_grasp"] - 0.5)) / 0.5)
        s_open = _minjerk((tg_ - ta["t_release"]) / open_s)
        level = s_close - s_open
        level[tg_ > ta["t_release"] + open_s] = 0.0
        level[tg_ < ta["t_grasp"] - 0.5] = 0.0
        glove += level[:, None] * (closed - OPEN)
        if a.dynamic:  # the fingers roll the object: index and thumb move against each other
            d0 = ta["t_grasp"] + settle_grip + 0.2
            m = (tg_ > d0) & (tg_ < d0 + 0.6)
            env = np.sin(np.pi * (tg_[m] - d0) / 0.6) ** 2
            glove[m, 4:7] += (0.25 * env * np.sin(2 * np.pi * 1.5 * (tg_[m] - d0)))[:, None]
    glove += cfg.glove_offset * rng.standard_normal(22)
    glove += cfg.glove_noise * rng.standard_normal(glove.shape)

    # forces
    tf = np.arange(0.0, t_end, 1.0 / FORCE_HZ)
    forces = np.zeros((len(tf), 5))
    for a, ta in zip(actions, truth_actions, strict=True):
        c = np.array(PROTOTYPES[a.grasp_type].contacts, dtype=float)
        up = np.clip((tf - ta["t_grasp"]) / 0.12, 0, 1)
        down = np.clip((tf - ta["t_release"]) / 0.12, 0, 1)
        level = (up - down) * cfg.grip_n
        knock_t = tf - ta["t_contact_table"]
        knock = np.where(knock_t >= 0, cfg.knock_n * np.exp(-knock_t / 0.08)
                         * np.sin(2 * np.pi * 12 * knock_t), 0.0)  # fmt: skip
        level = level + np.where(level > 0, knock, 0.0)
        if a.dynamic:
            d0 = ta["t_grasp"] + settle_grip + 0.2
            m = (tf > d0) & (tf < d0 + 0.6)
            env = np.sin(np.pi * (tf[m] - d0) / 0.6) ** 2
            level[m] += 1.5 * env * np.sin(2 * np.pi * 1.5 * (tf[m] - d0))
        forces += c[None, :] * level[:, None] * rng.uniform(0.8, 1.2, 5)
    for tb in cfg.blips:
        forces[(tf >= tb) & (tf < tb + 0.3), 1] += 2.0
    forces = np.maximum(forces + cfg.force_noise * rng.standard_normal(forces.shape), 0.0)

    # tracker, camera
    tt = np.arange(0.0, t_end, 1.0 / TRACKER_HZ)
    wp = wrist_at(tt)
    distortion = cfg.distortion * np.sin(3.0 * wp[:, [1, 2, 0]] + [0.3, 1.1, 2.0])
    tracker_pos = wp + distortion + cfg.tracker_noise * rng.standard_normal(wp.shape)
    quat = np.tile([0.0, 1.0, 0.0, 0.0], (len(tt), 1))  # palm down
    tc_ = np.arange(0.0, t_end, 1.0 / CAMERA_HZ)
    keep = rng.random(len(tc_)) > cfg.camera_drop
    keep[[0, -1]] = True
    tc_ = tc_[keep]
    cam = wrist_at(tc_) + cfg.camera_noise * rng.standard_normal((len(tc_), 3))

    streams = {
        "glove/joints": Stream(tg_, glove),
        "glove/forces": Stream(tf, forces),
        "tracker/wrist": Stream(tt, np.concatenate([tracker_pos, quat], axis=1)),
        "camera/hand": Stream(tc_, cam),
        "truth/wrist": Stream(tt, np.concatenate([wp, quat], axis=1)),
    }
    # objects
    names = {a.obj for a in actions} | set(objects or {})
    to = np.arange(0.0, t_end, 1.0 / CAMERA_HZ)
    for name in sorted(names):
        pos = np.tile(np.array((objects or {}).get(name, (0.0, 0.0, TABLE_Z))), (len(to), 1))
        mine = [(a, ta) for a, ta in zip(actions, truth_actions, strict=True) if a.obj == name]
        if mine:
            pos[:] = mine[0][0].start
        for a, ta in mine:
            held = (to >= ta["t_grasp"]) & (to <= ta["t_release"])
            pos[held] = wrist_at(to[held]) - [0, 0, WRIST_ABOVE_M]
            pos[to > ta["t_release"]] = a.goal
        seen = ~(
            np.any([(to >= ta["t_grasp"]) & (to <= ta["t_release"]) for _, ta in mine], axis=0)
            & (rng.random(len(to)) < 0.5)
        ) if mine else np.ones(len(to), bool)  # fmt: skip
        obs = pos[seen] + cfg.object_noise * rng.standard_normal((int(seen.sum()), 3))
        q = np.tile([1.0, 0.0, 0.0, 0.0], (len(obs), 1))
        streams[f"camera/object/{name}/pose"] = Stream(to[seen], np.concatenate([obs, q], 1))
    return Demonstration(
        task="household/synthetic-v0",
        demonstrator="glove-human",
        demonstrator_version=0,
        seed=seed,
        streams=streams,
        events=(),
        meta={"truth/actions": truth_actions, TRANSMITTER_META: [0.0, 0.5, 1.5]},
    )


TABLE_SETTING = [
    Action("plate", "power_disk", (0.3, 0.4, TABLE_Z), (0.0, 0.9, TABLE_Z)),
    Action("cup", "large_diameter", (0.4, 0.5, TABLE_Z), (0.15, 0.9, TABLE_Z)),
    Action("fork", "thumb_2_finger", (0.35, 0.3, TABLE_Z), (-0.15, 0.9, TABLE_Z)),
]
