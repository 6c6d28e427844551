"""The macro-operator tree: a demonstration chunked into STRIPS-like pick and place operators.

Ehrenmann et al. (2002), §3, Fig. 3: "The symbol sequence is now chunked in semantically related
groups ... approach phases, grasp and ungrasp phases. The result is a STRIPS ([8]) like structure
of operations ordered in a tree called macro operator ... The first branches lead to a symbol for
a pick and a place. They are subdivided in approach, grasp/ungrasp and disapproach phases.
Finally, the process ends up with the elementary operations at the leaves." And: "conditions for
applicability of subparts of the knowledge tree can be tested very easily".

Every node (:class:`MacroOp`) carries STRIPS preconditions and add and delete lists of ground
literals (Fikes and Nilsson 1971), written as strings:

* ``pick(o, s)``: pre hand_empty, on(o,s); add holding(o); delete hand_empty, on(o,s)
  * ``approach``: pre hand_empty; add at_hand(o) -- the reach, its move segments as leaves
  * ``grasp``: pre hand_empty, at_hand(o); add holding(o); delete hand_empty -- one ``grasp``
    leaf with the grasp type, its phases and the mapped Barrett grasp
  * ``disapproach``: pre holding(o); delete on(o,s), at_hand(o) -- the lift
* ``place(o, s')``: pre holding(o); add hand_empty, on(o,s'); delete holding(o)
  * ``approach``: pre holding(o); add at(o,s') -- the transfer down to the put-down
  * ``ungrasp``: pre holding(o), at(o,s'); add hand_empty, on(o,s'); delete holding(o), at(o,s')
  * ``disapproach``: pre hand_empty -- the retreat

so that the post of pick (holding(o)) is the pre of place, and applying the children in order
from the parent's preconditions yields the parent's effect (:func:`check`). Moves are the fused
wrist path cut at its speed minima (:data:`SPLIT_FRACTION`), each with start and end poses.
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from lfd_bench.exceptions import InvalidSkillFileError
from lfd_bench.suites.household.learner.analysis import ActionAnalysis, Analysis
from lfd_bench.suites.household.learner.grasp_phases import EXTERNAL

KINDS = ("task", "pick", "place", "approach", "grasp", "ungrasp", "disapproach", "move",
         "grasp_op", "release_op")  # fmt: skip
"""Node kinds: the root, the two operators, their phases, and the three kinds of leaf."""
SPLIT_FRACTION = 0.2
"""A move is cut where the wrist speed has a local minimum below this fraction of its peak
(the pause between two arm movements, our choice)."""
MIN_MOVE_S = 0.2
"""Shorter moves are joined to their neighbour."""
MIN_MOVE_M = 0.01
"""Moves that get the wrist less far than this are joined to their neighbour (the tracker and
camera fusion's noise, about a centimetre, makes a still hand wander that much)."""


@dataclass(frozen=True)
class MacroOp:
    """One node of the tree: kind, name (``pick(cup,counter)``), STRIPS pre/add/delete, the
    time span (s on the demonstration's clock), leaf data (poses, grasp type, mapping) and
    children in execution order."""

    kind: str
    name: str
    pre: tuple[str, ...] = ()
    add: tuple[str, ...] = ()
    delete: tuple[str, ...] = ()
    t0: float = 0.0
    t1: float = 0.0
    data: Mapping[str, Any] = field(default_factory=dict)
    children: tuple[MacroOp, ...] = ()

    # -- reading ------------------------------------------------------------------------------

    def walk(self) -> Iterator[MacroOp]:
        """This node and every node under it, depth first, in execution order."""
        yield self
        for c in self.children:
            yield from c.walk()

    def operators(self) -> list[MacroOp]:
        """The pick and place nodes in order."""
        return [n for n in self.walk() if n.kind in ("pick", "place")]

    def leaves(self) -> list[MacroOp]:
        return [n for n in self.walk() if not n.children and n.kind != "task"]

    def listing(self, indent: int = 0) -> str:
        """An indented, readable listing: one node a line with its conditions."""
        pad = "  " * indent
        span = f" [{self.t0:.2f}-{self.t1:.2f} s]" if self.kind != "task" else ""
        extra = ""
        if self.kind == "grasp_op":
            extra = f" type={self.data.get('grasp_type')}"
            if "posture" in self.data:
                extra += f" robot={self.data['posture']}"
        elif self.kind == "move":
            a, b = self.data.get("start"), self.data.get("end")
            if a is not None and b is not None:
                extra = f" {_fmt(a[:3])} -> {_fmt(b[:3])}"
        conds = ""
        if self.pre or self.add or self.delete:
            conds = (f"  pre: {', '.join(self.pre) or '-'}; add: {', '.join(self.add) or '-'}; "
                     f"del: {', '.join(self.delete) or '-'}")  # fmt: skip
        lines = [f"{pad}{self.name}{span}{extra}{conds}"]
        lines += [c.listing(indent + 1) for c in self.children]
        return "\n".join(lines)

    # -- JSON ---------------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "name": self.name,
            "pre": list(self.pre),
            "add": list(self.add),
            "delete": list(self.delete),
            "t0": float(self.t0),
            "t1": float(self.t1),
            "data": _jsonable(self.data),
            "children": [c.to_dict() for c in self.children],
        }

    @staticmethod
    def from_dict(d: Any, where: str = "tree") -> MacroOp:
        """Inverse of :meth:`to_dict`; a malformed node raises one line of
        :class:`~lfd_bench.exceptions.InvalidSkillFileError` naming where it is."""
        if not isinstance(d, Mapping):
            raise InvalidSkillFileError(f"macro-operator {where}: not an object")
        missing = [k for k in ("kind", "name", "children") if k not in d]
        if missing:
            raise InvalidSkillFileError(f"macro-operator {where}: misses {missing}")
        kind = d["kind"]
        if kind not in KINDS:
            raise InvalidSkillFileError(
                f"macro-operator {where}: unknown kind {kind!r}; valid: {', '.join(KINDS)}"
            )
        name = d["name"]
        if not isinstance(name, str) or not name:
            raise InvalidSkillFileError(f"macro-operator {where}: name must be a non-empty string")
        where = f"{where}/{name}"
        lits = {}
        for key in ("pre", "add", "delete"):
            v = d.get(key, [])
            if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
                raise InvalidSkillFileError(
                    f"macro-operator {where}: {key} must be a list of strings"
                )
            lits[key] = tuple(v)
        times = []
        for key in ("t0", "t1"):
            v = d.get(key, 0.0)
            if isinstance(v, bool) or not isinstance(v, int | float) or not np.isfinite(v):
                raise InvalidSkillFileError(
                    f"macro-operator {where}: {key} must be a finite number"
                )
            times.append(float(v))
        if times[1] < times[0]:
            raise InvalidSkillFileError(
                f"macro-operator {where}: ends ({times[1]}) before it starts ({times[0]})"
            )
        data = d.get("data", {})
        if not isinstance(data, Mapping):
            raise InvalidSkillFileError(f"macro-operator {where}: data must be an object")
        children = d["children"]
        if not isinstance(children, list):
            raise InvalidSkillFileError(f"macro-operator {where}: children must be a list")
        kids = tuple(MacroOp.from_dict(c, f"{where}[{i}]") for i, c in enumerate(children))
        return MacroOp(kind, name, lits["pre"], lits["add"], lits["delete"], times[0], times[1],
                       dict(data), kids)  # fmt: skip

    def to_json(self) -> str:
        return json.dumps(self.to_dict())

    @staticmethod
    def from_json(text: str) -> MacroOp:
        try:
            d = json.loads(text)
        except json.JSONDecodeError as exc:
            raise InvalidSkillFileError(f"macro-operator tree is not JSON ({exc.msg})") from None
        tree = MacroOp.from_dict(d)
        check(tree)
        return tree


