"""The collision module against shapely (GEOS) on random worlds, and ``ml.check_path``.

Polygons are exact in shapely, so polygon walls are compared to 1e-9. A
circle in shapely is a polygon, so circles are compared against their closed
forms through shapely's exact point and segment distances to the centre.
"""

from __future__ import annotations

import math
from unittest import mock

import numpy as np
import pytest
import shapely
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

import motionlab as ml
from motionlab.errors import ParameterError
from motionlab.geometry import collision
from motionlab.geometry.boundary import rings
from motionlab.geometry.collision import (
    clearance,
    entering,
    entering_from,
    first_wall,
    first_wall_on_arc,
    is_free,
    piece_clearance,
    wall_at,
)
from motionlab.geometry.distance import signed_distance
from motionlab.geometry.intersect import first_entry
from motionlab.geometry.pieces import Arc, Segment
from motionlab.geometry.shapes import Circle, Outside, Polygon
from motionlab.worlds import BoxBoundary, DiskBoundary, World

from ..budget import examples
from ..planners.bug_worlds import bug_worlds
from .geometry_strategies import graze_segments

coord = st.floats(-9.5, 9.5, allow_subnormal=False)
points = st.tuples(coord, coord)


@settings(max_examples=examples(40))
@given(bug_worlds(), st.lists(points, min_size=1, max_size=20))
def test_point_clearance_matches_shapely(world: World, pts) -> None:
    got = clearance(world, np.array(pts))
    for p, value in zip(pts, got.tolist(), strict=True):
        expected = math.inf
        for _, region in world.walls:
            shape = region.shape if isinstance(region, Outside) else region
            if isinstance(shape, Circle):
                d = math.dist(p, shape.center) - shape.radius
            else:
                poly = shapely.Polygon(shape.vertices, shape.holes)
                d = poly.boundary.distance(shapely.Point(p))
                if poly.contains(shapely.Point(p)):
                    d = -d
            expected = min(expected, -d if isinstance(region, Outside) else d)
        assert value == pytest.approx(expected, abs=1e-9)
    np.testing.assert_array_equal(is_free(world, np.array(pts)), got >= -1e-9 * world.scale)


def wall_reference(world: World, line: shapely.Geometry, a, b) -> tuple[float, bool]:
    """Least distance from ``line`` to the walls if it enters none, and whether it enters one.

    Circles from the closed form (distance from the centre to the segment,
    exact in GEOS); polygons by GEOS (a segment enters when its interior meets
    the polygon's interior, or leaves a polygon boundary's).
    """
    best, enters = math.inf, False
    for index, region in world.walls:
        shape = region.shape if isinstance(region, Outside) else region
        if isinstance(shape, Circle):
            if index == -1:
                value = shape.radius - max(math.dist(a, shape.center), math.dist(b, shape.center))
            else:
                value = line.distance(shapely.Point(shape.center)) - shape.radius
            enters |= value < 0
        else:
            poly = shapely.Polygon(shape.vertices, shape.holes)
            if index == -1:
                enters |= not poly.covers(line)
            else:
                enters |= bool(shapely.relate_pattern(line, poly, "T********"))
            value = poly.boundary.distance(line)
        best = min(best, value)
    return best, enters


def entry_reference(world: World, a, b) -> float:
    """Segment parameter of the first entry into a wall deeper than 1e-6 (shapely), or inf."""
    line = shapely.LineString([a, b])
    first = math.inf
    for index, region in world.walls:
        shape = region.shape if isinstance(region, Outside) else region
        if isinstance(shape, Circle):
            c, r = np.asarray(shape.center), shape.radius
            d = np.subtract(b, a)
            f = np.subtract(a, c)
            qa, qb, qc = d @ d, f @ d, f @ f - r * r
            disc = qb * qb - qa * qc
            if index == -1:
                if max(math.dist(a, c), math.dist(b, c)) > r + 1e-6:
                    first = min(first, (-qb + math.sqrt(max(disc, 0))) / qa)
            elif disc > 0:
                t1, t2 = (-qb - math.sqrt(disc)) / qa, (-qb + math.sqrt(disc)) / qa
                if min(t2, 1) - max(t1, 0) > 1e-6 / math.sqrt(qa):
                    first = min(first, max(t1, 0.0))
        else:
            poly = shapely.Polygon(shape.vertices, shape.holes)
            forbidden = shapely.box(-99, -99, 99, 99).difference(poly) if index == -1 else poly
            part = line.intersection(forbidden)
            if part.length > 1e-6:
                pts = shapely.get_coordinates(part)
                first = min(first, min(line.project(shapely.Point(q)) for q in pts) / line.length)
    return first


