"""The closed-form 2 x 2 solves against NumPy's LU solve."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from motionlab._linalg import solve_2x2_stack


@given(st.integers(0, 2**32 - 1))
def test_solves_equal_numpy_on_well_conditioned_systems(seed: int) -> None:
    rng = np.random.default_rng(seed)
    matrix = rng.normal(size=(50, 2, 2)) + 3.0 * np.eye(2)
    rhs = rng.normal(size=(50, 2))
    keep = np.linalg.cond(matrix) < 1e6
    expected = np.linalg.solve(matrix[keep], rhs[keep][..., None])[..., 0]
    got = solve_2x2_stack(matrix[keep], rhs[keep])
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-12)


def test_a_singular_system_is_not_finite_and_leaves_the_others_alone() -> None:
    matrix = np.array([[[1.0, 2.0], [2.0, 4.0]], [[2.0, 0.0], [0.0, 4.0]]])
    rhs = np.array([[1.0, 1.0], [2.0, 2.0]])
    with np.errstate(all="ignore"):
        got = solve_2x2_stack(matrix, rhs)
    assert not np.any(np.isfinite(got[0]))
    np.testing.assert_array_equal(got[1], [1.0, 0.5])
