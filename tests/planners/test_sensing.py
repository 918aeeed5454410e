"""Analytic sensing against a brute-force dense ray fan (the slow reference)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from motionlab.geometry.boundary import boundary_frame, rings
from motionlab.geometry.distance import signed_distance
from motionlab.geometry.intersect import ray_cast
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.planners.sensing import sense
from motionlab.worlds import BoxBoundary, World, default_world

from ..budget import examples
from .tangent_worlds import DEEP_STAR_VERTICES, worlds

FAN = 2048


def brute_rho(world: World, x: np.ndarray, theta: np.ndarray, sensor_range: float) -> np.ndarray:
    """The reference: one exact ray cast per direction against every wall, nearest wins."""
    v = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    origins = np.broadcast_to(x, v.shape)
    best = np.full(theta.shape, math.inf)
    if sensor_range == 0:
        return best
    for _, region in world.walls:
        best = np.minimum(best, ray_cast(region, origins, v, sensor_range))
    return best


def away_from_critical(sensing, theta: np.ndarray, margin: float = 1e-6) -> np.ndarray:
    """Directions not within ``margin`` of a sector boundary (where rho may jump)."""
    starts = np.array([s.theta0 for s in sensing.sectors])
    gap = np.abs(np.mod(theta[:, None] - starts[None, :] + math.pi, 2 * math.pi) - math.pi)
    return gap.min(axis=1) > margin


ranges = st.sampled_from([0.0, 1.5, 4.0, math.inf])


@settings(max_examples=examples(30))
@given(worlds(), ranges)
def test_rho_equals_dense_fan(world: World, sensor_range: float) -> None:
    x = np.array(world.start)
    sensing = sense(world, x, sensor_range)
    theta = np.linspace(0.0, 2 * math.pi, FAN, endpoint=False) + 1e-4
    keep = away_from_critical(sensing, theta)
    fast = sensing.rho(theta[keep])
    slow = brute_rho(world, x, theta[keep], sensor_range)
    assert np.array_equal(np.isinf(fast), np.isinf(slow))
    finite = np.isfinite(slow)
    np.testing.assert_allclose(fast[finite], slow[finite], rtol=0, atol=1e-9 * world.scale)


def gap(ra: float, rb: float) -> float:
    """Size of the change between two rho values (inf when exactly one is inf)."""
    if math.isinf(ra) and math.isinf(rb):
        return 0.0
    if math.isinf(ra) or math.isinf(rb):
        return math.inf
    return abs(ra - rb)


def real_jumps(world: World, x: np.ndarray, sensor_range: float) -> list[tuple[float, float]]:
    """Brackets ``[a, b]`` of brute-force rho discontinuities, narrowed by bisection."""
    theta = np.linspace(0.0, 2 * math.pi, FAN + 1) + 1e-4
    rho = brute_rho(world, x, theta, sensor_range)
    out = []
    for k in range(FAN):
        a, b = float(theta[k]), float(theta[k + 1])
        ra, rb = rho[k], rho[k + 1]
        if gap(ra, rb) <= 0.05:
            continue
        # Bisect: a real jump keeps its size as the bracket shrinks; a steep
        # but continuous stretch does not.
        for _ in range(40):
            m = 0.5 * (a + b)
            rm = brute_rho(world, x, np.array([m]), sensor_range)[0]
            if gap(ra, rm) > gap(rm, rb):
                b, rb = m, rm
            else:
                a, ra = m, rm
        if gap(ra, rb) > 1e-3:
            out.append((a, b))
    return out


@settings(max_examples=examples(15))
@given(worlds(max_obstacles=3), st.sampled_from([2.0, 5.0, math.inf]))
def test_every_fan_jump_has_an_endpoint(world: World, sensor_range: float) -> None:
    x = np.array(world.start)
    sensing = sense(world, x, sensor_range)
    angles = np.array([e.theta for e in sensing.endpoints])
    for a, b in real_jumps(world, x, sensor_range):
        gap = np.abs(np.mod(angles - 0.5 * (a + b) + math.pi, 2 * math.pi) - math.pi)
        assert len(angles) and gap.min() <= (b - a) + 1e-9, (a, b, angles)


@settings(max_examples=examples(25))
@given(worlds(max_obstacles=3), st.sampled_from([2.0, 5.0, math.inf]))
def test_every_endpoint_is_a_seen_discontinuity(world: World, sensor_range: float) -> None:
    x = np.array(world.start)
    sensing = sense(world, x, sensor_range)
    # Beside a tangent direction rho moves like sqrt(eps): keep eps tiny.
    eps = 1e-10
    for e in sensing.endpoints:
        sides = brute_rho(world, x, np.array([e.theta - eps, e.theta + eps]), sensor_range)
        # The point is seen from one side, at its distance, and rho jumps across it.
        assert np.min(np.abs(sides - e.distance)) <= 1e-4 * world.scale
        assert gap(float(sides[0]), float(sides[1])) > 1e-5
        assert abs(float(world.clearance(e.point))) <= 1e-9 * world.scale


@settings(max_examples=examples(20))
@given(worlds(max_obstacles=3), ranges)
def test_closest_visible_point_against_sampled_visible_set(
    world: World, sensor_range: float
) -> None:
    x = np.array(world.start)
    g = np.array(world.goal)
    sensing = sense(world, x, sensor_range)
    d_reach, p = sensing.closest_visible(g)
    assert d_reach == pytest.approx(math.dist(p, g), abs=1e-12)
    # The reference: the visible set sampled along a dense fan of rays.
    theta = np.linspace(0.0, 2 * math.pi, FAN, endpoint=False)
    reach = np.minimum(brute_rho(world, x, theta, sensor_range), sensor_range)
    reach = np.minimum(reach, 3 * world.scale)
    t = np.linspace(0.0, 1.0, 400)[None, :] * reach[:, None]
    pts = x + t[..., None] * np.stack([np.cos(theta), np.sin(theta)], axis=-1)[:, None, :]
    sampled = float(np.min(np.linalg.norm(pts - g, axis=-1)))
    # Nothing sampled is closer; the samples come as close as their spacing allows.
    spacing = float(reach.max()) * (2 * math.pi / FAN + 1 / 400)
    assert sampled >= d_reach - 1e-9 * world.scale
    assert sampled <= d_reach + spacing + 1e-9
    # The point returned is itself visible: the segment to it is free.
    assert float(world.clearance(np.linspace(x, p, 50)).min()) >= -1e-9 * world.scale
    if sensor_range < math.inf:
        assert math.dist(x, p) <= sensor_range + 1e-9


@settings(max_examples=examples(25))
@given(worlds(max_obstacles=3), ranges, st.floats(0.0, 1.0))
def test_rho_from_a_boundary_point_equals_dense_fan(
    world: World, sensor_range: float, fraction: float
) -> None:
    walls = [i for i, _ in world.walls]
    index = walls[int(fraction * 7919) % len(walls)]
    region = world.wall(index)
    ring = rings(region)[0]
    x = boundary_frame(region, fraction * ring.length).point
    corners = ring.walk_vertices()
    # Near a corner the reference's probe below would step past short chords.
    assume(len(corners) == 0 or np.hypot(*(corners - x).T).min() > 0.05)
    sensing = sense(world, x, sensor_range)
    theta = np.linspace(0.0, 2 * math.pi, FAN, endpoint=False) + 1e-4
    keep = away_from_critical(sensing, theta, margin=1e-3)
    theta = theta[keep]
    fast = sensing.rho(theta)
    # Reference: directions into the wall under the robot see it at distance 0;
    # the others are cast past the contact point.
    v = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    slow = np.full(theta.shape, math.inf)
    if sensor_range > 0:
        for i, other in world.walls:
            min_t = 1e-7 if i == index else 0.0
            hit = ray_cast(other, np.broadcast_to(x, v.shape), v, sensor_range, min_t=min_t)
            slow = np.minimum(slow, hit)
    into = signed_distance(region, x + 1e-7 * v) < 0
    slow = np.where(into, 0.0, slow)
    assert np.array_equal(np.isinf(fast), np.isinf(slow))
    finite = np.isfinite(slow)
    np.testing.assert_allclose(fast[finite], slow[finite], rtol=0, atol=1e-8 * world.scale)


def test_tangent_points_of_a_circle_by_hand() -> None:
    world = World([Circle((0, 0), 1)], None, (-2, 0), (5, 0))
    sensing = sense(world, world.start, math.inf)
    # Tangent points from (-2, 0) to the unit circle: (-1/2, +-sqrt(3)/2).
    points = sorted(e.point for e in sensing.endpoints)
    np.testing.assert_allclose(points, [(-0.5, -math.sqrt(3) / 2), (-0.5, math.sqrt(3) / 2)])
    assert {e.wall for e in sensing.endpoints} == {0}
    # Beyond the tangents nothing is seen (unbounded plane).
    assert math.isinf(float(sensing.rho(math.pi)))
    assert float(sensing.rho(0.0)) == pytest.approx(1.0)


def test_range_circle_endpoints_by_hand() -> None:
    # A wall x = 1 seen from the origin with R = 2: the visible piece ends where
    # the range circle meets it, at (1, +-sqrt(3)).
    square = Polygon([(1, -5), (3, -5), (3, 5), (1, 5)])
    world = World([square], None, (0, 0), (5, 0))
    sensing = sense(world, world.start, 2.0)
    points = sorted(e.point for e in sensing.endpoints)
    np.testing.assert_allclose(points, [(1, -math.sqrt(3)), (1, math.sqrt(3))])
    assert sensing.closest_visible(world.goal)[0] == pytest.approx(4.0)


def test_occluding_vertex_and_its_shadow_by_hand() -> None:
    box = BoxBoundary((-10, -10), (10, 10))
    square = Polygon([(1, -1), (3, -1), (3, 1), (1, 1)])
    world = World([square], box, (0, 0), (9, 0))
    sensing = sense(world, world.start, math.inf)
    points = {(round(p[0], 9), round(p[1], 9)) for p in (e.point for e in sensing.endpoints)}
    # The near corners (1, +-1) occlude; their shadows fall on x = 10 at y = +-10.
    assert points == {(1.0, 1.0), (1.0, -1.0), (10.0, 10.0), (10.0, -10.0)}


def test_robot_on_a_circle_sees_the_contact_half_plane() -> None:
    world = World([Circle((0, 0), 1)], None, (2, 0), (5, 0))
    sensing = sense(world, (1.0, 0.0), math.inf)
    assert float(sensing.rho(math.pi)) == 0.0
    assert math.isinf(float(sensing.rho(0.3)))
    assert sensing.closest_visible(world.goal)[0] == 0.0


def test_problem_set_start_sees_the_graze() -> None:
    world = default_world()
    sensing = sense(world, world.start, math.inf)
    points = {(round(e.point[0], 9), round(e.point[1], 9)) for e in sensing.endpoints}
    # The m-line y = 0 touches circle 0 at (-7, 0); (-9, 2) is its other tangent point.
    assert (-7.0, 0.0) in points and (-9.0, 2.0) in points


def test_robot_at_a_square_corner_sees_the_material_wedge() -> None:
    square = Polygon([(-1, -1), (1, -1), (1, 1), (-1, 1)])
    world = World([square], None, (2, 2), (5, 5))
    sensing = sense(world, (1.0, 1.0), math.inf)
    assert float(sensing.rho(5 * math.pi / 4)) == 0.0
    assert float(sensing.rho(math.pi + 0.1)) == 0.0
    assert math.isinf(float(sensing.rho(math.pi / 4)))
    assert math.isinf(float(sensing.rho(math.pi - 0.1)))


@pytest.mark.parametrize("wall", ["edge", "circle"])
def test_a_range_circle_tangent_to_a_wall_sees_no_sliver(wall: str) -> None:
    # Found by the deep hypothesis profile: the robot 2 above the box's bottom
    # edge with R = 2. The range circle touches the wall at one point; rounding
    # in the discriminant used to open a visible sliver 2.7e-7 wide there, with
    # two endpoints that no ray sees.
    x = (2.309772, -8.0)
    if wall == "edge":
        world = World([Circle((-6, -6), 1)], BoxBoundary((-10, -10), (10, 10)), x, (0, 0))
    else:
        world = World([Circle((2.309772, -11.0), 1.0)], None, x, (0, 0))
    sensing = sense(world, x, 2.0)
    assert sensing.endpoints == ()
    down = 1.5 * math.pi + np.linspace(-1e-6, 1e-6, 41)
    assert np.all(np.isinf(sensing.rho(down)))


@settings(max_examples=examples(20), deadline=None)
@given(world=worlds(), sensor_range=st.sampled_from([0.0, 1.0, 3.0, math.inf]))
def test_sector_arrays_say_what_the_sectors_say(world: World, sensor_range: float) -> None:
    # the per-sector arrays the closed forms run on, against the sector objects
    sensing = sense(world, world.start, sensor_range)
    kinds = ("near", "far", "edge", "range", "contact")
    assert [kinds[c] for c in sensing.codes.tolist()] == [s.kind for s in sensing.sectors]
    assert sensing.walls.tolist() == [-2 if s.wall is None else s.wall for s in sensing.sectors]
    assert sensing.edges.tolist() == [s.edge for s in sensing.sectors]


def test_a_sensor_told_there_is_no_contact_sees_what_it_would_find() -> None:
    # Tangent Bug passes contact=() when no wall is within the tolerance
    world = default_world()
    x = np.array([-4.5, 0.3])
    found, told = sense(world, x, 3.0), sense(world, x, 3.0, contact=())
    assert found.contact == ()
    assert found.sectors == told.sectors
    assert found.endpoints == told.endpoints


def test_a_hair_before_a_convex_corner_no_sliver_runs_into_the_wall() -> None:
    # A star's convex corner A = vertex 8 (-1.049, -1.818); its next edge runs
    # to the reflex corner vertex 9. From x on the edge into A, 2e-8 before A
    # (the tolerance is 2e-8, so the contact wedge is A's), the directions
    # between "towards vertex 9" and the next edge's own direction run a hair
    # inside that edge and, past vertex 9, deep into the star (shapely says
    # 0.3 deep within the range): they are blocked, not open range.
    star = shapely.Polygon(DEEP_STAR_VERTICES)
    vertices = np.asarray(star.exterior.coords)[:-1]
    world = World([Polygon(vertices)], BoxBoundary((-10, -10), (10, 10)), (-9, -9), (2.56, 2.39))
    x = np.array([-1.0494406118352189, -1.8176844346731817])
    tol = 1e-9 * world.scale
    assert star.exterior.distance(shapely.Point(x)) < 1e-15
    assert 0.5 * tol < float(np.linalg.norm(x - vertices[8])) <= tol
    sensor_range = 2.5
    sensing = sense(world, x, sensor_range, contact=(0,))
    to_reflex = math.atan2(*(vertices[9] - x)[::-1])
    along_edge = math.atan2(*(vertices[9] - vertices[8])[::-1])
    assert 0 < along_edge - to_reflex < 1e-7
    for theta in np.linspace(to_reflex, along_edge, 7)[1:-1]:
        ray = shapely.LineString(
            [x, x + sensor_range * np.array([math.cos(theta), math.sin(theta)])]
        )
        assert ray.intersection(star).length > 1.0  # the ray runs through the star
        assert float(sensing.rho(theta)) == 0.0
    # What the sensor says it sees is never inside the star.
    _, q = sensing.closest_visible(world.goal)
    assert not star.buffer(-tol).contains(shapely.Point(q))
    for e in sensing.endpoints:
        assert not star.buffer(-tol).contains(shapely.Point(e.point))
