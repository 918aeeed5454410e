"""The attractive/repulsive potential: problem-3 numbers, slow references, derivatives."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import assume, given
from hypothesis import strategies as st

from motionlab.errors import ParameterError
from motionlab.fields.potential import PotentialField, potential
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.worlds import PotentialParams, World, default_world, load_world


@pytest.fixture
def problem3(examples_dir) -> World:
    return load_world(examples_dir / "problem3_potential.yaml")


def test_problem3_value_and_gradient_exact(problem3: World) -> None:
    f = potential(problem3, [0.5, 0.0])
    # 1/2 * 0.5^2 + 1/2 * (1/0.5 - 1)^2 = 0.125 + 0.5; gradient (0.5, 0) + 4 * (1 - 2) * (-1, 0).
    assert abs(float(f.value) - 0.625) <= 1e-12
    np.testing.assert_allclose(f.gradient, [4.5, 0.0], rtol=0, atol=1e-12)
    assert bool(f.smooth)


def slow_potential(world: World, p: tuple[float, float], params: PotentialParams) -> float:
    """Independent reference: shapely distances, the textbook formula, one point at a time."""
    d = math.dist(p, world.goal)
    zeta, ds = params.zeta, params.d_star
    u = 0.5 * zeta * d * d if d <= ds else ds * zeta * d - 0.5 * zeta * ds * ds
    etas = params.per_obstacle("eta", len(world.obstacles))
    qs = params.per_obstacle("q_star", len(world.obstacles))
    for shape, eta, q in zip(world.obstacles, etas, qs, strict=True):
        geom = (
            shapely.Point(shape.center).buffer(shape.radius, 4096)
            if isinstance(shape, Circle)
            else shape.to_shapely()
        )
        dist = (
            math.dist(p, shape.center) - shape.radius
            if isinstance(shape, Circle)
            else float(geom.distance(shapely.Point(p)))
        )
        if dist <= q:
            u += 0.5 * eta * (1 / dist - 1 / q) ** 2
    return u


# A concave polygon (a U with its pocket open upward) and a square with a square hole.
U_SHAPE = Polygon([(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)])
FRAME = Polygon([(5, 0), (9, 0), (9, 4), (5, 4)], holes=[[(6, 1), (6, 3), (8, 3), (8, 1)]])


def mixed_world(cx: float, cy: float, r: float, eta: float, q: float) -> World:
    # Above the U (top y = 3) and left of the frame (x >= 5): disjoint by construction.
    r = min(r, cy - 3.1)
    return World(
        obstacles=[Circle((cx, cy), r), U_SHAPE, FRAME],
        goal=(-3.0, -3.0),
        potential=PotentialParams(zeta=1.3, d_star=2.0, eta=(eta, 1.0, 0.7), q_star=(q, 1.2, 0.6)),
    )


worlds = st.builds(
    mixed_world,
    st.floats(-4, 2.5),
    st.floats(4, 8),
    st.floats(0.3, 2.0),
    st.floats(0.2, 3.0),
    st.floats(0.3, 2.5),
)
points = st.tuples(st.floats(-6, 11), st.floats(-6, 11))
# Points within the polygons' repulsion ranges, to exercise vertex and edge features.
near_polygons = st.one_of(
    st.tuples(st.floats(-1.2, 4.2), st.floats(-1.2, 4.2)),
    st.tuples(st.floats(4.4, 9.6), st.floats(-0.6, 4.6)),
)


def _free(world: World, p: tuple[float, float], margin: float) -> bool:
    return bool(world.clearance(np.asarray(p)) > margin)


@given(worlds, points)
def test_value_equals_slow_reference(world: World, p: tuple[float, float]) -> None:
    assume(_free(world, p, 1e-3))
    assert world.potential is not None
    fast = float(potential(world, p).value)
    slow = slow_potential(world, p, world.potential)
    assert fast == pytest.approx(slow, rel=1e-7, abs=1e-9)


@given(worlds, st.one_of(points, near_polygons))
def test_gradient_is_central_difference_and_hessian_is_gradient_difference(
    world: World, p: tuple[float, float]
) -> None:
    assume(_free(world, p, 0.05))
    field = PotentialField.from_world(world)
    h = 1e-6
    # Smooth within 1e-4 of p: the difference stencils below cross no kink.
    f = field.evaluate(np.asarray(p), tol=1e-4)
    assume(bool(f.smooth))
    x = np.asarray(p)
    eye = np.eye(2)
    fd_grad = np.array([(field.value(x + h * e) - field.value(x - h * e)) / (2 * h) for e in eye])
    scale = 1.0 + float(np.abs(f.gradient).max())
    np.testing.assert_allclose(
        f.gradient, fd_grad, rtol=0, atol=2e-6 * scale * (1 + abs(float(f.value)))
    )
    fd_hess = np.stack(
        [(field.gradient(x + h * e) - field.gradient(x - h * e)) / (2 * h) for e in eye], axis=1
    )
    hscale = 1.0 + float(np.abs(f.hessian).max())
    np.testing.assert_allclose(f.hessian, fd_hess, rtol=0, atol=1e-5 * hscale)
    np.testing.assert_allclose(f.hessian, f.hessian.T, rtol=0, atol=1e-12 * hscale)


def test_grid_evaluation_equals_pointwise() -> None:
    world = mixed_world(0.0, 6.0, 1.0, 1.0, 1.5)
    field = PotentialField.from_world(world)
    rng = np.random.default_rng(3)
    pts = rng.uniform(-6, 11, size=(7, 5, 2))
    grid = field.evaluate(pts)
    assert grid.value.shape == (7, 5) and grid.hessian.shape == (7, 5, 2, 2)
    for idx in np.ndindex(7, 5):
        one = field.evaluate(pts[idx])
        np.testing.assert_array_equal(one.value, grid.value[idx])
        np.testing.assert_array_equal(one.gradient, grid.gradient[idx])


def test_non_smooth_sets_are_flagged_not_given_a_hessian(problem3: World) -> None:
    field = PotentialField.from_world(problem3)
    # The d_star sphere |q| = 1 (away from the obstacle's range): C^1, not C^2.
    on_sphere = field.evaluate(np.array([0.0, -1.0]))
    assert not bool(on_sphere.smooth) and np.isnan(on_sphere.hessian).all()
    assert any("d_star" in n for n in on_sphere.notes)
    below = field.gradient(np.array([0.0, -1.0 + 1e-9]))
    above = field.gradient(np.array([0.0, -1.0 - 1e-9]))
    np.testing.assert_allclose(below, above, atol=1e-8)
    # The Q* shell D = 1: the goal itself sits on it (|goal - centre| - r = 1 = Q*).
    goal = field.evaluate(np.array([0.0, 0.0]))
    assert not bool(goal.smooth) and any("Q*" in n for n in goal.notes)
    np.testing.assert_allclose(goal.gradient, [0.0, 0.0], atol=1e-15)
    # Inside the obstacle the potential is infinite.
    inside = field.evaluate(np.array([2.0, 0.5]))
    assert np.isinf(inside.value) and not bool(inside.smooth)


def test_polygon_feature_sets() -> None:
    world = World(
        obstacles=[U_SHAPE],
        goal=(-3.0, -3.0),
        potential=PotentialParams(q_star=5.0),
    )
    field = PotentialField.from_world(world)
    # x = 1.5 in the U's pocket: the inner walls x=1 and x=2 tie -> medial axis.
    medial = field.evaluate(np.array([1.5, 2.0]))
    assert not bool(medial.smooth) and any("medial" in n for n in medial.notes)
    # x = 3, below the shell: the normal line of the bottom-right vertex (3, 0).
    normal = field.evaluate(np.array([3.0, -0.7]))
    assert not bool(normal.smooth) and any("normal line" in n for n in normal.notes)
    # Off both sets: smooth; vertex region curves (rank-1 Hessian of D), edge region does not.
    vertex = field.evaluate(np.array([3.5, -0.5]))
    edge = field.evaluate(np.array([1.5, -0.5]))
    assert bool(vertex.smooth) and bool(edge.smooth)


def test_hole_repels_from_its_ring() -> None:
    world = World(obstacles=[FRAME], goal=(7.0, 2.0), potential=PotentialParams(q_star=0.6))
    field = PotentialField.from_world(world)
    # In the hole, 0.25 from its left wall x = 6: pushed right (+x), away from the wall.
    g = field.gradient(np.array([6.25, 2.0]))
    attract = np.array([6.25 - 7.0, 0.0])
    eta_term = -(1 / 0.25 - 1 / 0.6) / 0.25**2
    np.testing.assert_allclose(g, attract + eta_term * np.array([1.0, 0.0]), atol=1e-12)


def test_parameters_override_and_validate(problem3: World) -> None:
    f = potential(problem3, [0.5, 0.0], eta=2.0)
    assert float(f.value) == pytest.approx(0.125 + 1.0)
    with pytest.raises(ParameterError, match="zeta"):
        potential(problem3, [0.5, 0.0], zeta=-1.0)
    with pytest.raises(ParameterError, match="q_star"):
        potential(problem3, [0.5, 0.0], q_star=(1.0, 2.0))


def test_results_are_frozen(problem3: World) -> None:
    import dataclasses

    f = potential(problem3, [[0.5, 0.0], [3.0, 1.0]])
    with pytest.raises(dataclasses.FrozenInstanceError):
        f.value = np.zeros(2)  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        f.gradient[0, 0] = 1.0


@pytest.mark.parametrize("offset", [1e-320, 5e-324, 1e-310])
def test_a_subnormal_offset_from_the_goal_is_the_quadratic_branch(offset: float) -> None:
    # issue 11: the unused conic branch divided by a subnormal |q - goal| and
    # overflowed (a RuntimeWarning, an error under filterwarnings = error)
    world = default_world()
    field = PotentialField.from_world(world, zeta=2.0)
    q = np.array([[world.goal[0], world.goal[1] + offset]])
    out = field.evaluate(q)
    assert np.array_equal(out.hessian[0], 2.0 * np.eye(2))
    assert out.value[0] == pytest.approx(0.5 * 2.0 * offset**2, abs=1e-300)
    assert np.all(np.isfinite(out.gradient))
