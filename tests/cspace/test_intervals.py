"""Exact C-obstacle intervals (motionlab.cspace.intervals) against shapely per angle."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.cspace.intervals import (
    EMPTY,
    AngleIntervals,
    check_arm_configurations,
    collides,
    collides_many,
    shadow_intervals,
)
from motionlab.errors import WorldError
from motionlab.geometry.angles import TWO_PI
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.worlds import World
from motionlab.worlds.world import RRArm

from ..budget import examples
from .reference import arm_worlds, brute_collides, unambiguous

ANGLES = np.linspace(0.0, TWO_PI, 720, endpoint=False) + 1e-3


def _link_distance(shape: Circle | Polygon, pivot: np.ndarray, reach: float) -> np.ndarray:
    """GEOS distance from the link at each of ``ANGLES`` to the obstacle ``shape``."""
    tips = pivot + reach * np.stack([np.cos(ANGLES), np.sin(ANGLES)], axis=-1)
    links = shapely.linestrings(np.stack([np.broadcast_to(pivot, tips.shape), tips], axis=1))
    if isinstance(shape, Circle):
        return shapely.distance(links, shapely.Point(shape.center)) - shape.radius
    return shapely.distance(links, shape.to_shapely())


@settings(max_examples=examples(60))
@given(
    st.sampled_from(["circle", "square", "triangle"]),
    st.floats(-3, 3),
    st.floats(-3, 3),
    st.floats(0.5, 4.0),
    st.floats(0.0, 0.3),
)
def test_shadow_is_exactly_the_angles_at_which_the_link_meets_the_obstacle(
    kind: str, px: float, py: float, reach: float, width: float
) -> None:
    shape: Circle | Polygon
    if kind == "circle":
        shape = Circle((1.0, 0.5), 0.7)
    elif kind == "square":
        shape = Polygon([(0.5, -0.5), (1.5, -0.5), (1.5, 0.5), (0.5, 0.5)])
    else:
        shape = Polygon([(-1.0, 1.0), (0.0, 2.0), (-2.0, 2.0)])
    pivot = np.array([px, py])
    got = shadow_intervals(shape, pivot[None], reach, width).contains(ANGLES[None])[0]
    gap = _link_distance(shape, pivot, reach) - width
    clear = np.abs(gap) > 1e-9  # leave out grazing angles, where rounding decides
    np.testing.assert_array_equal(got[clear], (gap <= 0)[clear])


def test_a_pivot_inside_the_obstacle_blocks_every_angle() -> None:
    got = shadow_intervals(Circle((0, 0), 1.0), [[0.2, 0.1]], 0.5)
    assert got.contains(ANGLES[None])[0].all()


def test_intervals_wrap_round_zero() -> None:
    # [3 pi/2, 3 pi/2 + pi] covers 0 and pi/4, not pi; an EMPTY slot covers nothing.
    iv = AngleIntervals(np.array([[1.5 * math.pi, 0.0]]), np.array([[math.pi, EMPTY]]))
    assert iv.contains(np.array([[0.0, math.pi / 4, math.pi, 1.5 * math.pi]])).tolist() == [
        [True, True, False, True]
    ]
    moved = iv.shifted(np.array([math.pi / 2]))
    np.testing.assert_allclose(moved.start, [[math.pi, 1.5 * math.pi]])


@settings(max_examples=examples(20))
@given(arm_worlds(boundary=True), st.integers(0, 2**32 - 1))
def test_collides_equals_the_shapely_reference(world: World, seed: int) -> None:
    q = np.random.default_rng(seed).uniform(0, TWO_PI, (200, 2))
    ok = unambiguous(world, q)
    ref = brute_collides(world, q)
    got = collides_many(world, q)
    np.testing.assert_array_equal(got[ok], ref[ok])
    for k in np.flatnonzero(ok)[:20]:
        hit, walls = collides(world, q[k])
        assert hit == bool(ref[k].any())
        assert walls == tuple(world.walls[j][0] for j in np.flatnonzero(ref[k]))


def test_arm_start_and_goal_must_be_free() -> None:
    arm = RRArm((0, 0), (1, 1), start=(0.0, 0.0), goal=(math.pi, 0.0))
    # The obstacle on the +x axis holds the stretched arm at q = (0, 0): refused, named.
    with pytest.raises(WorldError, match=r"^arm\.start \[0\.0, 0\.0\]: the arm .* obstacle 0"):
        World(obstacles=[Circle((1.5, 0), 0.2)], arm=arm)
    world = World(obstacles=[Circle((0, 1.5), 0.2)], arm=arm)
    check_arm_configurations(world)  # both free: nothing raised
    assert collides(world, (math.pi / 2, 0.0)) == (True, (0,))
