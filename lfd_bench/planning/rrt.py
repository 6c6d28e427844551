"""Bidirectional RRT-Connect (Kuffner & LaValle 2000) in joint space, then path shortcutting.

The OIP system falls back to RRT-Connect when a straight Cartesian move is blocked (paper §VI-C,
MoveIt's ``RRTConnectkConfigDefault`` in the authors' code). This is the small in-repo planner
that the research notes recommend over OMPL: with a Python collision callback the checks dominate
either way, and a numpy planner is deterministic for a given ``numpy.random.Generator``.

Budgets are counted in samples, never in seconds: a wall-clock limit would make the same trial
plan differently on a loaded machine, breaking "same seed, same result".
"""

from __future__ import annotations

from enum import Enum

import numpy as np

from lfd_bench.exceptions import PlanningError
from lfd_bench.planning.collision import CollisionChecker

DEFAULT_STEP = 0.3
"""Largest tree edge (rad, Euclidean in joint space); the notes' benchmark used ε = 0.3."""
DEFAULT_RESOLUTION = 0.02
"""Edge check spacing (rad per joint): a UR5 link tip 0.9 m out moves < 2 cm between checks."""


class _Status(Enum):
    REACHED = 0
    ADVANCED = 1
    TRAPPED = 2


class _Tree:
    """Nodes and parent links of one tree, in a growable array for vectorised nearest search."""

    def __init__(self, root: np.ndarray) -> None:
        self.nodes = np.empty((64, root.size))
        self.parent = np.empty(64, dtype=int)
        self.nodes[0], self.parent[0], self.n = root, -1, 1

    def add(self, q: np.ndarray, parent: int) -> int:
        if self.n == len(self.nodes):
            self.nodes = np.concatenate([self.nodes, np.empty_like(self.nodes)])
            self.parent = np.concatenate([self.parent, np.empty_like(self.parent)])
        self.nodes[self.n], self.parent[self.n] = q, parent
        self.n += 1
        return self.n - 1

    def nearest(self, q: np.ndarray) -> int:
        return int(np.argmin(np.sum((self.nodes[: self.n] - q) ** 2, axis=1)))

    def branch(self, index: int) -> np.ndarray:
        """Configurations from node ``index`` back to the root."""
        out = []
        while index >= 0:
            out.append(self.nodes[index])
            index = self.parent[index]
        return np.array(out)


def rrt_connect(
    checker: CollisionChecker,
    q_start: np.ndarray,
    q_goal: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    rng: np.random.Generator,
    max_iters: int = 2000,
    step: float = DEFAULT_STEP,
    resolution: float = DEFAULT_RESOLUTION,
    shortcut_iters: int = 100,
) -> np.ndarray:
    """A collision-free joint path (N, D) from ``q_start`` to ``q_goal``, both included.

    Every consecutive pair of rows is a straight joint-space segment checked free at
    ``resolution``. Raises :class:`PlanningError` when start or goal is in collision or out of
    limits (said at once, with the colliding bodies: no search can fix those), or when
    ``max_iters`` samples do not connect the two trees.
    """
    q_start, q_goal = np.asarray(q_start, dtype=float), np.asarray(q_goal, dtype=float)
    lower, upper = np.broadcast_to(lower, q_start.shape), np.broadcast_to(upper, q_start.shape)
    _check_endpoint(checker, "start", q_start, lower, upper)
    _check_endpoint(checker, "goal", q_goal, lower, upper)
    if checker.segment_free(q_start, q_goal, resolution, check_start=False):
        return np.stack([q_start, q_goal])
    path = _search(checker, q_start, q_goal, lower, upper, rng, max_iters, step, resolution)
    return shortcut(checker, path, rng, shortcut_iters, resolution)


def _check_endpoint(
    checker: CollisionChecker, name: str, q: np.ndarray, lower: np.ndarray, upper: np.ndarray
) -> None:
    if q.shape != (checker.dim,):
        raise ValueError(f"{name} has shape {q.shape}, the checker plans {checker.dim} joints")
    if np.any(q < lower) or np.any(q > upper):
        out = np.flatnonzero((q < lower) | (q > upper)).tolist()
        raise PlanningError(f"{name} configuration outside the joint limits (joints {out})")
    if not checker.is_free(q):
        pairs = ", ".join(f"{a}–{b} ({d * 1000:.1f} mm)" for a, b, d in checker.contacts(q)[:3])
        raise PlanningError(f"{name} configuration is in collision: {pairs}")


