"""Bug2 on the problem set's disk world (exact values), random worlds (bounds) and a trap."""

from __future__ import annotations

import math

import pytest
from bug_worlds import bug_worlds, check_path, m_line_crossings
from hypothesis import given, settings

from motionlab.errors import ParameterError
from motionlab.geometry.shapes import Polygon
from motionlab.planners.bug2 import bug2
from motionlab.planners.result import Status
from motionlab.planners.shortest import shortest_path
from motionlab.worlds import BoxBoundary, World, default_world

# Circle 2 of the disk world, ((4, 1), 4), meets the m-line y = 0 where (x - 4)^2 + 1 = 16.
X_HIT = 4 - math.sqrt(15)
X_LEAVE = 4 + math.sqrt(15)
# Angles of the hit and leave points seen from the centre (both 1 below it).
TH_HIT = math.atan2(-1.0, X_HIT - 4)
TH_LEAVE = math.atan2(-1.0, X_LEAVE - 4)
ARC_BELOW = 4 * ((TH_LEAVE - TH_HIT) % (2 * math.pi))  # counter-clockwise, under the circle


def test_disk_world_turning_right_matches_the_hand_computation() -> None:
    result = bug2(default_world(), turn="right")
    assert result.status is Status.REACHED
    assert round(X_HIT + 9, 4) == 9.1270
    assert round(9 - X_LEAVE, 4) == 1.1270
    expected = (X_HIT + 9) + ARC_BELOW + (9 - X_LEAVE)
    assert result.length == pytest.approx(expected, rel=1e-9)
    kinds = [(e.kind, e.obstacle) for e in result.events]
    assert kinds == [("hit", 2), ("m_line", 2), ("leave", 2)]
    hit, _, leave = result.events
    assert hit.point == pytest.approx((X_HIT, 0.0), abs=1e-12)
    assert leave.point == pytest.approx((X_LEAVE, 0.0), abs=1e-12)
    assert hit.s == pytest.approx(X_HIT + 9, rel=1e-12)
    assert leave.s == pytest.approx(X_HIT + 9 + ARC_BELOW, rel=1e-12)
    # the path goes under circle 2 (turning right at a hit while heading +x)
    assert result.path[:, 1].min() == pytest.approx(-3.0, abs=1e-3)
    check_path(default_world(), result)


def test_disk_world_turning_left_goes_over_the_top() -> None:
    result = bug2(default_world(), turn="left")
    expected = (X_HIT + 9) + (8 * math.pi - ARC_BELOW) + (9 - X_LEAVE)
    assert result.length == pytest.approx(expected, rel=1e-9)
    assert result.path[:, 1].max() == pytest.approx(5.0, abs=1e-3)
    check_path(default_world(), result)


def test_the_graze_of_circle_0_is_not_a_hit() -> None:
    for turn in ("left", "right"):
        result = bug2(default_world(), turn=turn)
        assert all(e.obstacle == 2 for e in result.events)
        assert len(result.events_of("hit")) == 1


def ring_world(goal: tuple[float, float] = (0.0, 0.0)) -> World:
    ring = Polygon(
        [(-3, -3), (3, -3), (3, 3), (-3, 3)], holes=[[(-1, -1), (1, -1), (1, 1), (-1, 1)]]
    )
    return World([ring], BoxBoundary((-10, -10), (10, 10)), (-8.0, 0.5), goal)


@pytest.mark.parametrize("turn", ["left", "right"])
def test_goal_inside_a_ring_is_unreachable(turn: str) -> None:
    world = ring_world()
    result = bug2(world, turn=turn)
    assert result.status is Status.UNREACHABLE
    assert result.steps == 1
    # the m-line from (-8, 0.5) to (0, 0) hits the shell x = -3 at y = 0.5 * 3 / 8;
    # then one full loop round the shell (perimeter 24)
    assert result.length == pytest.approx(math.dist((-8, 0.5), (-3, 0.1875)) + 24.0, rel=1e-12)
    check_path(world, result)


def test_budget() -> None:
    result = bug2(default_world(), max_steps=1)
    assert result.status is Status.MAX_STEPS
    with pytest.raises(ParameterError, match="max_steps"):
        bug2(default_world(), max_steps=0)
    with pytest.raises(ParameterError, match="turn"):
        bug2(default_world(), turn="up")


@settings(max_examples=30)
@given(world=bug_worlds())
def test_random_worlds(world: World) -> None:
    start, goal = world.require_start_goal()
    optimum = shortest_path(world)
    bound = math.dist(start, goal) + 0.5 * sum(
        m_line_crossings(world, o) * o.perimeter for o in world.obstacles
    )
    for turn in ("left", "right"):
        result = bug2(world, turn=turn)
        check_path(world, result)
        if optimum.status is Status.REACHED:
            assert result.status is Status.REACHED
            assert result.length >= optimum.length * (1 - 1e-9)
        else:
            assert result.status is Status.UNREACHABLE
        if result:
            assert result.length <= bound * (1 + 1e-9)
