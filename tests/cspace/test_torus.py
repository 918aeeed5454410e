"""The flat torus (motionlab.cspace.torus) against a brute-force minimum over lifts."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from motionlab.cspace.torus import TWO_PI, so2_distance, torus_distance, torus_interpolate

angle = st.floats(-20.0, 20.0, allow_nan=False)


def _lift_distance(a: float, b: float) -> float:
    """The shorter arc as the least |b - a + 2 pi k| over the lifts k (slow reference)."""
    return min(abs(b - a + k * TWO_PI) for k in range(-6, 7))


@given(angle, angle)
def test_so2_distance_is_the_least_lift(a: float, b: float) -> None:
    d = float(so2_distance(a, b))
    assert 0.0 <= d <= math.pi
    assert math.isclose(d, _lift_distance(a, b), rel_tol=1e-12, abs_tol=1e-12)


@given(angle, angle, angle, angle)
def test_torus_distance_is_the_euclidean_norm_of_the_axis_distances(
    p1: float, p2: float, q1: float, q2: float
) -> None:
    got = float(torus_distance((p1, p2), (q1, q2)))
    expected = math.hypot(_lift_distance(p1, q1), _lift_distance(p2, q2))
    assert math.isclose(got, expected, rel_tol=1e-12, abs_tol=1e-12)
    assert math.isclose(got, float(torus_distance((q1, q2), (p1, p2))), abs_tol=1e-12)


@given(angle, angle, angle, angle)
def test_interpolation_is_the_straight_shortest_lift(
    p1: float, p2: float, q1: float, q2: float
) -> None:
    t = np.linspace(0.0, 1.0, 5)
    path = torus_interpolate((p1, p2), (q1, q2), t)
    np.testing.assert_allclose(path[0], (p1, p2), atol=0)
    # The end is the goal modulo 2 pi, reached by the shortest lift.
    assert float(torus_distance(path[-1], (q1, q2))) <= 1e-12
    steps = np.hypot(*np.diff(path, axis=0).T)
    total = float(torus_distance((p1, p2), (q1, q2)))
    np.testing.assert_allclose(steps, total / 4, rtol=1e-9, atol=1e-12)