def _fmt(p: Sequence[float]) -> str:
    return "(" + ", ".join(f"{v:.2f}" for v in p) + ")"


def _jsonable(x: Any) -> Any:
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, Mapping):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.floating | np.integer | np.bool_):
        return x.item()
    return x


# -- conditions ----------------------------------------------------------------------------


def apply(state: frozenset[str], op: MacroOp, where: str = "") -> frozenset[str]:
    """STRIPS: ``op``'s preconditions must hold in ``state``; returns the successor state."""
    missing = [p for p in op.pre if p not in state]
    if missing:
        raise InvalidSkillFileError(
            f"macro-operator {where or op.name}: precondition {', '.join(missing)} does not hold"
        )
    return (state - set(op.delete)) | set(op.add)


def initial_state(tree: MacroOp) -> frozenset[str]:
    """The state the demonstration started in: the hand empty and each object on the support
    its first pick took it from."""
    state = {"hand_empty"}
    seen = set()
    for op in tree.operators():
        obj = op.data.get("object")
        if op.kind == "pick" and obj not in seen:
            state.update(p for p in op.pre if p.startswith("on("))
        seen.add(obj)
    return frozenset(state)


def check(tree: MacroOp) -> frozenset[str]:
    """Run the tree's operators from :func:`initial_state` and each operator's children from
    that operator's state; a precondition that fails, or children whose net effect differs from
    their parent's, raises :class:`InvalidSkillFileError`. Returns the final state."""
    state = initial_state(tree)
    for op in tree.children:
        inner = state
        for child in op.children:
            inner = apply(inner, child, f"{op.name}/{child.name}")
        after = apply(state, op)
        if op.children and inner != after:
            raise InvalidSkillFileError(
                f"macro-operator {op.name}: its phases lead to {sorted(inner)}, "
                f"not to its own effect {sorted(after)}"
            )
        state = after
    return state


