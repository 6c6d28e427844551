"""Human comments: a scripted supervisor accepts or rejects the system's hypotheses.

Ehrenmann et al. (2002), §5: "we added the possibility to accept and reject interpretations of
the human demonstation made by the system ... all hypothesis about grasps including types and
grasped objects are displayed in a replayed scenario ... the user is prompted for acceptance or
rejection of actions", and §6: "sensor errors get corrected interactively. The system displays
it's hypotheses on recognized actions and their segments in time."

Our supervisor is scripted and knows the truth (``meta["truth/actions"]``), as the oip suite's
supervisor re-places a lost object model where the truth says it is and the record counts the
frames so corrected (``corrected_frames``, reported as a metric column). Here the hypotheses are
the grasp segments, their grasp types and their grasped objects; each is shown in turn:

* a segment is accepted when a true action matches it (one to one, :func:`.segmentation.match`)
  with both instants within ``tol_s``; otherwise it is corrected to the true instants; a found
  segment no true action matches is rejected and deleted; a true action no segment matches is
  added (each counts one segment correction);
* a matched or added segment's grasp type and object are accepted when equal to the truth,
  else corrected to it (one correction each).

:func:`review` returns the corrected hypotheses and the counts per kind; :meth:`Review.metrics`
gives them as the float metrics a demonstrator or learner reports.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from lfd_bench.suites.household.learner.segmentation import TOL_S, GraspInterval, match

KINDS = ("segments", "grasp_types", "objects")


@dataclass(frozen=True)
class Hypothesis:
    """What the system believes about one action: when it held what, with which grasp."""

    t_grasp: float
    t_release: float
    grasp_type: str
    obj: str | None

    def to_dict(self) -> dict[str, Any]:
        return {"t_grasp": self.t_grasp, "t_release": self.t_release,
                "grasp_type": self.grasp_type, "object": self.obj}  # fmt: skip


@dataclass(frozen=True)
class Review:
    """The supervisor's verdicts: the corrected hypotheses (in time order), the counts of
    corrections per kind, and a log line per correction."""

    corrected: tuple[Hypothesis, ...]
    counts: Mapping[str, int]
    log: tuple[str, ...] = field(default_factory=tuple)

    @property
    def total(self) -> int:
        return int(sum(self.counts.values()))

    def metrics(self) -> dict[str, float]:
        """``corrections`` and ``corrected_<kind>`` as floats, the way the oip demonstrator's
        ``metrics`` reports ``corrected_frames``."""
        out = {"corrections": float(self.total)}
        out.update({f"corrected_{k}": float(v) for k, v in self.counts.items()})
        return out

    def intervals(self) -> list[GraspInterval]:
        """The corrected segments as grasp intervals (to re-run the per-grasp analysis)."""
        return [GraspInterval(h.t_grasp, h.t_release, h.t_grasp, h.t_release)
                for h in self.corrected]  # fmt: skip


def hypotheses_of(analysis: Any) -> list[Hypothesis]:
    """The system's hypotheses from an :class:`~.analysis.Analysis`."""
    return [Hypothesis(a.interval.t_grasp, a.interval.t_release, a.grasp_type, a.obj)
            for a in analysis.actions]  # fmt: skip


def _truth(t: Mapping[str, Any]) -> Hypothesis:
    return Hypothesis(float(t["t_grasp"]), float(t["t_release"]), str(t["grasp_type"]),
                      str(t["object"]))  # fmt: skip


def review(
    hypotheses: Sequence[Hypothesis],
    truth: Sequence[Mapping[str, Any]],
    tol_s: float = TOL_S,
) -> Review:
    """Show each hypothesis to the scripted supervisor; see the module docstring."""
    true = [_truth(t) for t in truth]
    found = [h.to_dict() for h in hypotheses]
    pairs = dict(match(found, [t.to_dict() for t in true]))
    matched_true = set(pairs.values())
    counts = dict.fromkeys(KINDS, 0)
    log: list[str] = []
    out: list[Hypothesis] = []
    for i, h in enumerate(hypotheses):
        if i not in pairs:
            counts["segments"] += 1
            log.append(f"rejected segment {h.t_grasp:.2f}-{h.t_release:.2f} s (no action there)")
            continue
        t = true[pairs[i]]
        tg, tr = h.t_grasp, h.t_release
        if abs(tg - t.t_grasp) > tol_s or abs(tr - t.t_release) > tol_s:
            counts["segments"] += 1
            log.append(
                f"segment {tg:.2f}-{tr:.2f} s corrected to {t.t_grasp:.2f}-{t.t_release:.2f} s"
            )
            tg, tr = t.t_grasp, t.t_release
        gtype, obj = h.grasp_type, h.obj
        if gtype != t.grasp_type:
            counts["grasp_types"] += 1
            log.append(f"grasp at {tg:.2f} s: {gtype} corrected to {t.grasp_type}")
            gtype = t.grasp_type
        if obj != t.obj:
            counts["objects"] += 1
            log.append(f"grasp at {tg:.2f} s: object {obj} corrected to {t.obj}")
            obj = t.obj
        out.append(Hypothesis(tg, tr, gtype, obj))
    for j, t in enumerate(true):
        if j not in matched_true:
            counts["segments"] += 1
            log.append(f"added missed segment {t.t_grasp:.2f}-{t.t_release:.2f} s ({t.obj})")
            out.append(t)
    out.sort(key=lambda h: h.t_grasp)
    return Review(tuple(out), counts, tuple(log))


def corrected_analysis(analysis: Any, rev: Review, **kwargs: Any) -> Any:
    """The analysis re-run on the supervisor's corrected segments, types and objects (keyword
    arguments go to :func:`.analysis.analyse_intervals`: surfaces, fingertips, palm_of)."""
    from lfd_bench.suites.household.learner.analysis import analyse_intervals

    kwargs.setdefault("surfaces", analysis.surfaces)
    kwargs.setdefault("classifier", analysis.classifier)
    return analyse_intervals(
        analysis.pre, rev.intervals(),
        grasp_types=[h.grasp_type for h in rev.corrected],
        objects=[h.obj for h in rev.corrected], **kwargs,
    )  # fmt: skip


@dataclass(frozen=True)
class Interpretation:
    """A demonstration interpreted for programming: the (corrected) analysis, its
    macro-operator tree, and the supervisor's review (None where there was no supervisor: the
    record holds no truth to check against)."""

    analysis: Any
    tree: Any
    review: Review | None

    def metrics(self) -> dict[str, float]:
        return self.review.metrics() if self.review is not None else {}


def interpret(
    demo: Any,
    supports: Sequence[Any] = (),
    supervised: bool = True,
    tol_s: float = TOL_S,
    **kwargs: Any,
) -> Interpretation:
    """§3-§5 in one call: analyse the demonstration, let the scripted supervisor correct the
    hypotheses against ``demo.meta["truth/actions"]`` (where ``supervised`` and the record holds
    them), re-analyse with the corrections and build the macro-operator tree (named after the
    task). Keyword arguments go to :func:`.analysis.analyse` (fingertips, palm_of)."""
    from lfd_bench.suites.household.learner.analysis import analyse
    from lfd_bench.suites.household.learner.macro_ops import build_tree

    analysis = analyse(demo, supports, **kwargs)
    rev = None
    truth = demo.meta.get("truth/actions") if supervised else None
    if truth is not None:
        rev = review(hypotheses_of(analysis), truth, tol_s)
        if rev.total:
            analysis = corrected_analysis(analysis, rev, **kwargs)
    return Interpretation(analysis, build_tree(analysis, demo.task), rev)
