"""Shared pieces of the bench tests: which planners to run and row invariants."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import Any

import pytest

from motionlab.worlds import world_from_dict

# The planners of issue 8's acceptance command.
ACCEPTANCE_PLANNERS = ("bug1", "bug2", "tangent-bug", "navigation")
# The long runs (a run killed midway) use the exact optimum and the cheapest Bug.
CHEAP_PLANNERS = ("shortest", "bug2")


def _check_lengths(rows: Iterable[Mapping[str, Any]], worlds: Mapping[str, Any]) -> int:
    """Every reached length is at least its world's optimum; return how many were checked.

    "At least" within the geometry tolerance ``1e-9 * scale`` (DESIGN section 7):
    a Tangent Bug path that is the optimum sums the same segments and arcs in
    another order, a few ulps apart.
    """
    checked = 0
    for row in rows:
        if row["status"] == "reached" and row["optimal_length"] is not None:
            scale = world_from_dict(worlds[row["world_id"]]).scale
            assert row["length"] >= row["optimal_length"] - 1e-9 * scale, row
            checked += 1
    return checked


@pytest.fixture
def bench_planners() -> tuple[str, ...]:
    """The planners of the long runs: the exact optimum and Bug2."""
    return CHEAP_PLANNERS


@pytest.fixture
def check_lengths() -> Callable[[Iterable[Mapping[str, Any]], Mapping[str, Any]], int]:
    """The invariant ``reached length >= optimal_length - 1e-9 * scale``, as a checker."""
    return _check_lengths
