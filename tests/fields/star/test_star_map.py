"""The star-to-sphere map's parts on hand-built walls, against closed forms.

A disk world of circles is already a sphere world: there the map must be the
identity. A square obstacle's boundary must land on its model circle, the
switches must be exactly 1 on their own wall and 0 on the others and at the
goal, and the model world and the saturation lengths must follow their
definitions (Rimon & Koditschek 1991, sec. 3).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.errors import ParameterError
from motionlab.fields.star.beta import CircleFunction, PolygonFunction
from motionlab.fields.star.star_map import (
    StarMap,
    goal_function,
    model_world,
    saturated,
    saturation_lengths,
    switch,
)

from ...budget import examples

GOAL = np.array([3.0, -2.0])
SQUARE = np.array([[3.0, 2.0], [5.0, 2.0], [5.0, 4.0], [3.0, 4.0]])


def disk_walls() -> tuple:
    """A disk boundary of radius 8 about the origin, two circles inside."""
    return (
        CircleFunction(center=np.zeros(2), outer=True, radius=8.0),
        CircleFunction(center=np.array([-3.0, 1.0]), outer=False, radius=1.5),
        CircleFunction(center=np.array([2.0, 3.0]), outer=False, radius=1.0),
    )


def square_walls() -> tuple:
    """The disk boundary, one circle and a square about (4, 3)."""
    return (
        *disk_walls()[:2],
        PolygonFunction(center=np.array([4.0, 3.0]), outer=False, vertices=SQUARE),
    )


def star_map(walls: tuple, lam: float = 10.0, fraction: float = 0.5) -> StarMap:
    centers, radii = model_world(walls, GOAL, fraction)
    sat, goal_sat = saturation_lengths(walls, GOAL)
    return StarMap(walls, centers, radii, GOAL, lam, sat, goal_sat)


def free_points(walls: tuple, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    pts = rng.uniform(-8.0, 8.0, (8 * n, 2))
    keep = np.all([w.value(pts) > 1e-3 for w in walls], axis=0)
    return pts[keep][:n]


@given(lam=st.floats(0.1, 1e4), seed=st.integers(0, 2**32 - 1))
@settings(max_examples=examples(20), deadline=None)
def test_a_sphere_world_maps_onto_itself(lam: float, seed: int) -> None:
    walls = disk_walls()
    h = star_map(walls, lam)
    pts = free_points(walls, 50, seed)
    np.testing.assert_allclose(h(pts), pts, rtol=0, atol=1e-12)
    np.testing.assert_allclose(
        h.jacobian(pts), np.broadcast_to(np.eye(2), (len(pts), 2, 2)), atol=1e-12
    )
    centers, radii = model_world(walls, GOAL, 0.5)
    np.testing.assert_array_equal(radii, [8.0, 1.5, 1.0])
    np.testing.assert_array_equal(centers, [w.center for w in walls])


@pytest.mark.parametrize("lam", [1.0, 100.0])
def test_the_square_lands_on_its_model_circle_and_the_goal_is_fixed(lam: float) -> None:
    walls = square_walls()
    h = star_map(walls, lam)
    # sample_boundary starts each edge at its vertex: a kink of beta, whose
    # value there is still exactly 0, so h = T_i holds on vertices too.
    boundary = walls[2].sample_boundary(64)
    radius = np.hypot(*(h(boundary) - h.centers[2]).T)
    np.testing.assert_allclose(radius, h.radii[2], rtol=0, atol=1e-12)
    # Model radius: half the distance from the centre (4, 3) to the square, i.e. 0.5.
    assert h.radii[2] == pytest.approx(0.5, abs=1e-12)
    np.testing.assert_allclose(h(GOAL[None]), GOAL[None], atol=1e-15)
    circle = walls[1].sample_boundary(32)
    np.testing.assert_allclose(h(circle), circle, atol=1e-12)


def test_switches_are_one_on_their_own_wall_and_zero_elsewhere() -> None:
    walls = square_walls()
    h = star_map(walls, lam=5.0)
    for i, wall in enumerate(walls):
        pts = wall.sample_boundary(16)
        betas = h.betas(pts)
        sigmas = h.switches(pts, betas)
        np.testing.assert_allclose(sigmas[i].v, 1.0, atol=1e-12)
        for j, s in enumerate(sigmas):
            if j != i:
                np.testing.assert_allclose(s.v, 0.0, atol=1e-12)
    at_goal = h.switches(GOAL[None], h.betas(GOAL[None]))
    assert all(s.v[0] == 0.0 for s in at_goal)


def test_switch_is_the_formula() -> None:
    walls = square_walls()
    h = star_map(walls, lam=7.0)
    pts = free_points(walls, 40, seed=5)
    betas = h.betas(pts, second=False)
    beta_values = np.array([b.v for b in betas])
    b = beta_values / (beta_values + h.saturation[:, None])
    g = np.sum((pts - GOAL) ** 2, axis=1)
    gamma = g / (g + h.goal_saturation**2)
    gamma_jet = goal_function(pts, GOAL, h.goal_saturation, second=False)
    np.testing.assert_allclose(gamma_jet.v, gamma, rtol=1e-14)
    for i in range(len(walls)):
        others = gamma * np.prod(np.delete(b, i, axis=0), axis=0)
        expected = others / (others + 7.0 * b[i])
        got = switch(betas, h.saturation, gamma_jet, i, 7.0)
        np.testing.assert_allclose(got.v, expected, rtol=1e-13)
        reused = switch(betas, h.saturation, gamma_jet, i, 7.0, saturated(betas, h.saturation))
        np.testing.assert_array_equal(reused.v, got.v)


def test_saturation_lengths_of_circles_are_the_gaps() -> None:
    walls = disk_walls()
    gaps, goal_gap = saturation_lengths(walls, GOAL)
    c1, c2 = walls[1], walls[2]
    between = np.hypot(*(c1.center - c2.center)) - c1.radius - c2.radius
    to_goal = [8.0 - np.hypot(*GOAL)] + [np.hypot(*(c.center - GOAL)) - c.radius for c in (c1, c2)]
    to_boundary = [8.0 - np.hypot(*c.center) - c.radius for c in (c1, c2)]
    # shapely buffers the circles with 256 segments a quarter: within 1e-4 of the true gaps
    expected = [
        min(*to_boundary, to_goal[0]),
        min(between, to_boundary[0], to_goal[1]),
        min(between, to_boundary[1], to_goal[2]),
    ]
    np.testing.assert_allclose(gaps, expected, atol=1e-4)
    assert goal_gap == pytest.approx(min(to_goal), abs=1e-4)


@pytest.mark.parametrize("fraction", [0.0, 1.0, -0.5, 1.5])
def test_model_world_refuses_a_fraction_outside_the_open_unit_interval(fraction: float) -> None:
    with pytest.raises(ParameterError, match="radius_fraction: must be strictly between 0 and 1"):
        model_world(square_walls(), GOAL, fraction)


def test_model_world_refuses_disks_that_do_not_fit() -> None:
    walls = (
        CircleFunction(center=np.zeros(2), outer=True, radius=2.0),
        CircleFunction(center=np.array([1.5, 0.0]), outer=False, radius=1.0),
    )
    with pytest.raises(ParameterError, match="boundary: the model sphere world does not fit"):
        model_world(walls, np.array([-1.0, 0.0]), 0.5)
    with pytest.raises(ParameterError, match="does not fit"):
        model_world(disk_walls(), np.array([9.0, 0.0]), 0.5)
