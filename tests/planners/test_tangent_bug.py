"""Tangent Bug: exact small cases, paper invariants on random worlds, budgets, CLI."""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.errors import ParameterError
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.planners.result import Status
from motionlab.planners.shortest import shortest_path
from motionlab.planners.tangent_bug import tangent_bug
from motionlab.worlds import BoxBoundary, World, default_world, load_world

from ..budget import examples
from ..cli_run import run as motionlab
from .bug_worlds import bug_worlds
from .path_checks import assert_exact_path
from .tangent_worlds import DEEP_STAR_VERTICES, worlds


def check_path(world: World, result) -> None:
    """The exact-path invariants; never below the optimum; hits and leaves alternate."""
    assert_exact_path(world, result, goal_atol=1e-9 * world.scale)
    if result.status is Status.REACHED:
        optimum = shortest_path(world)
        assert optimum.status is Status.REACHED
        assert result.length >= optimum.length * (1 - 1e-9)
    # Hits and leaves alternate, each leave on the wall of its hit.
    contact = [e for e in result.events if e.kind in ("hit", "leave")]
    for a, b in zip(contact[::2], contact[1::2], strict=False):
        assert (a.kind, b.kind) == ("hit", "leave") and a.obstacle == b.obstacle
    for e in result.events_of("switch"):
        assert e.note in ("boundary-following", "motion-to-goal")


def test_single_circle_is_tangent_arc_tangent() -> None:
    start, goal = np.array([-3.0, 0.4]), np.array([3.5, -0.2])
    world = World([Circle((0, 0), 1)], None, tuple(start), tuple(goal))
    result = tangent_bug(world, sensor_range=math.inf)
    assert result.status is Status.REACHED

    # Independently: tangent points seen from each end, per side of the circle.
    def tangent_angles(p: np.ndarray) -> tuple[float, float]:
        """Polar angles of the tangent points from ``p``: (upper side, lower side)."""
        d = float(np.linalg.norm(p))
        base, half = math.atan2(p[1], p[0]), math.acos(1.0 / d)
        a, b = (math.atan2(math.sin(t), math.cos(t)) for t in (base + half, base - half))
        return (a, b) if a > b else (b, a)

    s_up, s_down = tangent_angles(start)
    g_up, g_down = tangent_angles(goal)
    leg = math.sqrt(start @ start - 1) + math.sqrt(goal @ goal - 1)
    up = leg + float(np.mod(s_up - g_up, 2 * math.pi))
    down = leg + float(np.mod(g_down - s_down, 2 * math.pi))
    # Tangent Bug heads for the tangent point minimising d(x, T) + d(T, goal).
    t_up = np.array([math.cos(s_up), math.sin(s_up)])
    t_down = np.array([math.cos(s_down), math.sin(s_down)])
    expected = up if np.linalg.norm(t_up - goal) < np.linalg.norm(t_down - goal) else down
    assert result.length == pytest.approx(expected, rel=1e-9)
    assert result.length == pytest.approx(shortest_path(world).length, rel=1e-9)
    check_path(world, result)


def test_square_with_infinite_range_goes_corner_to_corner() -> None:
    square = Polygon([(-1, -1), (1, -1), (1, 1), (-1, 1)])
    world = World([square], None, (-4, 0.3), (4, -0.5))
    result = tangent_bug(world, sensor_range=math.inf)
    assert result.status is Status.REACHED
    corners = [(-4, 0.3), (-1, -1), (1, -1), (4, -0.5)]
    expected = sum(math.dist(a, b) for a, b in itertools.pairwise(corners))
    assert result.length == pytest.approx(expected, rel=1e-12)
    # The drawn path is exactly those corners (duplicates aside).
    path = np.asarray(result.path)
    keep = np.concatenate([[True], np.linalg.norm(np.diff(path, axis=0), axis=1) > 1e-12])
    np.testing.assert_allclose(path[keep], corners, atol=1e-12)