@settings(max_examples=examples(60))
@given(bug_worlds(), points, points)
def test_segment_clearance_and_first_wall_match_shapely(world: World, a, b) -> None:
    """Exact segment clearance and the first wall entered, against GEOS and closed forms."""
    assume(float(clearance(world, np.array(a))) > 1e-6 and math.dist(a, b) > 1e-6)
    line = shapely.LineString([a, b])
    got = piece_clearance(world, Segment(a, b))
    value, enters = wall_reference(world, line, a, b)
    if enters:
        assert got.value <= 1e-12
    else:
        assert got.value == pytest.approx(value, abs=1e-9)
        assert float(clearance(world, np.array(got.point))) == pytest.approx(value, abs=1e-9)
    hit = first_wall(world, a, b)
    t_ref = entry_reference(world, a, b)
    if math.isfinite(t_ref):
        assert hit is not None
        assert t_ref - 1e-6 <= hit.t <= t_ref + 1e-9
    if hit is not None:
        assert abs(float(signed_distance(world.wall(hit.wall), hit.point))) <= 1e-9 * world.scale
    else:
        assert got.value >= -1e-6


@settings(max_examples=examples(60))
@given(bug_worlds(), points, points)
def test_first_wall_scalar_circles_agree_with_the_vectorised_step(world: World, a, b) -> None:
    """Few circles are solved one by one in scalar arithmetic: the same entries as in one step."""
    scalar = first_wall(world, a, b)
    with mock.patch.object(collision, "_FEW_CIRCLES", -1):
        vectorised = first_wall(world, a, b)
    assert (scalar is None) == (vectorised is None)
    if scalar is not None and vectorised is not None:
        assert scalar.wall == vectorised.wall
        assert scalar.t == pytest.approx(vectorised.t, rel=1e-12, abs=1e-15)
        assert scalar.point == pytest.approx(vectorised.point, rel=1e-12, abs=1e-12)


@st.composite
def grazing_circle_segments(draw: st.DrawFn) -> tuple[World, tuple, tuple]:
    """A world of circles and a segment built to graze one of them."""
    world = draw(bug_worlds())
    circles = [r for _, r in world.walls if isinstance(r, Circle)]
    assume(circles)
    a, b = draw(graze_segments(draw(st.sampled_from(circles)), 1e-9 * world.scale))
    return world, a, b


