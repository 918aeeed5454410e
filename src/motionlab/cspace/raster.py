"""Rasters of the RR arm's C-space, filled from the exact intervals.

Cell ``(i1, i2)`` of an ``N x N`` raster stands for its centre
``q = ((i1 + 0.5) 2 pi / N, (i2 + 0.5) 2 pi / N)`` (DESIGN.md section 6).
Each column ``i1`` gets its exact blocked ``q2`` intervals from
:mod:`motionlab.cspace.intervals` (all columns in one vectorised call); an
interval ``[s, s + l]`` covers the centres with indices
``ceil(s / h - 1/2) .. floor((s + l) / h - 1/2)`` (``h = 2 pi / N``), which
are split where they run past ``2 pi``, and each row becomes a short list of
runs (free, blocked, free, ...) from its sorted interval ends. One
:func:`numpy.repeat` of the run values by the run lengths then writes every
mask of the raster in a single pass, at the cost of writing the memory
(``benchmarks/cspace.py`` prints that floor beside it). No cell is ever
tested on its own.

References
----------
T. Lozano-Pérez, "Spatial planning: a configuration space approach", IEEE
Trans. Computers C-32(2) (1983) 108-120, doi:10.1109/TC.1983.1676196.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab._arrays import frozen_array
from motionlab.cspace.arm import require_arm
from motionlab.cspace.components import RowRuns, deepest_cells, label_runs
from motionlab.cspace.intervals import EMPTY, AngleIntervals, link1_intervals, link2_intervals
from motionlab.cspace.torus import TWO_PI, wrap_angle
from motionlab.errors import ParameterError
from motionlab.geometry.shapes import Region
from motionlab.jsonable import to_jsonable
from motionlab.specs import check_whole
from motionlab.worlds import World

__all__ = [
    "CSpaceMap",
    "Component",
    "cell_centers",
    "check_resolution",
    "cspace_map",
    "occupied_mask",
    "rasterise_intervals",
    "wall_masks",
]

BoolArray = NDArray[np.bool_]

MAX_RESOLUTION = 8192
_CHUNK_SLOTS = 1 << 20


def check_resolution(resolution: object) -> int:
    """``resolution`` as an int in ``[4, 8192]``, or a :class:`ParameterError`."""
    return check_whole(resolution, "resolution", minimum=4, maximum=MAX_RESOLUTION)


def cell_centers(resolution: int) -> NDArray[np.float64]:
    """Angles ``(N,)`` of the cell centres ``(i + 0.5) 2 pi / N``."""
    return np.asarray((np.arange(resolution) + 0.5) * (TWO_PI / resolution), dtype=float)


def _runs(intervals: AngleIntervals, resolution: int) -> tuple[BoolArray, NDArray[np.int64]]:
    """Each row's runs ``(R, 2P + 1)``: whether blocked, and how many cells long.

    Row ``r``'s lengths sum to ``N``, so the rows' runs laid end to end
    expand (:func:`numpy.repeat`) into the ``(R, N)`` raster in row-major order.
    """
    n = resolution
    h = TWO_PI / n
    # Slots empty in every row add nothing (the "pivot inside" slot, mostly).
    used_slots = (intervals.length >= 0).any(axis=0)
    start = intervals.start[:, used_slots]
    length = intervals.length[:, used_slots]
    rows = start.shape[0]
    first = np.ceil(start / h - 0.5).astype(np.int64)
    last = np.floor((start + length) / h - 0.5).astype(np.int64)
    count = np.where(length >= 0, np.minimum(np.maximum(last - first + 1, 0), n), 0)
    # ``first`` is in [0, N]; an interval covers cells first .. first + count - 1
    # mod N, i.e. at most two pieces of [0, N): the part up to N, the wrapped rest.
    a = first % n
    b = a + count
    lo = np.concatenate([a, np.zeros_like(a)], axis=1)
    hi = np.concatenate([np.minimum(b, n), np.maximum(b - n, 0)], axis=1)
    used = hi > lo
    lo = np.where(used, lo, 0)
    hi = np.where(used, hi, 0)
    # Sort each row's ends once, as keys 2 e + 1 for an opening end and 2 e
    # for a closing one (a close and an open at one cell make an empty run).
    keys = np.sort(np.concatenate([2 * lo + 1, 2 * hi], axis=1), axis=1)
    depth = np.cumsum(2 * (keys & 1) - 1, axis=1)
    # Runs: [0, e_0), [e_0, e_1), ..., [e_last, N); after end k the depth is depth_k.
    bounds = np.empty((rows, keys.shape[1] + 2), dtype=np.int64)
    bounds[:, 0] = 0
    bounds[:, 1:-1] = keys >> 1
    bounds[:, -1] = n
    blocked = np.empty((rows, keys.shape[1] + 1), dtype=bool)
    blocked[:, 0] = False
    blocked[:, 1:] = depth > 0
    return blocked, np.diff(bounds, axis=1)


def rasterise_intervals(intervals: AngleIntervals, resolution: int) -> BoolArray:
    """Cells whose centre lies in any interval of its row.

    Parameters
    ----------
    intervals : AngleIntervals
        Shape ``(R, K)``.
    resolution : int
        ``N``.

    Returns
    -------
    (R, N) bool ndarray
    """
    blocked, lengths = _runs(intervals, resolution)
    return np.repeat(blocked.ravel(), lengths.ravel()).reshape(-1, resolution)


def _row_intervals(
    world: World,
    resolution: int,
    widths: tuple[float, float] | None,
    regions: Sequence[Sequence[Region]] | None,
) -> Iterator[list[AngleIntervals]]:
    """Per chunk of rows, each wall's blocked ``q2`` intervals on those rows.

    Rows come in chunks of about ``_CHUNK_SLOTS`` interval slots over all
    walls, which bounds the interval kernels' temporaries (a caller that
    keeps every chunk holds ``N x slots`` starts and lengths, a few MB at
    N = 8192); row ``r`` of a chunk is the ``q1`` column of cell centre
    ``r``. Link 1 blocks whole columns: a full-row interval there.
    """
    arm = require_arm(world)
    n = resolution
    w1, w2 = widths if widths is not None else (arm.width, arm.width)
    per_wall = regions if regions is not None else [[r] for _, r in world.walls]
    q1 = cell_centers(n)
    columns = []
    for parts in per_wall:
        blocked = np.zeros(n, dtype=bool)
        for region in parts:
            blocked |= rasterise_intervals(link1_intervals(arm, region, w1), n)[0]
        columns.append(blocked)
    slots = sum(
        1 + sum(link2_intervals(arm, region, q1[:1], w2).start.shape[1] for region in parts)
        for parts in per_wall
    )
    chunk = max(1, _CHUNK_SLOTS // (slots + 1))
    for lo in range(0, n, chunk):
        rows = q1[lo : lo + chunk]
        out = []
        for parts, blocked in zip(per_wall, columns, strict=True):
            full = np.where(blocked[lo : lo + len(rows)], TWO_PI, EMPTY)[:, None]
            pieces = [link2_intervals(arm, region, rows, w2) for region in parts]
            out.append(
                AngleIntervals(
                    np.concatenate([np.zeros_like(full), *(p.start for p in pieces)], axis=1),
                    np.concatenate([full, *(p.length for p in pieces)], axis=1),
                )
            )
        yield out


def _wall_runs(
    chunks: Sequence[Sequence[AngleIntervals]], resolution: int
) -> tuple[list[BoolArray], list[NDArray[np.int64]]]:
    """Each wall's runs (:func:`_runs`) on every chunk of rows, wall after wall."""
    runs = [_runs(chunk[w], resolution) for w in range(len(chunks[0])) for chunk in chunks]
    return [b for b, _ in runs], [k for _, k in runs]