def test_problem_set_disk_world_exact_lengths() -> None:
    world = default_world()
    c, r = np.array([4.0, 1.0]), 4.0
    # The goal line y = 0 grazes circle 0 at (-7, 0) and hits circle 2 at x = 4 - sqrt(15).
    hit = np.array([4 - math.sqrt(15), 0.0])
    g = np.array(world.goal)
    w = g - c
    # The lower tangent point from the goal, and the arc from the hit to it (ccw).
    t_angle = math.atan2(w[1], w[0]) - math.acos(r / np.linalg.norm(w))
    h_angle = math.atan2(hit[1] - c[1], hit[0] - c[0])
    arc = r * float(np.mod(t_angle - h_angle, 2 * math.pi))
    expected = (hit[0] - world.start[0]) + arc + math.sqrt(w @ w - r * r)
    for sensor_range, turn in ((math.inf, "left"), (0.0, "right")):
        result = tangent_bug(world, sensor_range=sensor_range, turn=turn)
        assert result.status is Status.REACHED
        assert result.length == pytest.approx(expected, rel=1e-9)
        hits = result.events_of("hit")
        assert hits[0].obstacle == 2 and hits[0].point == pytest.approx(tuple(hit))
        check_path(world, result)


@pytest.mark.parametrize("sensor_range", [0.0, 2.0, 5.0, math.inf])
@pytest.mark.parametrize("turn", ["left", "right"])
def test_disk_world_reached(sensor_range: float, turn: str) -> None:
    world = default_world()
    result = tangent_bug(world, sensor_range=sensor_range, turn=turn)
    assert result.status is Status.REACHED
    check_path(world, result)


@pytest.mark.parametrize("sensor_range", [0.0, 2.0, math.inf])
def test_problem2_polygons_reached(examples_dir, sensor_range: float) -> None:
    world = load_world(examples_dir / "problem2_polygons.yaml")
    result = tangent_bug(world, sensor_range=sensor_range)
    assert result.status is Status.REACHED
    check_path(world, result)
    if sensor_range == 0:
        # Contact only: hit (3, 6) head-on, turn left (up), follow; leave on the
        # first point closer to the goal than d_followed = d((3, 6), goal) = 16
        # whose goal direction is free: on the edge (3, 8) -> (6, 4.5).
        hit, leave = result.events_of("hit")[0], result.events_of("leave")[0]
        assert hit.point == pytest.approx((3.0, 6.0), abs=1e-12)
        # ("closer" means by more than the geometric tolerance 1e-9 * scale)
        margin = 1e-9 * world.scale
        assert math.dist(leave.point, world.goal) == pytest.approx(16.0 - margin, abs=1e-12)
        lam = (leave.point[0] - 3.0) / 3.0
        assert leave.point[1] == pytest.approx(8.0 - 3.5 * lam, abs=1e-9)
        assert [e.note for e in result.events_of("switch")][:2] == [
            "boundary-following",
            "motion-to-goal",
        ]


def test_problem2_infinite_range_runs_corner_to_corner(examples_dir) -> None:
    world = load_world(examples_dir / "problem2_polygons.yaml")
    result = tangent_bug(world, sensor_range=math.inf)
    path = np.asarray(result.path)
    keep = np.concatenate([[True], np.linalg.norm(np.diff(path, axis=0), axis=1) > 1e-12])
    corners = np.array([v for shape in world.obstacles for v in shape.vertices])
    # Every turning point of the path is an obstacle corner.
    inner = path[keep][1:-1]
    assert len(inner)
    gaps = np.linalg.norm(inner[:, None, :] - corners[None, :, :], axis=-1).min(axis=1)
    assert gaps.max() <= 1e-12
    expected = float(np.linalg.norm(np.diff(path[keep], axis=0), axis=1).sum())
    assert result.length == pytest.approx(expected, rel=1e-12)
    # In this world the corner-to-corner path is the exact optimum itself.
    assert result.length == pytest.approx(shortest_path(world).length, rel=1e-12)


def test_finite_range_integration_converged() -> None:
    # The only integrated motion: toward an endpoint on the range circle.
    world = default_world()
    for sensor_range in (2.0, 5.0):
        default = tangent_bug(world, sensor_range=sensor_range)
        h = default.params["step"]
        half = tangent_bug(world, sensor_range=sensor_range, step=h / 2)
        assert default.status is half.status is Status.REACHED
        assert abs(default.length - half.length) <= 1e-3 * half.length


RING = Polygon([(-3, -3), (3, -3), (3, 3), (-3, 3)], [[(-2, -2), (2, -2), (2, 2), (-2, 2)]])


