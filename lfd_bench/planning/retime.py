"""Time-parametrise joint paths within velocity limits, and keep two arms in step.

Three jobs from the OIP paper (§VI-C) and the authors' executor:

- :func:`retime` turns a geometric path (planner waypoints) into a trajectory sampled every
  ``dt`` that never exceeds any joint's speed limit;
- :func:`slowdown_factor` is the paper's rule for demonstrated trajectories that are too fast:
  the factor by which the joint that exceeds its limit the most must slow down, applied to all
  joints (scale time by it) so the order of grasps and interactions is kept;
- :func:`synchronise` puts two arms' slices on one clock, both starting and ending each slice
  together (the authors' executor waits for both arms at every slice boundary).

The trajectory stays exactly on the piecewise-linear path: only the timing changes, never the
geometry, so a path checked collision-free stays collision-free when executed.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

Timed = tuple[np.ndarray, np.ndarray]
"""A sampled trajectory: times (N,) and configurations (N, D)."""

MIN_JERK_PEAK = 15.0 / 8.0
"""Peak speed of the minimum-jerk profile 10u³ − 15u⁴ + 6u⁵, in units of its average speed."""


def min_jerk(u: np.ndarray) -> np.ndarray:
    """Rest-to-rest minimum-jerk progress (0 → 1) over normalised time ``u`` in [0, 1]."""
    u = np.clip(u, 0.0, 1.0)
    return u**3 * (10.0 + u * (-15.0 + 6.0 * u))


def retime(
    path: np.ndarray,
    max_velocity: float | np.ndarray,
    dt: float,
    stop_at_waypoints: bool = True,
) -> Timed:
    """A trajectory through ``path`` (N, D) sampled every ``dt`` s, within ``max_velocity``.

    The path is parametrised by ``s``, the time each segment would take with its slowest joint
    at full speed (max over joints of ``|Δq| / v_max``). Progress along ``s`` follows a
    minimum-jerk profile, stretched by its peak ratio 15/8 so the peak speed is exactly the
    limit; durations are rounded up to whole ``dt`` so waypoints fall on samples.

    ``stop_at_waypoints=True`` runs one profile per segment, coming to rest at every waypoint:
    right for sparse planner paths, whose corners are sharp (passing them at speed would need
    unbounded acceleration). ``False`` runs one profile over the whole path without stopping:
    right for dense paths (IK of a Cartesian line every 2 cm), whose corners are tiny.
    Either way the total is at most 15/8 of the time at full speed (plus rounding).
    """
    path = _as_path(path)
    vmax = _as_limits(max_velocity, path.shape[1])
    if dt <= 0:
        raise ValueError(f"dt must be positive, got {dt}")
    path = _drop_repeats(path)
    if len(path) == 1:
        return np.zeros(1), path.copy()
    lengths = np.max(np.abs(np.diff(path, axis=0)) / vmax, axis=1)
    knots = np.concatenate([[0.0], np.cumsum(lengths)])
    if stop_at_waypoints:
        s = np.concatenate(
            [[0.0]] + [_profile(k0, ln, dt) for k0, ln in zip(knots[:-1], lengths, strict=True)]
        )
    else:
        s = np.concatenate([[0.0], _profile(0.0, knots[-1], dt)])
    return np.arange(len(s)) * dt, _interp_path(path, knots, s)


def _profile(s0: float, length: float, dt: float) -> np.ndarray:
    """Samples of ``s`` after ``s0`` (excluded) to ``s0 + length`` (included), min-jerk in time."""
    # The tiny tolerance keeps a duration that is a whole number of steps from gaining one.
    steps = max(1, int(np.ceil(MIN_JERK_PEAK * length / dt - 1e-9)))
    return s0 + length * min_jerk(np.arange(1, steps + 1) / steps)


def _interp_path(path: np.ndarray, knots: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Points of the piecewise-linear path at parameters ``s`` (knots at the waypoints)."""
    s = np.clip(s, knots[0], knots[-1])
    return np.stack([np.interp(s, knots, path[:, j]) for j in range(path.shape[1])], axis=1)


def slowdown_factor(t: np.ndarray, q: np.ndarray, max_velocity: float | np.ndarray) -> float:
    """How much slower a trajectory must run so no joint exceeds its limit (1.0 if none does).

    The paper's rule: the largest ratio of finite-difference joint speed to that joint's
    limit. Multiplying ``t`` by the factor slows every joint by the same factor, so all joints
    (and grasp events on the same clock) keep their relative timing.
    """
    t, q = np.asarray(t, dtype=float), _as_path(q)
    if len(t) != len(q):
        raise ValueError(f"t has {len(t)} samples, q has {len(q)}")
    if len(t) < 2:
        return 1.0
    step = np.diff(t)
    if np.any(step <= 0):
        raise ValueError("t must be strictly increasing")
    speed = np.abs(np.diff(q, axis=0)) / step[:, None]
    return max(1.0, float(np.max(speed / _as_limits(max_velocity, q.shape[1]))))


