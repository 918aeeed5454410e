"""The exact shortest path against independent references.

* disk worlds: a brute-force enumeration of every ordered choice of circles
  and winding directions, with the tangents built by a different
  construction (a directed line of angle alpha touching each circle on a
  chosen side: ``|D| sin(phi - alpha) = s2 r2 - s1 r1``) and no graph search;
* polygon worlds: a 16-connected grid search over a conservative (inflated)
  copy of the obstacles, whose every edge is checked by shapely, so its
  length is an upper bound that must not beat the exact optimum;
* hand-solved worlds (reflex vertices of holes and of a polygon boundary).
"""

from __future__ import annotations

import cmath
import itertools
import math
from collections.abc import Sequence

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from benchmarks.grid_baseline import OFFSETS_16, grid_graph, grid_length
from motionlab.errors import WorldError
from motionlab.geometry.shapes import MAX_COORDINATE, Circle, Polygon, Shape
from motionlab.planners.result import Status
from motionlab.planners.shortest import shortest_length, shortest_path
from motionlab.worlds import BoxBoundary, DiskBoundary, PolygonBoundary, World, default_world

from ..budget import examples
from .path_checks import assert_exact_path

# ---------------------------------------------------------------- references


def _directed_tangent(c1: complex, r1: float, s1: int, c2: complex, r2: float, s2: int):
    """Tangent points of the directed line leaving circle 1 and reaching circle 2.

    ``s = +1``: the path goes counter-clockwise round that circle (it lies on
    the path's left), ``-1`` clockwise; a point is a circle of radius 0.
    A line of direction ``u = exp(i alpha)`` touches circle ``(c, r)`` with it
    on the side ``s`` at ``c - s r i u``; both points on one line with
    direction ``u`` gives ``|D| sin(phi - alpha) = s2 r2 - s1 r1``.
    """
    d = c2 - c1
    k = s2 * r2 - s1 * r1
    if abs(k) > abs(d):
        return None
    alpha = cmath.phase(d) - math.asin(k / abs(d))
    u = cmath.exp(1j * alpha)
    return c1 - s1 * r1 * 1j * u, c2 - s2 * r2 * 1j * u


def _segment_clear(p: complex, q: complex, circles, boundary) -> bool:
    for c, r in circles:
        d = q - p
        t = 0.0 if d == 0 else min(1.0, max(0.0, ((c - p) * d.conjugate()).real / abs(d) ** 2))
        if abs(p + t * d - c) < r - 1e-9:
            return False
    bc, br = boundary
    return abs(p - bc) <= br + 1e-9 and abs(q - bc) <= br + 1e-9


def brute_force_disk_world(world: World) -> float:
    """Shortest length by enumerating circle sequences and winding directions."""
    circles = [(complex(*o.center), o.radius) for o in world.obstacles]
    assert isinstance(world.boundary, DiskBoundary)
    boundary = (complex(*world.boundary.center), world.boundary.radius)
    start, goal = complex(*world.start), complex(*world.goal)
    best = math.inf
    for k in range(len(circles) + 1):
        for seq in itertools.permutations(range(len(circles)), k):
            for sides in itertools.product((1, -1), repeat=k):
                stops = [(start, 0.0, 1)] + [
                    (*circles[i], s) for i, s in zip(seq, sides, strict=True)
                ]
                stops.append((goal, 0.0, 1))
                total, entry, ok = 0.0, None, True
                for m in range(len(stops) - 1):
                    (c1, r1, s1), (c2, r2, s2) = stops[m], stops[m + 1]
                    pair = _directed_tangent(c1, r1, s1, c2, r2, s2)
                    if pair is None or not _segment_clear(*pair, circles, boundary):
                        ok = False
                        break
                    t1, t2 = pair
                    if entry is not None:  # the arc round circle m, in direction s1
                        sweep = (s1 * (cmath.phase(t1 - c1) - cmath.phase(entry - c1))) % (
                            2 * math.pi
                        )
                        total += r1 * sweep
                    total += abs(t2 - t1)
                    entry = t2
                if ok:
                    best = min(best, total)
    return best


