"""The action primitive library of Table 1, fitted from the action layer's takes.

Cui et al. (2024), §4.3 and §4.5: the ten takes of each primitive (:mod:`..action_layer`) are
cleaned (:mod:`.preprocess`), encoded by one GMM over (time, position) by EM (:mod:`.gmm`, eq.
1-7, K by hand per primitive as the paper does, or by BIC), and regressed by GMR (:mod:`.gmr`,
eq. 8-10) to the primitive's generalised trajectory; its S, M and E and the takes' mean start
and end attitudes make the member's template (§4.3 step 6, §4.5), matched against by
:func:`.matching.match`. Choices made here:

- A take is one segment: the whole cleaned recording of the acting hand, rests included (as a
  task segment between two keyframe middles includes the hand's rests).
- Each member also keeps how much its ten takes vary in every matched feature
  (:class:`.matching.Spread`): the takes range from small to large amplitudes, and a segment
  as far from the member's mean as the takes themselves is a fair member of its class.
- The jaw and keyframe-flag primitives are events (Table 1: no movement, no planning). A take
  shows one when the acting hand's finger streams do: the last jaw event after the take's first
  sample (a hand closed on a block from the start is no event) names opening or closing; else a
  keyframe gesture (:mod:`.keyframes`) names the flag. Matching keeps events apart from motions.
- The library is demonstrated by one arm; a segment of the other arm is mirrored into it (x ->
  -x, the robot's and the person's left-right symmetry, §1). Pose change is mirror-invariant.

The file is JSON (no pickle), stamped with its format and with the primitive set it holds;
:meth:`PrimitiveLibrary.from_dict` refuses another set or a malformed file with one
:class:`~lfd_bench.exceptions.InvalidLibraryFileError` line.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation
from threadpoolctl import threadpool_limits

from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import InvalidDemoFileError, InvalidLibraryFileError
from lfd_bench.suites.keyframe.learner.gmm import GMMModel, fit_primitive
from lfd_bench.suites.keyframe.learner.gmr import generalised_trajectory
from lfd_bench.suites.keyframe.learner.matching import (
    MatchResult,
    MatchWeights,
    Spread,
    Template,
    match,
)
from lfd_bench.suites.keyframe.learner.segmentation import ARMS, arm_recording

FORMAT = "keyframe-primitive-library/1"
TABLE_1 = (
    "get ready",
    "back to origin",
    "outcome/straight line",
    "outcome/arc",
    "pull back/straight line",
    "pull back/arc",
    "small operation/straight line",
    "small operation/arc",
    "large operation/straight line",
    "large operation/arc",
    "operation/Euler angle",
    "opening jaw",
    "closing jaw",
    "keyframe flag",
)
"""Cui et al. (2024) Table 1, in its order (its two "Retraction/arc" rows read as the arcs of
outcome and pull back; see ``scripted_demos/keyframe/action-primitives.toml``)."""
EVENT_OF = {"opening jaw": "open_jaw", "closing jaw": "close_jaw", "keyframe flag": "keyframe"}
"""The motionless primitives and the event (:data:`.matching.EVENTS`) a segment shows."""
K_BY_HAND = {
    "get ready": 5,
    "back to origin": 5,
    "outcome/straight line": 4,
    "outcome/arc": 5,
    "pull back/straight line": 4,
    "pull back/arc": 5,
    "small operation/straight line": 4,
    "small operation/arc": 5,
    "large operation/straight line": 4,
    "large operation/arc": 7,
    "operation/Euler angle": 3,
    "opening jaw": 2,
    "closing jaw": 3,
    "keyframe flag": 2,
}
"""Gaussians per primitive, chosen by hand "according to the actual fitting situation" (§4.3).
A take is a rest, one minimum-jerk stroke and a rest. A straight stroke needs 4 in (time,
position): one per rest and two for the accelerating and braking halves of its S-shaped
progress. An arc or terminal curve bends once more within the stroke: 5. The large-operation
arcs sweep up to 330 deg (closed loops like the paper's circle, §5.1): 7, about one per 50 deg
of sweep. The attitude change barely moves the hand: 3 (rest, twist, rest). Jaw and keyframe
takes are nearly still: closing approaches its block first (3), opening and the flag hold (2).
BIC over 1-8 (``bic=True``, :func:`.gmm.choose_k_bic`) disagrees: on the shipped takes it
runs to the range's end, 8, for 8 of the 14 (the nearly still jaw and flag takes among them,
where extra Gaussians fit the rests' tremor and the takes' different places) and picks 3 for
three of the straight lines; held-out matching is about the same (0.900 against 0.886), so the
hand-chosen K, which describes the primitive's shape, is kept."""
GMM_POINTS = 100
BIC_RANGE = range(1, 9)
DEFAULT_WEIGHTS = MatchWeights(position_scale=200.0)
"""The S and E distances in units of 200 mm (or of the member's spread, if larger): the action
layer's places (ready, operating front and back, §4.2's Table 1 remarks) lie 200-350 mm apart,
so a segment at one of them is told from one at another, while a segment performed away from
all of them (the circle, §5.1, 300-500 mm from each) is matched by its |SE|, bend and pose more
than by its place. Measured trade-off (README): with 100 mm the held-out takes match better
(98.6 % against 88.6 %) but half the circle matches "pull back/arc"; without positions (the
paper's |SE|, R and pose alone) 67.9 %."""
MIRROR = np.array([-1.0, 1.0, 1.0])
"""x -> -x: the left arm's positions in the right arm's frame and back (both ways the same)."""


