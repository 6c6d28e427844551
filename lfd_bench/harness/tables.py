"""Plain-text tables of summary rows: ours beside the paper's numbers, for a terminal or a log.

The point of ``lfd-bench reproduce`` is the side-by-side comparison, so every cell that has a paper
counterpart shows both, and success always comes with its Wilson 95 % interval: with 10 trials,
"90 %" alone reads far more precise than it is.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from lfd_bench.evaluation.stats import wilson_interval

__all__ = ["MetricColumn", "format_failures", "format_table", "format_totals"]

MISSING = "–"
_GAP = "  "


@dataclass(frozen=True)
class MetricColumn:
    """One metric column: ``row["metrics"][key]``, with ``row["paper"][paper_key]`` beside it.

    ``fmt`` is a format spec for the number (``".1f"``); ``unit`` follows our value only, so a cell
    reads ``12.3 s (50.3)``. ``paper_key=None`` means the paper did not report this metric.
    """

    key: str
    header: str
    paper_key: str | None = None
    fmt: str = ".1f"
    unit: str = ""


def _number(value: Any, fmt: str) -> str | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return None
    return format(value, fmt)


def _percent(rate: float) -> str:
    return f"{100.0 * rate:.0f}%"


def _success_parts(row: dict) -> list[str]:
    """``["9/10", "90%", "[60–98]"]`` for our success column."""
    k, n = int(row["successes"]), int(row["trials"])
    lo, hi = row.get("ci95") or wilson_interval(k, n)
    rate = k / n if n else math.nan
    return [f"{k}/{n}", _percent(rate) if n else MISSING, f"[{100 * lo:.0f}–{100 * hi:.0f}]"]


def _paper_success_parts(row: dict) -> list[str]:
    """The paper's success as ``["9/10", "90%"]`` when it gave counts, else ``["", "90%"]``."""
    paper = row.get("paper") or {}
    k, n = paper.get("successes"), paper.get("trials")
    rate = paper.get("success_rate")
    if isinstance(k, int) and isinstance(n, int) and n > 0:
        return [f"{k}/{n}", _percent(k / n if rate is None else rate)]
    if _number(rate, "f") is not None:
        return ["", _percent(rate)]
    return ["", MISSING]


def _metric_parts(row: dict, col: MetricColumn) -> list[str]:
    ours = _number((row.get("metrics") or {}).get(col.key), col.fmt)
    ours_text = MISSING if ours is None else f"{ours}{' ' + col.unit if col.unit else ''}"
    if col.paper_key is None:
        return [ours_text, ""]
    paper = _number((row.get("paper") or {}).get(col.paper_key), col.fmt)
    return [ours_text, f"({MISSING if paper is None else paper})"]


def _join_parts(
    cells: Sequence[Sequence[str]], right: Sequence[bool], seps: Sequence[str] | None = None
) -> list[str]:
    """Join multi-part cells so each part lines up down the column; empty parts leave no gap.

    ``seps[i]`` goes between part ``i`` and the next (one space by default).
    """
    widths = [max(len(c[i]) for c in cells) for i in range(len(cells[0]))]
    seps = seps or [" "] * (len(widths) - 1)
    out = []
    for cell in cells:
        text = ""
        for i, (part, width, r) in enumerate(zip(cell, widths, right, strict=True)):
            if not width:
                continue
            if text:
                text += seps[i - 1]
            text += part.rjust(width) if r else part.ljust(width)
        out.append(text.rstrip())
    return out


def _render(headers: list[str], columns: list[list[str]]) -> str:
    widths = [max(len(h), *(len(v) for v in col)) for h, col in zip(headers, columns, strict=True)]
    lines = [_GAP.join(h.ljust(w) for h, w in zip(headers, widths, strict=True)).rstrip()]
    lines.append(_GAP.join("-" * w for w in widths))
    for i in range(len(columns[0])):
        cells = (col[i].ljust(w) for col, w in zip(columns, widths, strict=True))
        lines.append(_GAP.join(cells).rstrip())
    return "\n".join(lines)


def format_table(rows: list[dict], metric_columns: list[MetricColumn]) -> str:
    """Render summary rows (from :func:`~lfd_bench.harness.results.summarize`) as a text table.

    Columns: task, learner, our success as ``9/10  90% [60–98]`` (Wilson 95 % CI, in percent), the
    paper's success, then each metric as ``ours (paper)``. ``–`` marks a value that is missing or
    undefined (e.g. a time to completion when no trial completed).
    """
    if not rows:
        return "(no results)"
    return _render(*table_columns(rows, metric_columns))


def table_columns(
    rows: list[dict], metric_columns: list[MetricColumn]
) -> tuple[list[str], list[list[str]]]:
    """The headers and the cell texts, column by column, of :func:`format_table` (which renders
    them as text; the HTML report puts the same cells in a table)."""
    headers = ["Task", "Learner", "Success (95% CI)", "Paper"]
    columns = [
        [str(r["task"]) for r in rows],
        [str(r["learner"]) for r in rows],
        _join_parts([_success_parts(r) for r in rows], [True, True, False], ["  ", " "]),
        _join_parts([_paper_success_parts(r) for r in rows], [True, True], ["  "]),
    ]
    for col in metric_columns:
        headers.append(col.header if col.paper_key is None else f"{col.header} (paper)")
        columns.append(_join_parts([_metric_parts(r, col) for r in rows], [True, False]))
    return headers, columns


def format_failures(rows: list[dict]) -> str:
    """List why trials failed, per task and learner, most frequent reason first.

    Returns ``""`` when no trial failed, so callers print it only when there is something to say.
    """
    blocks = []
    for row in rows:
        failures = row.get("failures") or {}
        if not failures:
            continue
        ordered = sorted(failures.items(), key=lambda kv: (-kv[1], kv[0]))
        width = max(len(str(count)) for _, count in ordered)
        lines = [f"{row['task']}  {row['learner']}"]
        lines += [f"  {str(count).rjust(width)}  {reason}" for reason, count in ordered]
        blocks.append("\n".join(lines))
    return "\n".join(blocks)


def format_totals(rows: list[dict]) -> str:
    """One line per learner over all its tasks: successes (and plans found, where the trials
    report it) beside the paper's totals, as the OIP paper's "36 out of 40" reads.

    Returns ``""`` for a single task, where the table already says it all."""
    learners = sorted({r["learner"] for r in rows})
    lines = []
    for learner in learners:
        group = [r for r in rows if r["learner"] == learner]
        if len(group) < 2:
            continue
        k = sum(int(r["successes"]) for r in group)
        n = sum(int(r["trials"]) for r in group)
        text = f"Total {learner}: {k}/{n}"
        papers = [r.get("paper") or {} for r in group]
        if all(isinstance(p.get("successes"), int) for p in papers):
            pk = sum(p["successes"] for p in papers)
            pn = sum(int(p.get("trials", 0)) for p in papers)
            text += f" (paper {pk}/{pn})"
        plans = [(r.get("metrics") or {}).get("plan_found") for r in group]
        if all(isinstance(v, (int, float)) for v in plans):
            text += f", plans found {sum(plans):.0f}/{n}"
            if all(isinstance(p.get("plans_found"), int) for p in papers):
                text += f" (paper {sum(p['plans_found'] for p in papers)}/{pn})"
        lines.append(text)
    return "\n".join(lines)
