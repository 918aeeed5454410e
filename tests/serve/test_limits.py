"""The playground's request budgets (``motionlab.serve.limits``), counted before building."""

from __future__ import annotations

from typing import Any

import pytest

from motionlab.errors import ParameterError
from motionlab.serve.limits import BudgetError, Limits, check_world_size

SMALL = Limits(max_obstacles=2, max_vertices=10)


def _square(x: float) -> list[list[float]]:
    return [[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]]


def test_a_world_within_the_budget_passes() -> None:
    world = {"obstacles": [{"polygon": _square(0)}, {"circle": {"center": [5, 5], "radius": 1}}]}
    check_world_size(world, SMALL)


def test_too_many_obstacles_names_the_limit_and_both_numbers() -> None:
    world = {"obstacles": [{"circle": {"center": [i, 0], "radius": 0.1}} for i in range(3)]}
    with pytest.raises(
        BudgetError, match=r"^budget: obstacles: 3 exceeds the limit of 2 per request$"
    ):
        check_world_size(world, SMALL)


def test_vertices_count_every_ring_and_the_boundary() -> None:
    holed = {"polygon": {"shell": _square(0), "holes": [[[0.2, 0.2], [0.8, 0.2], [0.5, 0.8]]]}}
    # 4 + 3 in the obstacle, 4 in the boundary: 11 > 10
    world = {"obstacles": [holed], "boundary": {"polygon": [[-9, -9], [9, -9], [9, 9], [-9, 9]]}}
    with pytest.raises(
        BudgetError, match=r"^budget: vertices: 11 exceeds the limit of 10 per request$"
    ):
        check_world_size(world, SMALL)
    check_world_size({"obstacles": [holed]}, SMALL)


@pytest.mark.parametrize(
    "data",
    [
        None,
        [],
        "text",
        {"obstacles": "many"},
        {"obstacles": [1, {"polygon": 3}]},
        {"obstacles": [{"polygon": {"shell": 1, "holes": "x"}}], "boundary": "box"},
    ],
)
def test_malformed_worlds_are_left_to_the_world_checks(data: Any) -> None:
    check_world_size(data, SMALL)


def test_a_budget_error_is_a_parameter_error() -> None:
    # the API turns every ParameterError into HTTP 400 with its one line
    assert issubclass(BudgetError, ParameterError)