def grid_upper_bound(world: World, h: float, sides: int = 64) -> float:
    """Length of the shortest 16-connected grid path through a conservative world.

    Circles become circumscribed ``sides``-gons, so the grid's obstacles
    contain the true ones and any grid path is a free path: its length is
    at least the exact optimum.
    """
    pieces = []
    for o in world.obstacles:
        if isinstance(o, Circle):
            a = np.linspace(0, 2 * np.pi, sides, endpoint=False)
            big = o.radius / math.cos(math.pi / sides) * (1 + 1e-9)
            pieces.append(
                shapely.Polygon(np.c_[o.center[0] + big * np.cos(a), o.center[1] + big * np.sin(a)])
            )
        else:
            pieces.append(o.to_shapely())
    forbidden = shapely.union_all(pieces)
    x0, y0, x1, y1 = world.bounds()
    assert world.boundary is not None
    inside = world.boundary.shape.to_shapely()
    forbidden = shapely.union(
        forbidden, shapely.box(x0 - 1, y0 - 1, x1 + 1, y1 + 1).difference(inside)
    )
    shapely.prepare(forbidden)
    nodes, s, d = grid_graph(world, h, OFFSETS_16)
    lines = shapely.linestrings(np.stack([nodes[s], nodes[d]], axis=1))
    free = ~shapely.intersects(forbidden, lines)
    return grid_length(nodes, s[free], d[free])


# ------------------------------------------------------------------- disk worlds


def test_problem_set_disk_world() -> None:
    world = default_world()
    result = shortest_path(world)
    assert result.status is Status.REACHED
    reference = brute_force_disk_world(world)
    assert result.length == pytest.approx(reference, rel=1e-9)
    assert result.length == pytest.approx(19.345, abs=5e-4)
    assert_exact_path(world, result)
    assert result.info["touched"] == (1, 2)


def test_disk_world_by_hand() -> None:
    """Over circle 1, across under circle 2, then up to the goal, by hand.

    A tangent from a point at distance d to a circle of radius r has length
    sqrt(d^2 - r^2) and leaves at asin(r / d) off the line to the centre;
    the inner tangent of two circles has length sqrt(D^2 - (r1 + r2)^2) and
    leaves at asin((r1 + r2) / D) off the line of centres. Each arc's angle
    is the turn of the heading between the two segments it joins.
    """
    s, g = np.array([-9.0, 0.0]), np.array([9.0, 0.0])
    c1, r1 = np.array([0.0, -5.0]), 3.0
    c2, r2 = np.array([4.0, 1.0]), 4.0

    def direction(v: np.ndarray) -> float:
        return math.atan2(v[1], v[0])

    d1, dc, dg = np.linalg.norm(c1 - s), np.linalg.norm(c2 - c1), np.linalg.norm(g - c2)
    h1 = direction(c1 - s) + math.asin(r1 / d1)  # passes above circle 1
    h2 = direction(c2 - c1) - math.asin((r1 + r2) / dc)  # above 1, below 2
    h3 = direction(g - c2) + math.asin(r2 / dg)  # leaves circle 2 from below
    arc1 = r1 * ((h1 - h2) % (2 * math.pi))  # clockwise over circle 1
    arc2 = r2 * ((h3 - h2) % (2 * math.pi))  # counter-clockwise under circle 2
    segments = math.sqrt(d1**2 - r1**2) + math.sqrt(dc**2 - (r1 + r2) ** 2)
    hand = segments + arc1 + arc2 + math.sqrt(dg**2 - r2**2)
    assert shortest_path(default_world()).length == pytest.approx(hand, rel=1e-12)


def _box_world(draw: st.DrawFn, shapes: Sequence[Shape]) -> World:
    """``shapes`` in the box [-5, 5]², start and goal drawn on its left and right; invalid
    worlds are rejected as examples."""
    try:
        return World(
            tuple(shapes),
            BoxBoundary((-5, -5), (5, 5)),
            (-4.6, draw(st.floats(-4.5, 4.5))),
            (4.6, draw(st.floats(-4.5, 4.5))),
        )
    except WorldError:
        assume(False)
        raise


