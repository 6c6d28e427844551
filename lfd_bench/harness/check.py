"""``lfd-bench check``: has a success rate fallen below its committed baseline?

Trial outcomes are random, so equality with the baseline would fail CI on noise, and a fixed
tolerance ("within 10 points") is too strict at 10 trials and too loose at 200. Instead each
(task, learner) gets a one-sided exact binomial test: it regresses when the current success count is
improbably low for the baseline's rate. Doing better than the baseline never fails.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from lfd_bench.evaluation.stats import binomial_regression_pvalue
from lfd_bench.exceptions import InvalidArgumentError

__all__ = ["CheckReport", "baseline_from_rows", "compare_with_baseline", "load_baseline"]

_TOP_KEYS = {"suite": str, "split": str, "seed": int, "results": list}


@dataclass
class CheckReport:
    """Outcome of a check: ``ok`` is False when any baseline entry regressed or has no result.

    ``lines`` is the per-(task, learner) diff, one aligned line each, ending with a verdict line.
    """

    ok: bool
    lines: list[str] = field(default_factory=list)

    def __str__(self) -> str:
        return "\n".join(self.lines)


def _is_count(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


def _fraction(k: int, n: int) -> str:
    return f"{k}/{n} ({100 * k / n:.0f}%)" if n else f"{k}/{n}"


def _entry_status(current: dict | None, entry: dict, alpha: float) -> tuple[str, str, str]:
    """Return ``(status, current text, p-value text)`` for one baseline entry."""
    if current is None or not current["trials"]:
        return "MISSING", "no result", ""
    k, n = int(current["successes"]), int(current["trials"])
    p = binomial_regression_pvalue(
        k, n, entry["successes"] / entry["trials"], baseline_trials=entry["trials"]
    )
    return ("REGRESSION" if p < alpha else "OK"), _fraction(k, n), f"p={p:.3g}"


def _align(table: list[list[str]]) -> list[str]:
    widths = [max(len(r[i]) for r in table) for i in range(len(table[0]))]
    return ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in table]


def compare_with_baseline(
    current_rows: list[dict], baseline: dict, alpha: float = 0.05
) -> CheckReport:
    """Compare summary rows with a baseline (:func:`load_baseline`) and report regressions.

    An entry regresses when ``binomial_regression_pvalue`` of the current count under the baseline
    rate is below ``alpha``; an entry with no current row fails too (a task that stopped running
    must not pass silently). Rows absent from the baseline are listed as ``NEW`` and do not fail.
    """
    if not (isinstance(alpha, (int, float)) and math.isfinite(alpha) and 0.0 < alpha < 1.0):
        raise InvalidArgumentError(f"alpha must be in (0, 1), got {alpha!r}")
    by_key = {(r["task"], r["learner"]): r for r in current_rows}
    table = [["status", "task", "learner", "baseline", "current", "p-value"]]
    bad = 0
    for entry in baseline["results"]:
        key = (entry["task"], entry["learner"])
        status, cur, p = _entry_status(by_key.pop(key, None), entry, alpha)
        bad += status != "OK"
        table.append([status, *key, _fraction(entry["successes"], entry["trials"]), cur, p])
    for (task, learner), row in by_key.items():
        table.append(["NEW", task, learner, "-", _fraction(row["successes"], row["trials"]), ""])
    lines = _align(table)
    total = len(baseline["results"])
    verdict = f"check passed: {total} entries" if not bad else f"check FAILED: {bad} of {total}"
    lines.append(f"{verdict} (one-sided exact binomial test, alpha={alpha:g})")
    return CheckReport(ok=bad == 0, lines=lines)


def _entry_problem(i: int, entry: Any) -> str | None:
    if not isinstance(entry, dict):
        return f"results[{i}] is not an object"
    for key, kind in (("task", str), ("learner", str), ("trials", int), ("successes", int)):
        if key not in entry:
            return f"results[{i}] is missing {key!r}"
        ok = _is_count(entry[key]) if kind is int else isinstance(entry[key], str)
        if not ok:
            return f"results[{i}].{key} must be a {'count' if kind is int else 'string'}"
    if entry["trials"] == 0 or entry["successes"] > entry["trials"]:
        return f"results[{i}] needs 0 <= successes <= trials and trials > 0"
    return None


def _baseline_problem(data: Any) -> str | None:
    """Return what is wrong with a parsed baseline, or ``None`` when its shape is right."""
    if not isinstance(data, dict):
        return "top level is not a JSON object"
    for key, kind in _TOP_KEYS.items():
        if key not in data:
            return f"missing key {key!r}"
        if not isinstance(data[key], kind) or isinstance(data[key], bool):
            return f"{key!r} must be a {kind.__name__}"
    seen = set()
    for i, entry in enumerate(data["results"]):
        problem = _entry_problem(i, entry)
        if problem:
            return problem
        key = (entry["task"], entry["learner"])
        if key in seen:
            return f"results[{i}] repeats {key[0]} / {key[1]}"
        seen.add(key)
    return None


def load_baseline(path: str | os.PathLike[str]) -> dict:
    """Read and validate a baseline file; raise :class:`InvalidArgumentError` naming file and fault.

    The message is one line so that the CLI can print it as is and exit 2.
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise InvalidArgumentError(f"baseline {path}: cannot read ({e.strerror})") from None
    except UnicodeDecodeError:
        raise InvalidArgumentError(f"baseline {path}: not UTF-8 text") from None
    except json.JSONDecodeError as e:
        raise InvalidArgumentError(
            f"baseline {path}: invalid JSON ({e.msg} at line {e.lineno}, column {e.colno})"
        ) from None
    problem = _baseline_problem(data)
    if problem:
        raise InvalidArgumentError(f"baseline {path}: {problem}")
    return data


def baseline_from_rows(suite: str, split: str, seed: int, rows: list[dict]) -> dict:
    """Build a baseline (the shape :func:`load_baseline` accepts) from summary rows of a run."""
    results = [
        {
            "task": r["task"],
            "learner": r["learner"],
            "trials": int(r["trials"]),
            "successes": int(r["successes"]),
        }
        for r in rows
    ]
    baseline = {"suite": suite, "split": split, "seed": int(seed), "results": results}
    problem = _baseline_problem(baseline)
    if problem:
        raise ValueError(f"cannot make a baseline from these rows: {problem}")
    return baseline
