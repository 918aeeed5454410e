"""Angle wrapping (motionlab.geometry.angles), against exact rational references."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from motionlab.geometry.angles import TWO_PI, angle_difference, wrap_angle, wrap_angle_float

angles = st.floats(-1e6, 1e6, allow_nan=False)


@given(angles)
def test_wrap_angle_is_the_residue_in_zero_to_two_pi(a: float) -> None:
    w = float(wrap_angle(a))
    assert 0.0 <= w < TWO_PI
    # a - w is a whole number of turns (TWO_PI the float), to the rounding of the reduction.
    turns = (Fraction(a) - Fraction(w)) / Fraction(TWO_PI)
    assert abs(turns - round(turns)) * TWO_PI <= 4 * math.ulp(max(abs(a), TWO_PI))


def test_a_tiny_negative_angle_folds_to_zero_not_two_pi() -> None:
    assert np.mod(-1e-300, TWO_PI) == TWO_PI  # why the fold is needed
    assert float(wrap_angle(-1e-300)) == 0.0
    assert wrap_angle([[-1e-300, 0.0], [TWO_PI, 7.0]]).tolist() == [
        [0.0, 0.0],
        [0.0, 7.0 - TWO_PI],
    ]


@given(st.one_of(angles, st.floats(-1e-300, 1e-300), st.sampled_from([TWO_PI, -TWO_PI, 0.0])))
def test_the_float_wrap_is_the_array_wrap_to_the_bit(a: float) -> None:
    assert wrap_angle_float(a) == float(wrap_angle(a))
    assert wrap_angle_float(a) == float(wrap_angle(np.array([a]))[0])


@given(angles, angles)
def test_angle_difference_is_the_shortest_signed_turn(a: float, b: float) -> None:
    d = float(angle_difference(a, b))
    assert -math.pi <= d < math.pi
    # a + d equals b modulo 2 pi, and no other representative is shorter.
    gap = float(wrap_angle(a + d - b))
    assert min(gap, TWO_PI - gap) <= 8 * math.ulp(max(abs(a), abs(b), TWO_PI))
    assert abs(d) <= abs(d - TWO_PI) and abs(d) <= abs(d + TWO_PI) + 1e-12
