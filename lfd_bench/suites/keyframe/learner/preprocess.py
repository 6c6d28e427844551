"""Cleaning motion-capture streams before they are modelled.

Cui et al. (2024), §4.2 and §4.5 (measure 1): the recorded marker positions go through
"deletion and denoising" before the GMM sees them, but the paper gives no rule. This module
makes one explicit, deterministic choice per step, for streams sampled at a fixed rate with
NaN where a marker was occluded:

1. :func:`remove_outliers`: a Hampel filter per coordinate. A sample is an outlier when it is
   more than ``n_sigmas`` robust standard deviations (1.4826 x the median absolute deviation)
   from the median of a centred window. Median statistics are not dragged by the spikes they
   are meant to find (marker swaps and stray reflections give one- or two-sample spikes), which
   a mean/standard-deviation or velocity threshold would be. Outliers become NaN, i.e. gaps.
2. :func:`fill_gaps`: shape-preserving cubic (PCHIP) interpolation over interior gaps up to
   ``max_gap`` samples; PCHIP does not overshoot between samples as a cubic spline can. Longer
   gaps and gaps touching either end (nothing to interpolate towards) stay NaN and are
   reported.
3. :func:`lowpass`: zero-phase Butterworth low-pass (scipy.signal.filtfilt), 2nd order per pass
   (4th order overall, no phase lag, which would shift keyframe times), 6 Hz cut-off: voluntary
   human arm motion has almost all of its power below about 6 Hz (Winter, Biomechanics and Motor
   Control of Human Movement, 2009, ch. 3, recommends this filter for marker data), while
   marker jitter is broadband. Each finite run is filtered separately.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import PchipInterpolator
from scipy.signal import butter, filtfilt

MAD_TO_SIGMA = 1.4826
"""Scale of the median absolute deviation to a Gaussian standard deviation."""


def _as_2d(x: np.ndarray) -> tuple[np.ndarray, bool]:
    a = np.asarray(x, dtype=float)
    if a.ndim == 1:
        return a[:, None].copy(), True
    if a.ndim != 2:
        raise ValueError(f"expected a (T,) or (T, D) stream, got shape {a.shape}")
    return a.copy(), False


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Half-open ``[start, stop)`` runs where ``mask`` is true."""
    m = np.concatenate(([False], np.asarray(mask, dtype=bool), [False]))
    edges = np.flatnonzero(np.diff(m.astype(np.int8)))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def _window_median_mad(col: np.ndarray, window: int) -> tuple[np.ndarray, np.ndarray]:
    """Centred running median and median absolute deviation from it, ignoring NaN.

    The ends are padded by repeating the edge samples.
    """
    half = window // 2
    windows = np.lib.stride_tricks.sliding_window_view(np.pad(col, half, mode="edge"), window)
    if not np.isnan(col).any():  # the same numbers, without nanmedian's masked-array cost (10x)
        med = np.median(windows, axis=1)
        return med, np.median(np.abs(windows - med[:, None]), axis=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN windows give NaN
        med = np.nanmedian(windows, axis=1)
        mad = np.nanmedian(np.abs(windows - med[:, None]), axis=1)
    return med, mad


def remove_outliers(
    x: np.ndarray, window: int = 11, n_sigmas: float = 3.0, min_deviation: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Hampel filter: set samples far from their windowed median to NaN.

    ``window`` is the (odd) number of samples in the centred window; NaNs in the window are
    ignored. A sample is flagged when its deviation from the window median exceeds both
    ``n_sigmas`` x 1.4826 x MAD and ``min_deviation`` (a floor in the stream's units, so a
    nearly constant stretch does not turn its sensor noise into outliers). Returns the cleaned
    stream and the boolean outlier mask, both shaped like ``x``.
    """
    if window < 3 or window % 2 == 0:
        raise ValueError("window must be an odd number >= 3")
    a, flat = _as_2d(x)
    mask = np.zeros(a.shape, dtype=bool)
    for d in range(a.shape[1]):
        col = a[:, d]
        med, mad = _window_median_mad(col, window)
        limit = np.maximum(n_sigmas * MAD_TO_SIGMA * mad, min_deviation)
        with np.errstate(invalid="ignore"):
            mask[:, d] = np.abs(col - med) > limit
    a[mask] = np.nan
    return (a[:, 0], mask[:, 0]) if flat else (a, mask)


@dataclass(frozen=True)
class GapReport:
    """Gaps found by :func:`fill_gaps`, as half-open sample ranges ``(start, stop)``."""

    filled: list[tuple[int, int]] = field(default_factory=list)
    unfilled: list[tuple[int, int]] = field(default_factory=list)


def fill_gaps(x: np.ndarray, max_gap: int = 10) -> tuple[np.ndarray, GapReport]:
    """PCHIP-interpolate interior NaN gaps of at most ``max_gap`` samples.

    A sample counts as missing when any of its coordinates is NaN (a marker is either seen or
    not), so all coordinates are filled over the same ranges. Gaps longer than ``max_gap`` or
    touching the first or last sample are left NaN and listed in the report's ``unfilled``.
    """
    a, flat = _as_2d(x)
    missing = np.isnan(a).any(axis=1)
    a[missing] = np.nan
    valid = np.flatnonzero(~missing)
    report = GapReport()
    if valid.size < 2:
        report.unfilled.extend(_runs(missing))
        return (a[:, 0] if flat else a), report
    interp = PchipInterpolator(valid, a[valid], axis=0, extrapolate=False)
    for start, stop in _runs(missing):
        interior = start > 0 and stop < len(a)
        if interior and stop - start <= max_gap:
            a[start:stop] = interp(np.arange(start, stop))
            report.filled.append((start, stop))
        else:
            report.unfilled.append((start, stop))
    return (a[:, 0] if flat else a), report


def lowpass(x: np.ndarray, fs: float, cutoff: float = 6.0, order: int = 2) -> np.ndarray:
    """Zero-phase Butterworth low-pass of each finite run (filtfilt, ``order`` per pass).

    Runs too short for filtfilt's edge padding (``3 * (order + 1)`` samples or fewer) are left
    as they are; NaN samples stay NaN.
    """
    if not 0.0 < cutoff < fs / 2.0:
        raise ValueError(f"cutoff {cutoff} Hz must lie in (0, fs/2 = {fs / 2.0}) Hz")
    a, flat = _as_2d(x)
    b, c = butter(order, cutoff, btype="low", fs=fs)
    padlen = 3 * max(len(b), len(c))
    finite = ~np.isnan(a).any(axis=1)
    for start, stop in _runs(finite):
        if stop - start > padlen:
            a[start:stop] = filtfilt(b, c, a[start:stop], axis=0, padlen=padlen)
    return a[:, 0] if flat else a


@dataclass(frozen=True)
class Preprocessed:
    """Result of :func:`preprocess`: the clean stream and what was changed."""

    data: np.ndarray
    outliers: np.ndarray
    gaps: GapReport


def preprocess(
    x: np.ndarray,
    fs: float,
    *,
    window: int = 11,
    n_sigmas: float = 3.0,
    min_deviation: float = 0.0,
    max_gap: int = 10,
    cutoff: float = 6.0,
    order: int = 2,
) -> Preprocessed:
    """Outlier deletion, then gap filling, then zero-phase low-pass, in that order.

    Outliers are removed first so they become gaps and are interpolated rather than smeared
    over their neighbours by the filter.
    """
    cleaned, outliers = remove_outliers(x, window, n_sigmas, min_deviation)
    filled, gaps = fill_gaps(cleaned, max_gap)
    return Preprocessed(lowpass(filled, fs, cutoff, order), outliers, gaps)
