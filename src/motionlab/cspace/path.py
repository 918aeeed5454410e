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

A straight motion is certified free, not merely sampled: it is checked at
samples at most ``delta`` apart in each joint with the links widened by the
swept-volume margins of :mod:`motionlab.cspace.certify` for a box of side
``delta`` (``l1 delta / 2`` and ``l1 delta / 2 + l2 delta``), so every
configuration between two samples is free too. The returned path is in
unwrapped angles (consecutive configurations differ by their shortest torus
difference), so it can be drawn and replayed as one continuous motion.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.cspace.arm import require_arm
from motionlab.cspace.certify import conservative_occupied
from motionlab.cspace.intervals import collides, collides_many
from motionlab.cspace.raster import cell_centers, check_resolution
from motionlab.cspace.torus import TWO_PI, angle_difference
from motionlab.errors import ParameterError
from motionlab.planners.result import PlanResult, Status
from motionlab.worlds import World

__all__ = ["motion_is_free", "torus_path"]

FloatArray = NDArray[np.float64]

_STEPS = np.array([(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)])


def motion_is_free(world: World, a: ArrayLike, b: ArrayLike, delta: float) -> bool:
    """Whether the straight motion from ``a`` to ``b`` (unwrapped) is collision-free.

    Parameters
    ----------
    world : World
        With an arm.
    a, b : (2,) sequence of float
        Configurations; the motion is ``a + t (b - a)``, ``t`` in ``[0, 1]``.
    delta : float
        Largest joint step between checked samples (radians).
    """
    arm = require_arm(world)
    pa, pb = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    count = max(1, math.ceil(float(np.abs(pb - pa).max()) / delta))
    t = (np.arange(count) + 0.5) / count
    samples = pa + t[:, None] * (pb - pa)
    step = np.abs(pb - pa) / count
    l1, l2 = arm.links
    margins = (arm.width + l1 * step[0] / 2, arm.width + l1 * step[0] / 2 + l2 * step.sum())
    return not bool(collides_many(world, samples, widths=margins).any())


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
    c1, c2 = (int(np.floor(v / h)) % n for v in np.mod(q, TWO_PI))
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


def torus_path(
    world: World,
    start: Sequence[float] | None = None,
    goal: Sequence[float] | None = None,
    *,
    resolution: int = 256,
    max_steps: int = 10_000,
) -> PlanResult:
    """Shortest collision-free motion of the arm from ``start`` to ``goal`` on the torus.

    Parameters
    ----------
    world : World
        With an arm.
    start, goal : (2,) sequence of float, optional
        Configurations ``(q1, q2)``; default ``arm.start`` and ``arm.goal``.
    resolution : int
        Raster size ``N``.
    max_steps : int
        Budget of straight-motion checks for attaching and shortening.

    Returns
    -------
    PlanResult
        ``planner='cspace-path'``; ``path`` is ``(K, 2)`` unwrapped
        configurations from ``start`` to ``goal``; ``length`` is the exact
        torus length of that polyline. ``unreachable`` when the wholly free
        cells do not join both ends (``info['reason']`` says why; a finer
        resolution may still find a path through a narrow passage).
    """
    t0 = time.perf_counter()
    arm = require_arm(world)
    q_start = start if start is not None else arm.start
    q_goal = goal if goal is not None else arm.goal
    for name, q in (("start", q_start), ("goal", q_goal)):
        if q is None:
            raise ParameterError(f"{name}: no configuration given and the arm has no {name}")
        if collides(world, q)[0]:
            raise ParameterError(f"{name} {list(q)}: configuration collides")
    assert q_start is not None and q_goal is not None
    n = check_resolution(resolution)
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
            elapsed_s=time.perf_counter() - t0,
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
    # String pulling: greedy farthest free jump (each check is one vectorised call).
    kept = [0]
    steps = 0
    i = 0
    while i < len(points) - 1:
        j = i + 1
        while j + 1 < len(points):
            steps += 1
            if steps > max_steps:
                return failed("budget of motion checks spent", steps, Status.MAX_STEPS)
            if not motion_is_free(world, points[i], points[j + 1], delta):
                break
            j += 1
        kept.append(j)
        i = j
    path = points[kept]
    length = float(np.hypot(*np.diff(path, axis=0).T).sum())
    return PlanResult(
        "cspace-path",
        Status.REACHED,
        path,
        length,
        params=params,
        elapsed_s=time.perf_counter() - t0,
        steps=steps,
        info={"grid_length": float(dist[g_node]), "cells": len(nodes)},
    )