# -- building ------------------------------------------------------------------------------


def _moves(analysis: Analysis, t0: float, t1: float, label: str) -> tuple[MacroOp, ...]:
    """Elementary moves of the fused wrist over [t0, t1], cut at wrist speed minima."""
    pre = analysis.pre
    i0 = int(np.searchsorted(pre.t, t0))
    i1 = max(i0 + 1, min(len(pre.t) - 1, int(np.searchsorted(pre.t, t1))))
    pos = pre.wrist[i0 : i1 + 1, :3]
    cuts = [i0, i1]
    if len(pos) > 4:
        v = np.linalg.norm(np.gradient(pos, pre.t[i0 : i1 + 1], axis=0), axis=1)
        d = np.diff(v)
        minima = np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0] + 1
        minima = minima[v[minima] < SPLIT_FRACTION * v.max()]
        min_len = int(round(MIN_MOVE_S * pre.hz))
        inner = []
        for m in minima + i0:
            if m - (inner[-1] if inner else i0) >= min_len and i1 - m >= min_len:
                inner.append(int(m))
        cuts = [i0, *inner, i1]
        # a stretch where the hand stayed put (its noise has minima too) is no move of its own
        k = 1
        while len(cuts) > 2 and k < len(cuts):
            if np.linalg.norm(pre.wrist[cuts[k], :3] - pre.wrist[cuts[k - 1], :3]) < MIN_MOVE_M:
                del cuts[k if k < len(cuts) - 1 else k - 1]
            else:
                k += 1
    out = []
    for k, (a, b) in enumerate(zip(cuts[:-1], cuts[1:], strict=True)):
        out.append(MacroOp(
            "move", f"move{k}({label})", t0=float(pre.t[a]), t1=float(pre.t[b]),
            data={"start": pre.wrist[a].copy(), "end": pre.wrist[b].copy()},
        ))  # fmt: skip
    return tuple(out)


def _lift_time(analysis: Analysis, a: ActionAnalysis) -> float:
    """Where the pick's lift ends and the place's transfer begins: the wrist's highest point
    between grasp and put-down (the release where no put-down was seen)."""
    pre = analysis.pre
    t_end = a.t_contact_table or a.interval.t_release
    m = (pre.t >= a.interval.t_grasp) & (pre.t <= t_end)
    if m.sum() < 3:
        return 0.5 * (a.interval.t_grasp + a.interval.t_release)
    k = int(np.argmax(pre.wrist[m, 2]))
    return float(pre.t[m][k])


