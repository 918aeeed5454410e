"""Connected components of free space on the torus, and their representatives.

Labelling works on the free runs of each row (a C-space raster has a few
per row): runs holding 8-neighbouring cells, across rows and across the two
wrapped edges (``q1 = 0 ~ 2 pi`` and ``q2 = 0 ~ 2 pi``), are the edges of a
small graph whose connected components
(:func:`scipy.sparse.csgraph.connected_components`, a well-kept union-find)
are the torus components.

Connectivity is 8 (cells sharing an edge or a corner). This is the choice
that makes the certification in :mod:`motionlab.cspace.certify` sound: two
closed cells that are wholly free and share only a corner are joined through
that (free) corner, and a continuous free path passing from one cell to
another goes through a shared edge or a shared corner. It is also the
neighbourhood of the torus path search (:mod:`motionlab.cspace.path`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "RowRuns",
    "deepest_cells",
    "label_runs",
    "labelled_components",
    "representatives",
    "torus_clearance",
    "torus_components",
]

BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int32]

_EIGHT = np.ones((3, 3), dtype=bool)


@dataclass(frozen=True, slots=True)
class RowRuns:
    """The free runs of each row of a raster (along axis 1), in row-major order.

    Run ``k`` is row ``rows[k]``, columns ``starts[k] .. ends[k] - 1``;
    runs of one row are disjoint and do not touch (the cell before a run
    and the cell after it are occupied, except across the wrapped edge).
    """

    rows: NDArray[np.int64]
    starts: NDArray[np.int64]
    ends: NDArray[np.int64]

    @classmethod
    def of(cls, grid: BoolArray) -> RowRuns:
        """The runs of the True cells of ``grid`` (N1, N2)."""
        n1, n2 = grid.shape
        edges = np.zeros((n1, n2 + 2), dtype=bool)
        edges[:, 1:-1] = grid
        flat = np.flatnonzero(edges[:, 1:] != edges[:, :-1])
        # Transitions alternate start, end within a row: pairs in flat order.
        rows, cols = np.divmod(flat, n2 + 1)
        return cls(rows[0::2], cols[0::2], cols[1::2])


def _ranges(lo: NDArray[np.int64], size: NDArray[np.int64]) -> NDArray[np.int64]:
    """``lo[k], lo[k] + 1, .., lo[k] + size[k] - 1`` for every ``k``, laid end to end."""
    within = np.arange(int(size.sum())) - np.repeat(np.cumsum(size) - size, size)
    return np.asarray(np.repeat(lo, size) + within, dtype=np.int64)


def _run_pairs(
    rows: NDArray[np.int64], starts: NDArray[np.int64], ends: NDArray[np.int64], n1: int, n2: int
) -> NDArray[np.int64]:
    """Index pairs ``(P, 2)`` of runs that hold 8-neighbouring cells on the torus.

    Runs of rows ``i`` and ``i + 1`` (row ``n1 - 1`` beside row 0) touch when
    their column ranges overlap or meet at a corner; a run reaching the last
    column touches those starting at column 0 in its own row and in the two
    rows beside it (axis 1 wraps).
    """
    # Per row, runs [first[i], first[i] + count[i]) sorted by start.
    count = np.bincount(rows, minlength=n1)
    first = np.concatenate([[0], np.cumsum(count)[:-1]])
    below = (rows + 1) % n1 if n1 > 1 else rows
    # Runs of the next row overlapping [start - 1, end] (exclusive end + 1).
    # Keys order the runs by (row, column), so searchsorted finds the range.
    width = n2 + 2
    start_key = rows * width + starts
    end_key = rows * width + ends
    lo = np.searchsorted(end_key, below * width + starts, side="left")
    hi = np.searchsorted(start_key, below * width + ends, side="right")
    lo = np.clip(lo, first[below], first[below] + count[below])
    hi = np.clip(hi, first[below], first[below] + count[below])
    size = np.maximum(hi - lo, 0)
    left = np.repeat(np.arange(len(rows)), size)
    pairs = [np.stack([left, _ranges(lo, size)], axis=1)]
    # Wrap along axis 1: a run ending at the last column and one starting at column 0.
    last = np.flatnonzero(ends == n2)
    zero = np.full(n1, -1, dtype=np.int64)
    at_zero = np.flatnonzero(starts == 0)
    zero[rows[at_zero]] = at_zero
    for shift in (-1, 0, 1):
        other = zero[(rows[last] + shift) % n1]
        ok = other >= 0
        pairs.append(np.stack([last[ok], other[ok]], axis=1))
    return np.concatenate(pairs)


def torus_components(free: BoolArray) -> tuple[IntArray, int]:
    """Label the 8-connected components of ``free`` with both axes wrapping.

    The free cells of each row are taken as runs (a C-space raster has few
    per row: its columns are unions of intervals); runs that hold
    8-neighbouring cells, across rows and across both wrapped edges, are the
    edges of a graph whose connected components
    (:func:`scipy.sparse.csgraph.connected_components`) are the torus
    components; the labels are written back run by run.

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
    labels, count, _ = labelled_components(free)
    return labels, count


