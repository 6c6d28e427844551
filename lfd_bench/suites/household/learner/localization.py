"""Where the mobile base stands: a planar laser scan matched against the room's map.

ALBERT's platform ODETE "is equipped with supersonic sensors and a planar SICK laserscanner for
self-localization and obstacle recognition" (Ehrenmann, Zöllner, Rogalla and Dillmann 2002, §6).
Here the scanner is a fan of MuJoCo rangefinders on the base (the robot's MJCF); its readings are
taken in the composed scene at the robot's true pose, with a SICK LMS-class range error
(:data:`RANGE_NOISE_M`), and matched against the room's map (walls and furniture footprints as
rectangles) starting from dead reckoning (:data:`ODOMETRY_NOISE`).

The matcher is a likelihood-field scan matcher (Thrun, Burgard and Fox 2005, *Probabilistic
Robotics*, §6.4): every beam's end point, put in the map frame at a candidate base pose, should lie
on a map outline, so the pose minimises the end points' distances to the nearest map segment.
Beams that see what the map lacks (a chair leg, a person) are outliers: the loss is robust
(``soft_l1``, scale :data:`OUTLIER_SCALE_M`) so they cannot pull the pose. The minimisation is
``scipy.optimize.least_squares`` over (x, y, yaw) from a few starts around the odometry prior,
the best kept.

The planner then works in the *estimated* frame while the physics runs in the true one, so the
matcher's error shows in every placement (see :func:`odometry_command`).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
from scipy.optimize import least_squares

from lfd_bench.exceptions import PlanningError

RANGE_NOISE_M = 0.01
"""Standard deviation of a beam's range error (m). SICK's LMS 200/291 technical description gives
a systematic error of ±15 mm and a statistical error of 5 mm (1σ) at 1-8 m in millimetre mode;
1 cm of white noise covers both (the systematic part is not modelled as a bias)."""
ODOMETRY_NOISE = (0.05, 0.05, np.radians(3.0))
"""Dead-reckoning error (σ of x, y in m and yaw in rad) of the prior the matcher starts from: a
differential-drive platform's odometry drifts by centimetres and degrees over a few metres of
driving (Borenstein and Feng 1996, "Measurement and correction of systematic odometry errors in
mobile robots", IEEE Trans. Robotics and Automation 12(6): the UMBmark's uncorrected errors of a
few cm to over 10 cm after a 4 m square)."""
OUTLIER_SCALE_M = 0.03
"""Scale of the robust loss: beam end points farther than this from every map outline count less
and less (three σ of the range noise)."""
MIN_BEAMS = 30
"""Fewest valid returns a scan needs: three unknowns, and enough beams on at least two
non-parallel walls to fix them."""
MAX_RESIDUAL_M = 0.05
"""A match whose median end-point distance stays above this has not found the map."""
MAX_CORRECTION = (0.25, np.radians(15.0))
"""The farthest (m, rad) a match may be from the odometry prior: five σ of its error. A match
farther off fits some other part of a room that looks alike from there (a symmetric room turned
round), not where the robot is."""
GRID_XY_M = np.arange(-0.12, 0.121, 0.04)
GRID_YAW_RAD = np.radians(np.arange(-8.0, 8.01, 2.0))
"""Offsets from the prior of the coarse grid searched first (3σ of the odometry error): the
matcher's local minimisation alone can settle with a beam group on a neighbouring segment."""
STARTS = 3
"""The best grid cells the local minimisation starts from."""


@dataclass(frozen=True)
class MapRect:
    """A wall or a piece of furniture in the laser's plane: a rectangle (centre, half sizes,
    yaw)."""

    cx: float
    cy: float
    hx: float
    hy: float
    yaw: float = 0.0

    def corners(self) -> np.ndarray:
        """The four corners (4, 2), counter-clockwise."""
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        local = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float) * (self.hx, self.hy)
        return local @ np.array([[c, s], [-s, c]]) + (self.cx, self.cy)


def map_segments(rects: Iterable[MapRect]) -> np.ndarray:
    """The outlines of the map's rectangles as segments (M, 2, 2): what a laser can see."""
    segments = []
    for rect in rects:
        corners = rect.corners()
        segments.extend((corners[i], corners[(i + 1) % 4]) for i in range(4))
    if not segments:
        raise PlanningError("the room map has no walls or furniture to localise against")
    return np.asarray(segments, dtype=float)


