"""Connected components of free space on the torus, and their representatives.

Labelling uses :func:`scipy.ndimage.label` on the flat square and then merges
labels that touch across the two wrapped edges (``q1 = 0 ~ 2 pi`` and
``q2 = 0 ~ 2 pi``): the touching label pairs are the edges of a small graph
whose connected components (:func:`scipy.sparse.csgraph.connected_components`,
a well-kept union-find) are the torus components.

Connectivity is 8 (cells sharing an edge or a corner). This is the choice
that makes the certification in :mod:`motionlab.cspace.certify` sound: two
closed cells that are wholly free and share only a corner are joined through
that (free) corner, and a continuous free path passing from one cell to
another goes through a shared edge or a shared corner. It is also the
neighbourhood of the torus path search (:mod:`motionlab.cspace.path`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["representatives", "torus_clearance", "torus_components"]

BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int32]

_EIGHT = np.ones((3, 3), dtype=bool)


def _edge_pairs(labels: IntArray, axis: int) -> NDArray[np.int64]:
    """Label pairs ``(P, 2)`` of free cells that are 8-neighbours across the wrapped edge."""
    last = np.take(labels, -1, axis=axis)
    first = np.take(labels, 0, axis=axis)
    pairs = [np.stack([last, np.roll(first, s)], axis=1) for s in (-1, 0, 1)]
    both = np.concatenate(pairs)
    return both[(both[:, 0] > 0) & (both[:, 1] > 0)].astype(np.int64)


def torus_components(free: BoolArray) -> tuple[IntArray, int]:
    """Label the 8-connected components of ``free`` with both axes wrapping.

    Parameters
    ----------
    free : (N1, N2) bool array_like
        True for free cells.

    Returns
    -------
    labels : (N1, N2) int32 ndarray
        0 on occupied cells, ``1..count`` on free cells, numbered in the order
        of each component's first cell in row-major order.
    count : int
    """
    from scipy import ndimage
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    grid = np.asarray(free, dtype=bool)
    flat, n_flat = ndimage.label(grid, structure=_EIGHT)
    if n_flat == 0:
        return flat.astype(np.int32), 0
    pairs = np.concatenate([_edge_pairs(flat, 0), _edge_pairs(flat, 1)])
    graph = coo_matrix(
        (np.ones(len(pairs)), (pairs[:, 0] - 1, pairs[:, 1] - 1)), shape=(n_flat, n_flat)
    )
    count, merged = connected_components(graph, directed=False)
    # Renumber so that labels follow first appearance (deterministic,
    # row-major): ndimage.label numbers the flat pieces in that order, so a
    # torus component first appears with its lowest flat label.
    first_flat = np.unique(merged, return_index=True)[1]
    renumber = np.zeros(count, dtype=np.int32)
    renumber[merged[np.sort(first_flat)]] = np.arange(1, count + 1, dtype=np.int32)
    lookup = np.concatenate([[0], renumber[merged]]).astype(np.int32)
    return lookup[flat], int(count)


def torus_clearance(free: BoolArray) -> NDArray[np.float64]:
    """Distance (in cells) from each free cell centre to the nearest occupied cell centre.

    Computed with :func:`scipy.ndimage.distance_transform_edt` on the raster
    padded on every side by ``m`` wrapped cells. That is exact for every cell
    whose torus clearance is at most ``m`` (its nearest image lies in the
    padded square), so ``m`` is taken from the exact largest clearance
    (:func:`representatives` with all free cells as one set), capped at
    ``N / 2 + 1`` where the padded square holds every image within reach.
    ``inf`` when nothing is occupied.
    """
    from scipy import ndimage

    grid = np.asarray(free, dtype=bool)
    if grid.all():
        return np.full(grid.shape, np.inf)
    if not grid.any():
        return np.zeros(grid.shape)
    widest = float(representatives(grid, grid.astype(np.int32), 1)[1][0])
    p1, p2 = (min(n // 2 + 1, math.ceil(widest) + 1) for n in grid.shape)
    tiled = np.pad(grid, ((p1, p1), (p2, p2)), mode="wrap")
    n1, n2 = grid.shape
    return np.asarray(
        ndimage.distance_transform_edt(tiled)[p1 : p1 + n1, p2 : p2 + n2], dtype=float
    )


def _boundary_cells(free: BoolArray) -> NDArray[np.float64]:
    """``(B, 2)`` indices of occupied cells with a free 4-neighbour on the torus.

    The nearest occupied cell to a free cell is always one of these: an
    occupied cell whose neighbour towards the free cell is occupied too has
    that neighbour strictly closer.
    """
    near_free = np.zeros_like(free)
    for axis in (0, 1):
        for shift in (-1, 1):
            near_free |= np.roll(free, shift, axis=axis)
    return np.argwhere(~free & near_free).astype(float)


def _block_upper_bound(tree: Any, shape: tuple[int, int], block: int) -> NDArray[np.float32]:
    """``(N1, N2)``: an upper bound of each cell's clearance, constant on ``block`` squares.

    The clearance is 1-Lipschitz, so at every cell of a block it is at most
    the exact clearance of the block's centre plus the centre's distance to
    the block's farthest cell. Stored as float32 (half the memory at
    ``N = 8192``), rounded up by a relative ``1e-6``, far above float32's
    rounding, so that it stays an upper bound.
    """
    axes = []
    for n in shape:
        lo = np.arange(0, n, block)
        hi = np.minimum(lo + block, n) - 1
        axes.append(((lo + hi) / 2.0, (hi - lo) / 2.0, hi - lo + 1))
    (c1, e1, k1), (c2, e2, k2) = axes
    centres = np.stack(np.meshgrid(c1, c2, indexing="ij"), axis=-1).reshape(-1, 2)
    dist = tree.query(centres)[0].reshape(len(c1), len(c2))
    bound = ((dist + np.hypot(e1[:, None], e2[None, :])) * (1 + 1e-6) + 1e-6).astype(np.float32)
    return np.asarray(np.repeat(np.repeat(bound, k1, axis=0), k2, axis=1))


def representatives(
    free: BoolArray, labels: IntArray, count: int
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Per component, the cell of greatest torus clearance, and that clearance.

    The clearance of a free cell is the distance (in cells, on the torus)
    from its centre to the nearest occupied cell centre, the quantity that
    :func:`torus_clearance` gives for every cell. Only each component's
    maximum is needed, so it is found exactly without the whole field:
    :class:`scipy.spatial.cKDTree` with ``boxsize`` (periodic, i.e. torus,
    distances) over the occupied cells that border free ones gives exact
    clearances at any cells; a coarse pass at block centres bounds every
    cell from above (branch and bound), and only the cells whose bound
    reaches the best exact value already found in their component are
    evaluated exactly. Ties go to the first cell in row-major order.

    Parameters
    ----------
    free : (N1, N2) bool ndarray
    labels : (N1, N2) int ndarray
        From :func:`torus_components` (0 on occupied cells).
    count : int
        Number of components.

    Returns
    -------
    cells : (count, 2) int64 ndarray
        ``(i1, i2)`` of each component's representative, by component id.
    clearance : (count,) float ndarray
        Its clearance in cells; ``inf`` when nothing is occupied.
    """
    from scipy.spatial import cKDTree

    grid = np.asarray(free, dtype=bool)
    lab = np.asarray(labels)
    if count == 0:
        return np.zeros((0, 2), dtype=np.int64), np.zeros(0)
    if grid.all():
        # No obstacle: every cell is equally clear; keep each label's first cell.
        values, first = np.unique(lab.ravel(), return_index=True)
        cells = np.stack(np.unravel_index(first[values > 0], lab.shape), axis=1)
        return cells.astype(np.int64), np.full(count, np.inf)
    shape = (int(grid.shape[0]), int(grid.shape[1]))
    tree = cKDTree(_boundary_cells(grid), boxsize=shape)
    block = max(1, min(shape) // 256)
    upper = _block_upper_bound(tree, shape, block)
    # A lower bound per component: the exact clearance of a cell of largest
    # bound (np.maximum.at, linear time; ndimage's *_position sort the raster).
    best = np.full(count + 1, -np.inf, dtype=np.float32)
    np.maximum.at(best, lab.ravel(), upper.ravel())
    best[0] = np.inf
    tops = np.argwhere(upper == best[lab])
    top_labels = lab[tops[:, 0], tops[:, 1]]
    probes = tops[np.unique(top_labels, return_index=True)[1]].astype(float)
    lower = np.concatenate([[np.inf], tree.query(probes)[0]]).astype(np.float32)
    # Rounded down, so that a cell tying the best exact value is never pruned.
    lower = np.nextafter(lower, np.float32(-np.inf))
    candidates = np.argwhere((lab > 0) & (upper >= lower[lab]))
    exact = tree.query(candidates.astype(float))[0]
    owner = lab[candidates[:, 0], candidates[:, 1]]
    # argwhere is row-major, so a stable sort on (-clearance) within owner keeps ties in order.
    order = np.lexsort((-exact, owner))
    first = order[np.flatnonzero(np.diff(np.concatenate([[0], owner[order]])) != 0)]
    return candidates[first].astype(np.int64), exact[first]
