"""Signed distance, closest boundary point and distance gradient, vectorised.

Every function takes a region (:class:`Circle`, :class:`Polygon` or
:class:`Outside` for a world boundary) and an ``(..., 2)`` array of points
and returns arrays of the matching leading shape. Signed distance is positive
in free space and negative inside the forbidden region.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab._arrays import readonly
from motionlab.geometry.edge_index import DENSE_EDGES, DENSE_POINTS, edges_near, edges_nearest
from motionlab.geometry.shapes import Circle, Outside, Polygon, Region, base_shape

__all__ = [
    "closest_point",
    "distance_gradient",
    "polygon_edges",
    "scalar_segment_parameter",
    "segment_parameter",
    "segment_projection",
    "signed_distance",
    "signed_distance_and_closest",
    "signed_distance_within",
]

FloatArray = NDArray[np.float64]


def polygon_edges(polygon: Polygon) -> tuple[FloatArray, FloatArray]:
    """Start and end points of every edge of every ring, each ``(E, 2)``, read-only."""
    starts, ends = _edges(polygon)
    return readonly(starts.view()), readonly(ends.view())


def segment_projection(
    points: ArrayLike, a: ArrayLike, b: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """The point of each segment ``a -> b`` closest to ``points``, broadcast over ``(..., 2)``.

    The one home of point-to-segment projection in motionlab: the parameter
    ``t = clip((p - a) . (b - a) / |b - a|^2, 0, 1)`` and the foot
    ``a + t (b - a)``; a segment of zero length projects everything onto ``a``.

    Parameters
    ----------
    points, a, b : (..., 2) array_like
        Points and segment ends, broadcast against each other (``points[:, None]``
        against ``a[None]`` gives every point against every segment).

    Returns
    -------
    t : (...) ndarray
        In ``[0, 1]``.
    foot : (..., 2) ndarray
        The closest point of each segment.

    Examples
    --------
    >>> t, foot = segment_projection([3.0, 4.0], [0.0, 0.0], [2.0, 0.0])
    >>> float(t), foot.tolist()
    (1.0, [2.0, 0.0])
    """
    a_ = np.asarray(a, dtype=float)
    t = np.clip(segment_parameter(points, a_, b), 0.0, 1.0)
    return t, a_ + t[..., None] * (np.asarray(b, dtype=float) - a_)


# The least positive normal float: below it a square has lost its precision.
_TINY = float(np.finfo(float).tiny)


def segment_parameter(points: ArrayLike, a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Where ``points`` project on the lines through ``a -> b``, unclipped, over ``(..., 2)``.

    ``t = (p - a) . (b - a) / |b - a|^2``: 0 at ``a``, 1 at ``b``, outside
    ``[0, 1]`` beyond the ends (which :func:`segment_projection` clips); 0 for a
    segment of zero length.

    Parameters
    ----------
    points, a, b : (..., 2) array_like
        Points and segment ends, broadcast against each other.

    Returns
    -------
    (...) ndarray
        The line parameter of each foot.

    Examples
    --------
    >>> float(segment_parameter([3.0, 4.0], [0.0, 0.0], [2.0, 0.0]))
    1.5
    """
    p = np.asarray(points, dtype=float)
    a_ = np.asarray(a, dtype=float)
    b_ = np.asarray(b, dtype=float)
    # Component by component: broadcasting (S, 1) against (M,) makes no
    # (S, M, 2) work arrays, and the sums are the same two products.
    dx = b_[..., 0] - a_[..., 0]
    dy = b_[..., 1] - a_[..., 1]
    rx = p[..., 0] - a_[..., 0]
    ry = p[..., 1] - a_[..., 1]
    dd = dx * dx + dy * dy
    normal = dd >= _TINY
    if np.all(normal):
        return np.asarray((rx * dx + ry * dy) / dd)
    # |b - a|^2 underflows for a segment shorter than 1.5e-154 (to 0 below
    # 1e-162, where the plain formula would call it a point and answer 0):
    # with d scaled by its largest component m, t = (r . d/m) / |d/m|^2 / m,
    # the square in [1, 2]. A t beyond the largest float is inf. Element by
    # element, so that a segment's t does not depend on the others in the call.
    m = np.maximum(np.abs(dx), np.abs(dy))
    safe = np.where(m > 0, m, 1.0)
    ux, uy = dx / safe, dy / safe
    square = np.where(m > 0, ux * ux + uy * uy, 1.0)
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        t = np.where(normal, (rx * dx + ry * dy) / dd, (rx * ux + ry * uy) / square / safe)
    return np.asarray(t)


