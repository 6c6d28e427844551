"""``report.html``: a run folder's results as a page to open in a browser.

Every run folder (``run``, ``reproduce``, ``compare``) gets one, written from its own files
(``summary.json``, ``trials.jsonl``) and whatever figures and videos sit in it or were made with
it: the success table beside the papers' numbers with Wilson intervals (the same cells as the
command line's table), the totals, the paired comparison where there is one, the figures, the
videos, the failure reasons counted per task and learner with links to the failed trials, and
every trial's record. One self-contained file: no script, no stylesheet or font fetched from
anywhere, images and videos referenced relative to the folder, so it opens from a copied folder
or an archived CI artefact.
"""

from __future__ import annotations

import html
import json
import os
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from lfd_bench.harness.store import SUMMARY_FILE, atomic_write_text
from lfd_bench.harness.tables import format_totals, table_columns

__all__ = ["REPORT_FILE", "write_report"]

REPORT_FILE = "report.html"
_STYLE = """
body { font-family: sans-serif; margin: 2em; color: #222; max-width: 1400px; }
table { border-collapse: collapse; margin: 1em 0; font-size: 13px; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: left; vertical-align: top; }
td.cell { font-family: monospace; white-space: pre; }
th { background: #f0f0f0; }
tr.fail td { background: #fff3f3; }
img { max-width: 100%; border: 1px solid #ddd; margin: 0.5em 0; }
video { max-width: 640px; display: block; margin: 0.5em 0; }
code { background: #f5f5f5; padding: 0 3px; }
"""


def _e(value: Any) -> str:
    return html.escape(str(value), quote=True)


def _anchor(task: str, learner: str, trial: int) -> str:
    return _e(f"trial-{task}-{learner}-{trial}".replace("/", "_").replace(":", "_"))


def _results_table(rows: list[dict], columns: Sequence[Any]) -> str:
    headers, cols = table_columns(rows, list(columns))
    out = ["<table id='results'><tr>", *(f"<th>{_e(h)}</th>" for h in headers), "</tr>"]
    for i in range(len(rows)):
        out.append("<tr>" + "".join(f"<td class='cell'>{_e(c[i])}</td>" for c in cols) + "</tr>")
    out.append("</table>")
    return "".join(out)


def _failures(trials: list[dict]) -> str:
    groups: dict[tuple[str, str], Counter] = {}
    links: dict[tuple[str, str, str], list[str]] = {}
    for t in trials:
        if t["success"]:
            continue
        key = (t["task"], t["learner"])
        groups.setdefault(key, Counter())[t["failure"]] += 1
        link = f"<a href='#{_anchor(t['task'], t['learner'], t['trial'])}'>#{t['trial']}</a>"
        links.setdefault((*key, t["failure"]), []).append(link)
    if not groups:
        return "<p>No trial failed.</p>"
    out = ["<table id='failures'><tr><th>Task</th><th>Learner</th><th>Trials</th>"
           "<th>Failure</th><th>Which</th></tr>"]  # fmt: skip
    for (task, learner), counts in sorted(groups.items()):
        for reason, n in counts.most_common():
            which = " ".join(links[(task, learner, reason)])
            out.append(f"<tr><td>{_e(task)}</td><td>{_e(learner)}</td><td>{n}</td>"
                       f"<td>{_e(reason)}</td><td>{which}</td></tr>")  # fmt: skip
    out.append("</table>")
    return "".join(out)


def _comparison(block: dict[str, Any] | None) -> str:
    if not block:
        return ""
    learners = block["learners"]
    out = ["<h2>Paired comparison (same trials)</h2><table id='comparison'><tr><th>Task</th>",
           *(f"<th>{_e(n)}</th>" for n in learners), "</tr>"]  # fmt: skip
    pairs = []
    for b in block["blocks"]:
        cells = []
        for n in learners:
            r = b["learners"][n]
            lo, hi = r["wilson95"]
            cells.append(f"{r['successes']}/{r['trials']} [{100 * lo:.0f}–{100 * hi:.0f} %]")
        tds = "".join(f"<td class='cell'>{_e(c)}</td>" for c in cells)
        out.append(f"<tr><td>{_e(b['task'])}</td>{tds}</tr>")
        for p in b["pairs"]:
            lo, hi = p["difference95"]
            pairs.append(
                f"<tr><td>{_e(b['task'])}</td><td>{_e(p['a'])} − {_e(p['b'])}</td>"
                f"<td class='cell'>{100 * p['difference']:+.0f} % [{100 * lo:+.0f}, "
                f"{100 * hi:+.0f}]</td><td class='cell'>{p['mcnemar_p']:.3g}</td>"
                f"<td>{_e(', '.join(p['only_a']) or '–')}</td>"
                f"<td>{_e(', '.join(p['only_b']) or '–')}</td></tr>"
            )
    out.append("</table><table id='pairs'><tr><th>Task</th><th>A − B</th>"
               "<th>Difference [95 % Newcombe]</th><th>McNemar p</th><th>Only A passed</th>"
               "<th>Only B passed</th></tr>")  # fmt: skip
    out += pairs
    out.append("</table>")
    return "".join(out)


