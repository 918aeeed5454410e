"""A spatial index of a polygon's edges: which edges can lie near given points.

The distance from points to a polygon, and whether a boundary point lies on
an edge, are (points x edges) tables: ``O(P n)`` work for ``P`` points and
``n`` edges, which on a polygon of a thousand edges (a circle drawn as a
1000-gon, a star of many teeth) costs a tenth of a millisecond per point.
An R-tree over the edges (GEOS's ``STRtree`` through shapely, built once per
polygon) answers "which edges lie within ``r`` of this point" in about
``O(log n)``.

The index only *proposes* edges. Every decision is made afterwards by the
caller's own arithmetic on the proposed (point, edge) pairs, exactly as the
dense table would make it, so results are bit for bit those of the dense
table as long as no edge the dense table would choose is left out. GEOS
computes distances in its own way, which may differ from motionlab's in the
last bits: the radius asked of it is widened by a relative ``1e-9`` and an
absolute ``1e-12`` of the polygon's extent (rounding errors of a
point-to-segment distance are a few ulps of the coordinates, about
``1e-16`` of the extent), so the proposals are a superset.

References
----------
A. Guttman, "R-trees: a dynamic index structure for spatial searching",
Proc. ACM SIGMOD 1984, 47-57, doi:10.1145/602259.602266. S. T. Leutenegger,
M. A. Lopez and J. Edgington, "STR: a simple and efficient algorithm for
R-tree packing", Proc. ICDE 1997, 497-506, doi:10.1109/ICDE.1997.582015.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.geometry.shapes import Polygon

__all__ = ["DENSE_EDGES", "DENSE_POINTS", "edges_near", "edges_nearest"]

IntArray = NDArray[np.int_]

# Up to this many edges, or for fewer points than this, the dense (points x
# edges) tables are cheaper than the index's queries (each query builds
# shapely points and asks GEOS twice).
DENSE_EDGES = 64
DENSE_POINTS = 8

# Widening of the radius asked of GEOS (see the module docstring).
_REL_SLACK = 1e-9
_ABS_SLACK = 1e-12


@lru_cache(maxsize=256)
def _tree(polygon: Polygon) -> tuple[Any, float]:
    """The STRtree over the edges (indexed as ``polygon_edges``) and the absolute slack."""
    import shapely

    from motionlab.geometry.distance import polygon_edges

    starts, ends = polygon_edges(polygon)
    tree = shapely.STRtree(shapely.linestrings(np.stack([starts, ends], axis=1)))
    extent = float(np.max(np.abs(starts))) if len(starts) else 0.0
    return tree, _ABS_SLACK * max(extent, 1.0)


def _pairs(tree: Any, geoms: Any, radius: NDArray[np.float64]) -> tuple[IntArray, IntArray]:
    """The tree's (point, edge) pairs within ``radius`` (widened), sorted by point, then edge."""
    _, slack = tree
    pairs = tree[0].query(geoms, predicate="dwithin", distance=radius * (1 + _REL_SLACK) + slack)
    order = np.lexsort((pairs[1], pairs[0]))
    return np.asarray(pairs[0][order], dtype=int), np.asarray(pairs[1][order], dtype=int)


def edges_near(polygon: Polygon, points: ArrayLike, radius: ArrayLike) -> tuple[IntArray, IntArray]:
    """Every (point, edge) pair with the edge possibly within ``radius`` of the point.

    Parameters
    ----------
    polygon : Polygon
    points : (P, 2) array_like
    radius : float or (P,) array_like
        Non-negative distances.

    Returns
    -------
    rows, edges : (K,) ndarray of int
        Indices into ``points`` and into ``polygon_edges(polygon)``, sorted
        by row, then edge. Every pair whose edge lies within ``radius`` is
        there (a few farther ones may be too).

    Examples
    --------
    >>> square = Polygon([(0, 0), (1, 0), (1, 1), (0, 1)])
    >>> rows, edges = edges_near(square, [(0.5, -0.1), (2.0, 2.0)], 0.2)
    >>> rows.tolist(), edges.tolist()
    ([0], [0])
    """
    import shapely

    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    r = np.broadcast_to(np.asarray(radius, dtype=float), (len(pts),))
    return _pairs(_tree(polygon), shapely.points(pts), r)


def edges_nearest(polygon: Polygon, points: ArrayLike) -> tuple[IntArray, IntArray]:
    """For each point, candidate edges that include every edge nearest to it.

    Parameters
    ----------
    polygon : Polygon
    points : (P, 2) array_like

    Returns
    -------
    rows, edges : (K,) ndarray of int
        As in :func:`edges_near`, with every point present at least once.

    Examples
    --------
    >>> square = Polygon([(0, 0), (1, 0), (1, 1), (0, 1)])
    >>> rows, edges = edges_nearest(square, [(0.5, -0.1), (2.0, 2.0)])
    >>> rows.tolist(), edges.tolist()
    ([0, 1, 1], [0, 1, 2])
    """
    import shapely

    indexed = _tree(polygon)
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    geoms = shapely.points(pts)
    pairs, dist = indexed[0].query_nearest(geoms, return_distance=True, all_matches=False)
    least = np.full(len(pts), np.inf)
    np.minimum.at(least, pairs[0], dist)
    return _pairs(indexed, geoms, least)