def _search(
    checker: CollisionChecker,
    q_start: np.ndarray,
    q_goal: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    rng: np.random.Generator,
    max_iters: int,
    step: float,
    resolution: float,
) -> np.ndarray:
    """Grow a tree from each end, alternately extending one to a sample and connecting the other."""
    tree_a, tree_b = _Tree(q_start), _Tree(q_goal)
    a_is_start, checks_before = True, checker.n_checks
    for _ in range(max_iters):
        sample = rng.uniform(lower, upper)
        status, new = _extend(checker, tree_a, sample, step, resolution)
        if status is not _Status.TRAPPED:
            status, met = _connect(checker, tree_b, tree_a.nodes[new], step, resolution)
            if status is _Status.REACHED:
                from_a, from_b = tree_a.branch(new)[::-1], tree_b.branch(met)[1:]
                path = np.concatenate([from_a, from_b])  # tree_b's last node duplicates ``new``
                return path if a_is_start else path[::-1]
        tree_a, tree_b, a_is_start = tree_b, tree_a, not a_is_start
    raise PlanningError(
        f"no collision-free path after {max_iters} samples "
        f"({tree_a.n + tree_b.n} tree nodes, {checker.n_checks - checks_before} collision checks)"
    )


def _extend(
    checker: CollisionChecker, tree: _Tree, target: np.ndarray, step: float, resolution: float
) -> tuple[_Status, int]:
    """One step of at most ``step`` from the tree's nearest node toward ``target``."""
    near = tree.nearest(target)
    return _step_from(checker, tree, near, target, step, resolution)


def _step_from(
    checker: CollisionChecker,
    tree: _Tree,
    index: int,
    target: np.ndarray,
    step: float,
    resolution: float,
) -> tuple[_Status, int]:
    q_near = tree.nodes[index]
    delta = target - q_near
    dist = float(np.linalg.norm(delta))
    reached = dist <= step
    q_new = target.copy() if reached else q_near + delta * (step / dist)
    if not checker.segment_free(q_near, q_new, resolution, check_start=False):
        return _Status.TRAPPED, index
    new = tree.add(q_new, index)
    return (_Status.REACHED if reached else _Status.ADVANCED), new


def _connect(
    checker: CollisionChecker, tree: _Tree, target: np.ndarray, step: float, resolution: float
) -> tuple[_Status, int]:
    """Extend greedily toward ``target`` until it is reached or the way is blocked.

    After the first step the newest node is the nearest to ``target`` (it lies on the line to
    it), so later steps start from it without another nearest-neighbour search.
    """
    status, index = _extend(checker, tree, target, step, resolution)
    while status is _Status.ADVANCED:
        status, index = _step_from(checker, tree, index, target, step, resolution)
    return status, index


def shortcut(
    checker: CollisionChecker,
    path: np.ndarray,
    rng: np.random.Generator,
    iters: int = 100,
    resolution: float = DEFAULT_RESOLUTION,
) -> np.ndarray:
    """Shorten a free path by replacing stretches with straight segments that are free too.

    Random shortcuts between two points anywhere along the path (not only vertices: RRT
    vertices sit at random places, and cutting between edge points removes the zig-zags
    between them), then greedy removal of vertices the path can skip.
    """
    path = np.asarray(path, dtype=float)
    for _ in range(iters):
        if len(path) < 3:
            break
        path = _try_random_shortcut(checker, path, rng, resolution)
    return _skip_vertices(checker, path, resolution)


def _try_random_shortcut(
    checker: CollisionChecker, path: np.ndarray, rng: np.random.Generator, resolution: float
) -> np.ndarray:
    lengths = np.linalg.norm(np.diff(path, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(lengths)])
    s_a, s_b = np.sort(rng.uniform(0.0, cum[-1], size=2))
    i_a = min(int(np.searchsorted(cum, s_a, side="right")) - 1, len(lengths) - 1)
    i_b = min(int(np.searchsorted(cum, s_b, side="right")) - 1, len(lengths) - 1)
    if i_a == i_b:
        return path  # both on one edge: already straight
    q_a = _point_on_edge(path, cum, lengths, i_a, s_a)
    q_b = _point_on_edge(path, cum, lengths, i_b, s_b)
    if not checker.segment_free(q_a, q_b, resolution, check_start=False):
        return path
    return np.concatenate([path[: i_a + 1], [q_a, q_b], path[i_b + 1 :]])


def _point_on_edge(
    path: np.ndarray, cum: np.ndarray, lengths: np.ndarray, edge: int, s: float
) -> np.ndarray:
    u = 0.0 if lengths[edge] == 0 else (s - cum[edge]) / lengths[edge]
    return path[edge] + u * (path[edge + 1] - path[edge])


def _skip_vertices(checker: CollisionChecker, path: np.ndarray, resolution: float) -> np.ndarray:
    """From each kept vertex, jump to the farthest later vertex reachable in a straight line."""
    kept = [0]
    while kept[-1] < len(path) - 1:
        i = kept[-1]
        j = len(path) - 1
        while j > i + 1 and not checker.segment_free(path[i], path[j], resolution, False):
            j -= 1
        kept.append(j)
    return path[kept]