def _union_runs(
    chunks: Sequence[Sequence[AngleIntervals]], resolution: int
) -> tuple[BoolArray, NDArray[np.int64]]:
    """The runs of the union of the walls: every wall's intervals of a row in one list.

    Returns ``(N, 2P + 1)`` arrays, one row per raster row.
    """
    if not chunks[0]:
        # No wall: every row is one free run.
        return np.zeros((resolution, 1), dtype=bool), np.full((resolution, 1), resolution)
    runs = [
        _runs(
            AngleIntervals(
                np.concatenate([iv.start for iv in chunk], axis=1),
                np.concatenate([iv.length for iv in chunk], axis=1),
            ),
            resolution,
        )
        for chunk in chunks
    ]
    width = max(b.shape[1] for b, _ in runs)
    # Chunks of rows may have different numbers of runs: pad with empty ones.
    blocked = np.concatenate([np.pad(b, ((0, 0), (0, width - b.shape[1]))) for b, _ in runs])
    lengths = np.concatenate([np.pad(k, ((0, 0), (0, width - k.shape[1]))) for _, k in runs])
    return blocked, lengths


def _expand(
    blocked: Sequence[BoolArray], lengths: Sequence[NDArray[np.int64]], resolution: int
) -> BoolArray:
    """The rasters whose rows' runs are laid end to end in ``blocked`` and ``lengths``."""
    if not blocked:
        return np.zeros((0, resolution, resolution), dtype=bool)
    cells = np.repeat(
        np.concatenate([b.ravel() for b in blocked]), np.concatenate([k.ravel() for k in lengths])
    )
    return cells.reshape(-1, resolution, resolution)


