"""Statistics for success rates measured over a handful of trials.

The papers lfd-bench reproduces report success over 5 to 20 trials, and so do our runs. At those
sizes the textbook normal approximation is wrong exactly where it matters (it gives a zero-width
interval at 10/10), so everything here is either exact or the Wilson score interval, which stays
honest at 0 % and 100 %.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.stats import binom, norm

from lfd_bench.exceptions import InvalidArgumentError

__all__ = [
    "PairedTest",
    "mcnemar_exact",
    "paired_difference_interval",
    "wilson_interval",
]


def _check_counts(successes: int, trials: int) -> None:
    """Refuse counts that cannot come from trials (bools are refused too: True/1 hides a bug)."""
    for name, value in (("successes", successes), ("trials", trials)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            raise InvalidArgumentError(f"{name} must be an integer, got {value!r}")
    if trials < 0 or not 0 <= successes <= trials:
        raise InvalidArgumentError(
            f"need 0 <= successes <= trials, got successes={successes}, trials={trials}"
        )


def _check_probability(name: str, value: float, *, open_interval: bool = False) -> None:
    ok = math.isfinite(value) and (0.0 < value < 1.0 if open_interval else 0.0 <= value <= 1.0)
    if not ok:
        bounds = "(0, 1)" if open_interval else "[0, 1]"
        raise InvalidArgumentError(f"{name} must be in {bounds}, got {value!r}")


def wilson_interval(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """Return the Wilson score interval ``(lower, upper)`` for a success rate.

    Wilson rather than the normal (Wald) interval because with 10 trials Wald collapses to
    ``[1, 1]`` at 10/10 and ``[0, 0]`` at 0/10, claiming certainty from ten coin flips; Wilson gives
    ``[0.72, 1]`` at 10/10, keeps the bounds inside ``[0, 1]``, and has close to nominal coverage at
    these sizes. With no trials there is no information, so the interval is ``(0.0, 1.0)``.
    """
    _check_counts(successes, trials)
    _check_probability("confidence", confidence, open_interval=True)
    if trials == 0:
        return 0.0, 1.0
    z = float(norm.ppf(0.5 + confidence / 2.0))
    n, p = float(trials), successes / trials
    z2n = z * z / n
    centre = (p + z2n / 2.0) / (1.0 + z2n)
    half = z / (1.0 + z2n) * math.sqrt(p * (1.0 - p) / n + z2n / (4.0 * n))
    # Exact ends at 0/n and n/n: the formula lands there only up to rounding.
    lower = 0.0 if successes == 0 else max(0.0, centre - half)
    upper = 1.0 if successes == trials else min(1.0, centre + half)
    return lower, upper


@dataclass(frozen=True)
class PairedTest:
    """Result of an exact McNemar test between learners A and B run on the same trials.

    Only discordant trials carry information about which learner is better: ``n01`` counts trials
    that A failed and B passed, ``n10`` those A passed and B failed. ``pvalue`` is two-sided.
    """

    n01: int
    n10: int
    pvalue: float


def _as_bools(name: str, values: Sequence[bool]) -> list[bool]:
    out = []
    for i, v in enumerate(values):
        if not isinstance(v, (bool, np.bool_)):
            raise InvalidArgumentError(f"{name}[{i}] must be a bool, got {v!r}")
        out.append(bool(v))
    return out


def mcnemar_exact(a_success: Sequence[bool], b_success: Sequence[bool]) -> PairedTest:
    """Compare two learners trial by trial with the exact (binomial) McNemar test.

    Both learners see the same trial seeds, hence the same placements, so their outcomes are
    paired; comparing two independent success rates would throw that pairing away and lose most of
    the power. For the same reason ``lfd-bench check`` uses it between a baseline run (A) and the
    current code (B) on the frozen paper split.
    Under "no difference" each discordant trial is a fair coin, so the two-sided p-value is
    ``min(1, 2 * P(Binomial(n01 + n10, 1/2) <= min(n01, n10)))``; with no discordant trial it is 1.
    """
    a = _as_bools("a_success", a_success)
    b = _as_bools("b_success", b_success)
    if len(a) != len(b):
        raise InvalidArgumentError(
            "paired test needs the same trials for both learners, "
            f"got {len(a)} and {len(b)} results"
        )
    n01 = sum(1 for x, y in zip(a, b, strict=True) if not x and y)
    n10 = sum(1 for x, y in zip(a, b, strict=True) if x and not y)
    discordant = n01 + n10
    if discordant == 0:
        return PairedTest(n01=0, n10=0, pvalue=1.0)
    p = 2.0 * float(binom.cdf(min(n01, n10), discordant, 0.5))
    return PairedTest(n01=n01, n10=n10, pvalue=min(1.0, p))


def paired_difference_interval(
    a_success: Sequence[bool], b_success: Sequence[bool], confidence: float = 0.95
) -> tuple[float, float, float]:
    """The paired difference in success rate, A minus B, with its confidence interval.

    Newcombe (1998), "Improved confidence intervals for the difference between binomial
    proportions based on paired data", Statistics in Medicine 17, method 10: the Wilson interval
    of each rate, combined through the correlation ``phi`` of the paired outcomes. Like Wilson it
    stays inside [-1, 1] and is honest at 0 and 100 % where the Wald interval collapses; with
    ``phi`` taken as 0 when a margin is empty (every trial passed or failed for one learner).
    Returns ``(difference, lower, upper)``.
    """
    a = _as_bools("a_success", a_success)
    b = _as_bools("b_success", b_success)
    if len(a) != len(b):
        raise InvalidArgumentError(
            f"paired difference needs the same trials, got {len(a)} and {len(b)} results"
        )
    n = len(a)
    if n == 0:
        return 0.0, -1.0, 1.0
    both = sum(1 for x, y in zip(a, b, strict=True) if x and y)
    only_a = sum(1 for x, y in zip(a, b, strict=True) if x and not y)
    only_b = sum(1 for x, y in zip(a, b, strict=True) if not x and y)
    neither = n - both - only_a - only_b
    p1, p2 = (both + only_a) / n, (both + only_b) / n
    l1, u1 = wilson_interval(both + only_a, n, confidence)
    l2, u2 = wilson_interval(both + only_b, n, confidence)
    margins = (both + only_a) * (only_b + neither) * (both + only_b) * (only_a + neither)
    phi = (both * neither - only_a * only_b) / math.sqrt(margins) if margins else 0.0
    theta = p1 - p2
    delta = math.sqrt(max(0.0, (p1 - l1) ** 2 - 2 * phi * (p1 - l1) * (u2 - p2) + (u2 - p2) ** 2))
    eps = math.sqrt(max(0.0, (u1 - p1) ** 2 - 2 * phi * (u1 - p1) * (p2 - l2) + (p2 - l2) ** 2))
    return theta, max(-1.0, theta - delta), min(1.0, theta + eps)