@pytest.mark.parametrize("sensor_range", [0.0, 2.0, math.inf])
def test_goal_in_the_hole_of_a_ring_is_unreachable(sensor_range: float) -> None:
    world = World([RING], BoxBoundary((-10, -10), (10, 10)), (-6, 0.3), (0.2, 0.1))
    result = tangent_bug(world, sensor_range=sensor_range)
    assert result.status is Status.UNREACHABLE
    assert result.steps <= 50
    check_path(world, result)


@settings(max_examples=examples(40))
@given(
    worlds(max_obstacles=5),
    st.sampled_from([0.0, 2.5, math.inf]),
    st.sampled_from(["left", "right"]),
)
def test_random_worlds(world: World, sensor_range: float, turn: str) -> None:
    result = tangent_bug(world, sensor_range=sensor_range, turn=turn)
    # Disjoint convex obstacles strictly inside the boundary: the goal is reachable.
    assert result.status is Status.REACHED
    check_path(world, result)


@settings(max_examples=examples(25))
@given(
    worlds(max_obstacles=5, nonconvex=True),
    st.sampled_from([0.0, 2.5, math.inf]),
    st.sampled_from(["left", "right"]),
)
def test_random_worlds_with_u_shapes(world: World, sensor_range: float, turn: str) -> None:
    result = tangent_bug(world, sensor_range=sensor_range, turn=turn)
    assert result.status is Status.REACHED
    check_path(world, result)


@settings(max_examples=examples(20))
@given(
    bug_worlds(),
    st.sampled_from([0.0, 2.5, math.inf]),
    st.sampled_from(["left", "right"]),
)
def test_random_worlds_with_stars_and_rings(world: World, sensor_range: float, turn: str) -> None:
    """The Bug planners' worlds (non-convex stars, rings with holes): complete and exact.

    Tangent Bug reaches the goal exactly when the exact shortest path exists
    (else it proves it unreachable) and is never shorter than that optimum.
    """
    result = tangent_bug(world, sensor_range=sensor_range, turn=turn)
    reachable = shortest_path(world).status is Status.REACHED
    assert result.status is (Status.REACHED if reachable else Status.UNREACHABLE)
    check_path(world, result)


@settings(max_examples=examples(15))
@given(
    st.floats(1.5, 4.0),
    st.floats(0.2, 0.6),
    st.floats(0.3, 0.9),
    # Rounded: subnormal coordinates only exercise float overflow in the kernels.
    st.floats(-0.8, 0.8).map(lambda v: round(v, 6)),
    st.floats(-3.0, 3.0).map(lambda v: round(v, 6)),
    st.sampled_from([0.0, 2.0, math.inf]),
    st.sampled_from(["left", "right"]),
)
def test_u_trap_opening_toward_the_start(
    half: float,
    wall: float,
    depth: float,
    start_y: float,
    goal_y: float,
    sensor_range: float,
    turn: str,
) -> None:
    # A U whose pocket faces the start: motion to goal runs into the pocket,
    # so every run has to follow the boundary out of it.
    w, d = wall * half, (0.2 + depth) * half
    u = Polygon(
        [
            (-half, -half),
            (half, -half),
            (half, half),
            (-half, half),
            (-half, half - w),
            (half - d, half - w),
            (half - d, -half + w),
            (-half, -half + w),
        ]
    )
    inner = half - w
    world = World([u], BoxBoundary((-10, -10), (10, 10)), (-7.0, start_y * inner), (7.0, goal_y))
    result = tangent_bug(world, sensor_range=sensor_range, turn=turn)
    assert result.status is Status.REACHED
    check_path(world, result)


def test_budget_gives_max_steps() -> None:
    result = tangent_bug(default_world(), sensor_range=0.0, max_steps=1)
    assert result.status is Status.MAX_STEPS
    assert result.steps == 1


# A U open to the right with the goal in its pocket: turning left, the
# contact follower passes the top arm (closer to the goal than the hit, but
# the goal behind it), so its leave search takes a second round.
U_POCKET = Polygon([(-2, -2), (2, -2), (2, -1), (-1, -1), (-1, 1), (2, 1), (2, 2), (-2, 2)])


