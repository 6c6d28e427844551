"""The household room as data: walls, furniture footprints, surface heights, the place setting.

The same numbers as ``assets/scenes/household_room.xml`` (tests/test_household_models.py checks
that they agree), for what must not read the simulator: the base planner (footprints to keep
the platform off), the laser map (the walls and furniture sides a beam at 0.3 m meets), and the
success predicates (where the place setting belongs on the table, where the shelf is).

World frame: floor z = 0, origin at the room's centre, x east, y north (the scene file's).
Everything is a box: :class:`Box` (centre, half sizes, yaw, top height). The table moves per trial
(the task file's ``[[fixtures]]``): :func:`obstacles` and :func:`place_setting` take its pose.

The place setting (Ehrenmann et al. 2002, §6: "crockery is placed for one person"; their figure
10 shows a plate, a saucer with a cup and a glass). Layout by the common Western convention (for
example the Emily Post Institute's basic setting, stated here as our convention): the plate
centred on the diner's seat with its rim 2.5 cm from the table edge, the glass above the plate on
the right (at the knife's tip), the cup on its saucer to the right. Offsets are in the diner's
frame: ``u`` to the diner's right, ``v`` away from the diner across the table, from the middle of
the table's edge; the diner sits at the table's north long side (the side the robot serves from,
looking south).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfd_bench.geometry import Pose, yaw_quat


@dataclass(frozen=True)
class Box:
    """A box standing on the floor, as the planners see it."""

    name: str
    center: tuple[float, float]
    """Centre of its footprint (m, world)."""
    half: tuple[float, float]
    """Half sizes along its own x and y (m)."""
    yaw: float = 0.0
    """Rotation of its x axis from the world's x (rad)."""
    top: float = 0.0
    """Height of its top (m): what stands on it stands at this z."""
    bottom: float = 0.0
    """Height of its underside (m): 0 for a solid block, the top's underside for a table top
    over legs (a laser beam below it passes)."""

    def corners(self) -> np.ndarray:
        """Footprint corners (4, 2), counter-clockwise."""
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        hx, hy = self.half
        local = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
        return local @ np.array([[c, s], [-s, c]]) + np.asarray(self.center)

    def contains(self, xy: np.ndarray, margin: float = 0.0) -> bool:
        """Is a point (x, y) inside the footprint grown by ``margin``?"""
        d = np.asarray(xy, dtype=float) - np.asarray(self.center)
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        local = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
        return bool(np.all(np.abs(local) <= np.asarray(self.half) + margin))

    def moved(self, pose: Pose) -> Box:
        """The box of a moving frame's footprint in the world, for the frame at ``pose`` (the
        table's boxes are in its own frame: ``TABLE.moved(table_pose(offset))``)."""
        heading = pose.rotation[:, 0]
        yaw = float(np.arctan2(heading[1], heading[0]))
        centre = pose.transform_point(np.array([*self.center, 0.0]))[:2]
        return Box(self.name, (float(centre[0]), float(centre[1])), self.half, self.yaw + yaw,
                   self.top, self.bottom)  # fmt: skip


ROOM_HALF = (2.5, 2.0)
"""Inner faces of the walls at x = +-2.5 m and y = +-2.0 m (a 5 x 4 m room)."""
WALL_THICKNESS = 0.1
WALLS = (
    Box("wall_n", (0.0, 2.05), (2.6, 0.05), top=2.4),
    Box("wall_s", (0.0, -2.05), (2.6, 0.05), top=2.4),
    Box("wall_e", (2.55, 0.0), (0.05, 2.0), top=2.4),
    Box("wall_w", (-2.55, 0.0), (0.05, 2.0), top=2.4),
)

COUNTER_TOP = 0.90
"""Kitchen worktop height (m): 0.90 m, the usual EN 1116 / DIN 18022 kitchen height (approx.)."""
COUNTER = Box("counter", (0.8, 1.7), (1.0, 0.3), top=COUNTER_TOP)
"""Along the north wall, x -0.2 .. 1.8, y 1.4 .. 2.0 (the worktop's front edge at y = 1.4)."""
TRAY = Box("tray", (1.45, 1.57), (0.2, 0.15), top=COUNTER_TOP + 0.005)
"""Inside of the open grocery tray on the counter (floor 5 mm above the worktop, walls 4 cm),
its front wall 1.4 cm behind the worktop's edge: 11 cm further back, the groceries' top
grasps were out of the arm's reach from every base pose in front of the counter (a pre-grasp
wrist 0.83 m from the shoulder; the arm stretches to 0.79 m)."""
TRAY_WALL = 0.04