def _disk_world(
    circles: Sequence[Circle], start: tuple[float, float], goal: tuple[float, float]
) -> World:
    """``circles`` in the disk of radius 10 round the origin; invalid worlds are rejected
    as examples."""
    try:
        return World(tuple(circles), DiskBoundary((0, 0), 10), start, goal)
    except WorldError:
        assume(False)
        raise


@st.composite
def disk_worlds(draw, max_circles: int = 3) -> World:
    n = draw(st.integers(1, max_circles))
    coord = st.floats(-7.0, 7.0)
    circles: list[Circle] = []
    for _ in range(n):
        c = (draw(coord), draw(coord))
        r = draw(st.floats(0.3, 3.0))
        assume(math.hypot(*c) + r < 9.5)
        assume(all(math.dist(c, o.center) > r + o.radius + 0.05 for o in circles))
        circles.append(Circle(c, r))
    angle = draw(st.floats(0, 2 * math.pi))
    start = (9 * math.cos(angle), 9 * math.sin(angle))
    goal = (-9 * math.cos(angle), -9 * math.sin(angle) + draw(st.floats(-3, 3)))
    return _disk_world(circles, start, goal)


@settings(max_examples=examples(40))
@given(disk_worlds())
def test_random_disk_worlds_match_brute_force(world: World) -> None:
    result = shortest_path(world)
    assert result.status is Status.REACHED
    assert result.length == pytest.approx(brute_force_disk_world(world), rel=1e-6)
    assert_exact_path(world, result)


# ---------------------------------------------------------------- polygon worlds


@st.composite
def polygon_worlds(draw) -> World:
    shapes: list[Circle | Polygon] = []
    for _ in range(draw(st.integers(1, 4))):
        cx, cy = draw(st.floats(-3.5, 3.5)), draw(st.floats(-3.5, 3.5))
        if draw(st.booleans()):
            shape: Circle | Polygon = Circle((cx, cy), draw(st.floats(0.3, 1.2)))
        else:
            # A star-shaped (often non-convex) polygon round (cx, cy).
            k = draw(st.integers(3, 7))
            # Vertex i at angle (i + jitter_i) 2 pi / k, jitter in [0, 0.45]: the
            # angular gaps lie in [0.55, 1.45] 2 pi / k, never reaching pi, so the
            # vertices sorted by angle round the centre form a simple polygon.
            jitter = np.array(draw(st.lists(st.floats(0, 0.45), min_size=k, max_size=k)))
            angles = (np.arange(k) + jitter) * 2 * np.pi / k
            radii = np.array(draw(st.lists(st.floats(0.3, 1.5), min_size=k, max_size=k)))
            shape = Polygon(np.c_[cx + radii * np.cos(angles), cy + radii * np.sin(angles)])
        geom = (
            shape.to_shapely()
            if isinstance(shape, Polygon)
            else shapely.Point(shape.center).buffer(shape.radius)
        )
        for other in shapes:
            o = (
                other.to_shapely()
                if isinstance(other, Polygon)
                else shapely.Point(other.center).buffer(other.radius)
            )
            assume(geom.distance(o) > 0.6)
        shapes.append(shape)
    return _box_world(draw, shapes)


@settings(max_examples=examples(12))
@given(polygon_worlds())
def test_polygon_worlds_never_longer_than_grid(world: World) -> None:
    result = shortest_path(world)
    assert result.status is Status.REACHED
    assert_exact_path(world, result)
    h = 0.1
    grid = grid_upper_bound(world, h)
    assert grid >= result.length - 1e-9
    # The grid converges to the optimum: 16-connected headings are within
    # 1.4 % of any direction, and the inflation and end hooks cost O(h).
    assert grid <= result.length * 1.03 + 6 * h