@settings(max_examples=examples(60))
@given(grazing_circle_segments())
# ends 1.5 tol (3e-8) inside the circle, radially: deepest at its end, not the middle
# of its clipped chord (first_wall's closed forms judged the middle)
@example(
    (
        World([Circle((0, 0), 1)], DiskBoundary((0, 0), 10), (-9, 0), (9, 0)),
        (-2.0, 0.0),
        (-1 + 3e-8, 0.0),
    )
)
# a chord ending 1.1e-4 before the segment's end, its line 4.5e-4 from tangent:
# the root (-qb - sqrt(disc)) / dd and the stable qc / q differed by 2e-12
@example(
    (
        World(
            [Circle((5.0, -5.0), 1.2589822205160528)],
            BoxBoundary((-10.0, -10.0), (10.0, 10.0)),
            (0.0, 0.0),
            (0.0, 1.01),
        ),
        (3.4990160029628363, -3.1746005308962575),
        (5.396985241674009, -3.805245255686795),
    )
)
def test_first_wall_judges_circle_grazes_as_first_entry(case) -> None:
    """The closed forms for circles (one by one and in one step) keep geometry.intersect's rule."""
    world, a, b = case
    tol = 1e-9 * world.scale
    # A segment exactly tol deep (the generator builds them) is decided by
    # the last bit of the depth, which two closed forms round differently.
    pa, d = np.asarray(a), np.subtract(b, a)
    for _, r in world.walls:
        if isinstance(r, Circle):
            t = np.clip(-((pa - r.center_array) @ d) / max(float(d @ d), 1e-300), 0.0, 1.0)
            depth = r.radius - math.dist(pa + t * d, r.center)
            assume(abs(depth - tol) > 1e-12 * world.scale)
    ref = [(c.t, i) for i, r in world.walls if (c := first_entry(r, a, b, tol=tol)) is not None]
    for few in (collision._FEW_CIRCLES, -1):
        with mock.patch.object(collision, "_FEW_CIRCLES", few):
            hit = first_wall(world, a, b)
        assert (hit is None) == (not ref)
        if hit is not None:
            t, wall = min(ref)
            assert hit.t == pytest.approx(t, rel=1e-12, abs=1e-15)
            assert hit.wall == wall or abs(sorted(ref)[1][0] - t) < 1e-12


arcs_in_box = st.builds(
    Arc,
    points,
    st.floats(0.1, 6),
    st.floats(-math.pi, math.pi),
    st.floats(-2 * math.pi, 2 * math.pi).filter(lambda v: abs(v) > 1e-3),
)


@settings(max_examples=examples(40))
@given(bug_worlds(), arcs_in_box)
def test_arc_clearance_and_first_wall_against_dense_samples(world: World, arc: Arc) -> None:
    """Against 20 001 points on the arc (their clearance checked against shapely above): a free
    arc's exact clearance is at most every sample's and at least the least one minus half the
    spacing (clearance is 1-Lipschitz); an arc that dips deeper than that enters, and
    first_wall_on_arc finds its first entry no later than the first deep sample."""
    assume(float(clearance(world, np.asarray(arc.start))) > 1e-6)
    s = np.linspace(0.0, arc.length, 20_001)
    sampled = clearance(world, arc.point_at(s))
    half = arc.length / 40_000
    got = piece_clearance(world, arc)
    entry = first_wall_on_arc(world, arc)
    if sampled.min() > half:
        assert float(sampled.min()) - half - 1e-9 <= got.value <= float(sampled.min()) + 1e-9
        assert float(clearance(world, np.asarray(got.point))) == pytest.approx(got.value, abs=1e-9)
        assert entry is None
    deep = np.flatnonzero(sampled < -half - 1e-6)
    if len(deep):
        assert got.value < 0
        assert entry is not None and entry.t <= s[deep[0]] + 1e-9
    if entry is not None:
        assert (
            abs(float(signed_distance(world.wall(entry.wall), entry.point))) <= 1e-9 * world.scale
        )


def test_wall_at_and_entering() -> None:
    world = ml.default_world()
    assert wall_at(world, (4.0, 5.0)) == 2
    assert wall_at(world, (0.0, 10.0)) == -1
    assert wall_at(world, (0.0, 0.0)) is None
    circle = world.obstacles[2]
    into = entering(circle, (4.0, 5.0), [[0, -1], [0, 1], [1, 0]], 1e-9)
    assert into.tolist() == [True, False, False]
    square = Polygon([(0, 0), (2, 0), (2, 2), (0, 2)])
    # At the corner (0, 0) the material wedge is the first quadrant.
    assert entering(square, (0, 0), [[1, 1], [-1, 1], [1, 0]], 1e-9).tolist() == [
        True,
        False,
        False,
    ]


