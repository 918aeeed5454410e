"""Adversarial worlds and gains for the potential and navigation descents (issue 11, "the class").

Starts and goals within 1e-9 x scale of a wall, obstacles a hair apart,
gains and ranges from the smallest to the largest a run accepts. For each
run: it ends within its budget, the descended function never increases
along the path, and the path is free (``ml.check_path`` on its pieces).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from motionlab import check_path, plan
from motionlab.errors import WorldError
from motionlab.fields.navigation import navigation_function
from motionlab.fields.potential import PotentialField
from motionlab.fields.registry import MAX_GAIN, MAX_KAPPA, MAX_RANGE, MIN_PARAMETER
from motionlab.geometry.shapes import Circle, Polygon, Shape
from motionlab.planners.fixed_step import fixed_step_descent
from motionlab.planners.result import PlanResult, Status
from motionlab.worlds import BoxBoundary, DiskBoundary, World

from ..budget import examples
from .bug_worlds import edge_worlds, m_line_contact, many_vertices
from .path_checks import assert_exact_path

BUDGET = 400
GAINS = st.sampled_from([MIN_PARAMETER, 1e-3, 1.0, 1e3, MAX_GAIN])
RANGES = st.sampled_from([MIN_PARAMETER, 1e-2, 1.0, 1e2, MAX_RANGE])
# a hair off a wall, in units of 1e-9 x scale: inside the tolerance, at it, past it
HAIRS = st.sampled_from([0.1, 0.5, 1.0, 3.0, 1e3])
GAPS = st.sampled_from([1e-10, 1e-9, 1e-8, 1e-7, 1e-6])
# centimetre grid for the far end: subnormal coordinates are no world a user draws
COORD = st.integers(-900, 900).map(lambda k: k / 100)


def _world(
    obstacles: list[Shape],
    boundary: BoxBoundary | DiskBoundary,
    start: np.ndarray,
    goal: np.ndarray,
) -> World:
    try:
        return World(obstacles, boundary, tuple(map(float, start)), tuple(map(float, goal)))
    except WorldError:
        assume(False)
        raise


def _off(draw: st.DrawFn, centre: np.ndarray, radius: float, scale: float) -> np.ndarray:
    """A point a hair outside the circle ``(centre, radius)``, at a random angle."""
    phi = draw(st.floats(0, 2 * math.pi))
    gap = draw(HAIRS) * 1e-9 * scale
    return centre + (radius + gap) * np.array([math.cos(phi), math.sin(phi)])


@st.composite
def potential_worlds(draw: st.DrawFn) -> World:
    """Box [-10, 10]^2: two obstacles a hair apart, start or goal a hair from a wall."""
    scale = 20.0
    gap = draw(GAPS) * scale
    r1, r2 = draw(st.floats(0.8, 2.5)), draw(st.floats(0.8, 2.5))
    phi = draw(st.floats(0, 2 * math.pi))
    u = np.array([math.cos(phi), math.sin(phi)])
    c1 = -r1 * u
    obstacles: list[Shape] = [Circle(tuple(c1), r1)]
    if draw(st.booleans()):
        obstacles.append(Circle(tuple(c1 + (r1 + r2 + gap) * u), r2))
    else:
        # a square whose nearest edge is the gap away from the circle, across u
        n = np.array([-u[1], u[0]])
        near = gap * u
        square = [
            near + r2 * n,
            near - r2 * n,
            near - r2 * n + 2 * r2 * u,
            near + r2 * n + 2 * r2 * u,
        ]
        obstacles.append(Polygon(square))
    hair = _off(draw, c1, r1, scale)
    far = draw(st.tuples(COORD, COORD))
    if draw(st.booleans()):
        # the goal a hair from the box's wall instead
        hair = np.array([10.0 - draw(HAIRS) * 1e-9 * scale, draw(st.floats(-9, 9))])
    start, goal = (hair, np.array(far)) if draw(st.booleans()) else (np.array(far), hair)
    assume(float(np.linalg.norm(start - goal)) > 0.5)
    return _world(obstacles, BoxBoundary((-10, -10), (10, 10)), start, goal)


@st.composite
def sphere_edge_worlds(draw: st.DrawFn) -> World:
    """Disk of radius 10: two circles a hair apart, the goal or start a hair off one of them."""
    scale = 20.0
    gap = draw(GAPS) * scale
    r1, r2 = draw(st.floats(0.8, 2.5)), draw(st.floats(0.8, 2.5))
    phi = draw(st.floats(0, 2 * math.pi))
    u = np.array([math.cos(phi), math.sin(phi)])
    c1 = -r1 * u
    c2 = c1 + (r1 + r2 + gap) * u
    obstacles: list[Shape] = [Circle(tuple(c1), r1), Circle(tuple(c2), r2)]
    centre, radius = (c2, r2) if draw(st.booleans()) else (c1, r1)
    hair = _off(draw, centre, radius, scale)
    if draw(st.booleans()):
        # a hair inside the disk boundary instead
        psi = draw(st.floats(0, 2 * math.pi))
        hair = (10.0 - draw(HAIRS) * 1e-9 * scale) * np.array([math.cos(psi), math.sin(psi)])
    rho, psi = draw(st.floats(0, 8.5)), draw(st.floats(0, 2 * math.pi))
    far = rho * np.array([math.cos(psi), math.sin(psi)])
    start, goal = (hair, far) if draw(st.booleans()) else (far, hair)
    assume(float(np.linalg.norm(start - goal)) > 0.5)
    return _world(obstacles, DiskBoundary((0, 0), 10.0), start, goal)


def _check_run(world: World, result: PlanResult, values: np.ndarray) -> None:
    label = (result.planner, dict(result.params), result.status)
    assert 1 <= result.steps <= result.params["max_steps"], label
    assert result.status in (Status.REACHED, Status.LOCAL_MINIMUM, Status.MAX_STEPS), label
    assert np.all(np.isfinite(values)), label
    assert np.all(np.diff(values) <= 0), ("the descended function increased", label)
    checked = check_path(world, result)
    assert checked.ok, (checked.problems, label)
    # the pieces' invariants (free, path sampled from them, length their sum),
    # and a descent that reaches the goal is no shorter than the exact optimum:
    # it stops within tol of the goal, at e, so by the triangle inequality its
    # length is at least optimum(start, goal) - |e - goal|
    assert_exact_path(world, result, goal_atol=result.params["tol"])
    if result:
        optimum = plan("shortest", world)
        assert optimum.status is Status.REACHED, label
        short = math.dist(result.pieces[-1].end, world.goal)
        assert result.length >= optimum.length - short - 1e-9 * world.scale, label


def _check_potential_run(world: World, **gains: float) -> None:
    """The potential descent with ``gains`` on ``world``, held to the runs' invariants."""
    result = plan("potential", world, max_steps=BUDGET, **gains)
    field = PotentialField.from_world(world, **gains)
    _check_run(world, result, field.value(result.path))