def test_hole_with_reflex_corner_by_hand() -> None:
    """Start and goal inside an L-shaped hole: the path turns at its reflex corner."""
    hole = [(-3, -3), (3, -3), (3, -1), (-1, -1), (-1, 3), (-3, 3)]
    ring = Polygon([(-4, -4), (4, -4), (4, 4), (-4, 4)], [hole])
    world = World((ring,), BoxBoundary((-5, -5), (5, 5)), (2.5, -2), (-2, 2.5))
    result = shortest_path(world)
    corner = np.array([-1.0, -1.0])
    hand = np.linalg.norm(corner - world.start) + np.linalg.norm(corner - world.goal)
    assert result.length == pytest.approx(hand, rel=1e-12)
    assert_exact_path(world, result)


def test_goal_sealed_in_hole_is_unreachable() -> None:
    ring = Polygon([(-4, -4), (4, -4), (4, 4), (-4, 4)], [[(-2, -2), (2, -2), (2, 2), (-2, 2)]])
    world = World((ring,), BoxBoundary((-5, -5), (5, 5)), (-4.5, 0), (0, 0))
    result = shortest_path(world)
    assert result.status is Status.UNREACHABLE
    assert not result


def test_polygon_boundary_reflex_vertices_by_hand() -> None:
    """A U-shaped world: the path goes round the two inner corners of the U."""
    u = [(0, 0), (6, 0), (6, 5), (4, 5), (4, 1), (2, 1), (2, 5), (0, 5)]
    world = World((), PolygonBoundary(u), (1, 4), (5, 4))
    result = shortest_path(world)
    a, b = np.array([2.0, 1.0]), np.array([4.0, 1.0])
    hand = np.linalg.norm(a - (1, 4)) + np.linalg.norm(b - a) + np.linalg.norm((5, 4) - b)
    assert result.length == pytest.approx(hand, rel=1e-12)
    assert_exact_path(world, result)


def test_circle_in_a_polygon_pocket() -> None:
    """A circle hides the goal's straight line; path length vs the grid bound."""
    world = World(
        (Circle((0, 0), 1.5), Polygon([(-1, 2.2), (1, 2.2), (0, 3.5)])),
        BoxBoundary((-5, -5), (5, 5)),
        (-4, 0.2),
        (4, 0.1),
    )
    result = shortest_path(world)
    assert_exact_path(world, result)
    assert grid_upper_bound(world, 0.05) >= result.length - 1e-9


def test_unbounded_plane_straight_line() -> None:
    world = World((Circle((0, 5), 1),), None, (-3, 0), (3, 0))
    result = shortest_path(world)
    assert result.length == pytest.approx(6.0, rel=1e-15)
    assert result.info["touched"] == ()


def test_largest_allowed_world_is_exact() -> None:
    """Coordinates at the world limit: no overflow, the tangent-arc-tangent length by hand."""
    d, r = MAX_COORDINATE, MAX_COORDINATE / 10
    world = World((Circle((0, 0), r),), None, (-d, 0), (d, 0))
    hand = 2 * math.sqrt(d**2 - r**2) + r * (math.pi - 2 * math.acos(r / d))
    result = shortest_path(world)
    assert result.length == pytest.approx(hand, rel=1e-12)
    assert_exact_path(world, result)


def test_budget_gives_max_steps() -> None:
    result = shortest_path(default_world(), max_steps=3)
    assert result.status is Status.MAX_STEPS
    assert result.steps <= 3


# ------------------------------------------- convex polygons of many vertices