def moved(result: ml.PlanResult, offset: tuple[float, float]) -> ml.PlanResult:
    """``result`` with every piece translated by ``offset`` (same length)."""
    pieces = []
    for p in result.pieces:
        if isinstance(p, Segment):
            pieces.append(Segment(np.add(p.start, offset), np.add(p.end, offset)))
        else:
            pieces.append(Arc(np.add(p.center, offset), p.radius, p.start_angle, p.sweep))
    return ml.PlanResult(result.planner, result.status, pieces, result.length)


@pytest.mark.parametrize("planner", ["bug1", "bug2", "tangent-bug", "shortest", "potential"])
def test_check_path_accepts_every_planner_on_the_default_world(planner: str) -> None:
    world = ml.default_world()
    report = ml.check_path(world, ml.plan(planner, world))
    assert report.ok and bool(report)
    assert report.problems == ()
    assert report.clearance >= -report.tol
    assert report.to_dict()["ok"] is True


def test_check_path_rejects_a_path_moved_into_an_obstacle() -> None:
    world = ml.default_world()
    result = ml.plan("bug2", world, turn="right")
    bad = moved(result, (0.0, -1.0))  # the arc now runs through obstacle 2
    report = ml.check_path(world, bad)
    assert not report.ok
    dense = clearance(world, bad.sample(1e-4))
    assert report.clearance == pytest.approx(float(dense.min()), abs=1e-6)
    assert report.clearance < -0.5
    # The arc round obstacle 2, one lower, dips into obstacle 1 below it.
    assert report.wall == 1
    assert isinstance(bad.pieces[report.piece], Arc)
    assert any("enters obstacle 1" in line for line in report.problems)
    assert any("not at the start" in line for line in report.problems)


def test_check_path_rejects_a_segment_through_an_obstacle_and_gaps() -> None:
    world = ml.default_world()
    straight = ml.PlanResult("bug2", "reached", [Segment(world.start, world.goal)])
    report = ml.check_path(world, straight)
    assert not report.ok and report.wall == 2
    assert report.clearance == pytest.approx(-3.0, abs=1e-6)  # the m-line passes 1 from (4, 1)
    gap = ml.PlanResult(
        "bug2",
        "reached",
        [Segment(world.start, (-9, -1)), Segment((-8, -1), world.goal)],
    )
    problems = ml.check_path(world, gap).problems
    assert any("apart" in line for line in problems)
    short = ml.PlanResult("bug2", "reached", [Segment(world.start, (-8, -0.5))])
    assert any("not at the goal" in line for line in ml.check_path(world, short).problems)
    outside = ml.PlanResult("bug2", "max_steps", [Segment(world.start, (-11, 0))])
    report = ml.check_path(world, outside)
    assert report.wall == -1 and report.clearance == pytest.approx(-1.0)


def test_check_path_tangency_is_a_touch() -> None:
    world = ml.World([Circle((0, 1), 1)], None, (-3, 0), (3, 0))
    result = ml.PlanResult("shortest", "reached", [Segment(world.start, world.goal)])
    report = ml.check_path(world, result)
    assert report.ok and report.clearance == 0.0 and report.where == pytest.approx((0.0, 0.0))


def test_check_path_bad_arguments() -> None:
    world = ml.default_world()
    with pytest.raises(ParameterError, match="result"):
        ml.check_path(world, "path")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="world"):
        ml.check_path(None, ml.plan("bug2", world))  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "region",
    [
        Polygon([(0, 0), (3, 0), (3, 1), (1, 1), (1, 2), (0, 2)]),
        Outside(Polygon([(-5, -5), (5, -5), (5, 5), (-5, 5)])),
        Polygon([(-3, -3), (3, -3), (3, 3), (-3, 3)], holes=[[(-1, -1), (1, -1), (1, 1), (-1, 1)]]),
        Circle((0.5, -0.2), 1.3),
        Outside(Circle((0, 0), 4.0)),
    ],
)
def test_entering_from_many_points_is_entering_at_each(region) -> None:
    # corners, edge points, points a hair off the boundary, with many directions each
    rng = np.random.default_rng(7)
    points = []
    for ring in rings(region):
        w = ring.walk_vertices()
        if len(w):
            nxt = np.roll(w, -1, axis=0)
            for t in (0.0, 0.3, 0.5, 1.0 - 1e-12):
                points.append(w + t * (nxt - w))
        else:
            phi = rng.uniform(0, 2 * math.pi, 20)
            points.append(np.asarray(ring.center) + ring.radius * np.c_[np.cos(phi), np.sin(phi)])
    pts = np.concatenate(points)
    pts = pts + rng.normal(scale=1e-11, size=pts.shape)
    for _ in range(8):
        v = rng.normal(size=pts.shape)
        v[::7] = 0.0
        many = entering_from(region, pts, v, 1e-9)
        one = [
            bool(np.any(v[k])) and bool(entering(region, pts[k], v[k : k + 1], 1e-9)[0])
            for k in range(len(pts))
        ]
        np.testing.assert_array_equal(many, one)