def _free_runs(blocked: BoolArray, lengths: NDArray[np.int64]) -> RowRuns:
    """The free runs of the raster of :func:`_runs` output ``(R, 2P + 1)`` (rows in order).

    The runs of a row that :func:`_runs` gives are in order and cover it;
    the non-empty free ones are the row's free runs. Two of them are never
    adjacent: the depth changes by one at each interval end, and only empty
    runs lie between ends at one cell (closes sort before opens there), so
    from depth 0 to depth 0 again the row passes a non-empty blocked run.
    """
    ends = np.cumsum(lengths, axis=1)
    rows, k = np.nonzero(~blocked & (lengths > 0))
    found = ends[rows, k]
    return RowRuns(rows.astype(np.int64), found - lengths[rows, k], found)


def wall_masks(
    world: World,
    resolution: int,
    *,
    widths: tuple[float, float] | None = None,
    regions: Sequence[Sequence[Region]] | None = None,
) -> BoolArray:
    """One collision mask per wall, ``(W, N, N)`` bool, indexed ``[wall, i1, i2]``.

    Parameters
    ----------
    world : World
        Needs an arm.
    resolution : int
    widths : (float, float), optional
        Half-widths of links 1 and 2 (default: the arm's width for both).
    regions : sequence of sequences of Region, optional
        Per wall, the regions to test instead of the wall itself (used by the
        certification to pass eroded shapes); the wall's mask is their union.
    """
    n = check_resolution(resolution)
    return _expand(*_wall_runs(list(_row_intervals(world, n, widths, regions)), n), n)


def occupied_mask(
    world: World,
    resolution: int,
    *,
    widths: tuple[float, float] | None = None,
    regions: Sequence[Sequence[Region]] | None = None,
) -> BoolArray:
    """The union of :func:`wall_masks`, ``(N, N)`` bool, written from the union's runs.

    Each row's intervals of every wall are merged into one list of runs, so
    the union costs one pass over the raster instead of one per wall.

    Parameters
    ----------
    world, resolution, widths, regions
        As in :func:`wall_masks`.

    Returns
    -------
    (N, N) ndarray of bool
        Indexed ``[i1, i2]``: whether the arm at that cell meets any wall.
    """
    n = check_resolution(resolution)
    blocked, lengths = _union_runs(list(_row_intervals(world, n, widths, regions)), n)
    return _expand([blocked], [lengths], n)[0]


@dataclass(frozen=True, slots=True)
class Component:
    """One connected component of free space on the torus.

    Attributes
    ----------
    id : int
        Label in :attr:`CSpaceMap.labels` (from 1).
    cells : int
        Number of cells.
    cell : (int, int)
        ``(i1, i2)`` of the representative.
    representative : (float, float)
        The representative configuration ``(q1, q2)``: the cell centre with
        the most clearance.
    clearance : float
        Torus distance (radians) from the representative to the nearest
        occupied cell centre (``inf`` when no cell is occupied; ``"inf"`` in
        :meth:`CSpaceMap.to_dict`).
    """

    id: int
    cells: int
    cell: tuple[int, int]
    representative: tuple[float, float]
    clearance: float