def all_pairs_polygon_length(world: World) -> float:
    """Dijkstra over every pair of start, goal and polygon vertices, each pair checked by shapely.

    No supporting-line filter, no convexity shortcut: a pair is an edge when
    the open segment meets no obstacle's interior (shapely's DE-9IM).
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    polygons = [shapely.Polygon(o.vertices) for o in world.obstacles]
    nodes = np.array(
        [world.start, world.goal, *(v for o in world.obstacles for v in o.vertices)], dtype=float
    )
    a, b = np.triu_indices(len(nodes), k=1)
    lines = shapely.linestrings(np.stack([nodes[a], nodes[b]], axis=1))
    free = np.ones(len(a), dtype=bool)
    for polygon in polygons:
        shapely.prepare(polygon)
        free &= ~shapely.relate_pattern(polygon, lines, "T********")
    weight = np.linalg.norm(nodes[b] - nodes[a], axis=1)[free]
    n = len(nodes)
    matrix = coo_matrix((weight, (a[free], b[free])), shape=(n, n)).tocsr()
    return float(dijkstra(matrix, directed=False, indices=0)[1])


@st.composite
def convex_polygon_worlds(draw) -> World:
    """Up to 3 convex polygons (regular 3- to 300-gons, turned and squashed) and a star."""
    shapes: list[Polygon] = []
    for _ in range(draw(st.integers(1, 3))):
        cx, cy = draw(st.floats(-3.0, 3.0)), draw(st.floats(-3.0, 3.0))
        n = draw(st.sampled_from([3, 4, 7, 40, 300]))
        th = draw(st.floats(0, 1)) + 2 * np.pi * np.arange(n) / n
        rx, ry = draw(st.floats(0.4, 1.5)), draw(st.floats(0.4, 1.5))
        shapes.append(Polygon(np.c_[cx + rx * np.cos(th), cy + ry * np.sin(th)]))
    if draw(st.booleans()):
        # one non-convex polygon among them: its corners go the all-pairs way
        cx, cy = draw(st.floats(-3.0, 3.0)), draw(st.floats(-3.0, 3.0))
        th = np.arange(10) * np.pi / 5
        r = np.where(np.arange(10) % 2 == 0, 1.2, 0.5)
        shapes.append(Polygon(np.c_[cx + r * np.cos(th), cy + r * np.sin(th)]))
    for k, shape in enumerate(shapes):
        for other in shapes[:k]:
            assume(shape.to_shapely().distance(other.to_shapely()) > 0.3)
    return _box_world(draw, shapes)


@settings(max_examples=examples(12))
@given(convex_polygon_worlds())
def test_convex_polygons_match_all_pairs_brute_force(world: World) -> None:
    # the graph keeps only convex polygons' edges and tangent corners; the
    # brute force keeps every vertex pair shapely finds free
    result = shortest_path(world)
    assert result.status is Status.REACHED
    assert_exact_path(world, result)
    assert result.length == pytest.approx(all_pairs_polygon_length(world), rel=1e-9)


def test_a_1000_gon_needs_linear_candidates() -> None:
    theta = 2 * math.pi * np.arange(1000) / 1000
    world = World(
        [Polygon(np.c_[2 * np.cos(theta), 2 * np.sin(theta)])],
        BoxBoundary((-10, -10), (10, 10)),
        (-9, 0.3),
        (9, 0.1),
    )
    result = shortest_path(world)
    assert result.status is Status.REACHED
    # candidates: the 1000 edges, the two tangent corners from each of start
    # and goal, and start-goal (all vertex pairs would be about 500 000)
    assert result.steps == 1000 + 2 * 2 + 1
    assert_exact_path(world, result)
    # Round a convex obstacle that blocks the straight line, the optimum is
    # the shorter of the two chains of the convex hull of the obstacle, start
    # and goal between start and goal (shapely's hull, no graph).
    hull = shapely.MultiPoint([*world.obstacles[0].vertices, world.start, world.goal]).convex_hull
    ring = np.asarray(hull.exterior.coords)[:-1]
    at = [int(np.flatnonzero((ring == p).all(axis=1))[0]) for p in (world.start, world.goal)]
    edges = np.linalg.norm(np.roll(ring, -1, axis=0) - ring, axis=1)
    lo, hi = sorted(at)
    one_way = float(edges[lo:hi].sum())
    assert result.length == pytest.approx(min(one_way, hull.length - one_way), rel=1e-12)


# --------------------------------------- non-convex polygons of many vertices


def star_world(n: int, start=(8.0, 0.0), goal=(-8.0, 0.5)) -> World:
    """A star of ``n`` vertices, radii 2 and 2.3 alternating, in the box [-10, 10]^2."""
    theta = 0.3 + 2 * math.pi * np.arange(n) / n
    radius = 2.0 + 0.3 * (np.arange(n) % 2)
    shape = Polygon(np.c_[radius * np.cos(theta), radius * np.sin(theta)])
    return World([shape], BoxBoundary((-10, -10), (10, 10)), start, goal)


@pytest.mark.parametrize("n", [12, 40, 200])
def test_stars_match_all_pairs_brute_force(n: int) -> None:
    # every pair of tips is a candidate (the star is not convex); the brute
    # force checks every vertex pair, tips and notches, with shapely
    world = star_world(n)
    result = shortest_path(world)
    assert result.status is Status.REACHED
    assert_exact_path(world, result)
    assert result.length == pytest.approx(all_pairs_polygon_length(world), rel=1e-12)


@st.composite
def concave_hull_worlds(draw) -> World:
    """A random simple non-convex polygon: shapely's concave hull of random points."""
    seed = draw(st.integers(0, 2**32 - 1))
    count = draw(st.sampled_from([30, 80, 200]))
    rng = np.random.default_rng(seed)
    cloud = shapely.MultiPoint(rng.uniform(-3.0, 3.0, size=(count, 2)))
    hull = shapely.concave_hull(cloud, ratio=draw(st.floats(0.05, 0.4)))
    assume(isinstance(hull, shapely.Polygon) and not hull.is_empty)
    ring = np.asarray(hull.exterior.coords)[:-1]
    try:
        shape = Polygon(ring)
    except WorldError:
        assume(False)
        raise
    assume(not shape.is_convex)
    return _box_world(draw, [shape])


