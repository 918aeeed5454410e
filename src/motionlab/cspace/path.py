"""Shortest paths between two arm configurations on the torus.

Dijkstra's algorithm (Dijkstra 1959; :func:`scipy.sparse.csgraph.dijkstra`)
on the *wholly free* cells of the conservative raster
(:func:`~motionlab.cspace.certify.conservative_occupied`), 8-connected
with true step lengths (``h`` and ``h sqrt 2``) and edges across both wrapped
borders (a straight step between the centres of two wholly free cells that
share an edge or a corner stays inside those closed cells, so every grid
step is a free motion), then shortened by string pulling: from each kept configuration the
path jumps to the farthest later one that a straight (torus-geodesic) motion
reaches without collision.

A straight motion is certified free, not merely sampled
(:func:`motionlab.geometry.collision.motions_are_free`): it is checked at
samples at most ``delta`` apart in each joint with the links widened by the
swept-volume margins of :mod:`motionlab.cspace.certify` for a box of side
``delta`` (``l1 delta / 2`` and ``l1 delta / 2 + l2 delta``), so every
configuration between two samples is free too. The returned path is in
unwrapped angles (consecutive configurations differ by their shortest torus
difference), so it can be drawn and replayed as one continuous motion.

References
----------
T. Lozano-Pérez, "Spatial planning: a configuration space approach", IEEE
Trans. Computers C-32(2) (1983) 108-120, doi:10.1109/TC.1983.1676196.
E. W. Dijkstra, "A note on two problems in connexion with graphs", Numerische
Mathematik 1 (1959) 269-271, doi:10.1007/BF01386390.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import NDArray

from motionlab.cspace.arm import require_arm
from motionlab.cspace.certify import conservative_occupied
from motionlab.cspace.intervals import collides
from motionlab.cspace.raster import cell_centers, check_resolution
from motionlab.cspace.torus import TWO_PI, angle_difference, wrap_angle
from motionlab.errors import ParameterError
from motionlab.geometry.collision import motion_is_free, motions_are_free, motions_hit
from motionlab.geometry.polyline import polyline_length
from motionlab.planners._checks import check_max_steps
from motionlab.planners.registry import MAX_PATH_RESOLUTION
from motionlab.planners.result import PlanResult, Status
from motionlab.worlds import World

__all__ = ["torus_path"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.intp]

SHORTCUTS = ("optimal", "greedy")

_STEPS = np.array([(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)])


def _graph(free: NDArray[np.bool_], h: float) -> object:
    from scipy.sparse import coo_matrix

    n = free.shape[0]
    i1, i2 = np.nonzero(free)
    rows, cols, weights = [], [], []
    for d1, d2 in _STEPS:
        j1, j2 = (i1 + d1) % n, (i2 + d2) % n
        ok = free[j1, j2]
        rows.append(i1[ok] * n + i2[ok])
        cols.append(j1[ok] * n + j2[ok])
        weights.append(np.full(int(ok.sum()), h * math.hypot(d1, d2)))
    return coo_matrix(
        (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
        shape=(n * n, n * n),
    ).tocsr()


def _attach(world: World, occupied: NDArray[np.bool_], q: FloatArray, delta: float) -> int | None:
    """The nearest free cell (within 2 cells) that ``q`` reaches by a free straight motion."""
    n = occupied.shape[0]
    centres = cell_centers(n)
    h = TWO_PI / n
    c1, c2 = (int(np.floor(v / h)) % n for v in wrap_angle(q))
    candidates = []
    for d1 in range(-2, 3):
        for d2 in range(-2, 3):
            j1, j2 = (c1 + d1) % n, (c2 + d2) % n
            if occupied[j1, j2]:
                continue
            target = q + angle_difference(q, [centres[j1], centres[j2]])
            candidates.append((float(np.hypot(*(target - q))), j1 * n + j2, target))
    for _, node, target in sorted(candidates, key=lambda c: c[0]):
        if motion_is_free(world, q, target, delta):
            return int(node)
    return None


class _BudgetSpent(Exception):
    """Raised by :class:`_Checks` when the budget of motion checks is spent."""


class _Checks:
    """Motion checks of one world with a shared budget (``steps`` counts motions checked).

    ``spacings`` are the sample spacings of the exact (unwidened) filters run
    before the certified check, coarsest first: a sample in collision proves
    that the motion collides, so the filters only save work and never change
    an answer of :func:`motions_are_free`.
    """

    def __init__(
        self, world: World, delta: float, spacings: tuple[float, ...], budget: int
    ) -> None:
        self.world, self.delta, self.spacings, self.budget = world, delta, spacings, budget
        self.steps = 0

    def free(self, a: FloatArray, b: FloatArray, *, filtered: bool = True) -> BoolArray:
        """Certified freedom of each motion ``a[m] -> b[m]``."""
        self.steps += len(a)
        if self.steps > self.budget:
            raise _BudgetSpent
        out = np.ones(len(a), dtype=bool)
        for spacing in self.spacings if filtered else ():
            out[out] = ~motions_hit(self.world, a[out], b[out], spacing)
        if out.any():
            out[out] = motions_are_free(self.world, a[out], b[out], self.delta)
        return out


def _greedy_shortcut(points: FloatArray, checks: _Checks) -> list[int]:
    """From each kept vertex, extend the jump while the next vertex stays reachable."""
    kept = [0]
    i = 0
    while i < len(points) - 1:
        j = i + 1
        while j + 1 < len(points):
            if not checks.free(points[i : i + 1], points[j + 1 : j + 2], filtered=False)[0]:
                break
            j += 1
        kept.append(j)
        i = j
    return kept


def _chain_dp(
    points: FloatArray, allowed: Callable[[int], BoolArray]
) -> tuple[FloatArray, IntArray]:
    """Shortest chains from vertex 0 over the edges ``i -> j`` with ``allowed(j)[i]``.

    The DAG is in topological (index) order, so this is a plain dynamic
    programme over ``j`` (by hand: SciPy's graph routines would need the
    ``K^2`` edges stored and drop zero-length ones).
    """
    k = len(points)
    g = np.zeros(k)
    pred = np.zeros(k, dtype=int)
    for j in range(1, k):
        cost = np.where(allowed(j), g[:j] + np.hypot(*(points[j] - points[:j]).T), math.inf)
        pred[j] = int(np.argmin(cost))
        g[j] = cost[pred[j]]
    return g, pred


def _optimal_shortcut(
    points: FloatArray, checks: _Checks, known_free: Sequence[int] = ()
) -> list[int]:
    """Shortest chain ``0 = i_0 < i_1 < ... = K - 1`` whose straight motions are free.

    Lazy shortest path (Dellin & Srinivasa 2016, "A unifying formalism for
    shortest path problems with expensive edge evaluations via lazy best-first
    search over paths with edge selectors") on the DAG of vertex pairs
    ``i < j`` weighted by the straight length. Each round takes the shortest
    chains (to every vertex) over the edges not known to be blocked; when the
    chain to the last vertex is known free it is the shortest over all free
    edges (the blocked edges only grow), else the unchecked edges of the whole
    shortest-chain tree are checked in one batch. Edges between consecutive
    vertices are free already. An edge ``i -> j`` with
    ``|p_i - p_0| + |p_j - p_i| + |p_K - p_j|`` above the length ``U`` of the
    best chain known free can lie on no chain shorter than ``U`` and is never
    checked. ``known_free`` is a chain of vertex indices already known free
    (the greedy pass's), whose length starts the bound ``U``.
    """
    k = len(points)
    to_start = np.hypot(*(points - points[0]).T)
    to_goal = np.hypot(*(points[-1] - points).T)
    status = [np.zeros(j, dtype=np.int8) for j in range(k)]  # 1 free, -1 blocked
    for j in range(1, k):
        status[j][j - 1] = 1
    for i, j in itertools.pairwise(known_free):
        status[j][i] = 1
    while True:
        g, pred = _chain_dp(points, lambda j: status[j] >= 0)
        chain = [k - 1]
        while chain[-1] != 0:
            chain.append(int(pred[chain[-1]]))
        if all(status[j][i] == 1 for j, i in itertools.pairwise(chain)):
            return chain[::-1]
        bound = _chain_dp(points, lambda j: status[j] == 1)[0][-1] * (1 + 1e-9)
        todo = [
            (int(pred[j]), j)
            for j in range(1, k)
            if status[j][pred[j]] == 0
            and to_start[pred[j]] + g[j] - g[pred[j]] + to_goal[j] <= bound
        ]
        ii, jj = np.array(todo).reshape(-1, 2).T
        free = checks.free(points[ii], points[jj])
        for i, j, ok in zip(ii, jj, free, strict=True):
            status[j][i] = 1 if ok else -1
        for j in range(1, k):
            lower = to_start[:j] + np.hypot(*(points[j] - points[:j]).T) + to_goal[j]
            status[j][(status[j] == 0) & (lower > bound)] = -1


def _drop_collinear(path: FloatArray) -> FloatArray:
    """``path`` without interior vertices lying on the segment between their neighbours.

    The motion through such a vertex is the straight motion between its
    neighbours, already checked free piece by piece; a tie in the shortcut's
    lengths (a cell centre exactly on the straight line) can keep one.
    """
    keep = [0]
    for k in range(1, len(path) - 1):
        a, b, c = path[keep[-1]], path[k], path[k + 1]
        u, v = b - a, c - b
        cross = abs(u[0] * v[1] - u[1] * v[0])
        if not (cross <= 1e-12 * float(np.hypot(*u) * np.hypot(*v)) and float(u @ v) > 0):
            keep.append(k)
    keep.append(len(path) - 1)
    return path[keep]


def torus_path(
    world: World,
    start: Sequence[float] | None = None,
    goal: Sequence[float] | None = None,
    *,
    resolution: int = 256,
    max_steps: int = 10_000,
    shortcut: str = "optimal",
) -> PlanResult:
    """Shortest collision-free motion of the arm from ``start`` to ``goal`` on the torus.

    Parameters
    ----------
    world : World
        With an arm.
    start, goal : (2,) sequence of float, optional
        Configurations ``(q1, q2)``; default ``arm.start`` and ``arm.goal``.
    resolution : int
        Raster size ``N``, 4 to ``MAX_PATH_RESOLUTION`` (2048).
    max_steps : int
        Budget of straight-motion checks for shortening.
    shortcut : {'optimal', 'greedy'}
        How the grid path is shortened over its own vertices: ``'optimal'``
        the shortest chain of free straight motions (lazy shortest path over
        all vertex pairs); ``'greedy'`` string pulling, each jump extended
        while the next vertex stays reachable (the baseline; never shorter).

    Returns
    -------
    PlanResult
        ``planner='cspace-path'``; ``path`` is ``(K, 2)`` unwrapped
        configurations from ``start`` to ``goal``; ``length`` is the exact
        torus length of that polyline. ``unreachable`` when the wholly free
        cells do not join both ends (``info['reason']`` says why; a finer
        resolution may still find a path through a narrow passage).
    """
    arm = require_arm(world)
    q_start = start if start is not None else arm.start
    q_goal = goal if goal is not None else arm.goal
    for name, q in (("start", q_start), ("goal", q_goal)):
        if q is None:
            raise ParameterError(f"{name}: no configuration given and the arm has no {name}")
        if collides(world, q)[0]:
            raise ParameterError(f"{name} {list(q)}: configuration collides")
    assert q_start is not None and q_goal is not None
    if shortcut not in SHORTCUTS:
        raise ParameterError(f"shortcut: must be one of {', '.join(SHORTCUTS)}, got {shortcut!r}")
    n = check_resolution(resolution)
    if n > MAX_PATH_RESOLUTION:
        # The path graph has 8 edges per free cell: bounded so that it fits in memory.
        raise ParameterError(
            f"resolution: the torus path allows at most {MAX_PATH_RESOLUTION} cells per axis, "
            f"got {resolution!r}"
        )
    max_steps = check_max_steps(max_steps)
    occupied = conservative_occupied(world, n)
    h = TWO_PI / n
    delta = h / 8
    a = np.array(q_start, dtype=float)
    b = np.array(q_goal, dtype=float)
    params = {"resolution": n, "start": list(a), "goal": list(b)}

    def failed(reason: str, steps: int, status: Status = Status.UNREACHABLE) -> PlanResult:
        return PlanResult(
            "cspace-path",
            status,
            np.zeros((0, 2)),
            math.inf,
            params=params,
            steps=steps,
            info={"reason": reason},
        )

    s_node, g_node = _attach(world, occupied, a, delta), _attach(world, occupied, b, delta)
    if s_node is None or g_node is None:
        which = "start" if s_node is None else "goal"
        return failed(f"{which} reaches no free cell at resolution {n}", 0)
    from scipy.sparse.csgraph import dijkstra

    dist, pred = dijkstra(_graph(~occupied, h), indices=s_node, return_predecessors=True)
    if not math.isfinite(dist[g_node]):
        return failed("start and goal are in different components", 0)
    nodes = [g_node]
    while nodes[-1] != s_node:
        nodes.append(int(pred[nodes[-1]]))
    nodes.reverse()
    centres = cell_centers(n)
    wrapped = np.stack([centres[np.array(nodes) // n], centres[np.array(nodes) % n]], axis=1)
    raw = [a]
    for q in [*wrapped, b]:
        raw.append(raw[-1] + angle_difference(raw[-1], q))
    points = np.array(raw)
    points = points[np.r_[True, (np.diff(points, axis=0) != 0).any(axis=1)]]
    checks = _Checks(world, delta, (4 * h, h), max_steps)
    try:
        kept = _greedy_shortcut(points, checks)
    except _BudgetSpent:
        return failed("budget of motion checks spent", checks.steps, Status.MAX_STEPS)
    used = shortcut
    if shortcut == "optimal":
        # The greedy chain is free and bounds the optimum from the start; if
        # the optimal pass spends the rest of the budget, the greedy chain stands.
        try:
            kept = _optimal_shortcut(points, checks, known_free=kept)
        except _BudgetSpent:
            used = "greedy (the optimal pass ran out of budget)"
    steps = min(checks.steps, max_steps)
    path = _drop_collinear(points[kept])
    length = polyline_length(path)
    return PlanResult(
        "cspace-path",
        Status.REACHED,
        path,
        length,
        params=params,
        steps=steps,
        info={
            "grid_length": float(dist[g_node]),
            "cells": len(nodes),
            "grid_points": points,
            "shortcut": used,
        },
    )
