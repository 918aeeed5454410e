"""``follow.first_local_minimum`` (Tangent Bug's slide end) against a dense sampled walk."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.geometry.shapes import Circle, Polygon
from motionlab.planners.follow import Contour, Walk, first_local_minimum
from motionlab.worlds import World

from ..budget import examples
from .tangent_worlds import worlds


@settings(max_examples=examples(40))
@given(worlds(max_obstacles=3, nonconvex=True), st.floats(0, 1), st.sampled_from([-1, 1]))
def test_first_local_minimum_matches_dense_samples(
    world: World, fraction: float, direction: int
) -> None:
    walls = [i for i, _ in world.walls]
    index = walls[int(fraction * 7919) % len(walls)]
    region = world.wall(index)
    walk = Walk(Contour(index, 0, region), fraction * Contour(index, 0, region).length, direction)
    g = np.asarray(world.goal)
    u = first_local_minimum(walk, g)
    # Over a closed loop the distance must rise somewhere.
    assert u is not None
    # Reference, densely sampled: the distance falls all the way to u ...
    before = np.linalg.norm(walk.point(np.linspace(0.0, u, 4001)) - g, axis=1)
    assert np.all(np.diff(before) <= 1e-12)
    # ... and does not fall just after it (up to the next corner: a piece may
    # be far shorter than any sampling step).
    end = min(u + 1e-4 * walk.length, walk.pieces(u, u + 1e-4 * walk.length)[0].u1)
    after = np.linalg.norm(walk.point(np.linspace(u, end, 50)) - g, axis=1)
    assert after.min() >= after[0] - 1e-12


def test_circle_slide_ends_at_the_radial_point() -> None:
    world = World([Circle((0, 0), 1)], None, (-3, 0), (3, 1))
    contour = Contour(0, 0, world.wall(0))
    walk = Walk(contour, math.pi, -1)  # from (-1, 0) clockwise, over the top
    u = first_local_minimum(walk, world.goal)
    # The nearest point of the circle to (3, 1) is at angle atan2(1, 3).
    assert u == pytest.approx(math.pi - math.atan2(1, 3), rel=1e-12)


def test_square_slide_ends_at_the_foot_or_a_corner() -> None:
    square = Polygon([(-1, -1), (1, -1), (1, 1), (-1, 1)])
    world = World([square], None, (-3, 0), (0.5, -4))
    contour = Contour(0, 0, square)
    # From (-1, -1) along the bottom edge: the foot of the goal is x = 0.5.
    walk = Walk(contour, 0.0, 1)
    assert first_local_minimum(walk, world.goal) == pytest.approx(1.5, abs=1e-12)
    # Walking the other way (up the left edge) the distance grows at once.
    assert first_local_minimum(Walk(contour, 0.0, -1), world.goal) == 0.0
