"""One entry point for every planner, by name: used by the CLI, the demo and bench."""

from __future__ import annotations

from collections.abc import Callable
from importlib import import_module
from typing import Any

from motionlab.errors import ParameterError
from motionlab.planners.result import PlanResult
from motionlab.worlds import World

__all__ = ["PLANNERS", "run_planner"]

# name -> (module, function); imported lazily so that one planner's
# dependencies never slow down another's start-up.
PLANNERS: dict[str, tuple[str, str]] = {
    "shortest": ("motionlab.planners.shortest", "shortest_path"),
}


def get_planner(name: str) -> Callable[..., PlanResult]:
    """The planner function called ``name``."""
    if name not in PLANNERS:
        raise ParameterError(f"planner: unknown planner {name!r} (allowed: {', '.join(PLANNERS)})")
    module, function = PLANNERS[name]
    planner: Callable[..., PlanResult] = getattr(import_module(module), function)
    return planner


def run_planner(name: str, world: World, **options: Any) -> PlanResult:
    """Run planner ``name`` on ``world`` with keyword ``options``."""
    return get_planner(name)(world, **options)