def test_segments_free_is_shapely_on_a_polygon_world() -> None:
    """Random segments in a box with two polygons: free exactly when GEOS finds the segment
    outside every obstacle's interior and inside the box (no graze is drawn at random)."""
    triangle = [(-4.0, -3.0), (1.0, -2.0), (-2.0, 3.0)]
    square = [(2.0, 1.0), (6.0, 1.0), (6.0, 5.0), (2.0, 5.0)]
    world = World(
        [Polygon(triangle), Polygon(square)],
        ml.BoxBoundary((-8.0, -8.0), (8.0, 8.0)),
    )
    rng = np.random.default_rng(4)
    a, b = rng.uniform(-9.0, 9.0, (2, 400, 2))
    free = collision.segments_free(world, a, b)
    obstacles = shapely.union(shapely.Polygon(triangle), shapely.Polygon(square))
    box = shapely.box(-8.0, -8.0, 8.0, 8.0)
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    expected = shapely.covered_by(lines, box) & ~shapely.relate_pattern(
        lines, obstacles, "T********"
    )
    np.testing.assert_array_equal(free, expected)
    assert 0 < free.sum() < len(free)


def _clearance_exceeds_cases(world: World, rng: np.random.Generator) -> np.ndarray:
    """Random points over the world's box and round it, points on and a hair from
    every wall, vertices, and points that are not finite."""
    x0, y0, x1, y1 = world.bounds()
    pad = 0.2 * world.scale
    spread = rng.uniform([x0 - pad, y0 - pad], [x1 + pad, y1 + pad], (400, 2))
    on = []
    for _, region in world.walls:
        shape = region.shape if isinstance(region, Outside) else region
        if isinstance(shape, Circle):
            t = rng.uniform(0, 2 * math.pi, 40)
            ring = np.array(shape.center) + shape.radius * np.stack([np.cos(t), np.sin(t)], 1)
        else:
            v = np.array(shape.vertices)
            w = np.roll(v, -1, axis=0)
            s = rng.uniform(0, 1, (len(v), 5, 1))
            ring = np.concatenate([v, (v[:, None] + s * (w - v)[:, None]).reshape(-1, 2)])
        for gap in (0.0, 1e-12, -1e-12, 1e-9, 1e-6):
            on.append(ring + gap * world.scale * rng.standard_normal(ring.shape))
    odd = np.array([[np.nan, 0.0], [np.inf, 1.0], [0.0, -np.inf], [1e12, -1e12]])
    return np.concatenate([spread, *on, odd])


@settings(max_examples=examples(40), deadline=None)
@given(bug_worlds(), st.integers(0, 2**31), st.sampled_from([0.0, 1e-12, 1e-3, 0.5]))
def test_clearance_exceeds_is_the_full_clearance_compared(
    world: World, seed: int, margin: float
) -> None:
    from motionlab.geometry.collision import clearance_exceeds

    pts = _clearance_exceeds_cases(world, np.random.default_rng(seed))
    margin *= world.scale
    # the points that are not finite make NaN in either
    with np.errstate(invalid="ignore"):
        full = clearance(world, pts) > margin
        np.testing.assert_array_equal(clearance_exceeds(world, pts, margin), full)
        grid = pts[:24].reshape(2, 3, 4, 2)
        np.testing.assert_array_equal(
            clearance_exceeds(world, grid, margin), clearance(world, grid) > margin
        )


