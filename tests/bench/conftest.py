"""Shared pieces of the bench tests: which planners to run and row invariants."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import Any

import pytest

from motionlab.errors import ParameterError
from motionlab.planners.registry import get_planner
from motionlab.worlds import world_from_dict


def _available(name: str) -> bool:
    try:
        get_planner(name)
    except ParameterError:
        return False
    return True


# The small runs use the exact optimum and the cheapest real planner merged so far.
CHEAP = next((p for p in ("bug2", "bug1", "tangent-bug") if _available(p)), None)
PLANNERS: tuple[str, ...] = ("shortest",) if CHEAP is None else ("shortest", CHEAP)


def _check_lengths(rows: Iterable[Mapping[str, Any]], worlds: Mapping[str, Any]) -> int:
    """Every reached length is at least its world's optimum; return how many were checked."""
    checked = 0
    for row in rows:
        if row["status"] == "reached" and row["optimal_length"] is not None:
            scale = world_from_dict(worlds[row["world_id"]]).scale
            assert row["length"] >= row["optimal_length"] - 1e-9 * scale, row
            checked += 1
    return checked


@pytest.fixture
def bench_planners() -> tuple[str, ...]:
    """The planners of the small runs: the exact optimum and the cheapest Bug merged."""
    return PLANNERS


@pytest.fixture
def check_lengths() -> Callable[[Iterable[Mapping[str, Any]], Mapping[str, Any]], int]:
    """The invariant ``reached length >= optimal_length - 1e-9 * scale``, as a checker."""
    return _check_lengths