def _trials_table(trials: list[dict]) -> str:
    out = ["<table id='trials'><tr><th>Task</th><th>Learner</th><th>Trial</th><th>Seed</th>"
           "<th>Success</th><th>Failure</th><th>Sim steps</th><th>Wall (s)</th></tr>"]  # fmt: skip
    for t in trials:
        row_class = "" if t["success"] else " class='fail'"
        out.append(
            f"<tr id='{_anchor(t['task'], t['learner'], t['trial'])}'{row_class}>"
            f"<td>{_e(t['task'])}</td><td>{_e(t['learner'])}</td><td>{t['trial']}</td>"
            f"<td>{t['seed']}</td><td>{'yes' if t['success'] else 'no'}</td>"
            f"<td>{_e(t['failure'] or '')}</td><td>{t['sim_steps']}</td>"
            f"<td>{float(t['wall_s']):.2f}</td></tr>"
        )
    out.append("</table>")
    return "".join(out)


def _media(run_dir: Path, extra: Sequence[Path]) -> tuple[list[str], list[str]]:
    """Relative paths of the figures and videos in the folder (and given with it)."""
    found = sorted(run_dir.rglob("*.png")) + sorted(run_dir.rglob("*.mp4"))
    found += [Path(p) for p in extra if Path(p).is_file()]
    rel = []
    for path in dict.fromkeys(p.resolve() for p in found):
        rel.append(os.path.relpath(path, run_dir.resolve()))
    return [r for r in rel if r.endswith(".png")], [r for r in rel if r.endswith(".mp4")]


def write_report(run_dir: Path, columns: Sequence[Any] = (), media: Sequence[Path] = ()) -> Path:
    """Write ``run_dir/report.html`` from the folder's summary; returns its path.

    ``columns`` are the suite's metric columns (as in its text table); ``media`` figures and
    videos made with the run but kept elsewhere (``--video``, ``--plots`` paths).
    """
    run_dir = Path(run_dir)
    summary = json.loads((run_dir / SUMMARY_FILE).read_text(encoding="utf-8"))
    rows, trials = summary["results"], summary["trials"]
    figures, videos = _media(run_dir, media)
    title = (
        f"lfd-bench: {summary.get('suite') or ''} ({summary.get('split')}, seed {summary['seed']})"
    )
    parts = [
        f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{_e(title)}</title>",
        f"<style>{_STYLE}</style></head><body><h1>{_e(title)}</h1>",
        f"<p>lfd-bench {_e(summary['versions'].get('lfd-bench'))}, MuJoCo "
        f"{_e(summary['versions'].get('mujoco'))}; {len(trials)} trials. Success with 95 % "
        "Wilson intervals; the papers' numbers beside ours.</p>",
        "<h2>Results</h2>",
        _results_table(rows, columns),
    ]
    totals = format_totals(rows)
    if totals:
        parts.append(f"<pre id='totals'>{_e(totals)}</pre>")
    parts.append(_comparison(summary.get("comparison")))
    if figures:
        parts.append("<h2>Figures</h2>")
        parts += [f"<figure><img src='{_e(f)}' alt='{_e(f)}'><figcaption>{_e(f)}</figcaption>"
                  "</figure>" for f in figures]  # fmt: skip
    if videos:
        parts.append("<h2>Videos</h2>")
        parts += [f"<p>{_e(v)}</p><video controls src='{_e(v)}'></video>" for v in videos]
    parts += ["<h2>Failures</h2>", _failures(trials), "<h2>Trials</h2>", _trials_table(trials)]
    parts.append("</body></html>")
    path = run_dir / REPORT_FILE
    atomic_write_text(path, "\n".join(parts))
    return path