@dataclass(frozen=True)
class Scan:
    """One planar scan in the base frame: each beam's origin, direction and measured range.

    ``ranges`` holds NaN where a beam saw nothing within its range (MuJoCo's rangefinder reads -1).
    """

    origins: np.ndarray
    """(N, 2) beam origins in the base frame (m)."""
    angles: np.ndarray
    """(N,) beam directions in the base frame (rad, 0 along the base's x axis)."""
    ranges: np.ndarray
    """(N,) measured ranges (m), NaN for no return."""

    def points(self, pose: Sequence[float]) -> np.ndarray:
        """Beam end points (N, 2) in the map frame for a base pose (x, y, yaw); NaN rows for no
        return."""
        x, y, yaw = pose
        c, s = np.cos(yaw), np.sin(yaw)
        local = self.origins + self.ranges[:, None] * np.stack(
            [np.cos(self.angles), np.sin(self.angles)], axis=1
        )
        return local @ np.array([[c, s], [-s, c]]) + (x, y)


def ray_cast(segments: np.ndarray, origins: np.ndarray, angles: np.ndarray, max_range: float
             ) -> np.ndarray:  # fmt: skip
    """Ranges (N,) from each origin (N, 2) along each world angle (N,) to the first map segment,
    NaN beyond ``max_range`` (the map's own laser: a simulated scan for tests)."""
    d = np.stack([np.cos(angles), np.sin(angles)], axis=1)[:, None, :]  # (N, 1, 2)
    a, b = segments[None, :, 0, :], segments[None, :, 1, :]  # (1, M, 2)
    e = b - a
    o = origins[:, None, :]
    denom = d[..., 0] * e[..., 1] - d[..., 1] * e[..., 0]  # cross(d, e)
    w = a - o
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[..., 0] * e[..., 1] - w[..., 1] * e[..., 0]) / denom
        u = (w[..., 0] * d[..., 1] - w[..., 1] * d[..., 0]) / denom
    hit = (np.abs(denom) > 1e-12) & (t > 0) & (u >= 0) & (u <= 1)
    t = np.where(hit, t, np.inf).min(axis=1)
    return np.where(t <= max_range, t, np.nan)


def simulated_scan(
    segments: np.ndarray,
    pose: Sequence[float],
    angles: np.ndarray,
    rng: np.random.Generator | None,
    max_range: float = 8.0,
    noise: float = RANGE_NOISE_M,
) -> Scan:
    """A scan of the map from a base pose (beams from the base origin), with range noise: the
    matcher's test input without the physics."""
    x, y, yaw = pose
    origins = np.tile([x, y], (len(angles), 1))
    ranges = ray_cast(segments, origins, np.asarray(angles) + yaw, max_range)
    if rng is not None:
        ranges = ranges + rng.normal(0.0, noise, size=ranges.shape)
    return Scan(np.zeros((len(angles), 2)), np.asarray(angles, dtype=float), ranges)


# ------------------------------------------------------------------------------------------------
# The scanner in the composed scene: MuJoCo rangefinders on the base.
# ------------------------------------------------------------------------------------------------


def rangefinders(model: mujoco.MjModel, prefix: str) -> list[int]:
    """Sensor ids of the robot's rangefinders (its sites are named ``<prefix>/...``), in model
    order: the laser's beams."""
    found = []
    for i in range(model.nsensor):
        if int(model.sensor_type[i]) != int(mujoco.mjtSensor.mjSENS_RANGEFINDER):
            continue
        site = int(model.sensor_objid[i])
        if model.site(site).name.startswith(f"{prefix}/"):
            found.append(i)
    return found


def scan_from_scene(
    model: mujoco.MjModel,
    qpos: np.ndarray,
    base_body: str,
    prefix: str,
    rng: np.random.Generator | None,
    noise: float = RANGE_NOISE_M,
    max_range: float = np.inf,
) -> Scan:
    """The robot's laser as it reads in the scene at ``qpos`` (the robot's true joints: the
    physics' pose, not the planner's belief), with range noise, in the frame of ``base_body``.

    Each beam is a rangefinder on a site of the robot; its origin and direction are taken
    relative to the base body, so the scan says nothing of where the base is.
    """
    sensors = rangefinders(model, prefix)
    if not sensors:
        raise PlanningError(f"the robot {prefix!r} carries no rangefinders: no laser to localise")
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    body = model.body(base_body).id
    rot = data.xmat[body].reshape(3, 3)
    origin = data.xpos[body]
    origins, angles, ranges = [], [], []
    for i in sensors:
        site = int(model.sensor_objid[i])
        local = rot.T @ (data.site_xpos[site] - origin)
        axis = rot.T @ data.site_xmat[site].reshape(3, 3)[:, 2]
        origins.append(local[:2])
        angles.append(np.arctan2(axis[1], axis[0]))
        reading = float(data.sensordata[model.sensor_adr[i]])
        ranges.append(np.nan if reading < 0 or reading > max_range else reading)
    r = np.asarray(ranges)
    if rng is not None:
        r = r + rng.normal(0.0, noise, size=r.shape)
    return Scan(np.asarray(origins), np.asarray(angles), r)


