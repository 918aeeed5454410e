"""Fixed-step descent baseline: closed-form step counts, oscillation, collisions, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from motionlab.errors import ParameterError
from motionlab.geometry.shapes import Circle
from motionlab.planners.fixed_step import fixed_step_descent
from motionlab.planners.result import Status
from motionlab.worlds import World


def _open_world(start: tuple[float, float]) -> World:
    return World(obstacles=[], start=start, goal=(0.0, 0.0))


@given(
    alpha=st.floats(0.02, 0.45),
    x=st.floats(0.5, 5.0),
    y=st.floats(-5.0, 5.0),
)
def test_quadratic_bowl_converges_geometrically(alpha: float, x: float, y: float) -> None:
    # f = |q|^2: each step multiplies q by (1 - 2 alpha), so the count is the
    # smallest k with |q0| (1 - 2 alpha)^k <= tol.
    world = _open_world((x, y))
    tol = 1e-6 * world.scale
    result = fixed_step_descent(world, lambda q: 2 * q, step=alpha, max_steps=100_000)
    assert result.status is Status.REACHED
    r0 = math.hypot(x, y)
    expected = math.ceil(math.log(tol / r0) / math.log(1 - 2 * alpha))
    assert abs(result.steps - expected) <= 1
    ratios = np.linalg.norm(result.path[1:], axis=1) / np.linalg.norm(result.path[:-1], axis=1)
    np.testing.assert_allclose(ratios, 1 - 2 * alpha, rtol=1e-9)
    assert result.length == pytest.approx(r0 - np.linalg.norm(result.path[-1]), rel=1e-12)


def test_too_large_a_step_oscillates_until_the_budget() -> None:
    # alpha = 1 on |q|^2 maps q to -q forever.
    result = fixed_step_descent(_open_world((1.0, 0.0)), lambda q: 2 * q, step=1.0, max_steps=50)
    assert result.status is Status.MAX_STEPS
    assert result.steps == 50
    np.testing.assert_allclose(np.abs(result.path[:, 0]), 1.0)
    assert result.info["stop"] == "budget"


def test_normalised_steps_have_constant_length() -> None:
    # f = |q| (a cone): unit steps of 0.25 from distance 1 land on the goal in 4.
    result = fixed_step_descent(
        _open_world((0.6, 0.8)), lambda q: q / np.linalg.norm(q), step=0.25, normalise=True
    )
    assert result.status is Status.REACHED
    assert result.steps == 4
    np.testing.assert_allclose(np.linalg.norm(np.diff(result.path, axis=0), axis=1), 0.25)


def test_a_step_into_an_obstacle_stops_with_a_collision() -> None:
    world = World(obstacles=[Circle((2.0, 0.0), 0.5)], start=(4.0, 0.0), goal=(0.0, 0.0))
    result = fixed_step_descent(world, lambda q: q / np.linalg.norm(q), step=1.0, normalise=True)
    # Not UNREACHABLE: the goal is reachable (round the obstacle); only the
    # naive step left free space.
    assert result.status is Status.COLLISION and not result
    assert result.status.value == "collision"
    assert result.info["stop"] == "collision"
    np.testing.assert_allclose(result.path[-1], (2.0, 0.0))
    assert world.clearance(result.path[-1]) <= 0


def test_a_vanishing_gradient_is_a_local_minimum() -> None:
    result = fixed_step_descent(_open_world((1.0, 0.0)), lambda q: np.zeros(2), step=0.1)
    assert result.status is Status.LOCAL_MINIMUM
    assert result.steps == 0


@pytest.mark.parametrize(
    ("options", "field"),
    [
        ({"step": 0.0}, "step"),
        ({"step": math.inf}, "step"),
        ({"step": 0.1, "max_steps": 0}, "max_steps"),
        ({"step": 0.1, "tol": -1.0}, "tol"),
    ],
)
def test_bad_parameters_name_the_field(options: dict[str, float], field: str) -> None:
    with pytest.raises(ParameterError, match=field):
        fixed_step_descent(_open_world((1.0, 0.0)), lambda q: 2 * q, **options)  # type: ignore[arg-type]


@pytest.mark.parametrize("normalise", [False, True])
def test_each_iterate_is_the_update_on_arrays_to_the_last_bit(normalise: bool) -> None:
    # The loop runs on two floats: each iterate must equal the textbook
    # update computed on (2,) arrays, exactly.
    def gradient(q: np.ndarray) -> np.ndarray:
        assert isinstance(q, np.ndarray) and q.shape == (2,)
        return np.array([np.sin(q[0]) + 0.3 * q[1] ** 3, q[0] * q[1] + 0.7])

    world = _open_world((2.3, -1.7))
    step = 0.05 if normalise else 0.01
    result = fixed_step_descent(world, gradient, step=step, normalise=normalise, max_steps=60)
    assert result.status is Status.MAX_STEPS and result.path.shape == (61, 2)
    q = np.array(world.start, dtype=float)
    for got in result.path[1:]:
        g = gradient(q)
        q = q - step * (g / np.hypot(g[0], g[1]) if normalise else g)
        np.testing.assert_array_equal(got, q)
