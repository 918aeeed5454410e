"""The grid search a user would otherwise reach for: Dijkstra on a k-connected lattice.

Shared by ``benchmarks/shortest.py`` (the baseline, collision-checked with
motionlab's exact kernels) and ``tests/planners/test_shortest.py`` (an
independent upper bound, collision-checked by shapely against inflated
obstacles): both build the same lattice here and filter its edges their own way.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from motionlab.worlds import World

__all__ = ["OFFSETS_8", "OFFSETS_16", "grid_graph", "grid_length"]

OFFSETS_8 = ((1, 0), (0, 1), (1, 1), (1, -1))
OFFSETS_16 = (*OFFSETS_8, (2, 1), (1, 2), (2, -1), (1, -2))


def grid_graph(
    world: World, h: float, offsets: tuple[tuple[int, int], ...] = OFFSETS_16
) -> tuple[NDArray[np.float64], NDArray[np.intp], NDArray[np.intp]]:
    """Lattice nodes over ``world.bounds()`` and every candidate edge, not yet checked.

    Parameters
    ----------
    world : World
        Needs a start and a goal.
    h : float
        Lattice spacing.
    offsets : tuple of (int, int)
        Half of the neighbourhood (each edge once): 8-connected uses
        :data:`OFFSETS_8`, 16-connected :data:`OFFSETS_16`.

    Returns
    -------
    nodes : (M + 2, 2) ndarray
        The lattice points, then the start (index ``M``) and the goal (``M + 1``).
    src, dst : (E,) ndarray of int
        Candidate edges; start and goal join every lattice point within ``2.5 h``.
    """
    x0, y0, x1, y1 = world.bounds()
    xs = np.arange(x0, x1 + h / 2, h)
    ys = np.arange(y0, y1 + h / 2, h)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    start, goal = world.require_start_goal()
    nodes = np.vstack([np.c_[gx.ravel(), gy.ravel()], [start, goal]])
    nx, ny = len(xs), len(ys)
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    src, dst = [], []
    for di, dj in offsets:
        ok = (ii + di < nx) & (jj + dj >= 0) & (jj + dj < ny)
        src.append((ii * ny + jj)[ok])
        dst.append(((ii + di) * ny + (jj + dj))[ok])
    n_grid = nx * ny
    for special in (n_grid, n_grid + 1):
        near = np.flatnonzero(np.linalg.norm(nodes[:n_grid] - nodes[special], axis=1) < 2.5 * h)
        src.append(np.full(len(near), special))
        dst.append(near)
    return nodes, np.concatenate(src), np.concatenate(dst)


def grid_length(nodes: NDArray[np.float64], src: NDArray[np.intp], dst: NDArray[np.intp]) -> float:
    """Shortest start-to-goal length over the undirected edges ``src``-``dst`` (inf if none)."""
    w = np.linalg.norm(nodes[src] - nodes[dst], axis=1)
    n = len(nodes)
    graph = coo_matrix((w, (src, dst)), shape=(n, n)).tocsr()
    return float(dijkstra(graph, directed=False, indices=n - 2)[n - 1])