@settings(max_examples=examples(12))
@given(world=potential_worlds(), zeta=GAINS, eta=GAINS, d_star=RANGES, q_star=RANGES)
def test_potential_descent_at_the_edges(
    world: World, zeta: float, eta: float, d_star: float, q_star: float
) -> None:
    _check_potential_run(world, zeta=zeta, eta=eta, d_star=d_star, q_star=q_star)


@settings(max_examples=examples(20))
@given(
    world=sphere_edge_worlds(),
    kappa=st.sampled_from([1.0, 2.0, 10.0, 1e3, MAX_KAPPA]),
)
def test_navigation_descent_at_the_edges(world: World, kappa: float) -> None:
    result = plan("navigation", world, kappa=kappa, max_steps=BUDGET)
    nav = navigation_function(world, kappa)
    _check_run(world, result, nav.value(result.path))


def test_navigation_descent_from_a_start_in_a_crack() -> None:
    """A start 6.85e-14 off one circle, in the 2e-9 crack to its neighbour (found by 'deep').

    psi = kappa log gamma - log beta is not critical there: beta_1 ~ 1.4e-13
    makes grad psi ~ 1.5e13 point straight across the crack, away from the
    near circle. The descent used to stall at once with 0 steps, because its
    smallest trial step (1e-12 * scale = 2e-11) was longer than the free disk
    round the start (half the clearance, 3.4e-14): no step was ever tried.
    Steps down to 1e-9 of the free disk now take it across to the crack's
    centre line, where psi's curvature across the crack (~1e18) and rounding
    (coordinates near 1 resolve 1e-16, so beta ~ 2e-9 carries a relative
    error of 1e-7) swamp the slope along it (~2): no representable step
    decreases psi, the honest end is a stall there (or the budget), never a
    stall at the start.
    """
    world = World(
        [Circle((-1, 0), 1), Circle((1.000000002, 0), 1)],
        DiskBoundary((0, 0), 10),
        (6.85e-14, 0),
        (-0.4597, 0.8415),
    )
    for kappa in (1.0, 2.0, 10.0, 1e3, MAX_KAPPA):
        result = plan("navigation", world, kappa=kappa, max_steps=BUDGET)
        nav = navigation_function(world, kappa)
        _check_run(world, result, nav.value(result.path))
        end = result.path[-1]
        # across the crack: from 6.85e-14 off circle 1 to about its middle
        assert end[0] > 0.99e-9, kappa
        if result.status is Status.LOCAL_MINIMUM:
            assert abs(end[0] - 1e-9) < 1e-11, kappa