@dataclass(frozen=True)
class Take:
    """One action-layer take as a segment: acting-arm positions (T, 3) in mm in the library's
    arm frame, start and end ZYX Euler angles (deg) and the event it shows."""

    positions: np.ndarray
    euler: np.ndarray
    event: str | None

    def template(self) -> Template:
        return Template.from_trajectory(self.positions, self.euler, self.event)


def _euler(quat_wxyz: np.ndarray) -> np.ndarray:
    return Rotation.from_quat(np.asarray(quat_wxyz)[..., [1, 2, 3, 0]]).as_euler("ZYX", True)


def take_of(demo: Demonstration, library_arm: str = "right") -> Take:
    """The acting hand's cleaned stream of an action-layer demonstration, and its event."""
    try:
        arm = str(demo.meta["action_layer/arm"])
    except KeyError:
        raise InvalidDemoFileError(
            f"demonstration of {demo.task} is no action-layer take (no 'action_layer/arm')"
        ) from None
    rec = arm_recording(demo, arm, task_layer=False)
    jaw = [kind for index, kind in rec.jaw if index > 0]
    event = None
    if jaw:
        event = "open_jaw" if jaw[-1] == "open" else "close_jaw"
    elif len(rec.cuts) > 2:  # a keyframe gesture's middle cut the stream
        event = "keyframe"
    pos = rec.pos * 1000.0 * (MIRROR if arm != library_arm else 1.0)
    return Take(pos, _euler(rec.quat[[0, -1]]), event)


def _mean_quat_euler(euler: np.ndarray) -> np.ndarray:
    """Mean attitude (ZYX Euler deg) of several (chordal mean of the rotations)."""
    return Rotation.from_euler("ZYX", euler, degrees=True).mean().as_euler("ZYX", degrees=True)


def _spread(templates: Sequence[Template]) -> Spread:
    fs = [t.features for t in templates]
    s = np.array([f.start for f in fs])
    e = np.array([f.end for f in fs])
    return Spread(
        se=float(np.std([f.se_distance for f in fs])),
        bend=float(np.std([f.bend for f in fs])),
        pose=float(np.std([f.pose_change for f in fs])),
        start=float(np.sqrt(np.mean(np.sum((s - s.mean(0)) ** 2, axis=1)))),
        end=float(np.sqrt(np.mean(np.sum((e - e.mean(0)) ** 2, axis=1)))),
    )


@dataclass(frozen=True)
class Member:
    """One primitive: its GMM (positions in m), GMR trajectory (mm), template, takes used."""

    name: str
    model: GMMModel
    trajectory: np.ndarray
    template: Template
    takes: int

    def to_dict(self) -> dict[str, Any]:
        t = self.template
        return {
            "model": self.model.to_dict(),
            "trajectory_mm": np.round(self.trajectory, 4).tolist(),
            "euler_start": t.euler_start.tolist(),
            "euler_end": t.euler_end.tolist(),
            "event": t.event,
            "spread": (t.spread or Spread()).to_dict(),
            "takes": self.takes,
        }

    @staticmethod
    def from_dict(name: str, d: dict[str, Any]) -> Member:
        traj = np.asarray(d["trajectory_mm"], dtype=float)
        if traj.ndim != 2 or traj.shape[1] != 3 or len(traj) < 3 or not np.isfinite(traj).all():
            raise ValueError(f"trajectory of {name!r} is not (T >= 3, 3) finite numbers")
        base = Template.from_trajectory(traj, np.array([d["euler_start"], d["euler_end"]]))
        template = Template(base.start, base.middle, base.end, base.euler_start,
                            base.euler_end, d["event"], Spread(**d["spread"]))  # fmt: skip
        return Member(name, GMMModel.from_dict(d["model"]), traj, template, int(d["takes"]))