def test_clearance_exceeds_on_polygon_worlds_with_holes_and_polygon_boundaries() -> None:
    from motionlab.geometry.collision import clearance_exceeds
    from motionlab.worlds import PolygonBoundary, load_world
    from motionlab.worlds.random import random_world

    ring = Polygon(
        [[-6, -6], [6, -6], [6, 6], [-6, 6]], holes=[[[-3, -3], [-3, 3], [3, 3], [3, -3]]]
    )
    worlds = [
        load_world("examples/problem2_polygons.yaml"),
        World((ring, Circle((0.0, 0.0), 1.0)), BoxBoundary((-10, -10), (10, 10))),
        World(
            (Polygon([[1, 1], [2, 1], [1.5, 2]]),),
            PolygonBoundary([[-5, -5], [5, -5], [7, 3], [0, 6], [-6, 2]]),
        ),
        *(random_world("polygons", seed) for seed in range(6)),
    ]
    rng = np.random.default_rng(7)
    for world in worlds:
        pts = _clearance_exceeds_cases(world, rng)
        for margin in (0.0, 1e-12 * world.scale, 0.1):
            with np.errstate(invalid="ignore"):
                full = clearance(world, pts) > margin
                np.testing.assert_array_equal(clearance_exceeds(world, pts, margin), full)


def _every_wall_free(world: World, a: np.ndarray, b: np.ndarray, tol: float) -> np.ndarray:
    """segments_free's reference: every segment against every wall."""
    from motionlab.geometry.intersect import segments_enter

    free = np.ones(len(a), dtype=bool)
    for _, region in world.walls:
        free &= ~segments_enter(region, a, b, tol=tol)
    return free


def _segment_cases(world: World, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Segments from the points of _clearance_exceeds_cases (finite ones) to nearby and
    far points, and from each to the next (along a wall where both lie on one edge)."""
    pts = _clearance_exceeds_cases(world, rng)
    pts = pts[np.all(np.isfinite(pts), axis=1) & (np.max(np.abs(pts), axis=1) < 1e6)]
    short = pts + 0.05 * world.scale * rng.standard_normal(pts.shape)
    long = pts[rng.permutation(len(pts))]
    return np.concatenate([pts, pts, pts[:-1]]), np.concatenate([short, long, pts[1:]])


@settings(max_examples=examples(30), deadline=None)
@given(bug_worlds(), st.integers(0, 2**31), st.sampled_from([0.0, 1e-9, 0.3]))
def test_segments_free_is_every_segment_against_every_wall(
    world: World, seed: int, tol: float
) -> None:
    a, b = _segment_cases(world, np.random.default_rng(seed))
    np.testing.assert_array_equal(
        collision.segments_free(world, a, b, tol), _every_wall_free(world, a, b, tol)
    )


def test_segments_free_is_every_segment_against_every_wall_on_polygon_worlds() -> None:
    from motionlab.worlds import PolygonBoundary, load_world
    from motionlab.worlds.random import random_world

    worlds = [
        load_world("examples/problem2_polygons.yaml"),
        World(
            (Polygon([[1, 1], [2, 1], [1.5, 2]]),),
            PolygonBoundary([[-5, -5], [5, -5], [7, 3], [0, 6], [-6, 2]]),
        ),
        *(random_world("polygons", seed) for seed in range(4)),
    ]
    rng = np.random.default_rng(11)
    for world in worlds:
        a, b = _segment_cases(world, rng)
        for tol in (0.0, 1e-9 * world.scale):
            np.testing.assert_array_equal(
                collision.segments_free(world, a, b, tol), _every_wall_free(world, a, b, tol)
            )