def labelled_components(free: BoolArray) -> tuple[IntArray, int, NDArray[np.int64]]:
    """:func:`torus_components` and the number of cells of each label, counted per run.

    Returns
    -------
    labels : (N1, N2) int32 ndarray
    count : int
    sizes : (count + 1,) int64 ndarray
        ``sizes[k]`` cells carry label ``k`` (``sizes[0]``: the occupied ones).
    """
    grid = np.asarray(free, dtype=bool)
    labels, count, sizes, _ = label_runs(RowRuns.of(grid), grid.shape)
    return labels, count, sizes


def label_runs(
    runs: RowRuns, shape: tuple[int, int]
) -> tuple[IntArray, int, NDArray[np.int64], IntArray]:
    """:func:`labelled_components` of the raster whose free cells are ``runs``.

    For a caller that has the runs already (the C-space raster is written
    from them), so that the raster is not scanned for them again.

    Returns
    -------
    labels : (N1, N2) int32 ndarray
    count : int
    sizes : (count + 1,) int64 ndarray
    run_labels : (R,) int32 ndarray
        The label of each run.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n1, n2 = shape
    rows, starts, ends = runs.rows, runs.starts, runs.ends
    if len(rows) == 0:
        empty = np.zeros(0, dtype=np.int32)
        return np.zeros(shape, dtype=np.int32), 0, np.array([n1 * n2], dtype=np.int64), empty
    pairs = _run_pairs(rows, starts, ends, n1, n2)
    graph = coo_matrix(
        (np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(rows), len(rows))
    )
    count, merged = connected_components(graph, directed=False)
    # Renumber by first appearance: runs are in row-major order of their first cell.
    first_run = np.unique(merged, return_index=True)[1]
    renumber = np.zeros(count, dtype=np.int32)
    renumber[merged[np.sort(first_run)]] = np.arange(1, count + 1, dtype=np.int32)
    run_labels = renumber[merged]
    # The flat (row-major) raster alternates gaps (0) and runs (their label).
    bounds = np.empty(2 * len(rows) + 2, dtype=np.int64)
    bounds[0], bounds[-1] = 0, n1 * n2
    bounds[1:-1:2] = rows * n2 + starts
    bounds[2:-1:2] = rows * n2 + ends
    values = np.zeros(2 * len(rows) + 1, dtype=np.int32)
    values[1::2] = run_labels
    labels = np.repeat(values, np.diff(bounds)).reshape(n1, n2)
    sizes = np.zeros(count + 1, dtype=np.int64)
    np.add.at(sizes, run_labels, ends - starts)
    sizes[0] = n1 * n2 - sizes[1:].sum()
    return labels, int(count), sizes, run_labels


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


def _occupied_beside(runs: RowRuns, n1: int, n2: int, shift: int) -> NDArray[np.int64]:
    """Flat indices of the occupied cells of row ``r + shift`` (rows wrap) beside runs of row ``r``.

    The runs of row ``r + shift`` that overlap a run ``[b0, b1)`` are a range
    of run indices (runs are sorted and disjoint); the cells of ``[b0, b1)``
    between them, and before the first and after the last, are occupied.
    """
    rows, starts, ends = runs.rows, runs.starts, runs.ends
    target = (rows + shift) % n1
    width = n2 + 2
    lo = np.searchsorted(rows * width + ends, target * width + starts, side="right")
    hi = np.searchsorted(rows * width + starts, target * width + ends, side="left")
    overlaps = hi - lo
    # Per run, overlaps + 1 gaps: [b0, s_lo), [e_lo, s_lo+1), ..., [e_hi-1, b1).
    first_gap = np.cumsum(overlaps + 1) - (overlaps + 1)
    gap_lo = np.repeat(starts, overlaps + 1)
    gap_hi = np.repeat(ends, overlaps + 1)
    other = _ranges(lo, overlaps)
    slot = _ranges(first_gap, overlaps)
    gap_hi[slot] = starts[other]
    gap_lo[slot + 1] = ends[other]
    length = np.maximum(gap_hi - gap_lo, 0)
    return _ranges(np.repeat(target * n2, overlaps + 1) + gap_lo, length)


def _boundary_cells(runs: RowRuns, n1: int, n2: int) -> NDArray[np.float64]:
    """``(B, 2)`` indices of occupied cells with a free 4-neighbour on the torus, row-major.

    The nearest occupied cell to a free cell is always one of these: an
    occupied cell whose neighbour towards the free cell is occupied too has
    that neighbour strictly closer. All come from the free runs, without a
    scan of the raster: along a row, the cells just before and just after
    each run (unless, across the wrapped edge, another run of the row is
    there); across rows, the occupied cells above and below each run.
    """
    rows, starts, ends = runs.rows, runs.starts, runs.ends
    to_edge = np.zeros(n1, dtype=bool)
    to_edge[rows[ends == n2]] = True
    from_zero = np.zeros(n1, dtype=bool)
    from_zero[rows[starts == 0]] = True
    before = (starts > 0) | ~to_edge[rows]
    after = (ends < n2) | ~from_zero[rows]
    cells = np.sort(
        np.concatenate(
            [
                rows[before] * n2 + (starts[before] - 1) % n2,
                rows[after] * n2 + ends[after] % n2,
                _occupied_beside(runs, n1, n2, 1),
                _occupied_beside(runs, n1, n2, -1),
            ]
        )
    )
    # Each once (a cell beside a run and above another is found twice).
    first = np.ones(len(cells), dtype=bool)
    first[1:] = cells[1:] != cells[:-1]
    cells = cells[first]
    return np.stack(np.divmod(cells, n2), axis=1).astype(float)


def _blocks(n: int, block: int) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Starts and sizes of ``n // block`` blocks along an axis (the last one takes the rest)."""
    count = max(1, n // block)
    starts = np.arange(count, dtype=np.int64) * block
    sizes = np.diff(np.append(starts, n))
    return starts, sizes


def _block_reduce(values: NDArray[Any], block: int, ufunc: Any) -> NDArray[Any]:
    """``ufunc`` over the blocks of :func:`_blocks` on both axes (reshapes, no per-block loop)."""
    n1, n2 = values.shape
    m1, m2 = max(1, n1 // block), max(1, n2 // block)
    rows = ufunc.reduce(values[: m1 * block].reshape(m1, block, n2), axis=1)
    if n1 > m1 * block:
        rows[-1] = ufunc(rows[-1], ufunc.reduce(values[m1 * block :], axis=0))
    out = ufunc.reduce(rows[:, : m2 * block].reshape(m1, m2, block), axis=2)
    if n2 > m2 * block:
        out[:, -1] = ufunc(out[:, -1], ufunc.reduce(rows[:, m2 * block :], axis=1))
    return np.asarray(out)


def _block_upper_bound(
    occupied: BoolArray, block: int, axes: tuple[tuple[NDArray[np.int64], NDArray[np.int64]], ...]
) -> NDArray[np.float32]:
    """``(M1, M2)``: an upper bound of the clearance of every cell of each block.

    The small raster of blocks that hold an occupied cell gets an exact
    distance transform with, for each block ``X``, a nearest such block
    ``Y``. For a cell ``c`` of ``X`` and an occupied cell ``s`` of ``Y``,
    ``|c - s| <= |c - p_X| + |p_X - p_Y| + |p_Y - s|`` with ``p`` the block
    centres, each cell at most a half-diagonal ``e`` from its block's centre:
    the clearance is at most ``|p_X - p_Y| + 2 e`` (torus distance between the
    real centres). That holds for *any* occupied block ``Y``, so the raster
    is wrap-padded by an eighth of its size only (a quarter of the work of
    padding by half, which reaches every image): ``Y`` is the torus-nearest
    block wherever one lies within the padding, and a farther occupied block
    elsewhere, a looser bound that is still sound. Stored as float32,
    rounded up.
    """
    from scipy import ndimage

    (s1, k1), (s2, k2) = axes
    m1, m2 = len(s1), len(s2)
    n1, n2 = int(s1[-1] + k1[-1]), int(s2[-1] + k2[-1])
    coarse = _block_reduce(occupied, block, np.logical_or)
    p1, p2 = m1 // 8 + 1, m2 // 8 + 1
    padded = np.pad(coarse, ((p1, p1), (p2, p2)), mode="wrap")
    near = ndimage.distance_transform_edt(~padded, return_distances=False, return_indices=True)
    y1 = (near[0][p1 : p1 + m1, p2 : p2 + m2] - p1) % m1
    y2 = (near[1][p1 : p1 + m1, p2 : p2 + m2] - p2) % m2
    centre1, centre2 = s1 + (k1 - 1) / 2.0, s2 + (k2 - 1) / 2.0
    d1 = np.abs(centre1[:, None] - centre1[y1])
    d2 = np.abs(centre2[None, :] - centre2[y2])
    apart = np.hypot(np.minimum(d1, n1 - d1), np.minimum(d2, n2 - d2))
    half = math.hypot((int(k1.max()) - 1) / 2.0, (int(k2.max()) - 1) / 2.0)
    bound = (apart + 2.0 * half) * (1 + 1e-6) + 1e-6
    return np.asarray(bound, dtype=np.float32)


def _refine(
    tree: Any,
    cells: NDArray[np.int64],
    owner: IntArray,
    lower: NDArray[np.float32],
    group: int = 4,
) -> NDArray[np.bool_]:
    """Which ``cells`` (row-major, free, of components ``owner``) may still hold their maximum.

    Cells are grouped in ``group x group`` squares; the first cell of each
    square gets its exact clearance ``v``, a lower bound of its component's
    maximum, and bounds each cell ``c`` of its square by ``v + |c - probe|``
    (the clearance is 1-Lipschitz). Cells whose bound is below their
    component's best lower bound cannot be its maximum.
    """
    if len(cells) == 0:
        return np.zeros(0, dtype=bool)
    key = (cells[:, 0] // group) * (int(cells[:, 1].max()) // group + 1) + cells[:, 1] // group
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    probes = cells[first]
    value = tree.query(probes.astype(float))[0]
    best = lower.astype(float)
    np.maximum.at(best, owner[first], value)
    offset = np.hypot(*(cells - probes[inverse]).T.astype(float))
    bound = (value[inverse] + offset) * (1 + 1e-12) + 1e-12
    return np.asarray(bound >= best[owner])


def _candidate_cells(
    runs: RowRuns,
    run_lower: NDArray[np.float32],
    upper: NDArray[np.float32],
    block: int,
    axes: tuple[tuple[NDArray[np.int64], NDArray[np.int64]], ...],
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """The free cells whose block's bound reaches their component's lower bound.

    Each run is cut at the block columns it crosses; a piece is kept when
    its block's bound ``upper`` is at least the run's ``run_lower``. Runs of
    block rows whose largest bound is below theirs are dropped before they
    are cut.

    Returns
    -------
    cells : (C, 2) int64 ndarray
        Row-major.
    run : (C,) int64 ndarray
        The run each cell belongs to.
    """
    (s1, _), (s2, k2) = axes
    m1, m2 = len(s1), len(s2)
    block_row = np.minimum(runs.rows // block, m1 - 1)
    live = np.flatnonzero(upper.max(axis=1)[block_row] >= run_lower)
    lo = np.minimum(runs.starts[live] // block, m2 - 1)
    size = np.minimum((runs.ends[live] - 1) // block, m2 - 1) - lo + 1
    run = np.repeat(live, size)
    column = _ranges(lo, size)
    kept = upper[block_row[run], column] >= run_lower[run]
    run, column = run[kept], column[kept]
    first = np.maximum(runs.starts[run], s2[column])
    length = np.minimum(runs.ends[run], s2[column] + k2[column]) - first
    n2 = int(s2[-1] + k2[-1])
    cells = _ranges(runs.rows[run] * n2 + first, length)
    return np.stack(np.divmod(cells, n2), axis=1), np.repeat(run, length)


def representatives(
    free: BoolArray, labels: IntArray, count: int
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Per component, the cell of greatest torus clearance, and that clearance.

    The clearance of a free cell is the distance (in cells, on the torus)
    from its centre to the nearest occupied cell centre, the quantity that
    :func:`torus_clearance` gives for every cell. Ties go to the first cell
    in row-major order. :func:`deepest_cells` finds them; this finds the
    free runs of ``free`` for it.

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
    grid = np.asarray(free, dtype=bool)
    lab = np.asarray(labels)
    runs = RowRuns.of(grid)
    return deepest_cells(~grid, lab, count, runs, lab[runs.rows, runs.starts])


def deepest_cells(
    occupied: BoolArray, labels: IntArray, count: int, runs: RowRuns, run_labels: IntArray
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """:func:`representatives` of ``~occupied``, given its free runs and each run's label.

    Only each component's maximum is needed, so it is found exactly without
    the whole clearance field: :class:`scipy.spatial.cKDTree` with
    ``boxsize`` (periodic, i.e. torus, distances) over the occupied cells
    that border free ones gives exact clearances at any cells; a coarse pass
    at block centres bounds every cell from above (branch and bound), and
    only the cells whose bound reaches the best exact value already found in
    their component are evaluated exactly. The bordering cells and each
    block's components come from the runs, not from scans of the raster.

    Parameters
    ----------
    occupied : (N1, N2) bool ndarray
    labels : (N1, N2) int ndarray
        0 on occupied cells, ``1..count`` on free ones.
    count : int
    runs : RowRuns
        The free runs (those of ``~occupied``).
    run_labels : (R,) int ndarray
        The label of each run.

    Returns
    -------
    cells : (count, 2) int64 ndarray
    clearance : (count,) float ndarray
    """
    from scipy.spatial import cKDTree

    lab = labels
    if count == 0:
        return np.zeros((0, 2), dtype=np.int64), np.zeros(0)
    shape = (int(occupied.shape[0]), int(occupied.shape[1]))
    if len(runs.rows) == shape[0] and bool((runs.ends - runs.starts == shape[1]).all()):
        # No obstacle: every cell is equally clear; keep each label's first cell.
        values, first = np.unique(lab.ravel(), return_index=True)
        cells = np.stack(np.unravel_index(first[values > 0], lab.shape), axis=1)
        return cells.astype(np.int64), np.full(count, np.inf)
    # Built unbalanced (median-free splits): quicker to build, as quick to query here.
    tree = cKDTree(
        _boundary_cells(runs, *shape), boxsize=shape, balanced_tree=False, compact_nodes=False
    )
    block = max(1, min(shape) // 128)
    axes = tuple(_blocks(n, block) for n in shape)
    (s1, k1), (s2, k2) = axes
    upper = _block_upper_bound(occupied, block, axes)
    # A lower bound per component: the exact clearance of one of its cells,
    # the block centre of largest bound among the centres it owns
    # (np.maximum.at over the block centres only; ndimage's *_position sort).
    c1, c2 = s1 + (k1 - 1) // 2, s2 + (k2 - 1) // 2
    centre_labels = lab[np.ix_(c1, c2)]
    best = np.full(count + 1, -np.inf, dtype=np.float32)
    np.maximum.at(best, centre_labels.ravel(), upper.ravel())
    best[0] = np.inf
    tops = np.argwhere(upper == best[centre_labels])
    top_labels = centre_labels[tops[:, 0], tops[:, 1]]
    owners, first_top = np.unique(top_labels, return_index=True)
    probes = np.stack([c1[tops[first_top, 0]], c2[tops[first_top, 1]]], axis=1)
    # A component owning no block centre keeps -inf: all its cells are candidates.
    lower = np.full(count + 1, -np.inf, dtype=np.float32)
    lower[0] = np.inf
    lower[owners] = tree.query(probes.astype(float))[0]
    # Rounded down, so that a cell tying the best exact value is never pruned.
    lower = np.nextafter(lower, np.float32(-np.inf))
    cells, run = _candidate_cells(runs, lower[run_labels], upper, block, axes)
    owner = run_labels[run]
    kept = _refine(tree, cells, owner, lower)
    candidates, owner = cells[kept], owner[kept]
    exact = tree.query(candidates.astype(float))[0]
    # The candidates are row-major, so sorting on (-clearance) within owner keeps ties in order.
    order = np.lexsort((-exact, owner))
    first = order[np.flatnonzero(np.diff(np.concatenate([[0], owner[order]])) != 0)]
    return candidates[first].astype(np.int64), exact[first]
