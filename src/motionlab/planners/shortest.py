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

References
----------
.. [1] T. Lozano-Pérez and M. A. Wesley, "An algorithm for planning
   collision-free paths among polyhedral obstacles", Comm. ACM 22(10), 1979,
   doi:10.1145/359156.359164.
.. [2] J.-C. Latombe, *Robot Motion Planning*, Kluwer, 1991, ch. 4.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from motionlab.geometry.angles import wrap_angle
from motionlab.geometry.intersect import segments_enter
from motionlab.geometry.pieces import Arc, Piece, Segment, pieces_length
from motionlab.geometry.prepared import shapely_polygon
from motionlab.geometry.shapes import Circle, Outside, Polygon, Region, base_shape
from motionlab.planners._checks import check_max_steps
from motionlab.planners.result import PlanResult, Status
from motionlab.worlds import World, check_world

__all__ = ["shortest_path"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class _Node:
    point: tuple[float, float]
    kind: str  # 'start' | 'goal' | 'vertex' | 'tangent'
    obstacle: int | None = None  # wall index (-1: the boundary)
    angle: float = 0.0  # polar angle on the circle, for tangent points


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


def _is_convex(region: Region) -> bool:
    """A convex obstacle: a polygon without holes whose every vertex turns left."""
    if not isinstance(region, Polygon) or len(region.rings) != 1:
        return False
    ((vertices, _, _),) = _turning_vertices(region)
    return len(vertices) == len(region.rings[0])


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


def _point_tangents(p: FloatArray, circle: Circle) -> list[float]:
    """Polar angles (on ``circle``) of the two tangent points seen from ``p``."""
    rel = p - circle.center_array
    d = math.hypot(rel[0], rel[1])
    if d <= circle.radius:
        return []
    phi = math.atan2(rel[1], rel[0])
    alpha = math.acos(circle.radius / d)
    return [phi - alpha, phi + alpha]


def _bitangents(c1: Circle, c2: Circle) -> list[tuple[float, float]]:
    """Angle pairs ``(theta1, theta2)`` of the four bitangents of two disjoint circles."""
    rel = c2.center_array - c1.center_array
    d = math.hypot(rel[0], rel[1])
    phi = math.atan2(rel[1], rel[0])
    out = []
    # Outer tangents: the same outward normal at both tangent points.
    if d > abs(c1.radius - c2.radius):
        alpha = math.acos((c1.radius - c2.radius) / d)
        out += [(phi + alpha, phi + alpha), (phi - alpha, phi - alpha)]
    # Inner (cross) tangents: opposite normals.
    if d > c1.radius + c2.radius:
        beta = math.acos((c1.radius + c2.radius) / d)
        out += [(phi + beta, phi + beta + math.pi), (phi - beta, phi - beta + math.pi)]
    return out


def _on_circle(circle: Circle, theta: float) -> tuple[float, float]:
    cx, cy = circle.center
    return (cx + circle.radius * math.cos(theta), cy + circle.radius * math.sin(theta))


class _Graph:
    """Nodes and candidate edges of the tangent visibility graph."""

    def __init__(self) -> None:
        self.nodes: list[_Node] = []
        self.seg_i: list[int] = []
        self.seg_j: list[int] = []
        # Vertex nodes of convex obstacles, by obstacle: a candidate segment
        # supports such an obstacle at its own corner, so it cannot enter it.
        self.hull: dict[int, int] = {}
        # Point pairs the supporting-line test scanned (or would have).
        self.pairs = 0

    def add(self, node: _Node) -> int:
        self.nodes.append(node)
        return len(self.nodes) - 1

    def segment(self, i: int, j: int) -> None:
        self.seg_i.append(i)
        self.seg_j.append(j)


def _build(world: World, start: FloatArray, goal: FloatArray, max_pairs: int) -> _Graph:
    """All nodes and candidate segments (not yet checked for collisions).

    With more than ``max_pairs`` point pairs to scan, only the nodes are
    built (``pairs`` says how many there were).
    """
    g = _Graph()
    points = [g.add(_Node((float(start[0]), float(start[1])), "start"))]
    points.append(g.add(_Node((float(goal[0]), float(goal[1])), "goal")))
    ends = [np.stack([start, goal]).astype(float)]
    before, after = [ends[0]], [ends[0]]
    rest = [0, 1]
    groups: list[tuple[NDArray[np.int_], bool]] = []
    for index, region in world.walls:
        convex = index >= 0 and _is_convex(region)
        for ring, prev, nxt in _turning_vertices(region):
            first = len(points)
            points += [g.add(_Node((float(x), float(y)), "vertex", index)) for x, y in ring]
            members = list(range(first, len(points)))
            if convex:
                groups.append((np.array(members), True))
                g.hull.update({points[m]: index for m in members})
            else:
                rest += members
            ends.append(ring)
            before.append(prev)
            after.append(nxt)
    groups.append((np.array(rest), False))
    xy, xy_before, xy_after = (np.concatenate(part) for part in (ends, before, after))
    # Point pairs: only lines supporting the boundary at both corners can
    # carry a shortest path (a reduced visibility graph): from a point a
    # convex polygon shows 2 such corners, not all of them.
    g.pairs = _pair_count(groups)
    if g.pairs > max_pairs:
        return g
    a, b = _candidate_pairs(groups)
    keep = _supporting(xy[a], xy_before[a], xy_after[a], xy[b])
    keep &= _supporting(xy[b], xy_before[b], xy_after[b], xy[a])
    node_of = np.array(points)
    g.seg_i += node_of[a[keep]].tolist()
    g.seg_j += node_of[b[keep]].tolist()
    circles = [(i, o) for i, o in enumerate(world.obstacles) if isinstance(o, Circle)]
    for index, circle in circles:
        for k, p in enumerate(points):
            for theta in _point_tangents(xy[k], circle):
                on = np.asarray(_on_circle(circle, theta))[None, :]
                if not _supporting(xy[k : k + 1], xy_before[k : k + 1], xy_after[k : k + 1], on)[0]:
                    continue
                t = g.add(_Node(_on_circle(circle, theta), "tangent", index, theta))
                g.segment(p, t)
    for k, (i1, c1) in enumerate(circles):
        for i2, c2 in circles[k + 1 :]:
            for th1, th2 in _bitangents(c1, c2):
                t1 = g.add(_Node(_on_circle(c1, th1), "tangent", i1, th1))
                t2 = g.add(_Node(_on_circle(c2, th2), "tangent", i2, th2))
                g.segment(t1, t2)
    return g


def _arcs(
    world: World, g: _Graph
) -> tuple[list[int], list[int], list[float], list[int], list[float]]:
    """Arc edges between angularly consecutive tangent points of each circle.

    Each arc runs counter-clockwise from its first node to its second through
    the angle ``gap`` (returned too, so that the path's arc turns exactly
    through the angle its weight was computed from).
    """
    ai: list[int] = []
    aj: list[int] = []
    aw: list[float] = []
    ac: list[int] = []
    ag: list[float] = []
    by_circle: dict[int, list[int]] = {}
    for n, node in enumerate(g.nodes):
        if node.kind == "tangent" and node.obstacle is not None:
            by_circle.setdefault(node.obstacle, []).append(n)
    for index, members in by_circle.items():
        if len(members) < 2:
            continue
        circle = world.obstacles[index]
        assert isinstance(circle, Circle)
        angles = wrap_angle([g.nodes[n].angle for n in members])
        order = np.argsort(angles)
        ordered = [members[k] for k in order]
        sorted_angles = angles[order]
        gaps = np.diff(np.append(sorted_angles, sorted_angles[0] + 2 * math.pi))
        for k in range(len(ordered)):
            # Counter-clockwise from ordered[k] to its successor.
            ai.append(ordered[k])
            aj.append(ordered[(k + 1) % len(ordered)])
            aw.append(circle.radius * float(gaps[k]))
            ac.append(index)
            ag.append(float(gaps[k]))
    return ai, aj, aw, ac, ag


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
    start = np.array(start_pt)
    goal = np.array(goal_pt)
    max_steps = check_max_steps(max_steps)
    params = {"max_steps": max_steps}
    g = _build(world, start, goal, PAIRS_PER_STEP * max_steps)
    count = len(g.seg_i)

    def stopped(status: Status, steps: int, info: dict[str, object]) -> PlanResult:
        return PlanResult(
            "shortest",
            status,
            start[None, :],
            0.0,
            params=params,
            steps=steps,
            info=info,
        )

    if g.pairs > PAIRS_PER_STEP * max_steps or count > max_steps:
        return stopped(Status.MAX_STEPS, 0, {"candidate_edges": count, "point_pairs": g.pairs})

    pts = np.array([n.point for n in g.nodes])
    si = np.array(g.seg_i, dtype=int)
    sj = np.array(g.seg_j, dtype=int)
    free = np.ones(count, dtype=bool)
    tol = 1e-9 * world.scale
    owner = np.full(len(g.nodes), -2)
    owner[list(g.hull)] = list(g.hull.values())
    for index, region in world.walls:
        # A segment from a corner of a convex obstacle, supporting it there,
        # lies on a line with the whole obstacle on one side: no test needed.
        open_ = np.flatnonzero(free & (owner[si] != index) & (owner[sj] != index))
        free[open_] = ~_walls_entered(region, pts[si[open_]], pts[sj[open_]], tol)
    si, sj = si[free], sj[free]
    sw = np.linalg.norm(pts[sj] - pts[si], axis=1)
    ai, aj, aw, ac, ag = _arcs(world, g)

    # Edge table: segments first (circle -1), then counter-clockwise arcs.
    ei = np.concatenate([si, np.array(ai, dtype=int)])
    ej = np.concatenate([sj, np.array(aj, dtype=int)])
    ew = np.concatenate([sw, np.array(aw, dtype=float)])
    ecircle = np.concatenate([np.full(len(si), -1), np.array(ac, dtype=int)])
    egap = np.concatenate([np.zeros(len(si)), np.array(ag, dtype=float)])
    # Undirected: both directions; for each ordered pair keep the lightest edge
    # (two tangent points on a circle are joined by two arcs).
    src = np.concatenate([ei, ej])
    dst = np.concatenate([ej, ei])
    weight = np.concatenate([ew, ew])
    edge = np.concatenate([np.arange(len(ei)), np.arange(len(ei))])
    order = np.lexsort((weight, dst, src))
    src, dst, weight, edge = src[order], dst[order], weight[order], edge[order]
    first = np.ones(len(src), dtype=bool)
    first[1:] = (src[1:] != src[:-1]) | (dst[1:] != dst[:-1])
    src, dst, weight, edge = src[first], dst[first], weight[first], edge[first]
    best_edge = {
        (a, b): e for a, b, e in zip(src.tolist(), dst.tolist(), edge.tolist(), strict=True)
    }
    # Coincident tangent points give zero-length edges, which a sparse matrix
    # would drop; a tiny floor keeps them (the length is re-summed exactly).
    n = len(g.nodes)
    matrix = coo_matrix((np.maximum(weight, 1e-300), (src, dst)), shape=(n, n)).tocsr()
    dist, pred = dijkstra(matrix, directed=True, indices=0, return_predecessors=True)
    steps = count
    if not math.isfinite(float(dist[1])):
        return stopped(Status.UNREACHABLE, steps, {"graph_nodes": n, "graph_edges": len(ei)})

    sequence = [1]
    while sequence[-1] != 0:
        sequence.append(int(pred[sequence[-1]]))
    sequence.reverse()

    pieces: list[Piece] = []
    for a, b in itertools.pairwise(sequence):
        e = best_edge[(a, b)]
        circle_index = int(ecircle[e])
        if circle_index < 0:
            if float(ew[e]) > 0:
                pieces.append(Segment(pieces[-1].end if pieces else start, pts[b]))
            continue
        circle = world.obstacles[circle_index]
        assert isinstance(circle, Circle)
        # The stored arc runs counter-clockwise from ei[e] to ej[e] through egap[e]
        # (never the long way round: the sweep is the edge's own angle).
        sweep = float(egap[e]) if int(ei[e]) == a else -float(egap[e])
        last = pieces[-1] if pieces else None
        if isinstance(last, Arc) and last.center == circle.center and last.sweep * sweep > 0:
            # Tangent points passed on the way round one circle: one arc.
            pieces[-1] = Arc(circle.center, circle.radius, last.start_angle, last.sweep + sweep)
        elif sweep != 0:
            pieces.append(Arc(circle.center, circle.radius, g.nodes[a].angle, sweep))
    if pieces and isinstance(pieces[-1], Segment):
        pieces[-1] = Segment(pieces[-1].start, goal)
    length = pieces_length(pieces)

    info_nodes = []
    touched: list[int] = []
    for k in sequence:
        node = g.nodes[k]
        info_nodes.append({"point": list(node.point), "kind": node.kind, "obstacle": node.obstacle})
        if node.obstacle is not None and node.obstacle not in touched:
            touched.append(node.obstacle)
    return PlanResult(
        "shortest",
        Status.REACHED,
        pieces or [Segment(start, goal)],
        length,
        params=params,
        steps=steps,
        info={
            "nodes": info_nodes,
            "touched": touched,
            "graph_nodes": n,
            "graph_edges": len(ei),
        },
    )
