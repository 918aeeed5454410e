"""Shared pieces of the bench tests (``tests/bench`` and ``tests/cli/test_bench.py``):
which planners to run and the row invariant on lengths."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from motionlab.worlds import world_from_dict

# The planners of issue 8's acceptance command.
ACCEPTANCE_PLANNERS = ("bug1", "bug2", "tangent-bug", "navigation")
# The long runs (a run killed midway) use the exact optimum and the cheapest Bug.
CHEAP_PLANNERS = ("shortest", "bug2")


def check_lengths(rows: Iterable[Mapping[str, Any]], worlds: Mapping[str, Any]) -> int:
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
