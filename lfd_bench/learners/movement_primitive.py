"""Discrete dynamic movement primitives (Ijspeert et al.), as the kinesthetic-suite paper uses them.

Formulation (paper §4.3, eq. 1-6), one transformation system per dimension on one shared phase::

    tau * v' = K (g - x) - D v + A f(s)        (A = g - x0 in the paper; see the g ≈ x0 rule below)
    tau * x' = v
    tau * s' = -alpha_s s                       s(0) = 1, s(tau) = exp(-alpha_s)

    f(s) = sum_i psi_i(s) w_i s / sum_i psi_i(s),   psi_i(s) = exp(-h_i (s - c_i)^2)

``tau`` is the movement duration, so the phase depends on ``t / duration`` alone and changing the
duration replays the same path faster or slower. The paper's "D = K/4" is read as the usual
critically damped choice ``K = alpha * beta`` with ``beta = alpha / 4`` and ``D = alpha``: the
spring pulls the state to the goal without overshoot once the forcing term has faded with ``s``.
Kernel centres are spaced evenly in *time* (``c_i = exp(-alpha_s t_i / T)``), so every part of the
movement gets the same number of kernels, and each width comes from the spacing to the next centre
so that neighbouring kernels overlap by the same fraction.

Fitting (eq. 5-6): positions are differentiated with ``np.gradient`` on the real timestamps, the
target forcing term ``f_target = tau^2 x'' + D tau x' - K (g - x)`` is divided by the amplitude and
each weight is the closed-form locally weighted regression of one kernel,
``w_i = sum_t psi_i s f_target / sum_t psi_i s^2`` (Ijspeert et al. 2013, eq. 2.14), computed for
all kernels and dimensions in two matrix products.

Why the g ≈ x0 rule exists: a joint that leaves and returns (an approach that ends where it
started, a wrist that swings out and back) has ``g - x0 ≈ 0``. Dividing the target by it inflates
the weights without bound, and multiplying by a slightly different ``g - x0`` at run time scales the
excursion by a huge factor; exactly ``g = x0`` switches the forcing term off altogether. Schaal's
``dcp.m`` therefore fits with unit amplitude and rescales at run time only when the demonstration's
range is comparable to its displacement, ``range / |g - x0| <= 2``. This module does the same per
dimension: dimensions that pass keep the paper's form (``A = g - x0``, shape scaled with the new
displacement); the others keep the demonstrated forcing amplitude (``A = 1``) and the spring merely
shifts the movement to the new start and goal. Which rule applies is stored per dimension.

Rollout is exact for the linear part: the phase has a closed form, the forcing term is evaluated at
the middle of every step, and the spring-damper is advanced with its matrix exponential as a
constant-coefficient recursion (``scipy.signal.lfilter``), vectorised over dimensions. Its error is
the midpoint rule's O(dt^2) on the forcing term only, and a 6-DoF, 4 s rollout at dt = 2 ms takes
about a millisecond, most of it evaluating the kernels.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields
from typing import Any

import numpy as np
import scipy.signal

__all__ = ["DMPConfig", "DiscreteDMP"]

_FORMAT = "lfd_bench.discrete_dmp"
_VERSION = 1

# Kernel width as a fraction of the spacing to the next centre (the value in Schaal's dcp.m):
# psi_i = exp(-(s - c_i)^2 / (2 sigma_i^2)) with sigma_i = 0.55 * |c_{i+1} - c_i|, so a kernel
# is at exp(-1/(2 * 0.55^2)) ≈ 0.19 of its peak at its neighbour's centre.
_WIDTH_FRACTION = 0.55

# A dimension whose demonstrated displacement |g - x0| is below this (in the demo's units: rad or m)
# never scales with the goal, whatever the ratio limit: that would divide by ~0.
_STATIONARY_TOL = 1e-9


def _gaussians(s: np.ndarray, centres: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """Kernel activations ``psi_i(s) = exp(-h_i (s - c_i)^2)``, shape ``(len(s), N)``.

    Exponents are clipped at -50 (psi ≈ 2e-22; inside the phase range some kernel is always above
    0.19): exponents that would underflow take a slow path in ``np.exp`` and otherwise cost more
    than the rest of the rollout together. The clip also keeps ``sum psi`` from reaching 0.
    """
    arg = s[:, None] - centres
    arg *= arg
    arg *= -widths
    np.maximum(arg, -50.0, out=arg)
    return np.exp(arg, out=arg)


def _is_real(value: object) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)


def _finite_array(
    name: str, value: Any, *, ndim: int | None = None, shape: tuple[int, ...] | None = None
) -> np.ndarray:
    """``value`` as a new float array, checked for shape and finiteness; ``ValueError`` if not."""
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{name} must be numeric: {error}") from error
    if ndim is not None and array.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-D, got shape {array.shape}")
    if shape is not None and array.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} contains non-finite values")
    return array


@dataclass(frozen=True)
class DMPConfig:
    """Hyper-parameters of a discrete DMP; shared by all dimensions of one primitive."""

    n_kernels: int = 100
    """Gaussian kernels per dimension. Per-kernel LWR needs about 50-100 for sub-milliradian
    reproduction of a few-second joint demonstration (global least squares would need fewer)."""

    alpha: float = 25.0
    """Damping ``D = alpha``; stiffness ``K = alpha * alpha / 4`` makes the spring critically
    damped, so the state settles on the goal without overshoot once the forcing term has faded."""

    alpha_s: float = 4.0
    """Decay of the canonical system; the phase ends at ``s(duration) = exp(-alpha_s)`` (≈ 0.018
    for 4), low enough that the forcing term has faded and the spring holds the goal."""

    amplitude_ratio_limit: float = 2.0
    """Schaal's rule: a dimension scales its shape with ``(g - x0) / (g_demo - x0_demo)`` only if
    the demonstration's range / ``|g_demo - x0_demo|`` is at most this; otherwise its forcing
    amplitude stays as demonstrated. ``math.inf`` gives the paper's pure form wherever
    ``g_demo != x0_demo``."""

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """Raise ``ValueError`` naming the field if any value is outside its valid range."""
        if isinstance(self.n_kernels, bool) or not isinstance(self.n_kernels, (int, np.integer)):
            raise ValueError(f"n_kernels must be an int, got {self.n_kernels!r}")
        if self.n_kernels < 2:
            raise ValueError(
                f"n_kernels must be >= 2 (widths come from neighbour spacing), got {self.n_kernels}"
            )
        for name in ("alpha", "alpha_s"):
            value = getattr(self, name)
            if not _is_real(value) or not math.isfinite(value) or value <= 0.0:
                raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
        limit = self.amplitude_ratio_limit
        if not _is_real(limit) or math.isnan(limit) or limit < 1.0:
            raise ValueError(
                "amplitude_ratio_limit must be >= 1 (range / |g - x0| is never below 1) or inf, "
                f"got {limit!r}"
            )

    @property
    def stiffness(self) -> float:
        """``K = alpha * beta`` with ``beta = alpha / 4``."""
        return self.alpha * self.alpha / 4.0

    @property
    def damping(self) -> float:
        """``D = alpha``."""
        return float(self.alpha)


class DiscreteDMP:
    """A fitted multi-dimensional discrete DMP: one transformation system per dimension, one phase.

    Build it with :meth:`fit` or :meth:`from_dict`; the constructor takes the fitted parameters
    directly and validates them.
    """

    def __init__(
        self,
        config: DMPConfig,
        x0: np.ndarray,
        goal: np.ndarray,
        duration: float,
        weights: np.ndarray,
        scales_with_goal: np.ndarray,
    ) -> None:
        config.validate()
        x0 = _finite_array("x0", x0, ndim=1)
        n_dims = x0.shape[0]
        goal = _finite_array("goal", goal, shape=(n_dims,))
        weights = _finite_array("weights", weights, shape=(config.n_kernels, n_dims))
        scales = np.asarray(scales_with_goal)
        if scales.shape != (n_dims,) or scales.dtype != np.bool_:
            raise ValueError(
                f"scales_with_goal must be {n_dims} booleans, got {scales.dtype} {scales.shape}"
            )
        if not _is_real(duration) or not math.isfinite(duration) or duration <= 0.0:
            raise ValueError(f"duration must be a finite number > 0, got {duration!r}")
        self._config = config
        self._x0, self._goal, self._weights, self._scales = x0, goal, weights, scales.copy()
        self._duration = float(duration)
        self._centres, self._widths = _kernels(config)
        for array in (self._x0, self._goal, self._weights, self._scales):
            array.flags.writeable = False

    # ------------------------------------------------------------------------------------ fitting

    @classmethod
    def fit(cls, t: np.ndarray, x: np.ndarray, config: DMPConfig = DMPConfig()) -> DiscreteDMP:  # noqa: B008
        """Fit one DMP per column of ``x`` (shape ``(T, D)``) sampled at increasing times ``t``.

        Timestamps need not be uniform (recorded streams jitter); derivatives use ``np.gradient``
        on the real times. The demonstration should start and end at rest: the rollout starts with
        zero velocity and the spring ends with zero velocity.
        """
        config.validate()
        t = _finite_array("t", t, ndim=1)
        x = _finite_array("x", x, ndim=2)
        if t.shape[0] < 3:
            raise ValueError(f"need at least 3 samples to differentiate, got {t.shape[0]}")
        if x.shape[0] != t.shape[0]:
            raise ValueError(f"x has {x.shape[0]} samples but t has {t.shape[0]}")
        if np.any(np.diff(t) <= 0.0):
            raise ValueError("t must be strictly increasing")

        duration = float(t[-1] - t[0])
        tau = duration
        x0, goal = x[0].copy(), x[-1].copy()
        xd = np.gradient(x, t, axis=0, edge_order=2)
        xdd = np.gradient(xd, t, axis=0, edge_order=2)
        k, d = config.stiffness, config.damping
        f_target = tau * tau * xdd + d * tau * xd - k * (goal - x)

        displacement = goal - x0
        ranges = x.max(axis=0) - x.min(axis=0)
        # range / |g - x0| <= limit, written so that limit = inf and g = x0 need no special case.
        scales = (np.abs(displacement) > _STATIONARY_TOL) & (
            ranges / config.amplitude_ratio_limit <= np.abs(displacement)
        )
        amplitude = np.where(scales, displacement, 1.0)
        f_target /= amplitude

        centres, widths = _kernels(config)
        s = np.exp(-config.alpha_s * (t - t[0]) / tau)
        psi = _gaussians(s, centres, widths)  # (T, N)
        numerator = psi.T @ (s[:, None] * f_target)  # (N, D)
        denominator = psi.T @ (s * s)  # (N,)
        # A kernel with (almost) no samples under it would divide ~0 by ~0 and pick up noise; the
        # tiny ridge sends its weight to 0 instead and leaves well-covered kernels unchanged.
        denominator = denominator + 1e-12 * denominator.max()
        weights = numerator / denominator[:, None]
        return cls(config, x0, goal, duration, weights, scales)

    # ---------------------------------------------------------------------------------- properties

    @property
    def config(self) -> DMPConfig:
        """The hyper-parameters the primitive was fitted with."""
        return self._config

    @property
    def n_dims(self) -> int:
        """Number of dimensions (joints) driven by the shared phase."""
        return int(self._x0.shape[0])

    @property
    def x0(self) -> np.ndarray:
        """Start of the demonstration, ``(D,)``; the default start of a rollout."""
        return self._x0

    @property
    def goal(self) -> np.ndarray:
        """End of the demonstration, ``(D,)``; the default goal of a rollout."""
        return self._goal

    @property
    def duration(self) -> float:
        """Duration of the demonstration in seconds; the default rollout duration."""
        return self._duration

    @property
    def weights(self) -> np.ndarray:
        """LWR weights, ``(n_kernels, D)``, for the forcing term at the stored amplitude."""
        return self._weights

    @property
    def scales_with_goal(self) -> np.ndarray:
        """Per dimension, ``True`` where the forcing term is scaled by ``g - x0`` (the paper's
        form), ``False`` where Schaal's rule keeps the demonstrated amplitude (``g ≈ x0``)."""
        return self._scales

    # ------------------------------------------------------------------------------------- rollout

    def forcing(self, s: np.ndarray) -> np.ndarray:
        """Forcing term ``f(s)`` (eq. 2-4) at phases ``s`` (shape ``(n,)``), as ``(n, D)``.

        Multiply by :meth:`amplitude` to get the term that enters the transformation system.
        """
        s = np.asarray(s, dtype=float)
        psi = _gaussians(s, self._centres, self._widths)
        return (psi @ self._weights) * (s / psi.sum(axis=1))[:, None]

    def amplitude(self, x0: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """Forcing amplitude ``A`` per dimension for a movement from ``x0`` to ``goal``: ``g - x0``
        where the dimension scales with the goal, else 1 (the demonstrated amplitude)."""
        return np.where(self._scales, np.asarray(goal, float) - np.asarray(x0, float), 1.0)

    def rollout(
        self,
        x0: np.ndarray | None = None,
        goal: np.ndarray | None = None,
        duration: float | None = None,
        dt: float = 0.002,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Generate the movement from ``x0`` to ``goal`` in ``duration`` seconds, starting at rest.

        Returns ``(t, x, xd)``: times from 0 to exactly ``duration`` in equal steps of at most
        ``dt``, positions ``(n, D)`` and velocities ``(n, D)`` in units per second. Defaults are
        the demonstration's start, goal and duration.
        """
        x0 = self._x0 if x0 is None else _finite_array("x0", x0, shape=(self.n_dims,))
        goal = self._goal if goal is None else _finite_array("goal", goal, shape=(self.n_dims,))
        tau = self._duration if duration is None else duration
        if not _is_real(tau) or not math.isfinite(tau) or tau <= 0.0:
            raise ValueError(f"duration must be a finite number > 0, got {duration!r}")
        if not _is_real(dt) or not math.isfinite(dt) or dt <= 0.0:
            raise ValueError(f"dt must be a finite number > 0, got {dt!r}")
        tau = float(tau)
        n_steps = max(1, math.ceil(tau / dt - 1e-9))
        h = tau / n_steps
        t = np.linspace(0.0, tau, n_steps + 1)

        # Input of the linear spring-damper in goal-relative coordinates y = x - g, held at its
        # value in the middle of each step; the last entry only pads the sequence to n + 1.
        s_mid = np.exp(-self._config.alpha_s * (t[:-1] + 0.5 * h) / tau)
        u = np.zeros((n_steps + 1, self.n_dims))
        u[:-1] = self.forcing(s_mid) * self.amplitude(x0, goal)

        phi, gamma = self._transition(tau, h)
        # State recursion z_{k+1} = phi z_k + gamma u_k, z = (y, v), as a second-order IIR filter
        # per output (Cayley-Hamilton: both outputs share the denominator det(zI - phi)).
        den = np.array([1.0, -np.trace(phi), np.linalg.det(phi)])
        num_y = np.array([0.0, gamma[0], phi[0, 1] * gamma[1] - phi[1, 1] * gamma[0]])
        num_v = np.array([0.0, gamma[1], phi[1, 0] * gamma[0] - phi[0, 0] * gamma[1]])
        y = scipy.signal.lfilter(num_y, den, u, axis=0)
        v = scipy.signal.lfilter(num_v, den, u, axis=0)
        # Free response to the initial state (y0, v0 = 0): first column of phi^k, again from the
        # recursion, driven by an impulse.
        impulse = np.zeros(n_steps + 1)
        impulse[0] = 1.0
        p_yy = scipy.signal.lfilter([1.0, -phi[1, 1]], den, impulse)
        p_vy = scipy.signal.lfilter([0.0, phi[1, 0]], den, impulse)
        y0 = x0 - goal
        y += p_yy[:, None] * y0
        v += p_vy[:, None] * y0

        x = y + goal
        x[0] = x0  # exact, not a filter round-off
        return t, x, v / tau

    def _transition(self, tau: float, h: float) -> tuple[np.ndarray, np.ndarray]:
        """Exact one-step map of ``tau y' = v, tau v' = -K y - D v + u`` for u constant over h.

        With ``K = alpha^2 / 4`` and ``D = alpha`` the system is critically damped,
        ``y'' + 2 w y' + w^2 y = u / tau^2`` with ``w = alpha / (2 tau)``, and its matrix
        exponential has the closed form used here.
        Returns ``phi`` (2x2, acting on ``(y, v)``) and ``gamma`` (the response to ``u = 1``).
        """
        k = self._config.stiffness
        omega = self._config.alpha / (2.0 * tau)
        wh = omega * h
        decay = math.exp(-wh)
        phi = np.array(
            [
                [decay * (1.0 + wh), decay * h / tau],
                [-tau * omega * omega * h * decay, decay * (1.0 - wh)],
            ]
        )
        gamma = np.array([(-math.expm1(-wh) - wh * decay) / k, decay * h / tau])
        return phi, gamma

    # ------------------------------------------------------------------------------- serialisation

    def to_dict(self) -> dict[str, Any]:
        """JSON-serialisable parameters (plain lists and floats); :meth:`from_dict` inverts it."""
        return {
            "format": _FORMAT,
            "version": _VERSION,
            "config": asdict(self._config),
            "x0": self._x0.tolist(),
            "goal": self._goal.tolist(),
            "duration": self._duration,
            "weights": self._weights.tolist(),
            "scales_with_goal": self._scales.tolist(),
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> DiscreteDMP:
        """Rebuild a primitive from :meth:`to_dict` output; ``ValueError`` says what is wrong."""
        if not isinstance(d, Mapping):
            raise ValueError(f"DMP data must be a mapping, got {type(d).__name__}")
        required = (
            "format",
            "version",
            "config",
            "x0",
            "goal",
            "duration",
            "weights",
            "scales_with_goal",
        )
        missing = [key for key in required if key not in d]
        if missing:
            raise ValueError(f"DMP data misses key(s): {', '.join(missing)}")
        if d["format"] != _FORMAT or d["version"] != _VERSION:
            raise ValueError(
                f"DMP data is {d['format']!r} version {d['version']!r}; "
                f"expected {_FORMAT!r} version {_VERSION}"
            )
        raw_config = d["config"]
        if not isinstance(raw_config, Mapping):
            raise ValueError("DMP data 'config' must be a mapping")
        names = {f.name for f in fields(DMPConfig)}
        unknown, absent = sorted(set(raw_config) - names), sorted(names - set(raw_config))
        if unknown or absent:
            # Every field is required: a default filled in here would silently change a saved
            # primitive if the defaults ever change.
            raise ValueError(
                f"DMP config fields do not match: unknown {unknown}, missing {absent}; "
                f"valid: {sorted(names)}"
            )
        config = DMPConfig(**raw_config)
        scales = d["scales_with_goal"]
        if not isinstance(scales, (list, tuple)) or not all(isinstance(b, bool) for b in scales):
            raise ValueError("DMP data 'scales_with_goal' must be a list of booleans")
        return cls(
            config=config,
            x0=d["x0"],
            goal=d["goal"],
            duration=d["duration"],
            weights=d["weights"],
            scales_with_goal=np.array(scales, dtype=bool),
        )


def _kernels(config: DMPConfig) -> tuple[np.ndarray, np.ndarray]:
    """Centres evenly spaced in time mapped to phase, and widths ``h_i`` from the next spacing."""
    centres = np.exp(-config.alpha_s * np.linspace(0.0, 1.0, config.n_kernels))
    spacing = np.abs(np.diff(centres))
    spacing = np.append(spacing, spacing[-1])
    widths = 1.0 / (2.0 * (_WIDTH_FRACTION * spacing) ** 2)
    return centres, widths
