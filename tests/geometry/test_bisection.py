"""``first_true``: the bracket narrows to the change, the answer is on the true side."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motionlab.errors import ParameterError
from motionlab.geometry.bisection import MAX_HALVINGS, first_true


@given(
    threshold=st.floats(-1e6, 1e6),
    below=st.floats(1e-9, 1e3),
    above=st.floats(1e-9, 1e3),
    tol=st.floats(1e-12, 1.0),
)
def test_the_answer_holds_and_is_within_tol_of_the_change(
    threshold: float, below: float, above: float, tol: float
) -> None:
    calls: list[float] = []

    def holds(t: float) -> bool:
        calls.append(t)
        return t >= threshold

    lo, hi = threshold - below, threshold + above
    t = first_true(holds, lo, hi, tol)
    assert t >= threshold  # on the true side
    # within tol of the change, or down to the doubles next to it
    assert t - threshold <= max(tol, 4 * math.ulp(threshold) + 4 * math.ulp(hi))
    assert len(calls) <= max(0, math.ceil(math.log2((hi - lo) / tol))) + 1
    assert lo < min(calls, default=hi) and max(calls, default=lo) < hi


def test_a_bracket_already_narrow_is_returned_as_it_is() -> None:
    assert first_true(lambda t: pytest.fail("not called"), 0.0, 1e-13, 1e-12) == 1e-13


def test_a_tolerance_below_the_doubles_stops_at_adjacent_doubles() -> None:
    calls: list[float] = []

    def holds(t: float) -> bool:
        calls.append(t)
        return t >= 1.0

    t = first_true(holds, 0.5, 2.0, 1e-300)
    assert t == 1.0 and len(calls) <= MAX_HALVINGS


@pytest.mark.parametrize(
    ("lo", "hi", "tol", "message"),
    [
        (0.0, 1.0, 0.0, r"^tol: must be > 0, got 0.0$"),
        (0.0, 1.0, math.nan, r"^tol: must be > 0, got nan$"),
        (0.0, math.inf, 1.0, r"^bracket: must be finite, got \[0.0, inf\]$"),
    ],
)
def test_bad_arguments_are_named(lo: float, hi: float, tol: float, message: str) -> None:
    with pytest.raises(ParameterError, match=message):
        first_true(lambda t: True, lo, hi, tol)
