"""The shared boundary follower against closed forms, shapely and brute force."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.errors import ParameterError
from motionlab.geometry.boundary import boundary_frame
from motionlab.geometry.intersect import first_entry
from motionlab.geometry.shapes import Circle, Outside, Polygon
from motionlab.planners.follow import Contour, Walk, first_wall_hit, turn_direction
from motionlab.worlds import World, default_world

from ..budget import examples
from .bug_worlds import bug_worlds

L_SHAPE = Polygon([(0, 0), (4, 0), (4, 1), (1, 1), (1, 3), (0, 3)])
RING = Polygon([(-3, -3), (3, -3), (3, 3), (-3, 3)], holes=[[(-1, -1), (1, -1), (1, 1), (-1, 1)]])


def _dense(walk: Walk, u_max: float, n: int = 20001) -> tuple[np.ndarray, np.ndarray]:
    u = np.linspace(0.0, u_max, n)
    return u, walk.point(u)


def test_turn_direction() -> None:
    assert turn_direction("left") == -1
    assert turn_direction("right") == 1
    with pytest.raises(ParameterError, match="turn"):
        turn_direction("up")


@pytest.mark.parametrize("direction", [1, -1])
def test_circle_walk_is_the_analytic_arc(direction: int) -> None:
    c = Circle((4, 1), 4)
    walk = Walk(Contour(2, 0, c), 0.0, direction)
    u = np.linspace(0, 30, 7)
    th = direction * u / 4
    expected = np.stack([4 + 4 * np.cos(th), 1 + 4 * np.sin(th)], axis=-1)
    np.testing.assert_allclose(walk.point(u), expected, atol=1e-12)
    pieces = walk.pieces(0.0, 30.0)
    assert len(pieces) == math.ceil(30 / (8 * math.pi))  # one piece per lap
    for p in pieces:
        np.testing.assert_allclose(p.point(np.array([p.u0, p.u1])), walk.point([p.u0, p.u1]))
    pts = walk.samples(0.0, 30.0)
    np.testing.assert_allclose(np.hypot(pts[:, 0] - 4, pts[:, 1] - 1), 4.0, atol=1e-12)


@pytest.mark.parametrize("direction", [1, -1])
def test_world_boundary_walk_turns_the_other_way(direction: int) -> None:
    walk = Walk(Contour(-1, 0, Outside(Circle((0, 0), 10))), 0.0, direction)
    # s increases clockwise round the world boundary.
    p = walk.point(np.array(10 * math.pi / 2))
    np.testing.assert_allclose(p, [0.0, -10.0 * direction], atol=1e-12)


@pytest.mark.parametrize("polygon", [L_SHAPE, RING])
@pytest.mark.parametrize("direction", [1, -1])
@pytest.mark.parametrize("s0", [0.0, 1.0, 2.5])
def test_polygon_pieces_include_every_corner(polygon: Polygon, direction: int, s0: float) -> None:
    for ring_index in range(len(polygon.rings)):
        walk = Walk(Contour(0, ring_index, polygon), s0, direction)
        total = walk.length
        pieces = walk.pieces(0.0, total)
        assert sum(p.u1 - p.u0 for p in pieces) == pytest.approx(total, rel=1e-12)
        pts = walk.samples(0.0, total)
        ring = polygon.rings[ring_index]
        for v in ring:  # every corner is a sample
            assert np.min(np.hypot(*(pts - v).T)) < 1e-12
        # consecutive samples are joined by boundary segments: the polyline is exact
        assert np.linalg.norm(np.diff(pts, axis=0), axis=1).sum() == pytest.approx(total)
        boundary = shapely.LinearRing(ring)
        assert max(boundary.distance(shapely.Point(p)) for p in pts) < 1e-12


def test_disk_world_m_line_meetings() -> None:
    world = default_world()
    hit = first_wall_hit(world, world.start, world.goal)
    assert hit is not None and hit.wall == 2
    assert hit.point == pytest.approx((4 - math.sqrt(15), 0.0), abs=1e-12)
    walk = Walk(hit.contour, hit.s, turn_direction("right"))
    meets = walk.meetings(world.start, world.goal)
    # the other crossing, then the hit point again after a full loop
    assert meets[0].point == pytest.approx((4 + math.sqrt(15), 0.0), abs=1e-12)
    half = math.atan2(1, math.sqrt(15))  # angle of the chord's ends below the centre
    arc = 4 * (math.pi - 2 * half)
    assert meets[0].u == pytest.approx(arc, rel=1e-12)
    assert meets[-1].u == pytest.approx(walk.length, rel=1e-12)
    left = Walk(hit.contour, hit.s, turn_direction("left")).meetings(world.start, world.goal)
    assert left[0].u == pytest.approx(8 * math.pi - arc, rel=1e-12)


def test_graze_is_a_meeting_but_not_a_hit() -> None:
    world = default_world()
    # the m-line touches circle 0 at (-7, 0): no hit before circle 2
    assert first_wall_hit(world, world.start, (-5.0, 0.0)) is None
    walk = Walk(Contour(0, 0, world.obstacles[0]), 0.0, 1)
    meets = walk.meetings(world.start, world.goal)
    assert len(meets) == 1
    assert meets[0].point == pytest.approx((-7.0, 0.0), abs=1e-9)
    assert meets[0].u == pytest.approx(2 * 3 * math.pi / 2, rel=1e-12)


def test_collinear_edge_meets_at_both_ends() -> None:
    walk = Walk(Contour(0, 0, L_SHAPE), 0.0, 1)  # s = 0 at (0, 0), along y = 0
    meets = walk.meetings((-1.0, 0.0), (2.0, 0.0), after=-1.0)
    # ... and the start corner again when the loop closes
    assert [m.point for m in meets] == [pytest.approx(p) for p in [(0, 0), (2, 0), (0, 0)]]
    assert [m.u for m in meets] == [pytest.approx(u) for u in [0.0, 2.0, walk.length]]


polygons = st.sampled_from([L_SHAPE, RING, Polygon([(0, 0), (3, 1), (1, 4)])])


@settings(max_examples=examples(40))
@given(
    polygon=polygons,
    s0=st.floats(0, 20),
    direction=st.sampled_from([1, -1]),
    # grid coordinates: shapely's exact predicates and ours see the same degeneracies
    a=st.tuples(st.integers(-40, 40), st.integers(-40, 40)).map(lambda p: (p[0] / 8, p[1] / 8)),
    b=st.tuples(st.integers(-40, 40), st.integers(-40, 40)).map(lambda p: (p[0] / 8, p[1] / 8)),
)
def test_polygon_meetings_equal_shapely(
    polygon: Polygon, s0: float, direction: int, a: tuple, b: tuple
) -> None:
    if math.dist(a, b) < 1e-3:
        return
    walk = Walk(Contour(0, 0, polygon), s0, direction)
    meets = walk.meetings(a, b, after=-1.0)
    inter = shapely.LinearRing(polygon.rings[0]).intersection(shapely.LineString([a, b]))
    ref = [] if inter.is_empty else [g for g in getattr(inter, "geoms", [inter])]
    if any(g.geom_type != "Point" for g in ref):
        return  # collinear overlap: covered by its own test
    got = sorted({(round(m.point[0], 7), round(m.point[1], 7)) for m in meets})
    want = sorted({(round(g.x, 7), round(g.y, 7)) for g in ref})
    assert len(got) == len(want)
    if got:
        np.testing.assert_allclose(np.array(got), np.array(want), atol=1e-6)
    for m in meets:  # u is where the walk really is
        assert walk.point(np.array(m.u)) == pytest.approx(m.point, abs=1e-9)


@settings(max_examples=examples(40))
@given(
    shape=st.sampled_from([L_SHAPE, RING, Circle((1, 1), 2)]),
    s0=st.floats(0, 20),
    direction=st.sampled_from([1, -1]),
    target=st.tuples(st.floats(-6, 6), st.floats(-6, 6)),
    frac=st.floats(0.05, 1.6),
)
def test_closest_and_first_within_against_brute_force(
    shape: Circle | Polygon, s0: float, direction: int, target: tuple, frac: float
) -> None:
    walk = Walk(Contour(0, 0, shape), s0, direction)
    u_max = frac * walk.length
    u, pts = _dense(walk, u_max)
    d = np.hypot(*(pts - np.asarray(target)).T)
    best = walk.closest_to(target, u_max=u_max)
    assert best.distance <= d.min() + 1e-12
    assert best.distance >= d.min() - walk.length / 20000  # dense grid resolution
    assert math.dist(best.point, target) == pytest.approx(best.distance, abs=1e-12)
    assert walk.point(np.array(best.u)) == pytest.approx(best.point, abs=1e-9)
    radius = float(np.quantile(d, 0.3))
    first = walk.first_within(target, radius, u_max=u_max)
    inside = np.flatnonzero(d <= radius)
    assert first is not None
    assert u[max(inside[0] - 1, 0)] - 1e-9 <= first <= u[inside[0]] + 1e-9
    assert math.dist(walk.point(np.array(first)), target) <= radius + 1e-9
    # the generic sampled version never fires early, and agrees once it resolves the feature
    g = np.asarray(target)

    def near(p: np.ndarray) -> np.ndarray:
        return np.hypot(*(p - g).T) <= radius

    where = walk.first_where(near, u_max=u_max)
    assert where is not None and where >= first - 1e-9 and near(walk.point(np.array([where])))[0]
    fine = walk.first_where(near, u_max=u_max, per_edge=4000, max_angle=1e-3)
    assert fine == pytest.approx(first, abs=1e-7)
    _, vmin = walk.minimum_of(lambda p: np.hypot(*(p - g).T), u_max=u_max)
    assert vmin == pytest.approx(best.distance, abs=1e-7)


def test_closest_ties_go_first_along_the_walk() -> None:
    c = Circle((0, 0), 1)
    walk = Walk(Contour(0, 0, c), 1.0, -1)
    best = walk.closest_to((0.0, 0.0))  # every point ties
    assert best.u == 0.0
    square = Polygon([(-1, -1), (1, -1), (1, 1), (-1, 1)])
    walk = Walk(Contour(0, 0, square), 2.0, 1)  # from (1, -1) walking up
    best = walk.closest_to((0.0, 3.0))  # (0, 1): top edge, unique
    assert best.point == pytest.approx((0.0, 1.0))
    best = walk.closest_to((0.0, 0.0))  # all four edge midpoints tie: the first is (1, 0)
    assert best.point == pytest.approx((1.0, 0.0))
    assert best.u == pytest.approx(1.0)


@settings(max_examples=examples(40))
@given(
    world=bug_worlds(),
    a=st.tuples(st.integers(-900, 900), st.integers(-900, 900)),
    b=st.tuples(st.integers(-900, 900), st.integers(-900, 900)),
)
def test_first_wall_hit_equals_first_entry_per_wall(world: World, a: tuple, b: tuple) -> None:
    """The vectorised closed form for circles agrees with geometry.intersect, wall by wall."""
    pa, pb = np.array(a) / 100, np.array(b) / 100
    tol = 1e-9 * world.scale
    ref = [(c.t, i) for i, r in world.walls if (c := first_entry(r, pa, pb, tol=tol)) is not None]
    hit = first_wall_hit(world, pa, pb)
    if not ref:
        assert hit is None
        return
    t, wall = min(ref)
    assert hit is not None
    assert hit.t == pytest.approx(t, abs=1e-9)
    assert hit.wall == wall or abs(sorted(ref)[1][0] - t) < 1e-9
    assert hit.contour.point(hit.s) == pytest.approx(hit.point, abs=1e-9)


def test_the_minimum_at_a_kink_late_in_the_walk_is_found_to_the_bracket() -> None:
    """A target on the L's left edge, 12.7 along the walk (found by the deep profile).

    The distance has a V-shaped kink there; SciPy's bounded Brent stops within
    sqrt(eps) |x| of it, which in the walk's own distance was 1.2e-7.
    """
    walk = Walk(Contour(0, 0, L_SHAPE), 0.0, 1)
    target = np.array([0.0, 1.2648478398627312])
    u, value = walk.minimum_of(lambda p: np.hypot(*(p - target).T))
    assert value <= 1e-9
    assert walk.point(np.array(u)) == pytest.approx(target, abs=1e-9)


@settings(max_examples=examples(60))
@given(
    shape=st.sampled_from(
        [Circle((0.3, -0.2), 2.0), Polygon([(1.0, 2.6), (-2.6, 1.0), (-1.0, -2.6), (2.6, -1.0)])]
    ),
    s=st.floats(0, 1),
    hair=st.sampled_from([-0.9, -0.5, 0.0, 0.1, 0.5, 0.9, 1.1, 3.0]),
    radius=st.sampled_from([2e-9, 2e-8, 1e-6]),
    direction=st.sampled_from([1, -1]),
)
def test_first_within_finds_a_target_a_hair_from_the_wall(
    shape: Circle | Polygon, s: float, hair: float, radius: float, direction: int
) -> None:
    # A target hair * radius off a boundary point (outside, on, inside): the
    # walk comes within radius of it exactly when its closest point does.
    # The quadratic's difference of squares once lost a radius near the
    # tolerance to rounding (the deep profile: a goal 2e-9 off an edge 4 long,
    # Tangent Bug with R = 0.5 called it unreachable).
    contour = Contour(0, 0, shape)
    frame_s = s * contour.length
    walk = Walk(contour, 0.0, direction)
    frame = boundary_frame(shape, frame_s)
    g = frame.point + hair * radius * frame.normal
    loop = walk.length
    nearest = walk.closest_to(g, u_max=loop).distance
    found = walk.first_within(g, radius, u_max=loop)
    # rounding of coordinates near 3: a few 1e-16
    if nearest <= radius - 1e-14:
        assert found is not None
        assert float(np.linalg.norm(walk.point(np.array(found)) - g)) <= radius + 1e-14
    elif nearest > radius + 1e-14:
        assert found is None
