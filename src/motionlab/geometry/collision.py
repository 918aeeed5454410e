"""Collision queries, in one place: points, segments, arcs, whole paths, arm motions.

Every planner, the C-space path search, the tests and :func:`check_path`
ask their collision questions here.

- **Points**: :func:`clearance` (signed distance to the nearest wall,
  negative inside one), :func:`is_free`, :func:`wall_at` (the wall a point
  lies on).
- **Directions**: :func:`entering` (which directions from a boundary point
  go straight into its wall, from the boundary's tangent cone).
- **Motions**: :func:`first_wall` (the first wall a segment enters, circles
  in one vectorised closed-form step), :func:`first_wall_on_arc` (the same
  along an arc).
- **Pieces**: :func:`piece_clearance` (the least clearance over a
  :class:`~motionlab.geometry.pieces.Segment` or
  :class:`~motionlab.geometry.pieces.Arc`, and where), and
  :func:`check_path`, which verifies a planner's result exactly on its pieces.
- **Arm motions** (C-space): :func:`motions_are_free` and
  :func:`motion_is_free` certify straight joint-space motions of an RR arm;
  :func:`motions_hit` is their cheap exact filter.

Tangency is a touch, not a hit (DESIGN.md section 7): a motion that grazes a
wall, or slides along an edge, within ``1e-9 * world.scale`` does not enter
it.

How a piece's clearance is exact
--------------------------------
The distance from a segment to a circle is the distance from the centre to
the segment minus the radius; from an arc to a circle, the arc point toward
(or, for a disk boundary, away from) the other centre or an end point. The
distance from a piece to a polygon that it does not enter is the least
distance to an edge: segment to segment in closed form, arc to segment from
the finite list of candidates (intersections, the four end-point
projections, and the arc point on the perpendicular from the arc's centre
to the edge's line). Whether a piece enters a polygon is decided exactly by
cutting it wherever it meets an edge and testing each part's middle (as
:mod:`motionlab.geometry.intersect` does for segments). Only the depth of a
piece that does enter a polygon is approximate (the deepest of 65 samples
per entering part): it is reported, not used to decide.

References
----------
V. J. Lumelsky and A. A. Stepanov, "Path-planning strategies for a point
mobile automaton moving amidst unknown obstacles of arbitrary shape",
Algorithmica 2:403-430, 1987, doi:10.1007/BF01840369 (a path is valid when
it stays in the closure of free space).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.errors import ParameterError
from motionlab.geometry.angles import TWO_PI, wrap_angle
from motionlab.geometry.boundary import rings
from motionlab.geometry.distance import polygon_edges, segment_projection, signed_distance
from motionlab.geometry.edge_index import DENSE_EDGES, edges_near
from motionlab.geometry.intersect import (
    _segment_point_distance,
    circle_chord,
    disk_piece_depth,
    first_entry,
    segments_enter,
)
from motionlab.geometry.pieces import Arc, Piece, Segment
from motionlab.geometry.shapes import Circle, Outside, Polygon, Region, as_points, base_shape

if TYPE_CHECKING:
    from motionlab.planners.result import PlanResult
    from motionlab.worlds import World

__all__ = [
    "PathCheck",
    "PieceClearance",
    "WallEntry",
    "check_path",
    "clearance",
    "clearance_exceeds",
    "entering",
    "entering_from",
    "first_wall",
    "first_wall_on_arc",
    "is_free",
    "motion_is_free",
    "motions_are_free",
    "motions_hit",
    "piece_clearance",
    "segments_free",
    "wall_at",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


def _tolerance(world: World, tol: float | None) -> float:
    return 1e-9 * world.scale if tol is None else float(tol)


# ------------------------------------------------------------------- points
def clearance(world: World, points: ArrayLike) -> FloatArray:
    """Signed distance ``(...)`` from ``points`` ``(..., 2)`` to the nearest wall.

    Positive in free space, negative inside an obstacle or outside the
    boundary; ``inf`` in an empty, unbounded world.
    """
    pts = as_points(points)
    best = np.full(pts.shape[:-1], np.inf)
    for _, region in world.walls:
        best = np.minimum(best, signed_distance(region, pts))
    return best


# Beyond the rounding of a computed distance or crossing, relative to the size of the
# world's coordinates (a few operations, each rounded in the 16th digit).
CLEAR_SLACK = 1e-9


def clearance_exceeds(world: World, points: ArrayLike, margin: float = 0.0) -> BoolArray:
    """``clearance(world, points) > margin``, each wall measured only where it may decide it.

    The clearance exceeds ``margin`` where every wall's signed distance does. A wall
    cannot decide that at a point it is provably farther from (:func:`_undecided`):
    an obstacle at a point outside its bounding box grown by ``margin`` and a slack
    (``CLEAR_SLACK`` of the coordinates' size, far beyond rounding), a box boundary
    at a point inside the box shrunk by as much. Every other wall is measured by
    :func:`signed_distance` at the other points alone (point by point the same
    numbers), so the answer is the comparison of the full clearance, at a fraction
    of its cost where most points lie far from most obstacles. Points that are not
    finite are measured by every wall.

    Parameters
    ----------
    world : World
    points : (..., 2) array_like
    margin : float
        The clearance to exceed (``>= 0``).

    Returns
    -------
    (...) ndarray of bool
    """
    pts = as_points(points)
    shape = pts.shape[:-1]
    flat = pts.reshape(-1, 2)
    ok = np.ones(len(flat), dtype=bool)
    finite = np.all(np.isfinite(flat), axis=1)
    grow = margin + CLEAR_SLACK * _coordinate_size(world, flat[finite])
    for _, region in world.walls:
        measured = ok & _undecided(region, flat, flat, finite, grow)
        if np.any(measured):
            ok[measured] = signed_distance(region, flat[measured]) > margin
    return ok.reshape(shape)


def _coordinate_size(world: World, coords: FloatArray) -> float:
    """The world's size and its coordinates' and ``coords``' largest magnitude, summed."""
    size = world.scale + float(np.max(np.abs(world.bounds())))
    return size + (float(np.max(np.abs(coords))) if coords.size else 0.0)


def _undecided(
    region: Region, lo: FloatArray, hi: FloatArray, finite: BoolArray, grow: float
) -> BoolArray:
    """Which of the boxes ``lo[k]..hi[k]`` (``(K, 2)``: points, or segments' bounding
    boxes) ``region`` may come within ``grow`` of.

    An obstacle cannot where a box lies outside its bounding box grown by ``grow``
    (finite boxes only); a box boundary cannot where a box lies inside the box shrunk
    by ``grow``; any other boundary may everywhere. NaN compares false: undecided.
    """
    target = region.shape if isinstance(region, Outside) else region
    x0, y0, x1, y1 = target.bounds()
    if isinstance(region, Outside):
        if not (isinstance(target, Polygon) and _is_box(target)):
            return np.ones(len(lo), dtype=bool)
        inside = (lo[:, 0] > x0 + grow) & (lo[:, 1] > y0 + grow)
        inside &= (hi[:, 0] < x1 - grow) & (hi[:, 1] < y1 - grow)
        return np.asarray(~inside)
    apart = (hi[:, 0] < x0 - grow) | (lo[:, 0] > x1 + grow)
    apart |= (hi[:, 1] < y0 - grow) | (lo[:, 1] > y1 + grow)
    return np.asarray(~(apart & finite))


def _is_box(polygon: Polygon) -> bool:
    """Whether ``polygon`` is an axis-aligned rectangle without holes."""
    x0, y0, x1, y1 = polygon.bounds()
    corners = {(x0, y0), (x1, y0), (x1, y1), (x0, y1)}
    return not polygon.holes and len(polygon.vertices) == 4 and set(polygon.vertices) == corners


def is_free(world: World, points: ArrayLike, tol: float | None = None) -> BoolArray:
    """True where ``points`` ``(..., 2)`` are in free space or on its boundary (within ``tol``).

    ``tol`` defaults to ``1e-9 * world.scale`` (DESIGN.md section 7).
    """
    return np.asarray(clearance(world, points) >= -_tolerance(world, tol))


def segments_free(world: World, a: FloatArray, b: FloatArray, tol: float = 0.0) -> BoolArray:
    """Whether each straight segment ``a[k] -> b[k]`` ``(S, 2)`` enters no wall of ``world``.

    Exact, with the graze rule of :func:`~motionlab.geometry.intersect.segments_enter`
    (a piece enters when it reaches deeper than ``tol``); each wall tests only the
    segments still free that it may come within ``|tol|`` of (:func:`_undecided` of
    their bounding boxes, grown by a slack beyond rounding): one that lies farther
    enters no wall of it, so the answers are those of testing every segment.
    """
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    free = np.ones(len(a), dtype=bool)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    finite = np.all(np.isfinite(lo) & np.isfinite(hi), axis=1)
    grow = abs(tol) + CLEAR_SLACK * _coordinate_size(
        world, np.concatenate([lo, hi])[np.tile(finite, 2)]
    )
    for _, region in world.walls:
        if not np.any(free):
            break
        tested = free & _undecided(region, lo, hi, finite, grow)
        if np.any(tested):
            free[tested] = ~segments_enter(region, a[tested], b[tested], tol=tol)
    return free


def wall_at(world: World, point: ArrayLike, tol: float | None = None) -> int | None:
    """The first wall (obstacle index, ``-1`` the boundary) within ``tol`` of ``point``, if any."""
    p = np.asarray(point, dtype=float)
    limit = _tolerance(world, tol)
    for index, region in world.walls:
        if abs(float(signed_distance(region, p))) <= limit:
            return index
    return None


def entering(region: Region, x: ArrayLike, v: ArrayLike, tol: float) -> BoolArray:
    """Which directions ``v`` ``(N, 2)`` from boundary point ``x`` go straight into ``region``.

    Decided from the boundary's tangent cone at ``x`` (a half-plane on a
    circle or an edge, the material wedge at a vertex), not by probing a
    point, so that arbitrarily short chords near a vertex still count.

    Parameters
    ----------
    region : Circle, Polygon or Outside
    x : (2,) array_like
        A point on the region's boundary (within ``tol``).
    v : (N, 2) array_like
        Directions.
    tol : float
        Distance within which ``x`` counts as on an edge or at a vertex.

    Returns
    -------
    (N,) ndarray of bool
    """
    x = np.asarray(x, dtype=float)
    v = np.asarray(v, dtype=float).reshape(-1, 2)
    shape = base_shape(region)
    if isinstance(shape, Circle):
        radial = x - shape.center_array
        along = v @ radial
        return np.asarray(along > 0 if isinstance(region, Outside) else along < 0)
    theta = np.arctan2(v[:, 1], v[:, 0])
    out = np.zeros(len(v), dtype=bool)
    for ring in rings(region):
        # Walking order keeps the material on the left, for obstacles and boundaries alike.
        w = ring.walk_vertices()
        e = np.roll(w, -1, axis=0) - w
        _, foot = segment_projection(x, w, w + e)
        on = np.flatnonzero(np.hypot(*(foot - x).T) <= tol)
        for k in on.tolist():
            at_end = np.hypot(*(x - w[(k + 1) % len(w)])) <= tol
            at_start = np.hypot(*(x - w[k])) <= tol
            if at_end:
                continue  # the next edge starts here and handles the vertex
            e_out = e[k]
            e_in = e[k - 1] if at_start else e[k]
            start = math.atan2(e_out[1], e_out[0])
            width = wrap_angle(math.atan2(-e_in[1], -e_in[0]) - start)
            rel = wrap_angle(theta - start)
            out |= (rel > 0) & (rel < width)
    return out


def entering_from(region: Region, points: ArrayLike, v: ArrayLike, tol: float) -> BoolArray:
    """:func:`entering` for many boundary points, one direction each: ``v[k]`` from ``points[k]``.

    The same tangent-cone rule, vectorised over the points (a walk sampled
    at every corner of a polygon of many edges costs array work, not one
    call per point). Zero directions enter nothing.

    Parameters
    ----------
    region : Circle, Polygon or Outside
    points : (N, 2) array_like
        Points on the region's boundary (within ``tol``).
    v : (N, 2) array_like
        One direction per point.
    tol : float
        Distance within which a point counts as on an edge or at a vertex.

    Returns
    -------
    (N,) ndarray of bool
    """
    x = np.asarray(points, dtype=float).reshape(-1, 2)
    v = np.asarray(v, dtype=float).reshape(-1, 2)
    shape = base_shape(region)
    if isinstance(shape, Circle):
        along = np.einsum("ij,ij->i", v, x - shape.center_array)
        return np.asarray(along > 0 if isinstance(region, Outside) else along < 0)
    theta = np.arctan2(v[:, 1], v[:, 0])
    out = np.zeros(len(x), dtype=bool)
    # On a polygon of many edges the edge index proposes the (point, edge)
    # pairs within tol (a superset) instead of the full table; the same test
    # below decides them.
    near = None
    # (a query this close to the edges pays from the first point)
    if len(polygon_edges(shape)[0]) > DENSE_EDGES and len(x):
        near = edges_near(shape, x, tol)
    offset = 0
    for ring in rings(region):
        w = ring.walk_vertices()
        e = np.roll(w, -1, axis=0) - w
        ee = np.hypot(e[:, 0], e[:, 1]) ** 2  # as entering, to the last bit
        if near is not None:
            mine = (near[1] >= offset) & (near[1] < offset + len(w))
            stored = near[1][mine] - offset
            # A reversed ring walks stored edge j backwards as walk edge m - 2 - j.
            k = (len(w) - 2 - stored) % len(w) if ring.reverse else stored
            row = near[0][mine]
            rel = x[row] - w[k]
            u = np.clip(np.einsum("ij,ij->i", rel, e[k]) / ee[k], 0, 1)
            gap = rel - u[:, None] * e[k]
            on = np.hypot(gap[:, 0], gap[:, 1]) <= tol
            _cone_hits(out, x, theta, w, e, row[on], k[on], tol)
        else:
            for lo in range(0, len(x), 256):
                xs = x[lo : lo + 256]
                rel = xs[:, None, :] - w[None, :, :]
                u = np.clip(np.einsum("kej,ej->ke", rel, e) / ee, 0, 1)
                gap = rel - u[..., None] * e[None, :, :]
                row, k = np.nonzero(np.hypot(gap[..., 0], gap[..., 1]) <= tol)
                _cone_hits(out, x, theta, w, e, lo + row, k, tol)
        offset += len(w)
    return out & np.any(v != 0, axis=1)


def _cone_hits(
    out: BoolArray,
    x: FloatArray,
    theta: FloatArray,
    w: FloatArray,
    e: FloatArray,
    row: NDArray[np.int_],
    k: NDArray[np.int_],
    tol: float,
) -> None:
    """Mark ``out[row]`` where direction ``theta[row]`` enters the material wedge at ``x[row]``.

    ``x[row]`` lies within ``tol`` of walk edge ``k`` (``w[k] -> w[k] + e[k]``).
    """
    p = x[row]
    nxt = (k + 1) % len(w)
    at_end = np.hypot(*(p - w[nxt]).T) <= tol
    at_start = np.hypot(*(p - w[k]).T) <= tol
    keep = ~at_end  # the next edge starts there and handles the vertex
    row, k, at_start = row[keep], k[keep], at_start[keep]
    e_out = e[k]
    e_in = np.where(at_start[:, None], e[k - 1], e[k])
    start = np.arctan2(e_out[:, 1], e_out[:, 0])
    width = wrap_angle(np.arctan2(-e_in[:, 1], -e_in[:, 0]) - start)
    turn = wrap_angle(theta[row] - start)
    np.logical_or.at(out, row, (turn > 0) & (turn < width))


# ------------------------------------------------------------------ motions
@dataclass(frozen=True, slots=True)
class WallEntry:
    """Where a motion first enters a wall.

    Parameters
    ----------
    t : float
        The motion's parameter there: ``a + t (b - a)`` for a segment, the
        arc length from the start for an arc.
    point : (x, y)
    wall : int
        Obstacle index, ``-1`` for the world boundary.
    """

    t: float
    point: tuple[float, float]
    wall: int


@dataclass(frozen=True, slots=True)
class _WallIndex:
    """Circles as arrays (for one vectorised reject per segment) and the other walls.

    ``hull`` is the world boundary's shape when it is convex (a disk, a box, a
    convex polygon): a segment between two points of a convex set stays in it,
    so such a segment cannot enter the boundary's outside.
    """

    circle_walls: NDArray[np.int_]
    centres: FloatArray
    radii: FloatArray
    circles: tuple[tuple[int, float, float, float], ...]  # (wall, cx, cy, r), for few circles
    others: tuple[tuple[int, Region, tuple[float, float, float, float] | None], ...]
    tol: float
    hull: Circle | Polygon | None


def _convex_boundary(world: World) -> Circle | Polygon | None:
    for i, region in world.walls:
        if i == -1 and isinstance(region, Outside):
            shape = region.shape
            if isinstance(shape, Circle) or shape.is_convex:
                return shape
    return None


def _in_convex(shape: Circle | Polygon, p: tuple[float, float]) -> bool:
    """Whether ``p`` lies in the closed convex ``shape`` (a counter-clockwise polygon)."""
    if isinstance(shape, Circle):
        (cx, cy), r = shape.center, shape.radius
        return (p[0] - cx) ** 2 + (p[1] - cy) ** 2 <= r * r
    v = shape.vertices
    for (x0, y0), (x1, y1) in zip(v, v[1:] + v[:1], strict=True):
        if (x1 - x0) * (p[1] - y0) - (y1 - y0) * (p[0] - x0) < 0:
            return False
    return True


def _wall_index(world: World) -> _WallIndex:
    """The world's walls arranged for :func:`first_wall`, built once per world."""
    return world.derived("collision.wall_index", lambda: _build_wall_index(world))


def _build_wall_index(world: World) -> _WallIndex:
    circles = [(i, r) for i, r in world.walls if isinstance(r, Circle)]
    others = tuple(
        (i, r, None if isinstance(r, Outside) else r.bounds())
        for i, r in world.walls
        if not isinstance(r, Circle)
    )
    return _WallIndex(
        np.array([i for i, _ in circles], dtype=int),
        np.array([c.center for _, c in circles], dtype=float).reshape(-1, 2),
        np.array([c.radius for _, c in circles], dtype=float),
        tuple((i, c.center[0], c.center[1], c.radius) for i, c in circles),
        others,
        1e-9 * world.scale,
        _convex_boundary(world),
    )


# Up to this many circles, first_wall solves them one by one in scalar arithmetic
# (the same formulas), where NumPy's per-call overhead would dominate.
_FEW_CIRCLES = 24


def _first_circle_entry(
    circles: tuple[tuple[int, float, float, float], ...],
    a: tuple[float, float],
    b: tuple[float, float],
    tol: float,
) -> WallEntry | None:
    """The first circle the segment ``a -> b`` enters: :func:`first_wall`'s rule, per circle.

    The chord (:func:`~motionlab.geometry.intersect.circle_chord`) and the
    depth (:func:`~motionlab.geometry.intersect.disk_piece_depth`) of
    :func:`~motionlab.geometry.intersect.first_entry` itself, in floats.
    """
    (ax, ay), (bx, by) = a, b
    dx, dy = bx - ax, by - ay
    best: tuple[float, int] | None = None
    for wall, cx, cy, r in circles:
        chord = circle_chord(cx, cy, r, ax, ay, dx, dy)
        if chord is None:
            continue
        t1, t2 = max(chord[0], 0.0), min(chord[1], 1.0)
        if not t2 > t1 or (best is not None and t1 >= best[0]):
            continue
        # Deepest at the foot clamped to the chord's clipped piece
        # (geometry.intersect's graze rule; a piece ending inside is deepest at its end).
        depth = disk_piece_depth(cx, cy, r, a, b, t1, t2)
        starts_inside = float(np.hypot(ax - cx, ay - cy)) - r < -tol
        if depth > tol and not starts_inside:
            best = (t1, wall)
    if best is None:
        return None
    t, wall = best
    return WallEntry(t, (ax + t * dx, ay + t * dy), wall)


def first_wall(world: World, a: ArrayLike, b: ArrayLike) -> WallEntry | None:
    """The first point where the segment ``a -> b`` enters any wall of ``world``.

    Tangency (a graze) and sliding along an edge are not entries; the depth
    tolerance is ``1e-9 * world.scale``, and a segment starting inside a wall
    does not enter it (:func:`~motionlab.geometry.intersect.first_entry`'s
    rule). Circles are solved in closed form (one by one in scalar arithmetic
    when there are few, else in one vectorised step), polygons whose bounding
    box misses the segment's are skipped, and a convex world boundary is
    skipped when both ends lie inside it, so that a long m-line among many
    obstacles stays fast.

    Returns
    -------
    WallEntry or None
        ``t`` is the segment parameter in ``[0, 1]``; ``None`` for a free segment.
    """
    pa = np.asarray(a, dtype=float)
    pb = np.asarray(b, dtype=float)
    (ax, ay), (bx, by) = pa.tolist(), pb.tolist()
    lo = (min(ax, bx), min(ay, by))
    hi = (max(ax, bx), max(ay, by))
    index = _wall_index(world)
    # A chord of a convex boundary stays inside it: its outside is not entered.
    hull_free = (
        index.hull is not None
        and _in_convex(index.hull, (ax, ay))
        and _in_convex(index.hull, (bx, by))
    )
    tol = index.tol
    d = pb - pa
    dd = (bx - ax) * (bx - ax) + (by - ay) * (by - ay)
    best: WallEntry | None = None
    if len(index.circles) <= _FEW_CIRCLES and dd > 0:
        best = _first_circle_entry(index.circles, (ax, ay), (bx, by), tol)
    elif len(index.radii) and dd > 0:
        # Circles in closed form, all at once: the chord [t1, t2] of the
        # segment's line, clipped to [0, 1], is an entry when its deepest
        # point (the foot -qb / dd clamped to it) is deeper than tol (the
        # graze rule of geometry.intersect.first_entry).
        # The chords by circle_chord's stable roots, every circle at once (the
        # same operations, so the same t as first_entry).
        f = pa - index.centres
        qb = f[:, 0] * d[0] + f[:, 1] * d[1]
        qc = (f[:, 0] * f[:, 0] + f[:, 1] * f[:, 1]) - index.radii * index.radii
        disc = qb * qb - dd * qc
        q = -(qb + np.copysign(np.sqrt(np.maximum(disc, 0.0)), qb))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            other = np.where(q != 0, qc / np.where(q != 0, q, 1.0), -qb / dd)
        t1 = np.maximum(np.minimum(q / dd, other), 0.0)
        t2 = np.minimum(np.maximum(q / dd, other), 1.0)
        mid = pa + np.minimum(np.maximum(-qb / dd, t1), t2)[:, None] * d
        depth = index.radii - np.hypot(*(mid - index.centres).T)
        starts_inside = np.hypot(*f.T) - index.radii < -tol
        enters = (disc >= 0) & (t2 > t1) & (depth > tol) & ~starts_inside
        if enters.any():
            k = int(np.flatnonzero(enters)[np.argmin(t1[enters])])
            point = pa + t1[k] * d
            best = WallEntry(
                float(t1[k]), (float(point[0]), float(point[1])), int(index.circle_walls[k])
            )
    for wall, region, box in index.others:
        if wall == -1 and hull_free:
            continue
        if box is not None and (
            box[0] > hi[0] + tol
            or box[2] < lo[0] - tol
            or box[1] > hi[1] + tol
            or box[3] < lo[1] - tol
        ):
            continue  # bounding boxes apart: cannot meet
        crossing = first_entry(region, pa, pb, tol=tol)
        if crossing is not None and (best is None or crossing.t < best.t):
            best = WallEntry(crossing.t, crossing.point, wall)
    return best


def _in_sweep(arc: Arc, angles: FloatArray) -> tuple[BoolArray, FloatArray]:
    """Which polar ``angles`` the arc passes, and the arc length to the first pass."""
    turn = wrap_angle((angles - arc.start_angle) * math.copysign(1.0, arc.sweep))
    return np.asarray(turn <= abs(arc.sweep)), np.asarray(turn * arc.radius)


def _arc_boundary_lengths(arc: Arc, region: Region) -> FloatArray:
    """Arc lengths (from the arc's start) where the arc meets ``region``'s boundary."""
    shape = base_shape(region)
    c = np.asarray(arc.center)
    r = arc.radius
    if isinstance(shape, Circle):
        v = shape.center_array - c
        dist = math.hypot(v[0], v[1])
        if dist == 0 or dist > r + shape.radius or dist < abs(r - shape.radius):
            return np.empty(0)
        half = math.acos(
            max(-1.0, min(1.0, (r * r + dist * dist - shape.radius**2) / (2 * r * dist)))
        )
        phi = math.atan2(v[1], v[0])
        angles = np.array([phi - half, phi + half])
    else:
        starts, ends = polygon_edges(shape)
        e = ends - starts
        f = starts - c
        qa = np.einsum("ij,ij->i", e, e)
        qb = np.einsum("ij,ij->i", f, e)
        qc = np.einsum("ij,ij->i", f, f) - r * r
        disc = qb * qb - qa * qc
        ok = disc >= 0
        root = np.sqrt(np.where(ok, disc, 0.0))
        ts = np.concatenate([(-qb - root) / qa, (-qb + root) / qa])
        ok2 = np.concatenate([ok, ok]) & (ts >= 0) & (ts <= 1)
        pts = np.concatenate([starts, starts]) + ts[:, None] * np.concatenate([e, e])
        pts = pts[ok2] - c
        angles = np.arctan2(pts[:, 1], pts[:, 0])
    # Every lap of a long arc meets the boundary at the same angles.
    _, first = _in_sweep(arc, angles)
    lap = TWO_PI * r
    laps = np.arange(math.floor(arc.length / lap) + 1) * lap
    lengths = (first[:, None] + laps[None, :]).ravel()
    return np.asarray(lengths[lengths <= arc.length])


def _arc_parts(arc: Arc, region: Region) -> tuple[FloatArray, FloatArray]:
    """Cuts ``(K + 1,)`` of ``[0, arc.length]`` at the boundary meetings and the parts' middles."""
    cuts = np.unique(np.concatenate([[0.0, arc.length], _arc_boundary_lengths(arc, region)]))
    cuts = cuts[(cuts >= 0) & (cuts <= arc.length)]
    if len(cuts) < 2:
        cuts = np.array([0.0, arc.length])
    return cuts, 0.5 * (cuts[:-1] + cuts[1:])


def first_wall_on_arc(world: World, arc: Arc, tol: float | None = None) -> WallEntry | None:
    """The first point where ``arc`` enters any wall of ``world`` (deeper than ``tol``).

    The arc is cut wherever it meets a wall's boundary (circle-circle and
    circle-edge intersections, closed form); between cuts it lies on one side,
    so each part's middle decides it. An arc starting inside a wall enters
    it at its start (``t = 0``).

    Returns
    -------
    WallEntry or None
        ``t`` is the arc length from the arc's start.
    """
    limit = _tolerance(world, tol)
    best: WallEntry | None = None
    for wall, region in world.walls:
        if arc.length == 0:
            depth = signed_distance(region, np.asarray(arc.start))
            if float(depth) < -limit:
                return WallEntry(0.0, arc.start, wall)
            continue
        cuts, mids = _arc_parts(arc, region)
        inside = signed_distance(region, arc.point_at(mids)) < -limit
        if inside.any():
            s = float(cuts[int(np.argmax(inside))])
            if best is None or s < best.t:
                p = arc.point_at(s)
                best = WallEntry(s, (float(p[0]), float(p[1])), wall)
    return best


# ------------------------------------------------------------------- pieces
@dataclass(frozen=True, slots=True)
class PieceClearance:
    """The least clearance over a piece: ``value`` at ``point``, against ``wall``.

    Parameters
    ----------
    value : float
        A signed distance (negative: the piece enters ``wall`` that deep).
    point : (float, float)
        Where on the piece it is attained.
    wall : int or None
        The obstacle index (``-1``: the boundary); ``None`` in an empty
        unbounded world (``value = inf``).
    """

    value: float
    point: tuple[float, float]
    wall: int | None


def _segment_segment(
    a: FloatArray, b: FloatArray, p: FloatArray, q: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Distance ``(S, E)`` between segments ``a[s] b[s]`` and ``p[e] q[e]``, and the point on the
    first segment ``(S, E, 2)`` where it is reached."""
    d = (b - a)[:, None, :]
    e = (q - p)[None, :, :]
    w = p[None, :, :] - a[:, None, :]
    cross = d[..., 0] * e[..., 1] - d[..., 1] * e[..., 0]
    # A subnormal cross product (an end point a subnormal away from an
    # edge's line) overflows the quotient to inf: no crossing, as it should.
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t = (w[..., 0] * e[..., 1] - w[..., 1] * e[..., 0]) / cross
        u = (w[..., 0] * d[..., 1] - w[..., 1] * d[..., 0]) / cross
    crossing = (cross != 0) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    best = np.where(crossing, 0.0, np.inf)
    where = a[:, None, :] + np.where(crossing, t, 0.0)[..., None] * d

    def project(x: FloatArray, y0: FloatArray, y1: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Distance from points ``x`` to segments ``y0 y1`` and the foot, broadcast."""
        _, foot = segment_projection(x, y0, y1)
        return np.asarray(np.hypot(*np.moveaxis(x - foot, -1, 0))), foot

    a3, b3 = a[:, None, :], b[:, None, :]
    p3, q3 = p[None, :, :], q[None, :, :]
    shape = (*best.shape, 2)
    for x, on_first in ((a3, True), (b3, True), (p3, False), (q3, False)):
        if on_first:
            dist, _ = project(np.broadcast_to(x, shape), np.broadcast_to(p3, shape), q3)
            at = np.broadcast_to(x, shape)
        else:
            dist, at = project(np.broadcast_to(x, shape), np.broadcast_to(a3, shape), b3)
        closer = dist < best
        best = np.where(closer, dist, best)
        where = np.where(closer[..., None], at, where)
    return best, where


def _arc_point_distance(arc: Arc, x: FloatArray) -> tuple[float, FloatArray]:
    """Distance from point ``x`` to ``arc`` and the arc point reaching it (closed form)."""
    c = np.asarray(arc.center)
    v = x - c
    cands = [np.asarray(arc.start), np.asarray(arc.end)]
    if np.any(v):
        passed, _ = _in_sweep(arc, np.array([math.atan2(v[1], v[0])]))
        if passed[0]:
            cands.append(c + arc.radius * v / math.hypot(v[0], v[1]))
    dists = [math.hypot(*(p - x)) for p in cands]
    k = int(np.argmin(dists))
    return dists[k], cands[k]


def _arc_segment_distance(arc: Arc, p: FloatArray, q: FloatArray) -> tuple[float, FloatArray]:
    """Distance between ``arc`` and segment ``p q`` and the arc point reaching it (closed form).

    Candidates: the meetings (distance 0), the arc's ends against the segment,
    the segment's ends against the arc, and the arc point on the perpendicular
    from the centre to the segment's line (the only interior critical pair).
    """
    c = np.asarray(arc.center)
    best, where = math.inf, np.asarray(arc.start)
    for end in (np.asarray(arc.start), np.asarray(arc.end)):
        dist = float(_segment_point_distance(p[None], q[None], end)[0])
        if dist < best:
            best, where = dist, end
    for x in (p, q):
        dist, at = _arc_point_distance(arc, x)
        if dist < best:
            best, where = dist, at
    e = q - p
    ee = float(e @ e)
    if ee > 0:
        lam = float((c - p) @ e) / ee
        foot = p + lam * e
        v = foot - c
        if 0 <= lam <= 1 and np.any(v):
            passed, _ = _in_sweep(arc, np.array([math.atan2(v[1], v[0])]))
            if passed[0]:
                at = c + arc.radius * v / math.hypot(v[0], v[1])
                dist = abs(math.hypot(v[0], v[1]) - arc.radius)
                if dist < best:
                    best, where = dist, at
        # Meetings of the circle and the segment inside the sweep.
        f = p - c
        qb = float(f @ e)
        qc = float(f @ f) - arc.radius**2
        disc = qb * qb - ee * qc
        if disc >= 0:
            for t in ((-qb - math.sqrt(disc)) / ee, (-qb + math.sqrt(disc)) / ee):
                if 0 <= t <= 1:
                    m = p + t * e - c
                    passed, _ = _in_sweep(arc, np.array([math.atan2(m[1], m[0])]))
                    if passed[0]:
                        return 0.0, c + m
    return best, where


def _deepest(region: Region, points: FloatArray) -> tuple[float, FloatArray]:
    depth = signed_distance(region, points)
    k = int(np.argmin(depth))
    return float(depth[k]), points[k]


def _segments_clearance(
    region: Region, a: FloatArray, b: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Least signed distance ``(S,)`` over each segment ``a[s] -> b[s]`` to ``region`` and where."""
    shape = base_shape(region)
    if isinstance(shape, Circle):
        c = shape.center_array
        _, near = segment_projection(c, a, b)
        if isinstance(region, Outside):
            # The disk is convex: the farther end point is the least clear.
            da, db = np.hypot(*(a - c).T), np.hypot(*(b - c).T)
            far = np.where((db > da)[:, None], b, a)
            return shape.radius - np.maximum(da, db), far
        return np.hypot(*(near - c).T) - shape.radius, near
    starts, ends = polygon_edges(shape)
    value = np.empty(len(a))
    point = np.empty((len(a), 2))
    # Chunks keep the (segments x edges) work arrays small.
    chunk = max(1, 100_000 // len(starts))
    for lo in range(0, len(a), chunk):
        dist, where = _segment_segment(a[lo : lo + chunk], b[lo : lo + chunk], starts, ends)
        k = np.argmin(dist, axis=1)
        rows = np.arange(len(k))
        value[lo : lo + chunk] = dist[rows, k]
        point[lo : lo + chunk] = where[rows, k]
    enters = segments_enter(region, a, b, tol=0.0)
    for s in np.flatnonzero(enters | (value == 0)).tolist():
        t = np.linspace(0.0, 1.0, 65)
        depth, at = _deepest(region, a[s] + t[:, None] * (b[s] - a[s]))
        if depth < value[s]:
            value[s], point[s] = depth, at
    return value, point


def _arc_clearance(region: Region, arc: Arc) -> tuple[float, FloatArray]:
    """Least signed distance over ``arc`` to ``region`` and where."""
    shape = base_shape(region)
    c = np.asarray(arc.center)
    if isinstance(shape, Circle):
        v = shape.center_array - c
        angles = np.empty(0)
        if np.any(v):
            phi = math.atan2(v[1], v[0])
            # Nearest to an obstacle's centre; farthest from a boundary's.
            angles = np.array([phi + math.pi if isinstance(region, Outside) else phi])
        passed, lengths = _in_sweep(arc, angles)
        s = np.concatenate([[0.0, arc.length], lengths[passed]])
        pts = arc.point_at(s)
        return _deepest(region, pts)
    if arc.length == 0:
        return _deepest(region, np.asarray([arc.start]))
    starts, ends = polygon_edges(shape)
    best, where = math.inf, np.asarray(arc.start)
    for p, q in zip(starts, ends, strict=True):
        dist, at = _arc_segment_distance(arc, p, q)
        if dist < best:
            best, where = dist, at
    cuts, mids = _arc_parts(arc, region)
    inside = signed_distance(region, arc.point_at(mids)) < 0
    for k in np.flatnonzero(inside).tolist():
        s = np.linspace(cuts[k], cuts[k + 1], 65)
        depth, at = _deepest(region, arc.point_at(s))
        if depth < best:
            best, where = depth, at
    return best, where


def piece_clearance(world: World, piece: Piece) -> PieceClearance:
    """The least clearance over ``piece`` (a Segment or Arc) to the walls of ``world``.

    Exact for every piece in free space (see the module notes); a negative
    value says the piece enters a wall that deep.
    """
    return _clearances(world, [piece])[0]


def _clearances(world: World, pieces: Sequence[Piece]) -> list[PieceClearance]:
    """:func:`piece_clearance` for many pieces, segments vectorised per wall."""
    out: list[PieceClearance] = [
        PieceClearance(math.inf, (float(p.start[0]), float(p.start[1])), None) for p in pieces
    ]
    seg_index = [k for k, p in enumerate(pieces) if isinstance(p, Segment)]
    a = np.array([pieces[k].start for k in seg_index], dtype=float).reshape(-1, 2)
    b = np.array([pieces[k].end for k in seg_index], dtype=float).reshape(-1, 2)
    for wall, region in world.walls:
        if seg_index:
            values, points = _segments_clearance(region, a, b)
            for k, value, point in zip(seg_index, values.tolist(), points, strict=True):
                if value < out[k].value:
                    out[k] = PieceClearance(value, (float(point[0]), float(point[1])), wall)
        for k, piece in enumerate(pieces):
            if isinstance(piece, Arc):
                value, point = _arc_clearance(region, piece)
                if value < out[k].value:
                    out[k] = PieceClearance(value, (float(point[0]), float(point[1])), wall)
    return out


@dataclass(frozen=True, slots=True)
class PathCheck:
    """What :func:`check_path` found; ``bool(check)`` is ``check.ok``.

    Parameters
    ----------
    ok : bool
        Every rule holds.
    clearance : float
        The least signed distance from the path to any wall (``inf`` with no
        walls); negative inside a wall.
    where : (x, y) or None
        The path point where ``clearance`` is reached.
    piece : int or None
        Index of the piece holding ``where``.
    wall : int or None
        The wall concerned (obstacle index, ``-1`` the boundary).
    tol : float
        The tolerance used: ``1e-9 * world.scale`` by default.
    problems : tuple of str
        One line per broken rule (empty when ``ok``).
    """

    ok: bool
    clearance: float
    where: tuple[float, float] | None
    piece: int | None
    wall: int | None
    tol: float
    problems: tuple[str, ...] = ()

    def __bool__(self) -> bool:
        return self.ok

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping."""
        from motionlab.jsonable import to_jsonable

        return {
            "ok": self.ok,
            "clearance": to_jsonable(self.clearance),
            "where": None if self.where is None else list(self.where),
            "piece": self.piece,
            "wall": self.wall,
            "tol": self.tol,
            "problems": list(self.problems),
        }


def check_path(world: World, result: PlanResult, *, tol: float | None = None) -> PathCheck:
    """Verify a planner's result exactly on its pieces.

    The rules: every piece is free of every obstacle and inside the boundary
    (touching within ``tol`` is allowed: tangency is a touch), the path starts
    at ``world.start``, consecutive pieces meet, and a ``reached`` path ends
    at ``world.goal`` -- each within ``tol`` (the goal within the planner's
    own goal tolerance ``result.params['tol']`` where it has one: the
    descents stop near the goal).

    Parameters
    ----------
    world : World
        The world the result was planned in (with a start, and a goal).
    result : PlanResult
        A planar path (not a configuration-space one).
    tol : float, optional
        Distance tolerance; ``1e-9 * world.scale`` by default (DESIGN.md 7).

    Returns
    -------
    PathCheck
        ``ok``, the worst clearance and where it is (piece, point, wall), and
        one line per broken rule.

    Examples
    --------
    >>> import motionlab as ml
    >>> world = ml.default_world()
    >>> report = ml.check_path(world, ml.plan("bug2", world))
    >>> report.ok, round(report.clearance, 12)
    (True, 0.0)
    """
    from motionlab.planners.result import PlanResult
    from motionlab.worlds import World

    if not isinstance(world, World):
        raise ParameterError(f"world: expected a World, got {type(world).__name__}")
    if not isinstance(result, PlanResult):
        raise ParameterError(f"result: expected a PlanResult, got {type(result).__name__}")
    if result.planner == "cspace-path":
        raise ParameterError(
            "result: a configuration-space path (planner 'cspace-path') is not a planar path"
        )
    limit = _tolerance(world, tol)
    start, goal = world.require_start_goal()
    pieces = result.pieces
    problems: list[str] = []
    if not pieces:
        return PathCheck(False, math.inf, None, None, None, limit, ("the result has no pieces",))
    if math.dist(pieces[0].start, start) > limit:
        problems.append(f"starts at {list(pieces[0].start)}, not at the start {list(start)}")
    for k in range(1, len(pieces)):
        gap = math.dist(pieces[k - 1].end, pieces[k].start)
        if gap > limit:
            problems.append(f"pieces {k - 1} and {k} are {gap:.3g} apart")
    # Descents stop within their own goal tolerance (recorded as params['tol']).
    own = result.params.get("tol")
    reach = max(limit, float(own)) if isinstance(own, (int, float)) else limit
    if result.status.value == "reached" and math.dist(pieces[-1].end, goal) > reach:
        problems.append(f"is 'reached' but ends at {list(pieces[-1].end)}, not at the goal")
    found = _clearances(world, pieces)
    k = int(np.argmin([c.value for c in found]))
    worst = found[k]
    if worst.value < -limit:
        name = "the boundary" if worst.wall == -1 else f"obstacle {worst.wall}"
        problems.append(
            f"piece {k} ({pieces[k].kind}) enters {name} {-worst.value:.3g} deep "
            f"at {list(worst.point)}"
        )
    return PathCheck(
        not problems,
        worst.value,
        worst.point,
        k,
        worst.wall,
        limit,
        tuple(problems),
    )


# -------------------------------------------------------------- arm motions
def motions_are_free(world: World, a: ArrayLike, b: ArrayLike, delta: float) -> BoolArray:
    """Whether each straight arm motion from ``a[m]`` to ``b[m]`` (unwrapped) is collision-free.

    All motions are checked in one vectorised call of the exact kernel
    (:func:`~motionlab.cspace.intervals.collides_many`) at samples at most
    ``delta`` apart in each joint, with the links widened by the swept-volume
    margins of a box of side ``delta`` (``l1 delta / 2`` and
    ``l1 delta / 2 + l2 delta``, as in :mod:`motionlab.cspace.certify`): each
    configuration of the motion is within ``delta / 2`` of a sample in each
    joint, so ``True`` certifies the whole motion.

    Parameters
    ----------
    world : World
        With an arm.
    a, b : (M, 2) array_like
        Ends of the motions ``a + t (b - a)``, ``t`` in ``[0, 1]``.
    delta : float
        Largest joint step between checked samples (radians).

    Returns
    -------
    (M,) bool ndarray
    """
    from motionlab.cspace.arm import require_arm
    from motionlab.cspace.intervals import collides_many

    arm = require_arm(world)
    pa = np.asarray(a, dtype=float).reshape(-1, 2)
    d = np.asarray(b, dtype=float).reshape(-1, 2) - pa
    if len(pa) == 0:
        return np.zeros(0, dtype=bool)
    counts = np.maximum(1, np.ceil(np.abs(d).max(axis=1) / delta)).astype(int)
    owner = np.repeat(np.arange(len(pa)), counts)
    first = np.cumsum(counts) - counts
    t = (np.arange(int(counts.sum())) - first[owner] + 0.5) / counts[owner]
    samples = pa[owner] + t[:, None] * d[owner]
    l1, l2 = arm.links
    margins = (arm.width + l1 * delta / 2, arm.width + l1 * delta / 2 + l2 * delta)
    hit = collides_many(world, samples, widths=margins).any(axis=1)
    return ~np.logical_or.reduceat(hit, first)


def motion_is_free(world: World, a: ArrayLike, b: ArrayLike, delta: float) -> bool:
    """Whether the straight arm motion from ``a`` to ``b`` (unwrapped) is collision-free.

    One motion of :func:`motions_are_free`.

    Parameters
    ----------
    world : World
        With an arm.
    a, b : (2,) sequence of float
        Configurations; the motion is ``a + t (b - a)``, ``t`` in ``[0, 1]``.
    delta : float
        Largest joint step between checked samples (radians).
    """
    pa, pb = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return bool(motions_are_free(world, pa[None], pb[None], delta)[0])


def motions_hit(world: World, a: FloatArray, b: FloatArray, spacing: float) -> BoolArray:
    """Whether some sample (at most ``spacing`` apart) of each arm motion collides, exactly.

    A hit proves the motion collides, so :func:`motions_are_free` would
    reject it too: a cheap first filter with the same answers.
    """
    from motionlab.cspace.intervals import collides_many

    d = b - a
    counts = np.maximum(1, np.ceil(np.abs(d).max(axis=1) / spacing)).astype(int) + 1
    owner = np.repeat(np.arange(len(a)), counts)
    first = np.cumsum(counts) - counts
    t = (np.arange(int(counts.sum())) - first[owner]) / (counts[owner] - 1)
    hit = collides_many(world, a[owner] + t[:, None] * d[owner]).any(axis=1)
    return np.logical_or.reduceat(hit, first)