@settings(max_examples=examples(12), deadline=None)
@given(concave_hull_worlds())
def test_random_non_convex_polygons_match_all_pairs_brute_force(world: World) -> None:
    result = shortest_path(world)
    assert result.status is Status.REACHED
    assert_exact_path(world, result)
    assert result.length == pytest.approx(all_pairs_polygon_length(world), rel=1e-9)


def test_a_1000_vertex_star_is_within_the_default_budget() -> None:
    # issue 11: a non-convex 1000-gon drawn by the 'dev' profile ran for over
    # 10 minutes. 500 tips, start and goal: every pair supporting at both
    # ends is a candidate (about 122 000), each decided by one indexed test.
    world = star_world(1000)
    result = shortest_path(world)
    assert result.status is Status.REACHED
    assert 100_000 < result.steps <= result.params["max_steps"]
    assert_exact_path(world, result)
    # the optimum round a star passes only tips: it equals the optimum round
    # the polygon of its 500 tips (convex), which the graph takes apart
    tips = world.obstacles[0].vertices[1::2]
    hull = World([Polygon(tips)], world.boundary, world.start, world.goal)
    assert result.length == pytest.approx(shortest_path(hull).length, rel=1e-12)


def test_point_pairs_are_held_to_the_budget() -> None:
    # 100 tips, start and goal, all in one non-convex group: C(102, 2) pairs
    world = star_world(200)
    result = shortest_path(world, max_steps=10)
    assert result.status is Status.MAX_STEPS
    assert result.steps == 0
    assert result.info["point_pairs"] == 102 * 101 // 2