@dataclass(frozen=True, slots=True, eq=False)
class CSpaceMap:
    """A raster of the RR arm's C-space with attribution and torus components.

    Attributes
    ----------
    resolution : int
        ``N``: the raster is ``N x N`` over ``[0, 2 pi)^2``.
    walls : tuple of int
        The wall index of each mask (obstacles ``0..n-1``, boundary ``-1``).
    masks : (W, N, N) bool ndarray
        ``masks[j]`` is the C-obstacle of wall ``walls[j]``.
    occupied : (N, N) bool ndarray
        Union of the masks, indexed ``[i1, i2]``.
    labels : (N, N) int32 ndarray
        0 on occupied cells, component id on free cells.
    components : tuple of Component
    world : World, optional
        The world the map was computed from (for the exact :meth:`collides`).

    The arrays are read-only copies of those given and cannot be made
    writeable again.
    """

    resolution: int
    walls: tuple[int, ...]
    masks: BoolArray
    occupied: BoolArray
    labels: NDArray[np.int32]
    components: tuple[Component, ...]
    world: World | None = None

    def collides(self, q: ArrayLike) -> bool:
        """Whether configuration ``q = (q1, q2)`` collides, exactly (not from the raster)."""
        if self.world is None:
            raise ParameterError("collides: this map was built without its world")
        from motionlab.cspace.intervals import collides

        return collides(self.world, q)[0]

    def __post_init__(self) -> None:
        # Frozen copies: the map never shares memory with the arrays it was given.
        for name in ("masks", "occupied", "labels"):
            object.__setattr__(self, name, frozen_array(getattr(self, name)))
        object.__setattr__(self, "walls", tuple(self.walls))
        object.__setattr__(self, "components", tuple(self.components))

    def _repr_svg_(self) -> str:
        """The flat C-space drawn as SVG, for Jupyter."""
        from motionlab.plotting.notebook import cspace_svg

        return cspace_svg(self)

    @property
    def free_fraction(self) -> float:
        """Fraction of free cells."""
        return float(1.0 - self.occupied.mean())

    def mask(self, wall: int) -> BoolArray:
        """The C-obstacle of wall ``wall`` (obstacle index, or -1 for the boundary)."""
        return self.masks[self.walls.index(wall)]

    def cell_of(self, q: ArrayLike) -> tuple[int, int]:
        """The cell containing configuration ``q``."""
        h = TWO_PI / self.resolution
        w1, w2 = (float(v) for v in wrap_angle(q))
        i1 = math.floor(w1 / h) % self.resolution
        i2 = math.floor(w2 / h) % self.resolution
        return i1, i2

    def to_dict(self) -> dict[str, Any]:
        """The JSON summary of DESIGN.md section 6."""
        return {
            "resolution": self.resolution,
            "free_fraction": self.free_fraction,
            "components": [
                {
                    "id": c.id,
                    "cells": c.cells,
                    "representative": list(c.representative),
                    "clearance": to_jsonable(c.clearance),
                }
                for c in self.components
            ],
            "obstacles": [
                {"index": w, "cells": int(m.sum())}
                for w, m in zip(self.walls, self.masks, strict=True)
            ],
        }


def cspace_map(world: World, resolution: int = 256) -> CSpaceMap:
    """The C-space raster of ``world``'s arm: masks, components, representatives.

    Parameters
    ----------
    world : World
        With an :class:`~motionlab.worlds.world.RRArm`.
    resolution : int
        ``N`` cells per axis, 4..8192.

    Returns
    -------
    CSpaceMap
    """
    n = check_resolution(resolution)
    # The exact intervals, computed once, give each wall's mask, the union's
    # and the union's free runs for the labelling.
    chunks = list(_row_intervals(world, n, None, None))
    masks = _expand(*_wall_runs(chunks, n), n)
    blocked, lengths = _union_runs(chunks, n)
    occupied = _expand([blocked], [lengths], n)[0]
    runs = _free_runs(blocked, lengths)
    labels, count, sizes, run_labels = label_runs(runs, (n, n))
    cells, clearance = deepest_cells(occupied, labels, count, runs, run_labels)
    centres = cell_centers(n)
    h = TWO_PI / n
    components = tuple(
        Component(
            id=k + 1,
            cells=int(sizes[k + 1]),
            cell=(int(i1), int(i2)),
            representative=(float(centres[i1]), float(centres[i2])),
            clearance=float(clearance[k] * h),
        )
        for k, (i1, i2) in enumerate(cells)
    )
    return CSpaceMap(
        resolution=n,
        walls=tuple(i for i, _ in world.walls),
        masks=masks,
        occupied=occupied,
        labels=labels,
        components=components,
        world=world,
    )
