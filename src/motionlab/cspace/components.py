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
    # Renumber so that labels follow first appearance (deterministic, row-major).
    torus = np.concatenate([[0], merged + 1])[flat]
    values, first = np.unique(torus.ravel(), return_index=True)
    keep = values > 0
    order = values[keep][np.argsort(first[keep])]
    renumber = np.zeros(count + 1, dtype=np.int32)
    renumber[order] = np.arange(1, len(order) + 1, dtype=np.int32)
    return renumber[torus].astype(np.int32), int(count)


def torus_clearance(free: BoolArray) -> NDArray[np.float64]:
    """Distance (in cells) from each free cell centre to the nearest occupied cell centre.

    Computed with :func:`scipy.ndimage.distance_transform_edt` on the raster
    padded by wrapped copies of itself. A pad of ``m`` cells is exact for
    every cell whose clearance is at most ``m``; the pad grows until that
    holds for all cells, or else is redone at ``N / 2`` per side, where the
    padded square contains every torus image within reach (the nearest image
    of any cell is at most ``N / 2`` away along each axis). ``inf`` when
    nothing is occupied.
    """
    from scipy import ndimage

    grid = np.asarray(free, dtype=bool)
    if grid.all():
        return np.full(grid.shape, np.inf)
    n1, n2 = grid.shape
    full = (n1 // 2 + 1, n2 // 2 + 1)
    for pad in ((min(full[0], max(4, n1 // 8)), min(full[1], max(4, n2 // 8))), full):
        p1, p2 = pad
        tiled = np.pad(grid, ((p1, p1), (p2, p2)), mode="wrap")
        dist = ndimage.distance_transform_edt(tiled)[p1 : p1 + n1, p2 : p2 + n2]
        if dist.max() <= min(p1, p2):
            break
    return np.asarray(dist, dtype=float)


def representatives(
    labels: IntArray, count: int, clearance: NDArray[np.float64]
) -> NDArray[np.int64]:
    """Per component, the cell ``(i1, i2)`` of greatest clearance; ``(count, 2)``.

    Ties go to the first such cell in row-major order.
    """
    from scipy import ndimage

    if count == 0:
        return np.zeros((0, 2), dtype=np.int64)
    finite = np.where(np.isfinite(clearance), clearance, np.finfo(float).max)
    positions = ndimage.maximum_position(finite, labels, index=np.arange(1, count + 1))
    return np.asarray(positions, dtype=np.int64).reshape(count, 2)