def fit_member(name: str, takes: Sequence[Take], n_components: int | None) -> Member:
    """GMM (K given, or by BIC when None) and GMR of one primitive's takes (§4.3 steps 1-6)."""
    # in metres, as the task layer's segments: reg_covar's 1e-6 is then 1 mm^2 on positions and
    # negligible on normalised time
    model = fit_primitive([t.positions / 1000.0 for t in takes], n_components,
                          n_points=GMM_POINTS, k_range=BIC_RANGE)  # fmt: skip
    traj = generalised_trajectory(model, GMM_POINTS) * 1000.0
    eu = np.array([t.euler for t in takes])
    own = [t.template() for t in takes]
    events = {t.event for t in takes}
    event = events.pop() if len(events) == 1 else None
    base = Template.from_trajectory(traj, np.array([_mean_quat_euler(eu[:, 0]),
                                                    _mean_quat_euler(eu[:, 1])]))  # fmt: skip
    template = Template(base.start, base.middle, base.end, base.euler_start, base.euler_end,
                        EVENT_OF.get(name, event), _spread(own))  # fmt: skip
    return Member(name, model, traj, template, len(takes))


@dataclass(frozen=True)
class PrimitiveLibrary:
    """Table 1's primitives as fitted members, demonstrated by ``arm``."""

    members: dict[str, Member]
    arm: str = "right"
    weights: MatchWeights = DEFAULT_WEIGHTS

    @property
    def primitive_set(self) -> tuple[str, ...]:
        return tuple(self.members)

    def templates(self) -> dict[str, Template]:
        return {n: m.template for n, m in self.members.items()}

    def match(self, x: Template, arm: str) -> MatchResult:
        """§4.5 step 4 for a segment of ``arm`` (positions in mm in the world frame)."""
        if arm != self.arm:
            x = Template(x.start * MIRROR, x.middle * MIRROR, x.end * MIRROR, x.euler_start,
                         x.euler_end, x.event)  # fmt: skip
        return match(x, self.templates(), self.weights)

    def to_dict(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "primitive_set": list(self.primitive_set),
            "arm": self.arm,
            "members": {n: m.to_dict() for n, m in self.members.items()},
            "weights": asdict(self.weights),
        }

    @staticmethod
    def from_dict(data: Any, primitive_set: Sequence[str] = TABLE_1,
                  where: str = "primitive library") -> PrimitiveLibrary:  # fmt: skip
        """Read a library, refusing another format, another primitive set or bad contents."""
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            found = data.get("format") if isinstance(data, dict) else type(data).__name__
            raise InvalidLibraryFileError(f"{where}: format {found!r}, expected {FORMAT!r}")
        found = data.get("primitive_set")
        if found != list(primitive_set):
            have = set(found) if isinstance(found, list) else set()
            missing = [n for n in primitive_set if n not in have]
            extra = sorted(str(n) for n in have - set(primitive_set))
            raise InvalidLibraryFileError(
                f"{where}: library for another primitive set (missing {missing or 'none'}, "
                f"extra {extra or 'none'}{', other order' if not missing and not extra else ''});"
                f" this learner needs Table 1's {len(primitive_set)} primitives"
            )
        try:
            members = {n: Member.from_dict(n, data["members"][n]) for n in primitive_set}
            arm = str(data["arm"])
            if arm not in ARMS:
                raise ValueError(f"unknown arm {arm!r}")
            weights = MatchWeights(**{k: float(v) for k, v in data["weights"].items()})
        except (KeyError, TypeError, ValueError) as exc:
            raise InvalidLibraryFileError(
                f"{where}: malformed primitive library ({type(exc).__name__}: {exc})"
            ) from None
        return PrimitiveLibrary(members, arm, weights)