# -- the Bug family's adversarial worlds for the descents ----------------------
#
# An obstacle tangent to or lying on the segment from start to goal (where the
# potential's saddle sits), starts and goals a hair from walls, obstacles a
# hair apart, badly written polygons, polygons of up to 1000 vertices.


@settings(max_examples=examples(12))
@given(world=edge_worlds, zeta=GAINS, eta=GAINS, d_star=RANGES, q_star=RANGES)
def test_potential_descent_on_the_bug_edge_worlds(
    world: World, zeta: float, eta: float, d_star: float, q_star: float
) -> None:
    _check_potential_run(world, zeta=zeta, eta=eta, d_star=d_star, q_star=q_star)


@settings(max_examples=examples(2))
@given(world=many_vertices(), eta=GAINS, q_star=RANGES)
def test_potential_descent_by_polygons_of_many_vertices(
    world: World, eta: float, q_star: float
) -> None:
    _check_potential_run(world, eta=eta, q_star=q_star)


@st.composite
def sphere_m_line_worlds(draw: st.DrawFn) -> World:
    """Disk of radius 10: a circle tangent to the start-goal segment (or a hair off it).

    A second circle a hair from the first, across the segment, in half the draws.
    """
    scale = 20.0
    phi = draw(st.floats(0, 2 * math.pi))
    u = np.array([math.cos(phi), math.sin(phi)])
    n = np.array([-u[1], u[0]])
    start, goal = -8.0 * u, 8.0 * u
    r1 = draw(st.floats(0.8, 2.5))
    side = draw(st.sampled_from([-1.0, 1.0]))
    hair = draw(st.sampled_from([-0.5, 0.0, 0.5, 1.0, 3.0])) * 1e-9 * scale
    c1 = draw(st.floats(-4.0, 4.0)) * u + side * (r1 + hair) * n
    obstacles: list[Shape] = [Circle(tuple(c1), r1)]
    if draw(st.booleans()):
        r2 = draw(st.floats(0.8, 2.5))
        c2 = c1 - side * (r1 + r2 + draw(GAPS) * scale) * n
        obstacles.append(Circle(tuple(c2), r2))
    return _world(obstacles, DiskBoundary((0, 0), 10.0), start, goal)