# ------------------------------------------------------------------------------------------------
# Scan matching.
# ------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Localization:
    """The matcher's answer: the base pose in the map frame and how well the scan fits."""

    pose: np.ndarray
    """(x, y, yaw) of the base in the map frame."""
    median_residual_m: float
    """Median distance of the beams' end points to the map's outlines at that pose."""
    beams: int
    """Valid returns used."""


def _distances(points: np.ndarray, segments: np.ndarray, viewpoints: np.ndarray) -> np.ndarray:
    """Distance (N,) of each point to its nearest segment that faces the point's viewpoint
    (N, 2) (a laser sees a wall's near face only; without this a scan shifted by a wall's
    thickness fits its far faces as well). Outlines run counter-clockwise, so a segment's
    outward normal is its direction turned clockwise."""
    a, b = segments[None, :, 0, :], segments[None, :, 1, :]
    e = b - a
    normal = np.stack([e[..., 1], -e[..., 0]], axis=-1)
    facing = np.sum((viewpoints[:, None, :] - a) * normal, axis=-1) > 0
    p = points[:, None, :]
    u = np.clip(np.sum((p - a) * e, axis=-1) / np.maximum(np.sum(e * e, axis=-1), 1e-12), 0, 1)
    closest = a + u[..., None] * e
    d2 = np.where(facing, np.sum((p - closest) ** 2, axis=-1), np.inf)
    return np.sqrt(np.min(d2, axis=1))


def _grid_starts(scan: Scan, segments: np.ndarray, prior: np.ndarray) -> list[np.ndarray]:
    """The :data:`STARTS` poses of a coarse grid round the prior with the lowest robust cost
    (the same soft-L1 loss the minimisation uses)."""
    dx, dy, dyaw = np.meshgrid(GRID_XY_M, GRID_XY_M, GRID_YAW_RAD, indexing="ij")
    poses = prior + np.stack([dx.ravel(), dy.ravel(), dyaw.ravel()], axis=1)
    local = scan.origins + scan.ranges[:, None] * np.stack(
        [np.cos(scan.angles), np.sin(scan.angles)], axis=1
    )
    costs = np.empty(len(poses))
    for i in range(0, len(poses), 256):  # (chunk, beams, segments) at a time
        p = poses[i : i + 256]
        c, s = np.cos(p[:, 2]), np.sin(p[:, 2])
        x = p[:, None, 0] + c[:, None] * local[None, :, 0] - s[:, None] * local[None, :, 1]
        y = p[:, None, 1] + s[:, None] * local[None, :, 0] + c[:, None] * local[None, :, 1]
        view = scan.origins.mean(axis=0)  # the scanner, in the base frame
        vx = p[:, 0] + c * view[0] - s * view[1]
        vy = p[:, 1] + s * view[0] + c * view[1]
        views = np.repeat(np.stack([vx, vy], axis=1), len(local), axis=0)
        d = _distances(np.stack([x, y], axis=-1).reshape(-1, 2), segments, views)
        d = np.minimum(d, 10.0).reshape(len(p), -1)
        z = (d / OUTLIER_SCALE_M) ** 2
        costs[i : i + 256] = np.sum(2.0 * (np.sqrt(1.0 + z) - 1.0), axis=1)
    return [poses[k] for k in np.argsort(costs)[:STARTS]]


def _origins(scan: Scan, pose: Sequence[float]) -> np.ndarray:
    """The beams' origins (N, 2) in the map frame at a base pose."""
    x, y, yaw = pose
    c, s = np.cos(yaw), np.sin(yaw)
    return scan.origins @ np.array([[c, s], [-s, c]]) + (x, y)