TABLE_TOP = 0.75
"""Dining table height (m): 0.75 m, the usual height of a dining table (EN 1730 class, approx.)."""
TABLE_NOMINAL = (-0.7, -0.9, 0.0)
"""The table's origin (x, y, yaw) in the scene file; a task's fixture offset moves it."""
TABLE = Box("table", (0.0, 0.0), (0.6, 0.4), top=TABLE_TOP, bottom=TABLE_TOP - 0.04)
"""The table top in the table's own frame (1.2 x 0.8 m, long sides along x); over four legs."""
TABLE_LEGS = tuple(
    Box(f"leg_{n}", (sx * 0.525, sy * 0.325), (0.025, 0.025), top=TABLE_TOP - 0.04)
    for n, sx, sy in (("ne", 1, 1), ("nw", -1, 1), ("se", 1, -1), ("sw", -1, -1))
)
CHAIRS = (
    Box("chair_e", (0.925, 0.0), (0.225, 0.225), top=0.92),
    Box("chair_w", (-0.925, 0.0), (0.225, 0.225), top=0.92),
)
"""Chairs at the table's short ends (table frame), backs 0.92 m high: obstacles that move with
it."""

SHELF_TOP = 0.85
"""The cupboard's open shelf (m): its board's top face. At 0.95 m the arm could not put the
box down from above 30 cm inside the cupboard: its wrist would stand 1.37 m high, 0.56 m above
the shoulder (no IK solution with the hand pointing down)."""
CUPBOARD = Box("cupboard", (2.25, -0.8), (0.2, 0.4), top=1.9)
SHELF = Box("shelf", (2.24, -0.8), (0.19, 0.38), top=SHELF_TOP)
"""The shelf's usable area, inside the side panels (y -1.18 .. -0.42) and in front of the back
panel (x 2.05 .. 2.43)."""


def table_pose(offset: Pose | None = None) -> Pose:
    """The table's world pose (origin on the floor under the top's centre) for a trial's fixture
    offset (the placement's ``@table``; None: the scene file's)."""
    x, y, yaw = TABLE_NOMINAL
    nominal = Pose(np.array([x, y, 0.0]), yaw_quat(yaw))
    if offset is None:
        return nominal
    return Pose(nominal.pos + offset.pos, offset.quat) @ Pose(np.zeros(3), nominal.quat)


def table_boxes(table: Pose) -> tuple[Box, ...]:
    """The table top, its legs and its chairs in the world, for the table at ``table``."""
    return tuple(b.moved(table) for b in (TABLE, *TABLE_LEGS, *CHAIRS))


def obstacles(table: Pose) -> tuple[Box, ...]:
    """Every footprint the base must keep off (walls, counter, cupboard, table and chairs)."""
    return (*WALLS, COUNTER, CUPBOARD, TABLE.moved(table), *(c.moved(table) for c in CHAIRS))


def laser_boxes(table: Pose, height: float = 0.3) -> tuple[Box, ...]:
    """What a horizontal beam at ``height`` meets: every box whose solid part spans that height
    (the table top does not; its legs and the chairs do)."""
    boxes = (*WALLS, COUNTER, CUPBOARD, *table_boxes(table))
    return tuple(b for b in boxes if b.bottom <= height <= b.top)


PLACE_SETTING_UV: dict[str, tuple[float, float]] = {
    # Plate (26 cm): centred, its rim 2.5 cm from the edge (v = 0.025 + 0.13).
    "plate": (0.0, 0.155),
    # Saucer (15 cm) with the cup, to the right, a little back from the plate's centre line.
    "saucer": (0.24, 0.20),
    "cup": (0.24, 0.20),
    # Glass (7 cm) above the plate on the right, at the knife's tip.
    "glass": (0.12, 0.33),
}
"""Where each item's centre goes, (u right of the diner, v across the table) in m from the
middle of the table's north edge."""


def place_setting(table: Pose) -> dict[str, np.ndarray]:
    """World (x, y) of each item's centre in the place setting, for the table at ``table``."""
    out = {}
    for item, (u, v) in PLACE_SETTING_UV.items():
        # The diner at the north edge looks south (-y of the table): right is -x, away is -y.
        local = np.array([-u, TABLE.half[1] - v, 0.0])
        out[item] = table.transform_point(local)[:2]
    return out