def scalar_segment_parameter(
    px: float, py: float, ax: float, ay: float, bx: float, by: float
) -> float:
    """:func:`segment_parameter` of one point and one segment, in float arithmetic.

    The same operations in the same order (so the same rounding, a test holds
    the two equal bit for bit), without NumPy's per-call overhead: the scalar
    paths of :mod:`motionlab.geometry.intersect` judge one segment at a time.

    Parameters
    ----------
    px, py : float
        The point.
    ax, ay, bx, by : float
        The segment's ends.

    Returns
    -------
    float
        The line parameter of the foot, unclipped.

    Examples
    --------
    >>> scalar_segment_parameter(3.0, 4.0, 0.0, 0.0, 2.0, 0.0)
    1.5
    """
    dx, dy = bx - ax, by - ay
    rx, ry = px - ax, py - ay
    dd = dx * dx + dy * dy
    if dd >= _TINY:
        return (rx * dx + ry * dy) / dd
    m = max(abs(dx), abs(dy))
    safe = m if m > 0 else 1.0
    ux, uy = dx / safe, dy / safe
    square = ux * ux + uy * uy if m > 0 else 1.0
    return (rx * ux + ry * uy) / square / safe


@lru_cache(maxsize=4096)
def _edges(polygon: Polygon) -> tuple[FloatArray, FloatArray]:
    # Built once per shape: sensing asks for the edges of one polygon per ray sector.
    starts = readonly(np.concatenate(polygon.rings))
    ends = readonly(np.concatenate([np.roll(r, -1, axis=0) for r in polygon.rings]))
    return starts, ends


def _polygon_inside(polygon: Polygon, pts: FloatArray) -> NDArray[np.bool_]:
    # GEOS's vectorised point-in-polygon (shapely.contains_xy) is the well-kept
    # implementation; points exactly on the boundary get distance 0 anyway.
    import shapely

    from motionlab.geometry.prepared import shapely_polygon

    return np.asarray(
        shapely.contains_xy(shapely_polygon(polygon), pts[:, 0], pts[:, 1]), dtype=bool
    )