def check_scan(scan: Scan) -> Scan:
    """The scan with its no-return beams dropped, or one line saying why it cannot be used."""
    shapes = (np.shape(scan.origins), np.shape(scan.angles), np.shape(scan.ranges))
    n = shapes[2][0] if len(shapes[2]) == 1 else -1
    if n < 0 or shapes[0] != (n, 2) or shapes[1] != (n,):
        raise PlanningError(
            f"laser scan is malformed: origins {shapes[0]}, angles {shapes[1]}, ranges {shapes[2]}"
        )
    if not (np.isfinite(scan.origins).all() and np.isfinite(scan.angles).all()):
        raise PlanningError("laser scan is corrupt: non-finite beam origins or angles")
    ranges = np.asarray(scan.ranges, dtype=float)
    if np.isinf(ranges).any() or (ranges[np.isfinite(ranges)] < 0).any():
        raise PlanningError("laser scan is corrupt: infinite or negative ranges")
    keep = np.isfinite(ranges)
    if keep.sum() < MIN_BEAMS:
        raise PlanningError(
            f"laser scan too short: {int(keep.sum())} valid returns of {n}, need {MIN_BEAMS}"
        )
    return Scan(scan.origins[keep], scan.angles[keep], ranges[keep])


def localize(scan: Scan, segments: np.ndarray, prior: Sequence[float]) -> Localization:
    """The base pose (x, y, yaw) in the map frame that puts the scan on the map's outlines,
    searched from ``prior`` (odometry); :class:`PlanningError` when the scan is unusable or
    does not fit the map anywhere near the prior."""
    scan = check_scan(scan)
    prior = np.asarray(prior, dtype=float)
    if prior.shape != (3,) or not np.isfinite(prior).all():
        raise PlanningError(f"localisation prior must be a finite (x, y, yaw), got {prior}")

    def residuals(pose: np.ndarray) -> np.ndarray:
        return np.minimum(_distances(scan.points(pose), segments, _origins(scan, pose)), 10.0)

    best = None
    for start in _grid_starts(scan, segments, prior):
        fit = least_squares(
            residuals, start, loss="soft_l1", f_scale=OUTLIER_SCALE_M,
            x_scale=(0.1, 0.1, 0.05), xtol=1e-8, ftol=1e-10, max_nfev=200,
        )  # fmt: skip
        if best is None or fit.cost < best.cost:
            best = fit
    assert best is not None
    median = float(np.median(residuals(best.x)))
    if median > MAX_RESIDUAL_M:
        raise PlanningError(
            f"laser scan does not match the room map near the odometry pose (median end-point "
            f"distance {median * 100:.1f} cm)"
        )
    shift = float(np.hypot(*(best.x[:2] - prior[:2])))
    turn = float(abs(np.arctan2(np.sin(best.x[2] - prior[2]), np.cos(best.x[2] - prior[2]))))
    if shift > MAX_CORRECTION[0] or turn > MAX_CORRECTION[1]:
        raise PlanningError(
            f"laser scan does not match the room map near the odometry pose (best fit "
            f"{shift * 100:.0f} cm, {np.degrees(turn):.0f} deg away)"
        )
    pose = best.x.copy()
    pose[2] = float(np.arctan2(np.sin(pose[2]), np.cos(pose[2])))
    return Localization(pose, median, len(scan.ranges))


FIXTURE_GRID_XY_M = np.arange(-0.2, 0.201, 0.04)
FIXTURE_GRID_YAW_RAD = np.radians(np.arange(-15.0, 15.01, 3.0))
"""Offsets from a fixture's nominal pose searched first (a table set up anew within 20 cm and
15 degrees of where the map has it)."""
MIN_FIXTURE_BEAMS = 6
"""Fewest beams that must land on the fixture's outlines for its pose to count as seen."""


@dataclass(frozen=True)
class FixtureFix:
    """Where a movable piece of furniture was seen, or that it was not."""

    pose: np.ndarray | None
    """(x, y, yaw) of the fixture's frame in the map frame; None where too few beams hit it."""
    beams: int
    """Beams whose end points lie on its outlines at that pose."""


def _moved_segments(local: np.ndarray, pose: Sequence[float]) -> np.ndarray:
    c, s = np.cos(pose[2]), np.sin(pose[2])
    rot = np.array([[c, s], [-s, c]])
    return local @ rot + np.asarray(pose[:2])


