"""The exact shortest path: Dijkstra over the reduced (tangent) visibility graph.

Among disjoint circles and polygons a shortest path is a chain of straight
segments, each tangent to the obstacles it leaves and reaches, joined by arcs
of the circles it wraps and by polygon vertices it turns round (Lozano-Pérez &
Wesley 1979; for circles, the tangent graph of Chen & Wang and of Kim et al.,
see Latombe 1991, ch. 4). The graph here has

* nodes: start, goal, the polygon vertices a shortest path can turn round
  (vertices where the boundary turns left when walked with the forbidden
  region on the left: convex shell vertices, reflex vertices of holes and
  reflex vertices of a polygon world boundary), and the tangent points on
  circles;
* segment edges: bitangents between circles (two outer, two inner), tangents
  from start, goal and vertices to circles, and vertex/start/goal pairs whose
  line supports the boundary at each vertex end (both of its neighbours on
  one side: any other line could cut the corner, so it carries no shortest
  path), each kept only when it enters no wall
  (:func:`~motionlab.geometry.segments_enter`). For a convex obstacle only
  its edges pair its own corners (no other chord supports it at both ends),
  and its corners meet every other point through the supporting (tangent)
  test: a point sees two supporting corners of a convex polygon, two convex
  polygons have four common supporting lines. A segment supporting a convex
  obstacle at its own corner has the whole obstacle on one side, so it is
  not tested against that obstacle. A regular 1000-gon thus gives about
  1000 candidates, where all vertex pairs would be 500 000;
* arc edges: between consecutive tangent points on one circle, weight
  ``r * dtheta``. A circle's rim is free: obstacles are disjoint and strictly
  inside the boundary.

A disk world boundary never carries a shortest path (its inside is convex),
so it contributes no nodes, only the collision test.

On small worlds NumPy's per-call overhead, not the geometry, would set the
cost: so start and goal among a few circles (the common case of a
benchmark) are built one tangent at a time in scalar arithmetic, and a
graph of up to a thousand edges is searched by A* (the straight-line
distance to the goal as the estimate, which no edge beats) with a binary
heap in Python; the vectorised build and Dijkstra on a sparse matrix take
the rest. Both pairs give the same graph and the same optimum (a test
holds them together).

References
----------
.. [1] T. Lozano-Pérez and M. A. Wesley, "An algorithm for planning
   collision-free paths among polyhedral obstacles", Comm. ACM 22(10), 1979,
   doi:10.1145/359156.359164.
.. [2] J.-C. Latombe, *Robot Motion Planning*, Kluwer, 1991, ch. 4.
.. [3] P. E. Hart, N. J. Nilsson and B. Raphael, "A formal basis for the
   heuristic determination of minimum cost paths", IEEE Trans. Systems
   Science and Cybernetics 4(2), 1968, doi:10.1109/TSSC.1968.300136.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.angles import TWO_PI, wrap_angle
from motionlab.geometry.intersect import (
    disk_piece_depth,
    round_segment_enters,
    segments_enter,
    segments_enter_circles,
)
from motionlab.geometry.pieces import Arc, Piece, Segment, pieces_length
from motionlab.geometry.prepared import shapely_polygon
from motionlab.geometry.shapes import Circle, Outside, Point, Polygon, Region, base_shape
from motionlab.planners._checks import check_max_steps
from motionlab.planners.result import PlanResult, Status
from motionlab.worlds import World, check_world

__all__ = ["shortest_length", "shortest_path"]

FloatArray = NDArray[np.float64]


def _turning_vertices(region: Region) -> list[tuple[FloatArray, FloatArray, FloatArray]]:
    """Per ring, the vertices a shortest path may turn round (see module notes).

    Each ring gives ``(vertices, previous, following)``, three ``(K, 2)``
    arrays: the turning vertices and their two neighbours along the ring.
    """
    if isinstance(region, Circle) or (
        isinstance(region, Outside) and isinstance(region.shape, Circle)
    ):
        return []
    target = base_shape(region)
    assert isinstance(target, Polygon)
    out = []
    for ring in target.rings:
        # Stored rings keep the polygon's material on the left; a world
        # boundary's material is outside, so its ring is walked backwards.
        v = ring[::-1] if isinstance(region, Outside) else ring
        before = np.roll(v, 1, axis=0)
        after = np.roll(v, -1, axis=0)
        incoming = v - before
        outgoing = after - v
        cross = incoming[:, 0] * outgoing[:, 1] - incoming[:, 1] * outgoing[:, 0]
        turning = cross > 0
        out.append((v[turning], before[turning], after[turning]))
    return out


def _candidate_pairs(groups: list[tuple[NDArray[np.int_], bool]]) -> tuple[NDArray[np.int_], ...]:
    """Point pairs ``(a, b)`` that may carry a segment of a shortest path.

    ``groups`` partitions the points: each convex obstacle's vertices (in
    ring order, flagged ``True``) and the rest. Within a convex polygon only
    its edges can support it at both ends (any other chord has one of each
    end's neighbours on either side), so a polygon of ``n`` vertices gives
    ``n`` pairs, not ``n^2 / 2``; pairs across groups and within the rest
    are all candidates (the supporting test then keeps, from each point,
    the two tangent corners of a convex polygon).
    """
    firsts: list[NDArray[np.int_]] = []
    seconds: list[NDArray[np.int_]] = []
    for k, (members, convex) in enumerate(groups):
        if convex:
            firsts.append(members)
            seconds.append(np.roll(members, -1))
        else:
            a, b = np.triu_indices(len(members), k=1)
            firsts.append(members[a])
            seconds.append(members[b])
        for other, _ in groups[k + 1 :]:
            firsts.append(np.repeat(members, len(other)))
            seconds.append(np.tile(other, len(members)))
    return np.concatenate(firsts), np.concatenate(seconds)


def _pair_count(groups: list[tuple[NDArray[np.int_], bool]]) -> int:
    """How many pairs :func:`_candidate_pairs` gives for ``groups``, without building them."""
    sizes = [len(members) for members, _ in groups]
    within = sum(len(m) if convex else len(m) * (len(m) - 1) // 2 for m, convex in groups)
    total = sum(sizes)
    across = (total * total - sum(n * n for n in sizes)) // 2
    return within + across


def _supporting(
    p: FloatArray, before: FloatArray, after: FloatArray, q: FloatArray
) -> NDArray[np.bool_]:
    """Whether each line ``p[k] -> q[k]`` supports the boundary at corner ``p[k]``.

    A shortest path turns round a corner only along a line that leaves both
    of the corner's neighbours on one side (or on the line): otherwise it
    could cut the corner. Start and goal, given with both neighbours equal to
    themselves, support every line. All arrays are ``(K, 2)``.
    """
    w = q - p
    side_before = w[:, 0] * (before[:, 1] - p[:, 1]) - w[:, 1] * (before[:, 0] - p[:, 0])
    side_after = w[:, 0] * (after[:, 1] - p[:, 1]) - w[:, 1] * (after[:, 0] - p[:, 0])
    return np.asarray(side_before * side_after >= 0)


# Point pairs the candidate scan may look at per unit of budget: the scan
# costs a few vectorised products per pair, a collision check far more.
PAIRS_PER_STEP = 64

# The pre-filter's margin, in units of the tolerance: a point of the eroded
# polygon is at least DEEP * cos(pi / (4 * QUAD_SEGS)) * tol > tol inside.
DEEP = 3.0
QUAD_SEGS = 8


@lru_cache(maxsize=256)
def _deep_core(region: Polygon | Outside, tol: float) -> Any:
    """The prepared GEOS set of points deeper than ``2 tol`` in ``region``'s forbidden set.

    For a polygon, the polygon eroded by ``DEEP * tol``; for a polygon world
    boundary, the boundary polygon dilated by as much (its outside is the
    deep set). GEOS draws round joins as chords with their ends on the
    offset arc, so the set drawn lies within the exact offset's distance
    ``DEEP * tol * cos(pi / (4 QUAD_SEGS))`` of the boundary, never nearer.
    """
    import shapely

    shape = base_shape(region)
    assert isinstance(shape, Polygon)
    grow = DEEP * tol if isinstance(region, Outside) else -DEEP * tol
    core = shapely.buffer(shapely_polygon(shape), grow, quad_segs=QUAD_SEGS)
    shapely.prepare(core)
    return core


def _walls_entered(region: Region, a: FloatArray, b: FloatArray, tol: float) -> NDArray[np.bool_]:
    """:func:`~motionlab.geometry.segments_enter`, with GEOS pre-filters for polygons.

    Most candidate chords of a many-vertex polygon cut deep through it; the
    exact test cuts each at every edge crossing and measures every piece
    (``O(crossings * edges)`` per segment). Prepared GEOS predicates (an edge
    index, robust orientation tests on the given coordinates) decide the
    clear cases first: a segment meeting the deep core (:func:`_deep_core`)
    enters; one whose interior misses the forbidden interior altogether
    (``touches``/``disjoint``, or ``covered_by`` the boundary polygon) does
    not. Only the rest, which reach into the region less than ``DEEP * tol``,
    go through the exact test, whose tolerance rule decides them.
    """
    if isinstance(base_shape(region), Circle) or len(a) == 0:
        return segments_enter(region, a, b, tol=tol)
    import shapely

    shape = base_shape(region)
    assert isinstance(shape, Polygon)
    core = _deep_core(region, tol)
    polygon = shapely_polygon(shape)
    outside = isinstance(region, Outside)
    mid = 0.5 * (a + b)
    enters = shapely.contains_xy(core, mid[:, 0], mid[:, 1]) != outside
    rest = np.flatnonzero(~enters)
    lines = shapely.linestrings(np.stack([a[rest], b[rest]], axis=1))
    if outside:
        enters[rest] = ~shapely.covered_by(lines, core)
    else:
        enters[rest] = shapely.intersects(core, lines)
    # The clear test runs on the few shallow segments only: GEOS's relate
    # over a chord that crosses many edges is slow.
    shallow = ~enters[rest]
    rest, lines = rest[shallow], lines[shallow]
    if outside:
        clear = shapely.covered_by(lines, polygon)
    else:
        clear = shapely.disjoint(polygon, lines) | shapely.touches(polygon, lines)
    unsure = rest[~clear]
    enters[unsure] = segments_enter(region, a[unsure], b[unsure], tol=tol)
    return np.asarray(enters)


def _circle_arrays(world: World) -> tuple[NDArray[np.int_], FloatArray, FloatArray]:
    """The circular obstacles' indices, centres ``(M, 2)`` and radii ``(M,)``."""
    circles = [(i, o) for i, o in enumerate(world.obstacles) if isinstance(o, Circle)]
    index = np.array([i for i, _ in circles], dtype=int)
    centres = np.array([c.center for _, c in circles], dtype=np.float64).reshape(-1, 2)
    radii = np.array([c.radius for _, c in circles], dtype=np.float64)
    return index, centres, radii


def _segments_free(world: World, g: _Graph, a: FloatArray, b: FloatArray) -> NDArray[np.bool_]:
    """Whether each candidate segment ``a[k] -> b[k]`` of ``g`` enters no wall.

    All circles are tested in one vectorised step; each polygon wall then
    tests the segments still free, except those supporting it at one of
    its own corners when it is convex (the whole obstacle lies on one side).
    """
    tol = 1e-9 * world.scale
    _, centres, radii = g.circles
    free = ~segments_enter_circles(centres, radii, a, b, tol=tol)
    si, sj = g.seg_i, g.seg_j
    for index, region in world.walls:
        if isinstance(region, Circle) or _chords_of(region, a, b):
            continue
        open_ = np.flatnonzero(free & (g.hull[si] != index) & (g.hull[sj] != index))
        free[open_] = ~_walls_entered(region, a[open_], b[open_], tol)
    return free


def _chords_of(region: Region, a: FloatArray, b: FloatArray) -> bool:
    """Whether ``region`` is a disk boundary and every segment end lies in its closed disk.

    The disk is convex, so no such segment enters its outside: the graze
    rule (the farther end more than ``tol`` outside,
    :func:`~motionlab.geometry.segments_enter`) cannot fire, as that end's
    distance from the centre, recomputed as ``a + 1 (b - a)``, exceeds the
    radius by a few ulps at most, where ``tol`` is ``1e-9`` times the
    world's scale. The test costs two vectorised distances instead of the
    graze rule's pass over every segment.
    """
    if not (isinstance(region, Outside) and isinstance(region.shape, Circle)):
        return False
    (cx, cy), r = region.shape.center, region.shape.radius
    return bool(
        np.all(np.hypot(a[:, 0] - cx, a[:, 1] - cy) <= r)
        and np.all(np.hypot(b[:, 0] - cx, b[:, 1] - cy) <= r)
    )


# Node kinds, as stored in _Graph.kind.
KINDS = ("start", "goal", "vertex", "tangent")
_VERTEX, _TANGENT = 2, 3
# The obstacle of a node on no wall (start and goal).
_NO_WALL = -2


def _point_tangents(
    points: FloatArray, centres: FloatArray, radii: FloatArray
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Polar angles (on each circle) of the two tangent points seen from each point.

    Returns ``theta`` ``(M, N, 2)`` for ``M`` circles and ``N`` points, and
    whether the point lies outside the circle (else it has no tangents).
    """
    rel = points[None, :, :] - centres[:, None, :]
    d = np.hypot(rel[..., 0], rel[..., 1])
    outside = d > radii[:, None]
    phi = np.arctan2(rel[..., 1], rel[..., 0])
    alpha = np.arccos(np.where(outside, radii[:, None] / np.where(outside, d, 1.0), 1.0))
    return np.stack([phi - alpha, phi + alpha], axis=-1), outside


def _bitangents(
    centres: FloatArray, radii: FloatArray
) -> tuple[NDArray[np.int_], NDArray[np.int_], FloatArray, FloatArray]:
    """The four bitangents of every pair of disjoint circles: circle pair and angles.

    Per pair ``(k, l)``, ``k < l``, in order: the two outer tangents (the
    same outward normal at both tangent points) and the two inner (cross)
    tangents (opposite normals). Returns the circles ``k``, ``l`` and the
    angles ``theta_k``, ``theta_l`` of each bitangent that exists.
    """
    k, other = np.triu_indices(len(radii), k=1)
    rel = centres[other] - centres[k]
    d = np.hypot(rel[:, 0], rel[:, 1])[:, None]
    phi = np.arctan2(rel[:, 1], rel[:, 0])[:, None]
    r1, r2 = radii[k, None], radii[other, None]
    # Per pair: outer, outer, inner, inner (cosine of the normal's offset).
    reach = np.concatenate([r1 - r2, r1 - r2, r1 + r2, r1 + r2], axis=1)
    exists = d > np.abs(reach)
    offset = np.arccos(np.where(exists, reach / np.where(exists, d, 1.0), 1.0))
    th1 = phi + offset * _BITANGENT_SIGN
    th2 = th1 + _BITANGENT_TURN
    pair = np.nonzero(exists)[0]
    return k[pair], other[pair], th1[exists], th2[exists]


# Per bitangent of a pair (outer +, outer -, inner +, inner -): the sign of
# the offset from the centre line, and the turn from the first circle's
# normal to the second's.
_BITANGENT_SIGN = np.array([1.0, -1.0, 1.0, -1.0])
_BITANGENT_TURN = np.array([0.0, 0.0, math.pi, math.pi])


def _on_circles(centres: FloatArray, radii: FloatArray, theta: FloatArray) -> FloatArray:
    """Points ``(..., 2)`` at polar angles ``theta`` on the circles ``centres``, ``radii``."""
    return np.stack(
        [centres[..., 0] + radii * np.cos(theta), centres[..., 1] + radii * np.sin(theta)],
        axis=-1,
    )


@dataclass(slots=True)
class _Graph:
    """Nodes and candidate segment edges of the tangent visibility graph, as arrays.

    Node ``k`` is at ``xy[k]``, of kind ``KINDS[kind[k]]``, on wall
    ``obstacle[k]`` (``_NO_WALL`` for start and goal), at polar angle
    ``angle[k]`` on its circle (tangent points). Start and goal are nodes 0
    and 1, then the turning vertices, then the tangent points.
    """

    xy: FloatArray
    kind: NDArray[np.int8]
    obstacle: NDArray[np.int_]
    angle: FloatArray
    seg_i: NDArray[np.int_]
    seg_j: NDArray[np.int_]
    # The convex obstacle whose corner each node is (-2: none): a candidate
    # segment supports such an obstacle at its own corner, so cannot enter it.
    hull: NDArray[np.int_]
    # Point pairs the supporting-line test scanned (or would have).
    pairs: int
    # The circular obstacles (_circle_arrays), for the collision test.
    circles: tuple[NDArray[np.int_], FloatArray, FloatArray]


# Up to this many circles, in a world with no polygon corner to turn round,
# the graph is built one tangent at a time in scalar arithmetic (the same
# formulas as the vectorised build), where NumPy's per-call overhead would
# dominate; and a graph of up to _FEW_EDGES edges is searched by A* with a
# heap in Python rather than by Dijkstra through a sparse matrix.
_FEW_CIRCLES = 8
_FEW_EDGES = 1000


def _build_few(world: World, start: Point, goal: Point) -> _Graph:
    """:func:`_build` for start and goal among few circles, in scalar arithmetic.

    The same nodes and candidate segments in the same order: start and
    goal, the tangents from each to each circle (circle, point, tangent),
    then the bitangents of each pair of circles. Start and goal have no
    corner, so every line through them supports it.
    """
    circles = _circle_arrays(world)
    index_of, centres, radii = circles
    rows = [(cx, cy, r) for (cx, cy), r in zip(centres.tolist(), radii.tolist(), strict=True)]
    xs, ys = [start[0], goal[0]], [start[1], goal[1]]
    circle_of: list[int] = []
    angle: list[float] = []
    seg_i, seg_j = [0], [1]
    for m, (cx, cy, r) in enumerate(rows):
        for p in (0, 1):
            for theta in _tangent_angles(xs[p], ys[p], cx, cy, r):
                seg_i.append(p)
                seg_j.append(len(xs))
                x, y = _circle_point(cx, cy, r, theta)
                xs.append(x)
                ys.append(y)
                circle_of.append(m)
                angle.append(theta)
    for k, (c1x, c1y, r1) in enumerate(rows):
        for other in range(k + 1, len(rows)):
            c2x, c2y, r2 = rows[other]
            for th1, th2 in _bitangent_angles(c1x, c1y, r1, c2x, c2y, r2):
                seg_i.append(len(xs))
                seg_j.append(len(xs) + 1)
                (x1, y1), (x2, y2) = (
                    _circle_point(c1x, c1y, r1, th1),
                    _circle_point(c2x, c2y, r2, th2),
                )
                xs += (x1, x2)
                ys += (y1, y2)
                circle_of += (k, other)
                angle += (th1, th2)
    extra = len(angle)
    return _Graph(
        np.column_stack((xs, ys)),
        np.array([0, 1] + [_TANGENT] * extra, dtype=np.int8),
        np.concatenate([np.full(2, _NO_WALL), index_of[circle_of]]),
        np.array([0.0, 0.0, *angle]),
        np.array(seg_i),
        np.array(seg_j),
        np.full(2 + extra, _NO_WALL),
        1,
        circles,
    )


def _tangent_angles(px: float, py: float, cx: float, cy: float, r: float) -> tuple[float, ...]:
    """Polar angles on a circle of the two tangent points seen from ``(px, py)``, in floats.

    :func:`_point_tangents`' formulas (``phi - alpha``, then ``phi + alpha``);
    none from a point on or inside the circle.
    """
    rx, ry = px - cx, py - cy
    d = math.hypot(rx, ry)
    if not d > r:
        return ()
    phi = math.atan2(ry, rx)
    alpha = math.acos(r / d)
    return phi - alpha, phi + alpha


def _bitangent_angles(
    c1x: float, c1y: float, r1: float, c2x: float, c2y: float, r2: float
) -> list[tuple[float, float]]:
    """The bitangents of two circles as angle pairs (on the first, on the second), in floats.

    Outer (+, -), then inner (+, -): :func:`_bitangents`' order and formulas
    (``phi + offset * sign``, then ``+ 0`` or ``+ pi`` on the second circle).
    """
    rx, ry = c2x - c1x, c2y - c1y
    d = math.hypot(rx, ry)
    phi = math.atan2(ry, rx)
    pairs = []
    if d > abs(r1 - r2):
        offset = math.acos((r1 - r2) / d)
        pairs += [(phi + offset, phi + offset), (phi - offset, phi - offset)]
    if d > abs(r1 + r2):
        offset = math.acos((r1 + r2) / d)
        pairs += [(phi + offset, phi + offset + math.pi), (phi - offset, phi - offset + math.pi)]
    return pairs


def _circle_point(cx: float, cy: float, r: float, theta: float) -> tuple[float, float]:
    """The point at polar angle ``theta`` on a circle, in floats (:func:`_on_circles`' formula)."""
    return cx + r * math.cos(theta), cy + r * math.sin(theta)


def _few(world: World) -> bool:
    """Start, goal and at most ``_FEW_CIRCLES`` circles, no corner to turn round.

    (A convex boundary has none: its inside is convex.)
    """
    return (
        len(world.obstacles) <= _FEW_CIRCLES
        and all(isinstance(o, Circle) for o in world.obstacles)
        and not any(len(v) for _, wall in world.walls for v, _, _ in _turning_vertices(wall))
    )


def _build(world: World, start: FloatArray, goal: FloatArray, max_pairs: int) -> _Graph:
    """All nodes and candidate segments (not yet checked for collisions).

    With more than ``max_pairs`` point pairs to scan, only the start, goal
    and vertex nodes are built and no segment (``pairs`` says how many
    there were).
    """
    ends = np.stack([start, goal]).astype(float)
    xy_parts, before_parts, after_parts = [ends], [ends], [ends]
    wall_parts = [np.full(2, _NO_WALL)]
    hull_parts = [np.full(2, _NO_WALL)]
    rest = [np.arange(2)]
    groups: list[tuple[NDArray[np.int_], bool]] = []
    count = 2
    for index, region in world.walls:
        rings = _turning_vertices(region)
        convex = (
            index >= 0
            and isinstance(region, Polygon)
            and len(region.rings) == 1
            and len(rings[0][0]) == len(region.rings[0])
        )
        for ring, prev, nxt in rings:
            members = np.arange(count, count + len(ring))
            count += len(ring)
            if convex:
                groups.append((members, True))
            else:
                rest.append(members)
            xy_parts.append(ring)
            before_parts.append(prev)
            after_parts.append(nxt)
            wall_parts.append(np.full(len(ring), index))
            hull_parts.append(np.full(len(ring), index if convex else _NO_WALL))
    groups.append((np.concatenate(rest), False))
    xy, xy_before, xy_after = (
        np.concatenate(part) for part in (xy_parts, before_parts, after_parts)
    )
    kind = np.full(count, _VERTEX, dtype=np.int8)
    kind[:2] = (0, 1)
    obstacle = np.concatenate(wall_parts)
    hull = np.concatenate(hull_parts)
    # Point pairs: only lines supporting the boundary at both corners can
    # carry a shortest path (a reduced visibility graph): from a point a
    # convex polygon shows 2 such corners, not all of them.
    pairs = _pair_count(groups)
    circles = _circle_arrays(world)
    if pairs > max_pairs:
        no_edge = np.zeros(0, dtype=int)
        return _Graph(xy, kind, obstacle, np.zeros(count), no_edge, no_edge, hull, pairs, circles)
    a, b = _candidate_pairs(groups)
    keep = _supporting(xy[a], xy_before[a], xy_after[a], xy[b])
    keep &= _supporting(xy[b], xy_before[b], xy_after[b], xy[a])
    if not len(circles[0]):
        # No circle: no tangent node (and none of the work that finds them).
        return _Graph(xy, kind, obstacle, np.zeros(count), a[keep], b[keep], hull, pairs, circles)
    seg_i, seg_j = [a[keep]], [b[keep]]
    index_of, centres, radii = circles
    # Tangents from every point to every circle, in the order (circle,
    # point, tangent), each kept when its line supports the point's corner.
    theta, outside = _point_tangents(xy, centres, radii)
    on = _on_circles(centres[:, None, None, :], radii[:, None, None], theta)
    grid = np.indices(theta.shape)
    ok = np.broadcast_to(outside[..., None], theta.shape)
    m, n, theta, on = grid[0][ok], grid[1][ok], theta[ok], on[ok]
    ok = _supporting(xy[n], xy_before[n], xy_after[n], on)
    m, n, theta, on = m[ok], n[ok], theta[ok], on[ok]
    tangents = count + np.arange(len(m))
    seg_i.append(n)
    seg_j.append(tangents)
    # Bitangents: two tangent nodes each, one per circle, joined by a segment.
    k1, k2, th1, th2 = _bitangents(centres, radii)
    first = count + len(m) + 2 * np.arange(len(k1))
    seg_i.append(first)
    seg_j.append(first + 1)
    circle_of = np.concatenate([m, np.stack([k1, k2], axis=1).reshape(-1)])
    angle_of = np.concatenate([theta, np.stack([th1, th2], axis=1).reshape(-1)])
    tangent_xy = _on_circles(centres[circle_of], radii[circle_of], angle_of)
    extra = len(circle_of)
    return _Graph(
        np.concatenate([xy, tangent_xy]),
        np.concatenate([kind, np.full(extra, _TANGENT, dtype=np.int8)]),
        np.concatenate([obstacle, index_of[circle_of]]),
        np.concatenate([np.zeros(count), angle_of]),
        np.concatenate(seg_i),
        np.concatenate(seg_j),
        np.concatenate([hull, np.full(extra, _NO_WALL)]),
        pairs,
        circles,
    )


def _arcs(
    world: World, g: _Graph, only: int | None = None
) -> tuple[NDArray[np.int_], NDArray[np.int_], FloatArray, NDArray[np.int_], FloatArray]:
    """Arc edges between angularly consecutive tangent points of each circle.

    Each arc runs counter-clockwise from its first node to its second through
    the angle ``gap`` (returned too, so that the path's arc turns exactly
    through the angle its weight was computed from). Returns the two nodes,
    the weight ``r * gap``, the circle's obstacle index and ``gap``. With
    ``only``, the arcs of that obstacle's circle alone (the same values:
    every operation is per node or within a circle).
    """
    nodes = np.flatnonzero(g.kind == _TANGENT)
    if only is not None:
        nodes = nodes[g.obstacle[nodes] == only]
    circle = g.obstacle[nodes]
    angles = wrap_angle(g.angle[nodes])
    order = np.lexsort((angles, circle))
    nodes, circle, angles = nodes[order], circle[order], angles[order]
    last = np.ones(len(nodes), dtype=bool)
    last[:-1] = circle[1:] != circle[:-1]
    first = np.ones(len(nodes), dtype=bool)
    first[1:] = last[:-1]
    group = np.cumsum(first) - 1
    heads = np.flatnonzero(first)
    # Counter-clockwise from each tangent point to its successor, the last
    # of a circle to its first once round; a circle with one point has none.
    successor = np.arange(1, len(nodes) + 1)
    successor[last] = heads[group[last]]
    gaps = (angles[successor] + np.where(last, TWO_PI, 0.0)) - angles
    keep = np.diff(np.append(heads, len(nodes)))[group] >= 2
    radius = np.array([o.radius if isinstance(o, Circle) else 0.0 for o in world.obstacles])
    circle, gaps = circle[keep], gaps[keep]
    return nodes[keep], nodes[successor][keep], radius[circle] * gaps, circle, gaps


def _search(
    n: int, ei: NDArray[np.int_], ej: NDArray[np.int_], ew: FloatArray
) -> tuple[list[int], list[int]] | None:
    """Dijkstra from node 0 to node 1 over the undirected edges ``ei[e] - ej[e]``.

    Returns the node sequence and the edge taken at each step (the lightest
    of parallel edges), or ``None`` when node 1 is not reached.
    """
    # Imported here: SciPy's sparse graphs take a second to import, and small
    # graphs (a benchmark's worlds) never need them (_search_few).
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    # Both directions; for each ordered pair keep the lightest edge (two
    # tangent points on a circle are joined by two arcs).
    src = np.concatenate([ei, ej])
    dst = np.concatenate([ej, ei])
    weight = np.concatenate([ew, ew])
    edge = np.concatenate([np.arange(len(ei)), np.arange(len(ei))])
    order = np.lexsort((weight, dst, src))
    src, dst, weight, edge = src[order], dst[order], weight[order], edge[order]
    first = np.ones(len(src), dtype=bool)
    first[1:] = (src[1:] != src[:-1]) | (dst[1:] != dst[:-1])
    src, dst, weight, edge = src[first], dst[first], weight[first], edge[first]
    # Coincident tangent points give zero-length edges, which a sparse matrix
    # would drop; a tiny floor keeps them (the length is re-summed exactly).
    # The pairs are sorted by source, then target: the CSR rows directly.
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(src, minlength=n), out=indptr[1:])
    matrix = csr_matrix((np.maximum(weight, 1e-300), dst, indptr), shape=(n, n))
    dist, pred = dijkstra(matrix, directed=True, indices=0, return_predecessors=True)
    if not math.isfinite(float(dist[1])):
        return None
    sequence = [1]
    while sequence[-1] != 0:
        sequence.append(int(pred[sequence[-1]]))
    sequence.reverse()
    # Each step's edge, found among the sorted (source, target) pairs.
    hops = np.array(sequence)
    used = edge[np.searchsorted(src * n + dst, hops[:-1] * n + hops[1:])]
    return sequence, used.tolist()


def _search_few(
    n: int, ei: NDArray[np.int_], ej: NDArray[np.int_], ew: FloatArray, to_goal: FloatArray
) -> tuple[list[int], list[int]] | None:
    """:func:`_search` for a small graph: A* with a binary heap, in Python.

    ``to_goal[k]`` is the straight-line distance from node ``k`` to the goal:
    no edge is shorter than the chord between its ends (an arc's length
    ``r * gap`` is at least ``2 r sin(gap / 2)``), so the estimate is
    consistent and the first time the goal leaves the heap its distance is
    the optimum, the same as Dijkstra's (ties between equally short routes
    may be broken differently). Nodes farther from the goal than the optimum
    allows are never expanded. The edge reaching each node is recorded as
    it is relaxed.
    """
    adjacent: list[list[tuple[int, float, int]]] = [[] for _ in range(n)]
    for e, (i, j, w) in enumerate(zip(ei.tolist(), ej.tolist(), ew.tolist(), strict=True)):
        adjacent[i].append((j, w, e))
        adjacent[j].append((i, w, e))
    rest = to_goal.tolist()
    dist = [math.inf] * n
    back: list[tuple[int, int]] = [(-1, -1)] * n
    dist[0] = 0.0
    heap = [(rest[0], 0)]
    while heap:
        f, u = heapq.heappop(heap)
        d = dist[u]
        if f > d + rest[u]:
            continue  # a stale entry: u was reached by a shorter route since
        if u == 1:
            break
        for v, w, e in adjacent[u]:
            if d + w < dist[v]:
                dist[v] = d + w
                back[v] = (u, e)
                heapq.heappush(heap, (d + w + rest[v], v))
    if not math.isfinite(dist[1]):
        return None
    sequence, used = [1], []
    while sequence[-1] != 0:
        u, e = back[sequence[-1]]
        sequence.append(u)
        used.append(e)
    sequence.reverse()
    used.reverse()
    return sequence, used


def shortest_path(world: World, *, max_steps: int = 200_000) -> PlanResult:
    """The exact shortest collision-free path from ``world.start`` to ``world.goal``.

    Parameters
    ----------
    world : World
        Any world: circles, polygons (with holes), any boundary or none.
    max_steps : int
        Budget of candidate graph edges to check for collisions; a larger
        graph returns ``Status.MAX_STEPS`` without searching. It bounds the
        time: the point pairs scanned for candidates are held to
        ``PAIRS_PER_STEP * max_steps`` (a cheap vectorised test each), and
        a candidate's check against a polygon is an indexed GEOS query
        unless it grazes the polygon within the tolerance.

    Returns
    -------
    PlanResult
        ``pieces`` are the tangent segments and the arcs wrapped round
        circles; ``length`` is their exact sum; ``info`` holds the node sequence
        (``nodes``: point, kind, obstacle) and the obstacles the path touches.
        ``Status.UNREACHABLE`` when start and goal lie in different components
        of free space.

    Examples
    --------
    >>> from motionlab.worlds import default_world
    >>> round(shortest_path(default_world()).length, 3)
    19.345
    """
    start_pt, goal_pt = check_world(world).require_start_goal()
    max_steps = check_max_steps(max_steps)
    params = {"max_steps": max_steps}
    solved = _solve(world, start_pt, goal_pt, max_steps)
    if solved.status is not Status.REACHED:
        return PlanResult(
            "shortest",
            solved.status,
            np.array(start_pt)[None, :],
            0.0,
            params=params,
            steps=solved.steps,
            info=solved.info,
        )
    g, hops, xy = solved.graph, solved.hops, solved.xy
    assert g is not None
    info_nodes = []
    touched: list[int] = []
    for k, (kind, wall) in enumerate(
        zip(g.kind[hops].tolist(), g.obstacle[hops].tolist(), strict=True)
    ):
        obstacle = None if wall == _NO_WALL else wall
        info_nodes.append({"point": xy[k], "kind": KINDS[kind], "obstacle": obstacle})
        if obstacle is not None and obstacle not in touched:
            touched.append(obstacle)
    return PlanResult(
        "shortest",
        Status.REACHED,
        solved.pieces or [Segment._checked(start_pt, goal_pt)],
        solved.length,
        params=params,
        steps=solved.steps,
        info={"nodes": info_nodes, "touched": touched, **solved.info},
    )


@dataclass(slots=True)
class _Solved:
    """What :func:`_solve` found: a status, the steps spent and what the result reports.

    Reached: the path's ``pieces`` and their exact ``length``, the ``graph``,
    the node sequence ``hops`` and its points ``xy``; ``info`` the graph's
    size. Otherwise ``info`` says why (the budget's sizes, or the graph's).
    """

    status: Status
    steps: int
    info: dict[str, object]
    pieces: list[Piece] = field(default_factory=list)
    length: float = 0.0
    graph: _Graph | None = None
    hops: NDArray[np.int_] | None = None
    xy: list[list[float]] = field(default_factory=list)


def _solve(world: World, start_pt: Point, goal_pt: Point, max_steps: int) -> _Solved:
    """Build the graph, check its candidate edges, search it and join the path's pieces."""
    start = np.array(start_pt)
    goal = np.array(goal_pt)
    if _few(world):
        g = _build_few(world, start_pt, goal_pt)
    else:
        g = _build(world, start, goal, PAIRS_PER_STEP * max_steps)
    count = len(g.seg_i)
    if g.pairs > PAIRS_PER_STEP * max_steps or count > max_steps:
        return _Solved(Status.MAX_STEPS, 0, {"candidate_edges": count, "point_pairs": g.pairs})

    si, sj = g.seg_i, g.seg_j
    free = _segments_free(world, g, g.xy[si], g.xy[sj])
    si, sj = si[free], sj[free]
    sw = np.linalg.norm(g.xy[sj] - g.xy[si], axis=1)
    ai, aj, aw, ac, ag = _arcs(world, g)

    # Edge table: segments first (circle -1), then counter-clockwise arcs.
    ei = np.concatenate([si, ai])
    ej = np.concatenate([sj, aj])
    ew = np.concatenate([sw, aw])
    ecircle = np.concatenate([np.full(len(si), -1), ac]).tolist()
    egap = np.concatenate([np.zeros(len(si)), ag]).tolist()
    n = len(g.xy)
    if len(ei) <= _FEW_EDGES:
        to_goal = np.hypot(g.xy[:, 0] - g.xy[1, 0], g.xy[:, 1] - g.xy[1, 1])
        route = _search_few(n, ei, ej, ew, to_goal)
    else:
        route = _search(n, ei, ej, ew)
    steps = count
    sizes: dict[str, object] = {"graph_nodes": n, "graph_edges": len(ei)}
    if route is None:
        return _Solved(Status.UNREACHABLE, steps, sizes)
    hops = np.array(route[0])
    xy = g.xy[hops].tolist()
    edges = (ei.tolist(), ew.tolist(), ecircle, egap)
    pieces = _join(world, (start_pt, goal_pt), route, (xy, g.angle[hops].tolist()), edges)
    return _Solved(Status.REACHED, steps, sizes, pieces, pieces_length(pieces), g, hops, xy)


# An edge table as lists: each edge's first node, weight, circle (-1: a
# segment) and counter-clockwise gap (arcs).
_Edges = tuple[list[int], list[float], list[int], list[float]]


def _join(
    world: World,
    ends: tuple[Point, Point],
    route: tuple[list[int], list[int]],
    hops: tuple[list[list[float]], list[float]],
    edges: _Edges,
) -> list[Piece]:
    """The pieces of a route: its nodes and the edges taken (``route``) of a graph's ``edges``.

    ``hops`` holds each node's point and polar angle on its circle, in
    route order. Segments between the nodes, the arcs passed on one circle
    joined into one arc; the last segment ends exactly at the goal
    (``ends``: start, goal).
    """
    first_node, weight, ecircle, egap = edges
    start_pt, goal_pt = ends
    sequence, used = route
    xy, angle = hops
    pieces: list[Piece] = []
    for k, e in enumerate(used):
        circle_index = ecircle[e]
        if circle_index < 0:
            if weight[e] > 0:
                end = (xy[k + 1][0], xy[k + 1][1])
                pieces.append(Segment._checked(pieces[-1].end if pieces else start_pt, end))
            continue
        circle = world.obstacles[circle_index]
        assert isinstance(circle, Circle)
        # The stored arc runs counter-clockwise from ei[e] to ej[e] through egap[e]
        # (never the long way round: the sweep is the edge's own angle).
        sweep = egap[e] if first_node[e] == sequence[k] else -egap[e]
        last = pieces[-1] if pieces else None
        if isinstance(last, Arc) and last.center == circle.center and last.sweep * sweep > 0:
            # Tangent points passed on the way round one circle: one arc.
            pieces[-1] = Arc._checked(
                circle.center, circle.radius, last.start_angle, last.sweep + sweep
            )
        elif sweep != 0:
            pieces.append(Arc._checked(circle.center, circle.radius, angle[k], sweep))
    if pieces and isinstance(pieces[-1], Segment):
        pieces[-1] = Segment._checked(pieces[-1].start, goal_pt)
    return pieces


def shortest_length(world: World, *, max_steps: int = 200_000) -> float | None:
    """``shortest_path(world, max_steps=max_steps).length`` when it reaches the goal, else None.

    What a benchmark stores as each run's optimum, without the result the
    planner builds round it (its node list, its frozen info); the pieces
    are still joined, since their exact sum is the length. Among few circles (the graph
    :func:`_build_few` builds, whose first candidate edge is start to
    goal), a straight segment from start to goal that enters no wall, by
    the same test the graph's edges get, is the shortest path (no route is
    shorter than its chord): its length is returned without building the
    rest of the graph. Otherwise the planner runs.

    Examples
    --------
    >>> from motionlab.worlds import default_world
    >>> round(shortest_length(default_world()), 3)
    19.345
    """
    start_pt, goal_pt = check_world(world).require_start_goal()
    max_steps = check_max_steps(max_steps)
    if _few(world) and all(isinstance(base_shape(r), Circle) for _, r in world.walls):
        # Disks and a disk boundary: the edge test of one segment in floats.
        tol = 1e-9 * world.scale
        if not any(round_segment_enters(r, start_pt, goal_pt, tol) for _, r in world.walls):
            return pieces_length([Segment._checked(start_pt, goal_pt)])
        # Blocked: most often the path goes round the one disk in the way.
        length = _round_one_disk(world, start_pt, goal_pt)
        if length is not None:
            return length
    elif _few(world):
        ends = np.array([start_pt, goal_pt], dtype=np.float64)
        only = np.zeros(1, dtype=int)
        straight = _Graph(
            ends,
            np.array([0, 1], dtype=np.int8),
            np.full(2, _NO_WALL),
            np.zeros(2),
            only,
            only + 1,
            np.full(2, _NO_WALL),
            1,
            _circle_arrays(world),
        )
        if _segments_free(world, straight, ends[:1], ends[1:])[0]:
            return pieces_length([Segment._checked(start_pt, goal_pt)])
    solved = _solve(world, start_pt, goal_pt, max_steps)
    return solved.length if solved.status is Status.REACHED else None


# How far (times the world's scale) the straight segment must go into the
# disk in its way, and the other walls keep from the route round it, for
# :func:`_round_one_disk` to name that route without searching; and how much
# shorter (relative) it must be than the route round the disk's other side.
_ONE_DISK_MARGIN = 1e-6
_ONE_DISK_TIE = 1e-9


def _round_one_disk(world: World, start_pt: Point, goal_pt: Point) -> float | None:
    """The search's length when the shortest path goes round the one disk in the way, else None.

    Among disks (and a disk boundary) whose straight start-goal segment goes
    into disk ``C``, the shortest path that avoids ``C`` alone is the shorter
    of the two routes round it: tangent, arc, tangent [1]_. When the other
    walls keep clear of that route (by ``_ONE_DISK_MARGIN`` times the scale,
    so that no grazing edge of the graph can compete) and it is clearly
    shorter than the other side's (``_ONE_DISK_TIE``), no path in the world
    is shorter, and the search (:func:`_solve`) returns it. Its nodes here
    are the graph's nodes on ``C`` (:func:`_build_few`'s formulas and order:
    the tangent points from start and goal, then those of the bitangents),
    the route passes those between its ends by the graph's arcs (their gaps
    as :func:`_arcs` computes them) and its pieces are joined as the
    search's are (:func:`_join`): the same length to the last bit (a test
    compares the two on many worlds), without the graph's other nodes, its
    edge checks or the search. Returns None whenever any of this does not
    hold: the caller searches.

    References
    ----------
    .. [1] T. Lozano-Perez and M. A. Wesley, "An algorithm for planning
       collision-free paths among polyhedral obstacles", Commun. ACM 22(10),
       1979, doi:10.1145/359156.359164 (shortest paths run through tangent
       points and along the obstacles' boundaries between them).
    """
    scale = world.scale
    tol, margin = 1e-9 * scale, _ONE_DISK_MARGIN * scale
    circles = [o for o in world.obstacles if isinstance(o, Circle)]
    if len(circles) != len(world.obstacles):
        return None
    depth, disk = max(
        (
            (disk_piece_depth(*o.center, o.radius, start_pt, goal_pt, 0.0, 1.0), i)
            for i, o in enumerate(circles)
        ),
        default=(0.0, _NO_WALL),
    )
    if depth <= margin:
        return None
    (cx, cy), r = circles[disk].center, circles[disk].radius
    # The graph's nodes on the disk, in its order: start's two tangent
    # points, goal's two, then the disk's end of each bitangent.
    theta = [*_tangent_angles(*start_pt, cx, cy, r), *_tangent_angles(*goal_pt, cx, cy, r)]
    if len(theta) != 4:
        return None
    for k, c1 in enumerate(circles):
        for other in range(k + 1, len(circles)):
            if disk in (k, other):
                c2 = circles[other]
                pairs = _bitangent_angles(*c1.center, c1.radius, *c2.center, c2.radius)
                theta += [pair[0 if k == disk else 1] for pair in pairs]
    # _arcs of this one circle: its points by wrapped angle (ties in node
    # order), each arc counter-clockwise to the next through `gap`.
    wrapped = wrap_angle(np.array(theta)).tolist()
    order = sorted(range(len(theta)), key=wrapped.__getitem__)
    n = len(order)
    gap = [
        (wrapped[order[(q + 1) % n]] + (TWO_PI if q == n - 1 else 0.0)) - wrapped[order[q]]
        for q in range(n)
    ]
    place = {node: q for q, node in enumerate(order)}

    def side(first: int, last: int, ccw: bool) -> tuple[float, list[int]]:
        # The arcs (by sorted place) from node `first` to node `last`.
        arcs: list[int] = []
        q = place[first]
        while order[q] != last:
            if not ccw:
                q = (q - 1) % n
            arcs.append(q)
            if ccw:
                q = (q + 1) % n
        (sx, sy), (tx, ty) = (
            _circle_point(cx, cy, r, theta[first]),
            _circle_point(cx, cy, r, theta[last]),
        )
        legs = math.hypot(sx - start_pt[0], sy - start_pt[1]) + math.hypot(
            goal_pt[0] - tx, goal_pt[1] - ty
        )
        return legs + r * sum(gap[q] for q in arcs), arcs

    # Counter-clockwise from the start's second tangent point to the goal's
    # first; clockwise from the start's first to the goal's second.
    ccw, cw = side(1, 2, True), side(0, 3, False)
    if abs(ccw[0] - cw[0]) <= _ONE_DISK_TIE * max(ccw[0], cw[0]):
        return None
    anticlockwise = ccw[0] < cw[0]
    first, last = (1, 2) if anticlockwise else (0, 3)
    arcs = (ccw if anticlockwise else cw)[1]
    if any(gap[q] == 0.0 for q in arcs):
        return None  # coincident tangent points: the search may pass them another way
    a, b = _circle_point(cx, cy, r, theta[first]), _circle_point(cx, cy, r, theta[last])
    for leg in ((start_pt, a), (b, goal_pt)):
        if not _clear(world, leg, disk, tol, margin):
            return None
    # The route as the search reports it: nodes (start 0, goal 1, the disk's
    # node j as 2 + j), each node's point and angle, and its edge table.
    passed = [order[(q + 1) % n] if anticlockwise else order[q] for q in arcs]
    nodes = [first, *passed]
    points = [_circle_point(cx, cy, r, theta[j]) for j in nodes]
    xy = [list(start_pt), *([x, y] for x, y in points), list(goal_pt)]
    angle = [0.0, *(theta[j] for j in nodes), 0.0]
    sequence = [0, *(2 + j for j in nodes), 1]
    edges: _Edges = (
        [0, *(2 + order[q] for q in arcs), 2 + last],
        [_norm(xy[1], xy[0]), *(r * gap[q] for q in arcs), _norm(xy[-1], xy[-2])],
        [-1, *([disk] * len(arcs)), -1],
        [0.0, *(gap[q] for q in arcs), 0.0],
    )
    used = list(range(len(arcs) + 2))
    return pieces_length(_join(world, (start_pt, goal_pt), (sequence, used), (xy, angle), edges))


def _clear(world: World, leg: tuple[Point, Point], disk: int, tol: float, margin: float) -> bool:
    """Whether segment ``leg`` enters no wall and keeps ``margin`` from all but ``disk``.

    Entering is the graph's edge test; ``disk`` is the one the leg touches,
    and the boundary disk must hold both ends ``margin`` inside it.
    """
    a, b = leg
    if any(round_segment_enters(region, a, b, tol) for _, region in world.walls):
        return False
    for index, region in world.walls:
        target = base_shape(region)
        if not isinstance(target, Circle):
            return False
        (cx, cy), r = target.center, target.radius
        if isinstance(region, Outside):
            if max(math.hypot(px - cx, py - cy) for px, py in leg) > r - margin:
                return False
        elif index != disk and disk_piece_depth(cx, cy, r, a, b, 0.0, 1.0) > -margin:
            return False
    return True


def _norm(p: list[float], q: list[float]) -> float:
    """``np.linalg.norm(p - q)`` of two points, operation by operation."""
    dx, dy = p[0] - q[0], p[1] - q[1]
    return math.sqrt(dx * dx + dy * dy)
