"""One Gaussian mixture per action primitive over (time, position[, orientation]).

Cui et al. (2024), §4.3, eq. 1–7: the demonstrations of a primitive are encoded by a GMM of K
Gaussians whose parameters are estimated by EM (eq. 4 responsibilities, eq. 5–7 updates) from a
k-means initialisation; the paper picks K by hand "according to the actual fitting situation".
Here K is either given per primitive or chosen by the Bayesian information criterion over a
range (:func:`choose_k_bic`), which penalises components the data do not support.

Each demonstration is time-normalised to [0, 1] and resampled to the same number of points
first, so every demonstration weighs the same whatever its duration, and time is the input
dimension (column 0) GMR conditions on (:mod:`.gmr`). EM is scikit-learn's
``GaussianMixture`` with ``init_params="kmeans"``, a fixed ``random_state`` (deterministic
fits) and ``reg_covar`` added to every covariance diagonal, which keeps the covariances
invertible when a component collapses onto a few nearly identical samples (the paper's §4.5
"regularization").
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from sklearn.mixture import GaussianMixture
from threadpoolctl import threadpool_limits


@dataclass(frozen=True)
class GMMModel:
    """A fitted mixture: ``priors`` (K,), ``means`` (K, D), ``covariances`` (K, D, D).

    Column 0 is normalised time; the remaining columns are the demonstrated outputs.
    """

    priors: np.ndarray
    means: np.ndarray
    covariances: np.ndarray

    def __post_init__(self) -> None:
        priors = np.asarray(self.priors, dtype=float)
        means = np.asarray(self.means, dtype=float)
        covs = np.asarray(self.covariances, dtype=float)
        k, d = means.shape
        if priors.shape != (k,) or covs.shape != (k, d, d):
            raise ValueError(
                f"inconsistent shapes: priors {priors.shape}, means {means.shape}, "
                f"covariances {covs.shape}"
            )
        if not np.isclose(priors.sum(), 1.0) or np.any(priors < 0):
            raise ValueError("priors must be non-negative and sum to 1")
        object.__setattr__(self, "priors", priors)
        object.__setattr__(self, "means", means)
        object.__setattr__(self, "covariances", covs)

    @property
    def n_components(self) -> int:
        return int(self.priors.shape[0])

    @property
    def n_dims(self) -> int:
        return int(self.means.shape[1])

    def to_dict(self) -> dict[str, Any]:
        """Plain lists, for JSON."""
        return {
            "priors": self.priors.tolist(),
            "means": self.means.tolist(),
            "covariances": self.covariances.tolist(),
        }

    @staticmethod
    def from_dict(d: dict[str, Any]) -> GMMModel:
        return GMMModel(
            np.asarray(d["priors"], dtype=float),
            np.asarray(d["means"], dtype=float),
            np.asarray(d["covariances"], dtype=float),
        )


def time_normalise(demos: Sequence[np.ndarray], n_points: int = 100) -> np.ndarray:
    """Stack demonstrations as ``(len(demos) * n_points, 1 + D)`` rows of (time, values).

    Each demonstration (T_i, D), sampled at a fixed rate, gets time ``i / (T_i - 1)`` and is
    linearly resampled to ``n_points`` equally spaced times in [0, 1].
    """
    if not demos:
        raise ValueError("no demonstrations")
    t = np.linspace(0.0, 1.0, n_points)
    rows = []
    for demo in demos:
        a = np.asarray(demo, dtype=float)
        if a.ndim == 1:
            a = a[:, None]
        if len(a) < 2 or np.isnan(a).any():
            raise ValueError("each demonstration needs >= 2 samples and no NaN (preprocess it)")
        src = np.linspace(0.0, 1.0, len(a))
        values = np.column_stack([np.interp(t, src, a[:, j]) for j in range(a.shape[1])])
        rows.append(np.column_stack([t, values]))
    return np.vstack(rows)


def _mixture(k: int, reg_covar: float, random_state: int) -> GaussianMixture:
    return GaussianMixture(
        n_components=k,
        covariance_type="full",
        init_params="kmeans",
        reg_covar=reg_covar,
        random_state=random_state,
        max_iter=500,
        n_init=1,
    )


def fit_gmm(
    data: np.ndarray, n_components: int, *, reg_covar: float = 1e-6, random_state: int = 0
) -> GMMModel:
    """EM fit of ``n_components`` full-covariance Gaussians to rows of (time, values)."""
    gm = _mixture(n_components, reg_covar, random_state).fit(np.asarray(data, dtype=float))
    return GMMModel(gm.weights_, gm.means_, gm.covariances_)


def choose_k_bic(
    data: np.ndarray,
    k_range: Iterable[int] = range(1, 11),
    *,
    reg_covar: float = 1e-6,
    random_state: int = 0,
) -> tuple[int, dict[int, float]]:
    """The K of lowest BIC over ``k_range`` and the BIC of every K tried."""
    x = np.asarray(data, dtype=float)
    bics = {int(k): float(_mixture(int(k), reg_covar, random_state).fit(x).bic(x)) for k in k_range}
    if not bics:
        raise ValueError("empty k_range")
    return min(bics, key=bics.__getitem__), bics


def fit_primitive(
    demos: Sequence[np.ndarray],
    n_components: int | None = None,
    *,
    n_points: int = 100,
    k_range: Iterable[int] = range(1, 11),
    reg_covar: float = 1e-6,
    random_state: int = 0,
) -> GMMModel:
    """GMM of one primitive from its demonstrations; K by hand, or by BIC when ``None``."""
    data = time_normalise(demos, n_points)
    # One thread, as for the library's fits (:func:`.library.fit_library`): BIC's dozens of
    # small fits spent most of their time in oversubscribed BLAS threads (solve_triangular).
    with threadpool_limits(1):
        if n_components is None:
            n_components, _ = choose_k_bic(
                data, k_range, reg_covar=reg_covar, random_state=random_state
            )
        return fit_gmm(data, n_components, reg_covar=reg_covar, random_state=random_state)