def locate_fixture(
    scan: Scan,
    base_pose: Sequence[float],
    static: np.ndarray,
    fixture_local: np.ndarray,
    nominal: Sequence[float],
) -> FixtureFix:
    """Where a movable fixture (a table with its chairs, outlines ``fixture_local`` in its own
    frame) stands, from the beams of a scan taken at the (estimated) ``base_pose``: the fixture
    pose near ``nominal`` that puts the beams the static map does not explain on its outlines
    (the same likelihood-field fit as :func:`localize`, the static map's segments kept so its
    beams stay explained whatever the fixture's pose)."""
    scan = check_scan(scan)
    points = scan.points(base_pose)
    views = _origins(scan, base_pose)
    unexplained = _distances(points, static, views) > OUTLIER_SCALE_M
    if unexplained.sum() < MIN_FIXTURE_BEAMS:
        return FixtureFix(None, int(unexplained.sum()))
    points, views = points[unexplained], views[unexplained]

    def residuals(pose: np.ndarray) -> np.ndarray:
        return np.minimum(_distances(points, _moved_segments(fixture_local, pose), views), 1.0)

    nominal = np.asarray(nominal, dtype=float)
    dx, dy, dyaw = np.meshgrid(FIXTURE_GRID_XY_M, FIXTURE_GRID_XY_M, FIXTURE_GRID_YAW_RAD,
                               indexing="ij")  # fmt: skip
    grid = nominal + np.stack([dx.ravel(), dy.ravel(), dyaw.ravel()], axis=1)

    def cost(pose: np.ndarray) -> float:
        z = (residuals(pose) / OUTLIER_SCALE_M) ** 2
        return float(np.sum(2.0 * (np.sqrt(1.0 + z) - 1.0)))

    costs = np.array([cost(g) for g in grid])
    best = None
    for start in grid[np.argsort(costs)[:STARTS]]:
        fit = least_squares(
            residuals, start, loss="soft_l1", f_scale=OUTLIER_SCALE_M,
            x_scale=(0.1, 0.1, 0.05), max_nfev=200,
        )  # fmt: skip
        if best is None or fit.cost < best.cost:
            best = fit
    assert best is not None
    on = int(np.sum(residuals(best.x) < OUTLIER_SCALE_M))
    if on < MIN_FIXTURE_BEAMS:
        return FixtureFix(None, on)
    return FixtureFix(best.x.copy(), on)


def odometry_prior(true_pose: Sequence[float], rng: np.random.Generator) -> np.ndarray:
    """Where dead reckoning believes the base is: the true pose plus :data:`ODOMETRY_NOISE`."""
    return np.asarray(true_pose, dtype=float) + rng.normal(0.0, ODOMETRY_NOISE)


# ------------------------------------------------------------------------------------------------
# Planning in the estimated frame, driving in the true one.
# ------------------------------------------------------------------------------------------------


def compose2(a: Sequence[float], b: Sequence[float]) -> np.ndarray:
    """Planar pose composition a ∘ b of (x, y, yaw) triples."""
    c, s = np.cos(a[2]), np.sin(a[2])
    return np.array([a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2]])


def inverse2(a: Sequence[float]) -> np.ndarray:
    """Inverse of a planar pose (x, y, yaw)."""
    c, s = np.cos(a[2]), np.sin(a[2])
    return np.array([-(c * a[0] + s * a[1]), s * a[0] - c * a[1], -a[2]])


def odometry_command(
    q_base_now: Sequence[float], estimate: Sequence[float], targets: np.ndarray
) -> np.ndarray:
    """The base joints to command so the robot makes the moves from where it *believes* it is
    (``estimate``, map frame) to each of ``targets`` ((N, 3) or (3,), map frame): the move
    ``estimate⁻¹ ∘ target`` made from the joints it has now (``q_base_now``, its odometry frame).
    With a perfect estimate the base ends at each target; otherwise it ends off by the
    localisation error, as a real robot would. A rigid change of frame: straight legs stay
    straight and the heading stays along them, and the yaw is never wrapped (a continuous
    path stays continuous)."""
    targets = np.asarray(targets, dtype=float)
    flat = targets.reshape(-1, 3)
    offset = compose2(q_base_now, inverse2(estimate))
    c, s = np.cos(offset[2]), np.sin(offset[2])
    out = np.stack(
        [
            offset[0] + c * flat[:, 0] - s * flat[:, 1],
            offset[1] + s * flat[:, 0] + c * flat[:, 1],
            flat[:, 2] + (q_base_now[2] - estimate[2]),
        ],
        axis=1,
    )
    return out.reshape(targets.shape)