def _polygon_closest(polygon: Polygon, pts: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Unsigned distance ``(P,)`` and closest boundary point ``(P, 2)``; ties to the first edge.

    Many points against a polygon of many edges measure only the edges the
    index proposes (:func:`~motionlab.geometry.edge_index.edges_nearest`),
    with the same arithmetic as the dense table: the same answer to the bit.
    """
    a, b = polygon_edges(polygon)
    if _indexed(polygon, len(pts)):
        return _polygon_closest_indexed(polygon, pts, a, b)
    return _polygon_closest_dense(pts, a, b)


def _indexed(polygon: Polygon, points: int) -> bool:
    """Whether ``points`` points against ``polygon`` go through the edge index."""
    return len(polygon_edges(polygon)[0]) > DENSE_EDGES and points >= DENSE_POINTS


def _polygon_closest_dense(
    pts: FloatArray, a: FloatArray, b: FloatArray
) -> tuple[FloatArray, FloatArray]:
    dist = np.empty(len(pts))
    best_c = np.empty_like(pts)
    # (points x edges) tables in chunks: vectorised over both, memory bounded.
    chunk = max(1, 262_144 // len(a))
    for k in range(0, len(pts), chunk):
        part = pts[k : k + chunk]
        _, foot = segment_projection(part[:, None, :], a[None, :, :], b[None, :, :])
        gap = part[:, None, :] - foot
        d2 = np.einsum("pej,pej->pe", gap, gap)
        e = np.argmin(d2, axis=1)
        rows = np.arange(len(part))
        dist[k : k + chunk] = np.sqrt(d2[rows, e])
        best_c[k : k + chunk] = foot[rows, e]
    return dist, best_c


def _pair_feet(
    pts: FloatArray, rows: NDArray[np.int_], edges: NDArray[np.int_], a: FloatArray, b: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Foot ``(K, 2)`` and squared distance ``(K,)`` of each proposed (point, edge) pair."""
    _, foot = segment_projection(pts[rows], a[edges], b[edges])
    gap = pts[rows] - foot
    return foot, np.einsum("ij,ij->i", gap, gap)


def _polygon_closest_indexed(
    polygon: Polygon, pts: FloatArray, a: FloatArray, b: FloatArray
) -> tuple[FloatArray, FloatArray]:
    rows, edges = edges_nearest(polygon, pts)
    foot, d2 = _pair_feet(pts, rows, edges, a, b)
    # Per point the least d2, ties to the first edge (rows and edges come sorted).
    order = np.lexsort((edges, d2, rows))
    first = order[np.concatenate([[True], np.diff(rows[order]) != 0])]
    return np.sqrt(d2[first]), foot[first]


def signed_distance_and_closest(region: Region, points: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Signed distance ``(...)`` and closest boundary point ``(..., 2)`` together.

    Parameters
    ----------
    region : Circle, Polygon or Outside
    points : (..., 2) array_like

    Returns
    -------
    distance : (...) ndarray
        Positive outside the region's forbidden set, negative inside.
    closest : (..., 2) ndarray
        The nearest point of the region's boundary.
    """
    pts = np.asarray(points, dtype=float)
    shape = pts.shape[:-1]
    flat = pts.reshape(-1, 2)
    sign = 1.0
    target: Circle | Polygon
    if isinstance(region, Outside):
        sign, target = -1.0, region.shape
    else:
        target = region
    if isinstance(target, Circle):
        c = target.center_array
        v = flat - c
        norm = np.hypot(v[:, 0], v[:, 1])
        safe = np.where(norm > 0, norm, 1.0)
        unit = np.where((norm > 0)[:, None], v / safe[:, None], np.array([1.0, 0.0]))
        dist = norm - target.radius
        closest = c + target.radius * unit
    else:
        unsigned, closest = _polygon_closest(target, flat)
        dist = np.where(_polygon_inside(target, flat), -unsigned, unsigned)
    return (sign * dist).reshape(shape), closest.reshape(*shape, 2)


def signed_distance(region: Region, points: ArrayLike) -> FloatArray:
    """Signed distance from ``points`` ``(..., 2)`` to ``region``.

    See :func:`signed_distance_and_closest`.

    Parameters
    ----------
    region : Circle, Polygon or Outside
        The region.
    points : (..., 2) array_like
        Query points.

    Returns
    -------
    (...) ndarray
        Positive outside the region, negative inside, zero on its boundary.

    Examples
    --------
    >>> float(signed_distance(Circle((0, 0), 1), [3.0, 4.0]))
    4.0
    """
    return signed_distance_and_closest(region, points)[0]


def signed_distance_within(region: Region, points: ArrayLike, reach: float) -> FloatArray:
    """:func:`signed_distance` where it lies within ``reach`` of 0, else ``+-inf`` by its sign.

    For tests against a depth threshold (is a point more than ``tol`` inside?),
    which need the distance only near the boundary. On a polygon of many
    edges, only the edges within ``reach`` are measured
    (:func:`~motionlab.geometry.edge_index.edges_near`): a point deep inside a
    round polygon, about equally far from every edge, costs no more than one
    near an edge. The values within ``reach`` are :func:`signed_distance`'s to the bit.

    Parameters
    ----------
    region : Circle, Polygon or Outside
    points : (..., 2) array_like
    reach : float
        ``>= 0``.

    Returns
    -------
    (...) ndarray

    Examples
    --------
    >>> points = [[1.5, 0.0], [9.0, 0.0], [0.0, 0.0]]
    >>> signed_distance_within(Circle((0, 0), 1), points, 0.8).tolist()
    [0.5, inf, -inf]
    """
    pts = np.asarray(points, dtype=float)
    flat = pts.reshape(-1, 2)
    target = base_shape(region)
    if not isinstance(target, Polygon) or not _indexed(target, len(flat)):
        dist = signed_distance(region, flat)
    else:
        a, b = polygon_edges(target)
        rows, edges = edges_near(target, flat, reach)
        least = np.full(len(flat), np.inf)
        np.minimum.at(least, rows, _pair_feet(flat, rows, edges, a, b)[1])
        unsigned = np.sqrt(least)
        dist = np.where(_polygon_inside(target, flat), -unsigned, unsigned)
        if isinstance(region, Outside):
            dist = -dist
    return np.where(np.abs(dist) <= reach, dist, np.copysign(np.inf, dist)).reshape(pts.shape[:-1])


def closest_point(region: Region, points: ArrayLike) -> FloatArray:
    """Closest point of the region's boundary to each of ``points`` ``(..., 2)``.

    Parameters
    ----------
    region : Circle, Polygon or Outside
        The region.
    points : (..., 2) array_like
        Query points.

    Returns
    -------
    (..., 2) ndarray
        The closest boundary point of each query point.
    """
    return signed_distance_and_closest(region, points)[1]


def distance_gradient(region: Region, points: ArrayLike) -> FloatArray:
    """Gradient ``(..., 2)`` of the signed distance (a unit vector off the boundary).

    Undefined on the boundary itself and on the medial axis; there the
    direction from the closest point found is returned.

    Parameters
    ----------
    region : Circle, Polygon or Outside
        The region.
    points : (..., 2) array_like
        Query points.

    Returns
    -------
    (..., 2) ndarray
        Unit vectors pointing away from the region.
    """
    pts = np.asarray(points, dtype=float)
    dist, closest = signed_distance_and_closest(region, pts)
    if isinstance(region, Circle):
        v = pts - region.center_array
        n = np.linalg.norm(v, axis=-1, keepdims=True)
        return np.asarray(v / np.where(n > 0, n, 1.0))
    v = pts - closest
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    unit = v / np.where(n > 0, n, 1.0)
    # (p - c)/|p - c| points away from the boundary; inside, distance grows toward it.
    return np.asarray(np.where((dist < 0)[..., None], -unit, unit))