@settings(max_examples=examples(20))
@given(world=sphere_m_line_worlds(), kappa=st.sampled_from([1.0, 2.0, 10.0, 1e3, MAX_KAPPA]))
def test_navigation_descent_past_a_circle_tangent_to_the_m_line(world: World, kappa: float) -> None:
    result = plan("navigation", world, kappa=kappa, max_steps=BUDGET)
    nav = navigation_function(world, kappa)
    _check_run(world, result, nav.value(result.path))


def _check_fixed_step(
    world: World, gradient: Callable[[np.ndarray], np.ndarray], alpha: float
) -> None:
    """The naive baseline: within its budget, every iterate but a colliding last one free.

    It does not cap its step by the clearance (that is what it is measured
    for), so only its iterates are held to the free space, not its chords.
    Run with the step ``alpha`` on the gradient and with the normalised step
    ``alpha / 100`` of the world's scale.
    """
    for normalise in (False, True):
        step = alpha * 1e-2 * world.scale if normalise else alpha
        result = fixed_step_descent(
            world, gradient, step=step, normalise=normalise, max_steps=BUDGET
        )
        label = (step, normalise, result.status)
        # one point per iterate (a run of no step is drawn as the start twice)
        assert len(result.path) == max(result.steps, 1) + 1, label
        assert result.steps <= BUDGET, label
        np.testing.assert_array_equal(result.path[0], world.start)
        if result.status is Status.LOCAL_MINIMUM:
            # where it stopped the gradient is zero in floating point (at
            # kappa = 1e3 the navigation gradient underflows far from the goal)
            g = np.asarray(gradient(result.path[-1]), dtype=float)
            assert not (np.all(np.isfinite(g)) and np.any(g != 0)), label
        clear = world.clearance(result.path)
        if result.status is Status.COLLISION:
            assert clear[-1] <= 0 and np.all(clear[:-1] > 0), label
        else:
            assert np.all(clear > 0), label
        if result:
            assert math.dist(result.path[-1], world.goal) <= result.params["tol"], label
        if normalise and result.steps:
            # every step is the step's length (to the rounding of the iterates)
            hops = np.hypot(*np.diff(result.path, axis=0).T)
            np.testing.assert_allclose(hops, step, rtol=1e-9)
        polyline = math.fsum(np.hypot(*np.diff(result.path, axis=0).T))
        assert result.length == pytest.approx(polyline, rel=1e-12, abs=1e-15), label


ALPHAS = st.sampled_from([1e-3, 1e-1, 1.0, 10.0])


@settings(max_examples=examples(12))
@given(world=potential_worlds(), alpha=ALPHAS)
def test_the_fixed_step_baseline_at_the_edges(world: World, alpha: float) -> None:
    _check_fixed_step(world, PotentialField.from_world(world).gradient, alpha)


@settings(max_examples=examples(12))
@given(world=m_line_contact(), alpha=ALPHAS)
def test_the_fixed_step_baseline_on_the_m_line_contact_worlds(world: World, alpha: float) -> None:
    # an obstacle tangent to, lying on or cornered on the segment from start
    # to goal: where the potential's saddle sits
    _check_fixed_step(world, PotentialField.from_world(world).gradient, alpha)


@settings(max_examples=examples(12))
@given(
    world=st.one_of(sphere_edge_worlds(), sphere_m_line_worlds()),
    kappa=st.sampled_from([1.0, 2.0, 10.0, 1e3, MAX_KAPPA]),
    alpha=st.sampled_from([1e-3, 1.0, 1e3, 1e5]),
)
def test_the_fixed_step_baseline_on_navigation_gradients(
    world: World, kappa: float, alpha: float
) -> None:
    # the sphere worlds at the edges: circles a hair apart, starts and goals
    # a hair from walls, a circle tangent to the start-goal segment
    _check_fixed_step(world, navigation_function(world, kappa).gradient, alpha)