def _free_split(analysis: Analysis, t0: float, t1: float) -> float:
    """Where a retreat ends and the next reach starts: the slowest wrist instant in the middle
    half of the free gap between a release and the next grasp."""
    pre = analysis.pre
    a, b = t0 + 0.25 * (t1 - t0), t0 + 0.75 * (t1 - t0)
    m = (pre.t >= a) & (pre.t <= b)
    if m.sum() < 3:
        return 0.5 * (t0 + t1)
    v = np.linalg.norm(np.gradient(pre.wrist[:, :3], pre.t, axis=0), axis=1)
    return float(pre.t[m][int(np.argmin(v[m]))])


def build_tree(analysis: Analysis, task: str = "task") -> MacroOp:
    """The macro-operator tree of an analysed demonstration (Fig. 3)."""
    pre = analysis.pre
    acts = analysis.actions
    starts = [float(pre.t[0])]
    ends = []
    for k in range(len(acts)):
        if k + 1 < len(acts):
            split = _free_split(analysis, acts[k].interval.t_release, acts[k + 1].interval.t_grasp)
            ends.append(split)
            starts.append(split)
        else:
            ends.append(float(pre.t[-1]))
    ops: list[MacroOp] = []
    for k, a in enumerate(acts):
        o = a.obj or f"object{k}"
        s0, s1 = a.support_before, a.support_after
        tg, tr = a.interval.t_grasp, a.interval.t_release
        tl = min(max(_lift_time(analysis, a), tg), tr)
        on0, on1 = f"on({o},{s0})", f"on({o},{s1})"
        hold, at_hand, at = f"holding({o})", f"at_hand({o})", f"at({o},{s1})"
        grasp_data: dict[str, Any] = {
            "object": o, "grasp_type": a.grasp_type,
            "phases": [{"kind": p.kind, "t0": p.t0, "t1": p.t1} for p in a.phases],
            "contacts": list(a.contacts), "wrist": a.wrist.copy(),
        }  # fmt: skip
        if a.mapped is not None:
            grasp_data["posture"] = a.mapped.posture
            grasp_data["mapped"] = a.mapped.to_dict()
        pick = MacroOp(
            "pick", f"pick({o},{s0})", (on0, "hand_empty"), (hold,), ("hand_empty", on0),
            starts[k], tl, {"object": o, "from": s0, "pose": a.pose_before},
            (
                MacroOp("approach", f"approach({o})", ("hand_empty",), (at_hand,), (),
                        starts[k], tg, {"object": o}, _moves(analysis, starts[k], tg, o)),
                MacroOp("grasp", f"grasp({o})", ("hand_empty", at_hand), (hold,), ("hand_empty",),
                        tg, tg, {"object": o},
                        (MacroOp("grasp_op", f"grasp_op({o},{a.grasp_type})", t0=tg, t1=tg,
                                 data=grasp_data),)),
                MacroOp("disapproach", f"disapproach({o})", (hold,), (), (on0, at_hand),
                        tg, tl, {"object": o}, _moves(analysis, tg, tl, o)),
            ),
        )  # fmt: skip
        contact = a.t_contact_table
        place = MacroOp(
            "place", f"place({o},{s1})", (hold,), ("hand_empty", on1), (hold,),
            tl, ends[k], {"object": o, "to": s1, "pose": a.pose_after},
            (
                MacroOp("approach", f"approach({o},{s1})", (hold,), (at,), (), tl, tr,
                        {"object": o, "t_contact": contact,
                         "external_force": any(p.kind == EXTERNAL for p in a.phases)},
                        _moves(analysis, tl, tr, o)),
                MacroOp("ungrasp", f"ungrasp({o})", (hold, at), ("hand_empty", on1), (hold, at),
                        tr, tr, {"object": o},
                        (MacroOp("release_op", f"release_op({o})", t0=tr, t1=tr,
                                 data={"object": o}),)),
                MacroOp("disapproach", f"disapproach({o},{s1})", ("hand_empty",), (), (),
                        tr, ends[k], {"object": o}, _moves(analysis, tr, ends[k], o)),
            ),
        )  # fmt: skip
        ops += [pick, place]
    t0 = float(pre.t[0])
    t1 = float(pre.t[-1])
    tree = MacroOp("task", task, t0=t0, t1=t1, data={"actions": len(acts)}, children=tuple(ops))
    check(tree)
    return tree
