"""The shared planner option checks of ``motionlab.planners._checks``."""

from __future__ import annotations

import numpy as np
import pytest

from motionlab.errors import ParameterError
from motionlab.planners._checks import check_choice, check_max_steps


@pytest.mark.parametrize("value", [1, 7, np.int64(10), np.int32(3), 10**9])
def test_max_steps_accepts_whole_numbers_of_any_integer_type(value: object) -> None:
    steps = check_max_steps(value)
    assert type(steps) is int and steps == int(value)  # type: ignore[call-overload]


@pytest.mark.parametrize("value", [0, -1, True, "x", 2.5, None, np.float64(1.5)])
def test_max_steps_refuses_the_rest_by_name(value: object) -> None:
    with pytest.raises(ParameterError, match=r"^max_steps: .*"):
        check_max_steps(value)


def test_a_choice_is_returned_or_refused_with_the_allowed_values() -> None:
    assert check_choice("turn", "left", ("left", "right")) == "left"
    with pytest.raises(ParameterError, match=r"^turn: expected one of 'left', 'right', got 'up'$"):
        check_choice("turn", "up", ("left", "right"))