def synchronise(
    slices_a: Sequence[Timed | None],
    slices_b: Sequence[Timed | None],
    start_a: np.ndarray | None = None,
    start_b: np.ndarray | None = None,
    stretch: bool = True,
) -> tuple[list[Timed], list[Timed]]:
    """Both arms' slices on one clock, each pair lasting as long as its slower member.

    Slice ``k`` of both arms starts when both have finished slice ``k − 1``. The shorter of a
    pair is either stretched in time to the longer duration (``stretch=True``: one smooth,
    slower motion; slower is always within limits) or played at its own speed and then held
    (``stretch=False``: what the authors' executor does by waiting for both arms).

    A slice is ``(t, q)`` with ``t`` from any origin, or ``None`` when that arm does nothing;
    it then holds where its previous slice ended (``start_*`` before the first motion, else
    where its first motion starts). Both arms' outputs of a slice share one time array, on the
    common clock starting at 0; consecutive slices share their boundary instant.
    """
    if len(slices_a) != len(slices_b):
        raise ValueError(f"arm A has {len(slices_a)} slices, arm B has {len(slices_b)}")
    filled_a, filled_b = _fill_holds(slices_a, start_a), _fill_holds(slices_b, start_b)
    out_a: list[Timed] = []
    out_b: list[Timed] = []
    clock = 0.0
    for a, b in zip(filled_a, filled_b, strict=True):
        duration = max(a[0][-1], b[0][-1])
        a, b = _fit(a, duration, stretch), _fit(b, duration, stretch)
        grid = _merge_times(a[0], b[0])
        out_a.append((clock + grid, _resample(a, grid)))
        out_b.append((clock + grid, _resample(b, grid)))
        clock += duration
    return out_a, out_b


def _fill_holds(slices: Sequence[Timed | None], start: np.ndarray | None) -> list[Timed]:
    """Replace empty slices by a one-sample hold, times shifted to start at 0."""
    moving = [s for s in slices if s is not None]
    if start is None:
        if not moving:
            raise ValueError("an arm with no motion in any slice needs its start configuration")
        start = _as_path(moving[0][1])[0]
    q_hold = np.asarray(start, dtype=float)
    out: list[Timed] = []
    for s in slices:
        if s is None:
            out.append((np.zeros(1), q_hold[None, :].copy()))
            continue
        t, q = np.asarray(s[0], dtype=float), _as_path(s[1])
        out.append((t - t[0], q))
        q_hold = q[-1]
    return out


def _fit(part: Timed, duration: float, stretch: bool) -> Timed:
    """Stretch a slice member's times to ``duration``, or leave them (it holds at its end)."""
    t, q = part
    if stretch and 0 < t[-1] < duration:
        t = t * (duration / t[-1])
    return t, q


def _merge_times(t_a: np.ndarray, t_b: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """Both members' sample times, so neither arm's path is cut short between its samples.

    Times closer than ``tol`` merge: a near-zero interval would blow up the executor's
    finite-difference velocity feed-forward.
    """
    t = np.union1d(t_a, t_b)
    keep = np.concatenate([[True], np.diff(t) > tol])
    return t[keep]


def _resample(part: Timed, grid: np.ndarray) -> np.ndarray:
    """A slice member at the common sample times; past its end it holds its last sample.

    Linear interpolation between samples cannot raise a finite-difference speed above the
    largest one it interpolates, so resampling keeps the velocity limit.
    """
    t, q = part
    return np.stack([np.interp(grid, t, q[:, j]) for j in range(q.shape[1])], axis=1)


def _as_path(path: np.ndarray) -> np.ndarray:
    path = np.asarray(path, dtype=float)
    if path.ndim != 2 or len(path) == 0:
        raise ValueError(f"a path is an (N, D) array with N ≥ 1, got shape {path.shape}")
    if not np.all(np.isfinite(path)):
        raise ValueError("path has non-finite values")
    return path


def _as_limits(max_velocity: float | np.ndarray, dim: int) -> np.ndarray:
    vmax = np.broadcast_to(np.asarray(max_velocity, dtype=float), (dim,))
    if np.any(vmax <= 0):
        raise ValueError(f"velocity limits must be positive, got {vmax.tolist()}")
    return vmax


def _drop_repeats(path: np.ndarray) -> np.ndarray:
    """Remove consecutive duplicate waypoints (zero-length segments have no direction)."""
    keep = np.concatenate([[True], np.any(np.diff(path, axis=0) != 0, axis=1)])
    return path[keep]