@settings(max_examples=examples(30), deadline=None)
@given(
    n=st.sampled_from([12, 60]),
    seed=st.integers(0, 2**32 - 1),
    eps=st.sampled_from([0.0, 1e-9, 1e-8, 3e-8, 6e-8, 1e-7, 1e-6]),
)
def test_the_collision_prefilter_equals_the_exact_test(n: int, seed: int, eps: float) -> None:
    # segments between vertices, vertex to random points, and chords pushed
    # off an edge by eps (grazes either side of the tolerance 2e-8), against
    # the star and against a star-shaped polygon boundary
    from motionlab.geometry.intersect import segments_enter
    from motionlab.geometry.shapes import Outside
    from motionlab.planners.shortest import _walls_entered

    world = star_world(n)
    star = world.obstacles[0]
    v = star.vertices_array
    rng = np.random.default_rng(seed)
    i, j = rng.integers(0, n, size=(2, 200))
    a = np.concatenate([v[i], v[i], v[i] + eps * rng.normal(size=(200, 2))])
    b = np.concatenate([v[j], rng.uniform(-4, 4, size=(200, 2)), v[(i + 1) % n]])
    tol = 1e-9 * world.scale
    for region in (star, Outside(star)):
        assert np.array_equal(
            _walls_entered(region, a, b, tol), segments_enter(region, a, b, tol=tol)
        )


@settings(max_examples=examples(40))
@given(disk_worlds(max_circles=6))
def test_the_scalar_build_and_search_equal_the_vectorised_ones(world: World) -> None:
    # Few circles take the scalar graph build and the A* search; the
    # vectorised build and Dijkstra on a sparse matrix must give the same
    # graph (same nodes in the same order, same candidate segments) and optimum.
    from motionlab.planners.shortest import (
        _arcs,
        _build,
        _build_few,
        _search,
        _search_few,
        _segments_free,
    )

    start, goal = np.array(world.start), np.array(world.goal)
    few = _build_few(world, world.start, world.goal)
    full = _build(world, start, goal, max_pairs=10**6)
    assert np.allclose(few.xy, full.xy, rtol=0, atol=1e-12)
    assert np.allclose(few.angle, full.angle, rtol=0, atol=1e-12)
    for name in ("kind", "obstacle", "seg_i", "seg_j", "hull"):
        assert np.array_equal(getattr(few, name), getattr(full, name)), name
    assert few.pairs == full.pairs
    free = _segments_free(world, full, full.xy[full.seg_i], full.xy[full.seg_j])
    ai, aj, aw, _, _ = _arcs(world, full)
    ei = np.concatenate([full.seg_i[free], ai])
    ej = np.concatenate([full.seg_j[free], aj])
    ew = np.concatenate([np.hypot(*(full.xy[ej[: free.sum()]] - full.xy[ei[: free.sum()]]).T), aw])
    to_goal = np.hypot(*(full.xy - full.xy[1]).T)
    routes = [_search(len(full.xy), ei, ej, ew), _search_few(len(full.xy), ei, ej, ew, to_goal)]
    assert routes[0] is not None and routes[1] is not None
    lengths = [math.fsum(ew[e] for e in used) for _, used in routes]
    assert lengths[0] == pytest.approx(lengths[1], rel=1e-12)
    assert lengths[0] == pytest.approx(shortest_path(world).length, rel=1e-12)
    for sequence, used in routes:
        assert (sequence[0], sequence[-1]) == (0, 1)
        for (a, b), e in zip(itertools.pairwise(sequence), used, strict=True):
            assert {a, b} == {int(ei[e]), int(ej[e])}


def _planner_length(world: World, max_steps: int = 200_000) -> float | None:
    result = shortest_path(world, max_steps=max_steps)
    return result.length if result.status is Status.REACHED else None


@settings(max_examples=examples(60))
@given(disk_worlds(max_circles=6))
def test_shortest_length_is_the_planners_length_to_the_bit(world: World) -> None:
    assert shortest_length(world) == _planner_length(world)


def test_shortest_length_on_the_benchmark_worlds_straight_or_not() -> None:
    """A benchmark's worlds, a third of them with a free straight line: equal to the bit."""
    from motionlab.bench.tasks import make_worlds

    straight = 0
    for kind in ("disk", "polygons"):
        for record in make_worlds(kind, 5, 60, (2, 6)):
            world = record.parsed
            assert world is not None
            expected = _planner_length(world)
            assert shortest_length(world) == expected, record.seed
            assert expected is not None
            straight += expected == math.dist(world.start, world.goal)
    assert straight > 0


