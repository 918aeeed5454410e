"""Worlds at the edge of exactness (issue 11): each once exactly, then its whole class.

Repeated and straight polygon vertices, a polygon edge lying on the m-line,
sensor ranges below the geometric tolerance, a goal a hair from a wall, an
m-line grazing a circle. Each case is held to its exact answer (hand-computed
or the exact shortest path), its path checked free.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab import plan
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.planners.result import PlanResult, Status
from motionlab.planners.sensing import sense
from motionlab.worlds import BoxBoundary, DiskBoundary, World, default_world

from ..budget import examples
from .bug_worlds import edge_worlds, many_vertices
from .path_checks import assert_exact_path

BOX = BoxBoundary((-10, -10), (10, 10))


def _repeated_vertex_world() -> World:
    # [1, -1] twice: the square [-1, 1]^2 with a repeated corner (issue 11 point 1)
    square = Polygon([[-1, -1], [1, -1], [1, -1], [1, 1], [-1, 1]])
    return World([square], BOX, (-9, 0), (9, 0))


def test_repeated_vertex_is_dropped_before_planning() -> None:
    world = _repeated_vertex_world()
    assert world.obstacles[0] == Polygon([[-1, -1], [1, -1], [1, 1], [-1, 1]])
    optimum = plan("shortest", world)
    # over a corner of the square: two tangents of length sqrt(8^2 + 1) and the top edge
    assert optimum.length == pytest.approx(2 * math.hypot(8, 1) + 2, rel=1e-12)
    for turn in ("left", "right"):
        result = plan("bug2", world, turn=turn)
        assert result.status is Status.REACHED
        # 8 to the square, half a side, a side, half a side, 8 to the goal
        assert result.length == pytest.approx(20.0, rel=1e-12)
        kinds = [(e.kind, e.point) for e in result.events]
        assert kinds == [("hit", (-1.0, 0.0)), ("m_line", (1.0, 0.0)), ("leave", (1.0, 0.0))]
        assert_exact_path(world, result)
    for sensor_range in (0.0, 1.0, math.inf):
        result = plan("tangent-bug", world, sensor_range=sensor_range)
        assert result.status is Status.REACHED
        assert result.length >= optimum.length * (1 - 1e-12)
        assert_exact_path(world, result)
    # with an unlimited range Tangent Bug runs corner to corner: the optimum
    assert plan("tangent-bug", world).length == pytest.approx(optimum.length, rel=1e-12)


def test_polygon_edge_on_the_m_line_is_not_crossed() -> None:
    # issue 11 point 2: the m-line y = 0 enters the polygon at (-2.5, 0), runs
    # inside it (at most 0.124 deep) to the corner (-2, 0), then along the edge to (-1, 0)
    world = World([Polygon([[-1, 0], [-2, 0], [-4, 1], [-1, -1]])], BOX, (-9, 0), (9, 0))
    optimum = plan("shortest", world)
    assert optimum.status is Status.REACHED
    # under the bottom corner (-1, -1), then straight to the goal
    assert optimum.length == pytest.approx(math.hypot(8, 1) + math.hypot(10, 1), rel=1e-12)
    assert plan("tangent-bug", world).length == pytest.approx(optimum.length, rel=1e-12)
    lengths = []
    for sensor_range in (0.0, 1.0, 2.0, 3.0, 5.0):
        result = plan("tangent-bug", world, sensor_range=sensor_range)
        assert result.status is Status.REACHED
        assert result.length >= optimum.length * (1 - 1e-12)
        assert_exact_path(world, result)
        lengths.append(result.length)
    # a longer range sees the corner earlier: never a longer path
    assert lengths[1:] == sorted(lengths[1:], reverse=True)
    for name in ("bug1", "bug2"):
        result = plan(name, world)
        assert result.status is Status.REACHED
        assert_exact_path(world, result)


@pytest.mark.parametrize("sensor_range", [1e-9, 5e-9, 1e-8, 2e-8])
def test_a_range_below_the_tolerance_is_the_contact_sensor(sensor_range: float) -> None:
    # issue 11 point 4: the disk world has scale 20, tolerance 2e-8
    world = default_world()
    contact = plan("tangent-bug", world, sensor_range=0.0)
    result = plan("tangent-bug", world, sensor_range=sensor_range)
    assert result.status is Status.REACHED
    assert result.params["sensor_range"] == sensor_range
    assert result.length == contact.length
    np.testing.assert_array_equal(result.path, contact.path)


@pytest.mark.parametrize("sensor_range", [3e-8, 1e-7, 1e-6])
def test_a_tiny_range_above_the_tolerance_reaches(sensor_range: float) -> None:
    world = default_world()
    optimum = plan("shortest", world)
    result = plan("tangent-bug", world, sensor_range=sensor_range)
    assert result.status is Status.REACHED
    assert result.length >= optimum.length * (1 - 1e-12)
    assert_exact_path(world, result)


def test_a_goal_a_hair_from_a_circle_is_reached_on_it() -> None:
    # issue 11 point 5: the goal (9, 0) lies 1e-9 (below the tolerance 2e-8) from the circle
    r = 1.999999999
    world = World([Circle((7, 0), r)], DiskBoundary((0, 0), 10), (-9, 0), (9, 0))
    tol = 1e-9 * world.scale
    optimum = plan("shortest", world)
    assert optimum.status is Status.REACHED
    # over the top: m-line hit at 7 - r, half the circle, then the last hair
    half_round = (7 - r + 9) + math.pi * r + (9 - 7 - r)
    for sensor_range in (0.0, 1.0, 2.0, math.inf):
        result = plan("tangent-bug", world, sensor_range=sensor_range)
        assert result.status is Status.REACHED, sensor_range
        assert not [e for e in result.events if e.kind == "switch" and e.point[0] > 8.9]
        np.testing.assert_array_equal(result.path[-1], world.goal)
        assert result.length >= optimum.length - tol
        assert_exact_path(world, result)
        if sensor_range == math.inf:
            assert result.length == pytest.approx(optimum.length, abs=tol)
        else:
            assert result.length == pytest.approx(half_round, abs=tol)
    for name in ("bug1", "bug2"):
        assert plan(name, world).status is Status.REACHED


@pytest.mark.parametrize("sensor_range", [2.0, 3.0])
def test_an_m_line_grazing_a_circle_is_passed(sensor_range: float) -> None:
    # issue 11 point 6: y = 0 touches circle 1 at (-5, 0), its top
    world = World(
        [Circle((-2, -0.5), 1.5), Circle((-5, -1), 1)], DiskBoundary((0, 0), 10), (-9, 0), (9, 0)
    )
    unlimited = plan("tangent-bug", world)
    contact = plan("tangent-bug", world, sensor_range=0.0)
    # beyond the graze both run into circle 0 on the m-line and round its top
    assert contact.length == pytest.approx(unlimited.length, rel=1e-12)
    result = plan("tangent-bug", world, sensor_range=sensor_range, max_steps=200)
    assert result.status is Status.REACHED
    assert result.steps < 20
    assert result.length == pytest.approx(unlimited.length, rel=1e-9)
    assert result.length >= plan("shortest", world).length
    assert_exact_path(world, result)


def test_a_start_just_past_the_tolerance_sees_the_circle_it_nearly_touches() -> None:
    # 2e-8 (the tolerance, to rounding) off a unit circle: the robot is not on
    # the wall, so the circle's tangent directions bound what it sees; without
    # them the sensor took the whole circle for one near side, chose a
    # "corner" behind the robot and cut 0.141 deep through the circle.
    start = (1.00000002, 0.0)
    goal = (-3.3291746923771393, 7.274379414605454)
    world = World([Circle((0, 0), 1)], BOX, start, goal)
    optimum = plan("shortest", world)
    for turn in ("left", "right"):
        result = plan("tangent-bug", world, sensor_range=math.inf, turn=turn)
        assert result.status is Status.REACHED
        assert_exact_path(world, result)
        # to the tangent point seen from the start, round the rim, then the
        # tangent from the goal: the optimum
        assert result.length == pytest.approx(optimum.length, abs=1e-9 * world.scale)
    sensing = sense(world, np.array(start), math.inf)
    assert sensing.contact == ()
    assert all(e.distance > 0 for e in sensing.endpoints)
    # the two tangent points: sqrt(d^2 - 1) from the start
    tangent = math.sqrt(start[0] ** 2 - 1)
    near = sorted(e.distance for e in sensing.endpoints if e.wall == 0)
    assert near == pytest.approx([tangent, tangent], rel=1e-6)


def _notch(x0: float, side: float, phi: float) -> World:
    # issue 11 point 2's notch turned by phi: an edge on the m-line and an
    # edge the m-line crosses, met obliquely
    pts = np.array([(x0 + 1, 0.0), (x0, 0.0), (x0 - 2, side), (x0 + 1, -side)])
    rot = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    ends = np.array([(-9.0, 0.0), (9.0, 0.0)]) @ rot.T
    return World([Polygon(pts @ rot.T)], BOX, tuple(ends[0]), tuple(ends[1]))


@pytest.mark.parametrize(
    ("x0", "side", "phi"),
    [
        # the robot stopped R short of an oblique edge, within the tolerance
        # of it, and crept forward by rounding errors into max_steps
        (4.504636963259353, -1.0, 0.9057815605287021),
        (-4.604071233357971, 1.0, 3.3212242924482505),
        # a sliver sector along the edge under the robot gave visible points
        # 0.8 beyond a range of 1e-6, and the follower reported unreachable
        (-2.7479281000940814, 1.0, 1.8860003910648933),
    ],
)
@pytest.mark.parametrize("sensor_range", [3e-8, 1e-7, 1e-6])
def test_a_tiny_range_on_a_notch_reaches_in_few_steps(
    x0: float, side: float, phi: float, sensor_range: float
) -> None:
    world = _notch(x0, side, phi)
    optimum = plan("shortest", world)
    result = plan("tangent-bug", world, sensor_range=sensor_range, max_steps=1000)
    assert result.status is Status.REACHED
    # the approach to a wall is about R / step = 128 integration steps, not
    # 128 ln(R / tolerance) (and never a creep of rounding errors)
    assert result.steps <= 300
    assert result.length >= optimum.length - 1e-9 * world.scale
    assert_exact_path(world, result)


def test_the_range_sensor_never_sees_beyond_its_range() -> None:
    world = _notch(-2.7479281000940814, 1.0, 1.8860003910648933)
    # on the crossed edge, a rounding hair off its line, 1.3e-6 from the m-line
    hit = plan("tangent-bug", world, sensor_range=1e-6).events[0]
    assert hit.kind == "hit"
    x = np.array(hit.point)
    g = np.array(world.goal)
    rounding = 1e-12 * world.scale  # coordinates near 3 carry about 4e-16 of rounding
    for sensor_range in (1e-7, 1e-6, 1e-3):
        sensing = sense(world, x, sensor_range, contact=(0,))
        d_reach, q = sensing.closest_visible(g)
        far = float(np.linalg.norm(g - x)) - sensor_range - rounding
        assert float(np.linalg.norm(np.array(q) - x)) <= sensor_range + rounding
        assert d_reach >= far
        assert sensing.closest_on_wall(g, 0) >= far


# -- the whole class: adversarial worlds for every planner --------------------

BUDGET = 200


def _runs(world: World, sensor_range: float) -> list[PlanResult]:
    """Every Bug-family run on ``world``; Tangent Bug also with ``sensor_range``."""
    runs = [
        plan("bug1", world, max_steps=BUDGET),
        plan("bug1", world, turn="right", max_steps=BUDGET),
        plan("bug2", world, max_steps=BUDGET),
        plan("bug2", world, turn="right", max_steps=BUDGET),
        plan("tangent-bug", world, sensor_range=0.0, max_steps=BUDGET),
        plan("tangent-bug", world, sensor_range=math.inf, turn="right", max_steps=BUDGET),
    ]
    if sensor_range >= 1.0:
        # a coarse integration step keeps large finite ranges quick (accuracy is tested elsewhere)
        step = world.scale / 32
        runs.append(
            plan("tangent-bug", world, sensor_range=sensor_range, step=step, max_steps=20 * BUDGET)
        )
    else:
        runs.append(plan("tangent-bug", world, sensor_range=sensor_range, max_steps=20 * BUDGET))
    return runs


def _check_against_optimum(world: World, results: list[PlanResult]) -> None:
    optimum = plan("shortest", world)
    assert optimum.status in (Status.REACHED, Status.UNREACHABLE)
    assert 1 <= optimum.steps <= optimum.params["max_steps"]
    if optimum:
        assert_exact_path(world, optimum)
    tol = 1e-9 * world.scale
    expected = optimum.status
    for result in results:
        label = (result.planner, dict(result.params))
        assert 1 <= result.steps <= result.params["max_steps"], label
        assert_exact_path(world, result)
        assert result.status is expected, label
        if result:
            assert result.length >= optimum.length - tol, label


# R from below the tolerance (contact) through just above it (3e-8 ... 1e-6
# here) to far beyond the world (unlimited in effect).
sensor_ranges = st.sampled_from([2e-10, 1e-9, 3e-8, 1e-7, 1e-6, 0.5, 3.0, 1e3, 1e9])


@settings(max_examples=examples(8))
@given(world=edge_worlds, sensor_range=sensor_ranges)
def test_every_planner_on_worlds_at_the_tolerance(world: World, sensor_range: float) -> None:
    _check_against_optimum(world, _runs(world, sensor_range))


@settings(max_examples=examples(2))
@given(world=many_vertices())
def test_planners_on_polygons_of_many_vertices(world: World) -> None:
    # Convex or a star: Tangent Bug with R = 0 slides into (nearly) every
    # notch of a star and follows out of it, so its budget grows with the
    # polygon (a slide and a following episode per tooth, two teeth per notch).
    polygon = world.obstacles[0]
    assert isinstance(polygon, Polygon)
    budget = BUDGET + len(polygon.vertices)
    runs = [
        plan("bug1", world, max_steps=BUDGET),
        plan("bug2", world, max_steps=BUDGET),
        plan("tangent-bug", world, sensor_range=math.inf, max_steps=BUDGET),
        plan("tangent-bug", world, sensor_range=0.0, max_steps=budget),
        plan("tangent-bug", world, sensor_range=1.0, step=world.scale / 32, max_steps=budget),
    ]
    _check_against_optimum(world, runs)


def _round_star(n: int) -> World:
    """A star of ``n`` vertices on radii 2 and 2.3 (a round non-convex polygon), start and
    goal on a circle of radius 8 (the goal 3 radians round from the start)."""
    th = 0.2 + 2 * math.pi * np.arange(n) / n
    radius = 2.0 + 0.3 * (np.arange(n) % 2)
    star = Polygon(np.c_[radius * np.cos(th), radius * np.sin(th)])
    start = (8 * math.cos(0.3), 8 * math.sin(0.3))
    goal = (8 * math.cos(3.3), 8 * math.sin(3.3))
    return World([star], BOX, start, goal)


@pytest.mark.parametrize("sensor_range", [0.0, 1.0, math.inf])
def test_tangent_bug_round_a_star_of_a_thousand_vertices(sensor_range: float) -> None:
    # Issue 11 point 7: once minutes (R = 0: 323 s, R = 1: 140 s) for a scan of
    # every edge per sample, per step. With the default integration step.
    world = _round_star(1000)
    result = plan("tangent-bug", world, sensor_range=sensor_range, max_steps=BUDGET + 1000)
    _check_against_optimum(world, [result])


# Findings of the 'deep' profile (issue 11 point 4), kept as explicit cases.


@pytest.mark.parametrize(
    "start", [(-3.3291746923771393, 7.274379414605454), (-4.433516211939334, -6.659124116463898)]
)
def test_a_goal_a_few_tolerances_off_a_circle_is_reached(start: tuple[float, float]) -> None:
    # The goal 6e-8 (3 tolerances) off the unit circle: the free goal
    # directions on the circle form an arc 7e-4 rad wide round (1, 0),
    # narrower than the walk's 2-degree samples. From above, the slide ended
    # at the distance's local minimum (1, 0) and took it for a blocked one;
    # from below (turning left, away from the goal), the contact leave search
    # sampled straight past the arc: R = 0 reported 'unreachable' both ways.
    # At that minimum the goal direction is the circle's outward normal: the
    # robot leaves there.
    world = World([Circle((0, 0), 1.0)], BOX, start, (1.00000006, 0.0))
    _check_against_optimum(world, _runs(world, 2e-10))
    for turn in ("left", "right"):
        result = plan("tangent-bug", world, sensor_range=0.0, turn=turn, max_steps=BUDGET)
        assert result.status is Status.REACHED, turn


def test_a_goal_a_tenth_of_the_tolerance_off_an_edge_is_found_on_the_walk() -> None:
    # Found by the 'deep' profile: the goal 2e-9 (a tenth of the tolerance)
    # off the square's edge 4 long. Following the square, the closed-form
    # "first point within the tolerance of the goal" solved its quadratic as
    # a difference of squares (~64 each, rounding 1e-14) for a discriminant
    # of 6e-15, found none, and with R = 0.5 and R = 1 turning left the
    # loop ended in 'unreachable'. The discriminant is now Lagrange's form.
    square = Polygon(
        [
            (1.0139100516320412, 2.6404519323781512),
            (-2.6404519323781512, 1.0139100516320412),
            (-1.0139100516320412, -2.6404519323781512),
            (2.6404519323781512, -1.0139100516320412),
        ]
    )
    world = World(
        [square],
        BOX,
        (-1.2115448164297191, -7.907727812575637),
        (-0.20421061051796036, 2.0982713072899624),
    )
    _check_against_optimum(world, _runs(world, 0.5))
    for sensor_range in (0.5, 1.0):
        for turn in ("left", "right"):
            result = plan("tangent-bug", world, sensor_range=sensor_range, turn=turn)
            assert result.status is Status.REACHED, (sensor_range, turn)


def test_a_start_a_subnormal_off_the_axis_checks_its_path() -> None:
    # A start (1 + 2e-9, 2.2e-311): the path check's segment-segment quotient
    # divided by a subnormal cross product and overflowed (a RuntimeWarning,
    # an error under filterwarnings = error) instead of finding no crossing.
    world = World(
        [Circle((0, 0), 1.0)],
        BOX,
        (1.000000002, 2.225073862957e-311),
        (-3.3291746923771393, 7.274379414605454),
    )
    _check_against_optimum(world, _runs(world, 2e-10))


def test_a_path_just_beyond_the_tolerance_under_a_corner_is_not_a_graze() -> None:
    # A square's top edge on the m-line, a triangle's corner 2e-9 above it,
    # the goal 1.2e-7 below the line: Tangent Bug (R = inf) went from near
    # the square's left corner straight to the goal, 2.09e-8 deep under the
    # top edge (the tolerance is 2e-8). The graze test judged the piece
    # within the tolerance of the edges because its corner disk at (1, 0),
    # 2.24e-8 off the line, was met by rounding: b^2 - dd c cancelled.
    square = Polygon([(-1.0, -2.0), (1.0, -2.0), (1.0, 0.0), (-1.0, 0.0)])
    tri = Polygon([(0.0, 2e-09), (1.0, 1.000000002), (-1.0, 1.000000002)])
    world = World([square, tri], BOX, (-9.0, 0.0), (9.0, -1.192092896e-07))
    _check_against_optimum(world, _runs(world, 0.5))
    _check_against_optimum(world, _runs(world, 3.0))
