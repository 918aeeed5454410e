"""FieldValue and the Hessian rule (motionlab.fields.result)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from motionlab.fields.result import FieldValue, classify_hessian

eigen = st.floats(-1e3, 1e3, allow_nan=False).filter(lambda v: abs(v) > 1e-3)


@given(eigen, eigen, st.floats(0, 2 * math.pi))
def test_kind_follows_the_signs_of_the_eigenvalues(lo: float, hi: float, phi: float) -> None:
    # H = R diag(lo, hi) R^T: a rotated quadratic form with known eigenvalues.
    c, s = math.cos(phi), math.sin(phi)
    rot = np.array([[c, -s], [s, c]])
    hess = rot @ np.diag([lo, hi]) @ rot.T
    kind, eig = classify_hessian(hess)
    expected = "minimum" if min(lo, hi) > 0 else "maximum" if max(lo, hi) < 0 else "saddle"
    assert kind == expected
    np.testing.assert_allclose(eig, sorted((lo, hi)), rtol=1e-9, atol=1e-9)


def test_degenerate_and_unknown_hessians() -> None:
    assert classify_hessian([[1.0, 0.0], [0.0, 1e-12]])[0] == "degenerate"
    # With rtol 0 only an exact zero is degenerate.
    assert classify_hessian([[1.0, 0.0], [0.0, 1e-12]], rtol=0.0)[0] == "minimum"
    assert classify_hessian([[1.0, 0.0], [0.0, 0.0]], rtol=0.0)[0] == "degenerate"
    kind, eig = classify_hessian([[np.inf, 0.0], [0.0, 1.0]])
    assert kind == "unknown" and all(math.isnan(v) for v in eig)
    # An asymmetric input is symmetrised: [[0, 2], [0, 0]] reads as [[0, 1], [1, 0]].
    assert classify_hessian([[0.0, 2.0], [0.0, 0.0]]) == ("saddle", (-1.0, 1.0))


def test_field_values_are_read_only_copies() -> None:
    value = np.array([1.0, 2.0])
    got = FieldValue(value, np.zeros((2, 2)), np.zeros((2, 2, 2)), np.ones(2, dtype=bool))
    value[0] = 9.0
    assert got.value.tolist() == [1.0, 2.0]
    with pytest.raises(ValueError, match="read-only"):
        got.value[0] = 3.0