def test_shortest_length_without_a_path_or_budget_is_none() -> None:
    ring = Polygon([(-4, -4), (4, -4), (4, 4), (-4, 4)], [[(-2, -2), (2, -2), (2, 2), (-2, 2)]])
    sealed = World((ring,), BoxBoundary((-5, -5), (5, 5)), (-4.5, 0), (0, 0))
    assert shortest_length(sealed) is None
    assert shortest_length(default_world(), max_steps=3) is None
    assert shortest_length(default_world()) == shortest_path(default_world()).length


@pytest.mark.parametrize("goal", [(4.0, 4.0), (4.0, 0.1)])
def test_shortest_length_in_a_box_and_in_the_plane(goal: tuple[float, float]) -> None:
    """A box boundary (the vectorised edge test) and no boundary (the scalar one)."""
    circles = (Circle((0, 0), 1.5), Circle((2.5, -3.0), 0.7))
    for boundary in (BoxBoundary((-5, -5), (5, 5)), None):
        world = World(circles, boundary, (-4, 0.2), goal)
        assert shortest_length(world) == _planner_length(world)


@settings(max_examples=examples(40))
@given(disk_worlds(max_circles=6))
def test_a_disk_boundary_is_never_entered_by_the_graphs_chords(world: World) -> None:
    """The skipped test (_chords_of): every candidate segment stays in the boundary disk."""
    from motionlab.geometry.intersect import segments_enter, segments_enter_circles
    from motionlab.geometry.shapes import Outside
    from motionlab.planners.shortest import _build_few, _segments_free

    g = _build_few(world, world.start, world.goal)
    a, b = g.xy[g.seg_i], g.xy[g.seg_j]
    tol = 1e-9 * world.scale
    assert world.boundary is not None
    boundary = Outside(world.boundary.shape)
    assert not segments_enter(boundary, a, b, tol=tol).any()
    _, centres, radii = g.circles
    every_wall = ~segments_enter_circles(centres, radii, a, b, tol=tol)
    assert np.array_equal(_segments_free(world, g, a, b), every_wall)


@st.composite
def one_disk_worlds(draw) -> World:
    """A disk across the start-goal line (on it, for a tie of its two sides, or off it), and
    up to 4 other disks anywhere, some touching the routes round it."""
    r = draw(st.floats(0.5, 3.0))
    c = (draw(st.sampled_from([0.0, draw(st.floats(-5.0, 5.0))])), draw(st.floats(-r, r)))
    circles = [Circle(c, r)]
    for _ in range(draw(st.integers(0, 4))):
        o = (draw(st.floats(-7.0, 7.0)), draw(st.floats(-7.0, 7.0)))
        radius = draw(st.floats(0.2, 2.0))
        assume(math.hypot(*o) + radius < 9.5)
        assume(all(math.dist(o, p.center) > radius + p.radius + 0.01 for p in circles))
        circles.append(Circle(o, radius))
    start, goal = (-9.0, draw(st.floats(-1.0, 1.0))), (9.0, draw(st.sampled_from([0.0, 0.5])))
    return _disk_world(circles, start, goal)


@settings(max_examples=examples(150))
@given(one_disk_worlds())
def test_the_route_round_one_disk_is_the_searchs_to_the_bit(world: World) -> None:
    """Named without a search (or left to it: a tie, a wall near the route), the same length."""
    assert shortest_length(world) == _planner_length(world)


def test_most_blocked_benchmark_worlds_go_round_one_disk_named_without_a_search() -> None:
    """Benchmark worlds whose straight line is blocked: equal to the bit, most named at once."""
    from motionlab.bench.tasks import make_worlds
    from motionlab.planners.shortest import _round_one_disk

    blocked = named = 0
    for record in make_worlds("disk", 17, 300, (2, 6)):
        world = record.parsed
        assert world is not None
        expected = _planner_length(world)
        assert shortest_length(world) == expected, record.seed
        if expected != math.dist(world.start, world.goal):
            blocked += 1
            named += _round_one_disk(world, world.start, world.goal) is not None
    assert blocked > 100 and named > blocked / 2