def fit_library(takes: Sequence[Take], names: Sequence[str], *, bic: bool = False,
                arm: str = "right") -> PrimitiveLibrary:  # fmt: skip
    """The library from labelled takes (``names[i]`` the primitive of ``takes[i]``): one member
    per primitive of Table 1, K from :data:`K_BY_HAND` or, with ``bic``, by BIC."""
    by_name: dict[str, list[Take]] = {n: [] for n in TABLE_1}
    for take, name in zip(takes, names, strict=True):
        if name not in by_name:
            raise InvalidLibraryFileError(f"take of {name!r}, not a primitive of Table 1")
        by_name[name].append(take)
    missing = [n for n, ts in by_name.items() if not ts]
    if missing:
        raise InvalidLibraryFileError(f"no takes of {', '.join(missing)}")
    # One thread: these 1000-row fits gain nothing from OpenMP/BLAS threads, and on a shared
    # 2-core machine oversubscribed threads made the 14 fits 15 s instead of 0.4 s (measured).
    with threadpool_limits(1):
        members = {n: fit_member(n, ts, None if bic else K_BY_HAND[n])
                   for n, ts in by_name.items()}  # fmt: skip
    return PrimitiveLibrary(members, arm)


def fit_from_demonstrations(demos: Sequence[Demonstration], *, bic: bool = False
                            ) -> PrimitiveLibrary:  # fmt: skip
    """The library from action-layer demonstrations; their truth labels say which primitive
    each take demonstrates (as the paper's demonstrator performs them one by one, §4.2)."""
    takes = [take_of(d) for d in demos]
    return fit_library(takes, [str(d.meta["truth/primitive"]) for d in demos], bic=bic)


def save(library: PrimitiveLibrary, path: str | Path) -> Path:
    path = Path(path)
    path.write_text(json.dumps(library.to_dict()))
    return path


def load(path: str | Path, primitive_set: Sequence[str] = TABLE_1) -> PrimitiveLibrary:
    """A library file, or one :class:`InvalidLibraryFileError` line saying why not."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InvalidLibraryFileError(f"{path}: cannot read primitive library ({exc})") from None
    return PrimitiveLibrary.from_dict(data, primitive_set, str(path))


# -- held-out accuracy --------------------------------------------------------------------------


@dataclass(frozen=True)
class Confusion:
    """Counts[i, j]: held-out takes of primitive i matched to primitive j."""

    names: tuple[str, ...]
    counts: np.ndarray

    @property
    def accuracy(self) -> float:
        return float(np.trace(self.counts) / self.counts.sum())

    def format(self) -> str:
        """The matrix as a text table (rows: true primitive, columns: matched), numbered."""
        n = len(self.names)
        head = "true \\ matched".ljust(34) + "".join(f"{j + 1:>4}" for j in range(n))
        rows = [head]
        for i, name in enumerate(self.names):
            cells = "".join(f"{c:>4}" if c else "   ." for c in self.counts[i])
            rows.append(f"{i + 1:>2} {name:<31}{cells}")
        rows.append(f"accuracy {self.accuracy:.3f} ({int(np.trace(self.counts))}/"
                    f"{int(self.counts.sum())})")  # fmt: skip
        return "\n".join(rows)


def held_out_confusion(
    takes: Sequence[Take],
    names: Sequence[str],
    test_per_primitive: int = 3,
    weights: MatchWeights = DEFAULT_WEIGHTS,
    bic: bool = False,
) -> Confusion:
    """Cross-validated matching: each fold holds out the next ``test_per_primitive``
    consecutive takes of every primitive (for 10 takes and 3: takes 0-2, 3-5, 6-8, then 9), fits
    the library on the rest and matches the held-out takes, so every take is matched once by a
    library that never saw it. The takes step from small to large amplitudes, so a held-out
    block lies partly outside the amplitudes fitted: harder than a random split."""
    idx: dict[str, list[int]] = {n: [] for n in TABLE_1}
    for i, n in enumerate(names):
        idx[n].append(i)
    counts = np.zeros((len(TABLE_1), len(TABLE_1)), dtype=int)
    n_takes = min(len(v) for v in idx.values())
    for first in range(0, n_takes, test_per_primitive):
        held = {i for v in idx.values() for i in v[first : first + test_per_primitive]}
        train = [i for i in range(len(takes)) if i not in held]
        lib = fit_library([takes[i] for i in train], [names[i] for i in train], bic=bic)
        lib = PrimitiveLibrary(lib.members, lib.arm, weights)
        for i in sorted(held):
            got = lib.match(takes[i].template(), lib.arm).primitive_id
            counts[TABLE_1.index(names[i]), TABLE_1.index(got)] += 1
    return Confusion(TABLE_1, counts)