def test_the_contact_leave_search_draws_on_the_budget() -> None:
    world = World([U_POCKET], BoxBoundary((-10, -10), (10, 10)), (-9, 0.5), (0, 0.5))
    full = tangent_bug(world, sensor_range=0.0, turn="left")
    assert full.status is Status.REACHED
    # the move to the U, the slide that ends in boundary following, the
    # leave search's second round, the move into the pocket to the goal
    assert full.steps == 4
    # 7 to the U, 1.5 up, 4 over the top, 1 down the arm's end, along the
    # inner edge y = 1 to x = sqrt(2) (distance 1.5 to the goal, the record
    # set on the top arm), then 1.5 straight to the goal
    tol = 1e-9 * world.scale
    assert full.length == pytest.approx(7 + 1.5 + 4 + 1 + (2 - math.sqrt(2)) + 1.5, abs=10 * tol)
    assert_exact_path(world, full)
    for budget in range(1, full.steps):
        result = tangent_bug(world, sensor_range=0.0, turn="left", max_steps=budget)
        # running out inside the search is the budget's answer, never a proof
        assert result.status is Status.MAX_STEPS
        assert result.steps == budget
    # with 2 decisions the second round is refused: the robot stays at the hit point
    stopped = tangent_bug(world, sensor_range=0.0, turn="left", max_steps=2)
    np.testing.assert_array_equal(stopped.path[-1], (-2.0, 0.5))


@pytest.mark.parametrize("sensor_range", [0.0, 2.0, math.inf])
def test_an_unproven_ring_ends_in_max_steps(sensor_range: float) -> None:
    world = World([RING], BoxBoundary((-10, -10), (10, 10)), (-6, 0.3), (0.2, 0.1))
    proof = tangent_bug(world, sensor_range=sensor_range)
    assert proof.status is Status.UNREACHABLE
    for budget in range(1, proof.steps):
        result = tangent_bug(world, sensor_range=sensor_range, max_steps=budget)
        assert result.status is Status.MAX_STEPS
        assert result.steps == budget


@pytest.mark.parametrize(
    "options",
    [{"sensor_range": -1.0}, {"sensor_range": "far"}, {"sensor_range": math.nan}, {"turn": "up"}],
)
def test_bad_options(options) -> None:
    with pytest.raises(ParameterError):
        tangent_bug(default_world(), **options)


CLI = ("plan", "--planner", "tangent-bug")


def test_cli_plan_tangent_bug(tmp_path) -> None:
    out = tmp_path / "t.png"
    run = motionlab(*CLI, "--sensor-range", "inf", "--json", "--plot", str(out))
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    assert data["status"] == "reached" and data["params"]["sensor_range"] == "inf"
    assert out.stat().st_size > 0
    bad = motionlab(*CLI, "--sensor-range", "-2")
    assert bad.returncode == 2 and bad.stdout == ""
    assert bad.stderr.count("\n") == 1 and "--sensor-range" in bad.stderr


# The deep profile's star and rings world (bug_worlds): with R = 2.5, turning
# right, the leave point round the star came out 2e-8 before its convex
# corner (-1.049, -1.818), where the sensor saw a sliver of range along the
# next edge, past the reflex corner at its far end, and the robot went
# straight through the star (0.315 deep).
STAR = Polygon(DEEP_STAR_VERTICES)


def _star_and_rings_world() -> World:
    lo, hi = -6.428783439071402, -3.5712165609285984
    a, b = -5.4115543709704275, -4.5884456290295725
    ring = Polygon(
        [(lo, lo), (hi, lo), (hi, hi), (lo, hi)], holes=[[(a, b), (b, b), (b, a), (a, a)]]
    )
    circles = [
        Circle((5.0, 5.0), 0.4),
        STAR,
        Circle((-5.0, 0.0), 0.4),
        Circle((-5.0, 5.0), 1.5946834978672633),
        Circle((0.0, -5.0), 1.9238366335160229),
        Circle((0.0, 5.0), 0.4),
        Circle((5.0, -5.0), 1.7305249547682826),
        Circle((5.0, 0.0), 0.4),
    ]
    box = BoxBoundary((-10.0, -10.0), (10.0, 10.0))
    return World([ring, *circles], box, (-8.38, -8.38), (2.56, 2.39))


def test_a_leave_a_hair_before_a_star_corner_does_not_cut_through_the_star() -> None:
    world = _star_and_rings_world()
    result = tangent_bug(world, sensor_range=2.5, turn="right")
    assert result.status is Status.REACHED
    check_path(world, result)
