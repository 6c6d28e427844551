"""The household room as the robot's planners know it: the laser's static map, the movable
table's outlines, the drive's obstacles and the supports things stand on
(Ehrenmann, Zöllner, Rogalla and Dillmann 2002, §6: ALBERT "moves freely" in a household
environment it has a map of)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from lfd_bench.geometry import Pose, quat_yaw, yaw_quat
from lfd_bench.suites.household.learner.localization import (
    MapRect,
)

# ------------------------------------------------------------------------------------------------
# The room, as the planners need it.
# ------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Support:
    """A surface things are picked from and put on (a counter, the table): its footprint and
    top height."""

    name: str
    rect: MapRect
    top_z: float
    open_side: tuple[float, float] | None = None
    """The outward normal (map frame) of the one side the arm reaches in from (a shelf inside
    a cupboard: its open front); None: any side. Chosen by nearness, a box put down near the
    shelf's side panel got the panel's side, and no base pose there reaches over it."""

    def side(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The open side's midpoint and outward normal, or None (:attr:`open_side`)."""
        if self.open_side is None:
            return None
        normal = np.asarray(self.open_side, dtype=float)
        r = self.rect
        ax = np.array([np.cos(r.yaw), np.sin(r.yaw)])
        ay = np.array([-ax[1], ax[0]])
        depth = abs(float(normal @ ax)) * r.hx + abs(float(normal @ ay)) * r.hy
        return np.array([r.cx, r.cy]) + normal * depth, normal

    @property
    def frame(self) -> Pose:
        """The support's frame: centre of its top, x along its rectangle's x."""
        return Pose(np.array([self.rect.cx, self.rect.cy, self.top_z]), yaw_quat(self.rect.yaw))


@dataclass(frozen=True)
class RoomMap:
    """What the robot knows of the room: the laser's static map, the movable table's outlines
    (its own frame), the drive's obstacles and the supports, for a table pose (map frame)."""

    laser: tuple[MapRect, ...]
    """What the laser sees of the room that never moves (walls, counter, cupboard)."""
    table_laser: tuple[MapRect, ...]
    """What it sees of the table and its chairs, in the table's frame."""
    table_nominal: np.ndarray
    """(x, y, yaw) of the table where the map has it."""
    table: np.ndarray
    """(x, y, yaw) of the table as the robot believes it now stands."""
    obstacles: tuple[MapRect, ...]
    supports: dict[str, Support]
    floor: MapRect | None = None
    """The floor inside the walls (where the base can stand at all)."""

    def support_under(self, xy: np.ndarray) -> Support:
        """The support whose footprint holds ``xy`` (nearest if none does)."""
        from lfd_bench.suites.household.learner.mobile import rect_distance

        return min(self.supports.values(), key=lambda s: float(rect_distance(s.rect, xy)[0]))


def _rect(box: Any) -> MapRect:
    return MapRect(float(box.center[0]), float(box.center[1]), float(box.half[0]),
                   float(box.half[1]), float(box.yaw))  # fmt: skip


def _planar(pose: Pose) -> np.ndarray:
    return np.array([pose.pos[0], pose.pos[1], quat_yaw(pose.quat)])


def _pose3(xyyaw: Sequence[float]) -> Pose:
    return Pose(np.array([xyyaw[0], xyyaw[1], 0.0]), yaw_quat(float(xyyaw[2])))


LASER_HEIGHT_M = 0.3
"""Height of the laser's plane (the robot's ``LASER_POS``): the boxes spanning it are mapped."""
CHAIR_BASE_HALF_M = 0.2
"""Half size of a chair's base under its seat, what the laser's plane cuts (the scene file's
``chair_*_base``: 0.4 m square under a 0.45 m seat); ``room.CHAIRS`` are the seats."""


def room_map(table: Sequence[float] | None = None) -> RoomMap:
    """The household room as the robot's map (:mod:`lfd_bench.suites.household.room`), the
    table at ``table`` (x, y, yaw; None: where the map has it)."""
    from lfd_bench.suites.household import room

    nominal = _planar(room.table_pose(None))
    where = nominal if table is None else np.asarray(table, dtype=float)
    table_pose = _pose3(where)
    static = tuple(
        _rect(b) for b in (*room.WALLS, room.COUNTER, room.CUPBOARD)
        if b.bottom <= LASER_HEIGHT_M <= b.top
    )  # fmt: skip
    chairs = tuple(replace_half(c, CHAIR_BASE_HALF_M) for c in room.CHAIRS)
    table_laser = tuple(_rect(b) for b in (*room.TABLE_LEGS, *chairs))
    supports = {
        "counter": Support("counter", _rect(room.COUNTER), room.COUNTER.top),
        "table": Support("table", _rect(room.TABLE.moved(table_pose)), room.TABLE.top),
        "shelf": Support("shelf", _rect(room.SHELF), room.SHELF.top, open_side=(-1.0, 0.0)),
        "tray": Support("tray", _rect(room.TRAY), room.TRAY.top),
    }
    return RoomMap(
        laser=static,
        table_laser=table_laser,
        table_nominal=nominal,
        table=where,
        obstacles=tuple(_rect(b) for b in room.obstacles(table_pose)),
        supports=supports,
        floor=_floor(room.WALLS),
    )


def _floor(walls: Sequence[Any]) -> MapRect:
    """The floor inside axis-aligned walls round the origin: between their inner faces."""
    x_walls = [b for b in walls if b.half[1] > b.half[0]]  # running along y: east and west
    y_walls = [b for b in walls if b.half[0] > b.half[1]]
    x0 = max(b.center[0] + b.half[0] for b in x_walls if b.center[0] < 0.0)
    x1 = min(b.center[0] - b.half[0] for b in x_walls if b.center[0] > 0.0)
    y0 = max(b.center[1] + b.half[1] for b in y_walls if b.center[1] < 0.0)
    y1 = min(b.center[1] - b.half[1] for b in y_walls if b.center[1] > 0.0)
    return MapRect(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (x1 - x0), 0.5 * (y1 - y0))


def replace_half(box: Any, half: float) -> Any:
    return replace(box, half=(half, half))
