"""Shapes are immutable: frozen fields and read-only arrays; limits on their numbers."""

from __future__ import annotations

import numpy as np
import pytest

from motionlab import Circle, Polygon, WorldError
from motionlab.geometry.shapes import MAX_COORDINATE, check_positive
from motionlab.planners.result import PlanResult, Status


def test_shape_arrays_are_read_only_copies() -> None:
    square = Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (1, 2), (2, 2), (2, 1)]])
    for array in (square.vertices_array, *square.rings):
        assert not array.flags.writeable
        with pytest.raises(ValueError, match="read-only"):
            array[0, 0] = 9.0
    assert square.vertices[0] == (0.0, 0.0)
    # The hole is stored clockwise (material on the left of every ring).
    hole = square.rings[1]
    assert (
        0.5 * np.sum(hole[:, 0] * np.roll(hole[:, 1], -1) - np.roll(hole[:, 0], -1) * hole[:, 1])
        < 0
    )


def test_plan_result_path_is_read_only() -> None:
    result = PlanResult("shortest", Status.REACHED, [[0, 0], [1, 0]], 1.0)
    with pytest.raises(ValueError, match="read-only"):
        result.path[0, 0] = 5.0


@pytest.mark.parametrize(
    ("value", "kwargs", "fragment"),
    [
        (0, {}, r"> 0, got 0"),
        (-1.0, {"allow_zero": True}, r">= 0, got -1.0"),
        (float("nan"), {}, "finite"),
        (2.0, {"maximum": 1.0}, r"<= 1, got 2.0"),
        ("3", {}, "expected a number, got '3'"),
        (True, {}, "expected a number, got True"),
    ],
)
def test_check_positive_names_field_value_and_rule(value, kwargs, fragment) -> None:
    with pytest.raises(WorldError, match=f"^gain: .*{fragment}"):
        check_positive(value, "gain", **kwargs)


def test_limits_are_inclusive() -> None:
    assert Circle((MAX_COORDINATE, -MAX_COORDINATE), MAX_COORDINATE).radius == MAX_COORDINATE
    assert check_positive(0, "width", allow_zero=True) == 0.0
