"""One entry point for every planner, by name: used by the CLI, the demo and bench."""

from __future__ import annotations

from collections.abc import Callable
from importlib import import_module
from typing import Any

from motionlab.errors import ParameterError
from motionlab.planners.result import PlanResult
from motionlab.worlds import World

__all__ = ["PLANNERS", "get_planner", "run_planner"]

# name -> (module, function); imported lazily so that one planner's
# dependencies never slow down another's start-up. Every function has the
# signature ``f(world, *, max_steps=..., **keyword_options) -> PlanResult``.
PLANNERS: dict[str, tuple[str, str]] = {
    "bug1": ("motionlab.planners.bug1", "bug1"),
    "bug2": ("motionlab.planners.bug2", "bug2"),
    "tangent-bug": ("motionlab.planners.tangent_bug", "tangent_bug"),
    "potential": ("motionlab.planners.potential", "potential_descent"),
    "navigation": ("motionlab.planners.navigation", "navigation_descent"),
    "shortest": ("motionlab.planners.shortest", "shortest_path"),
}


def get_planner(name: str) -> Callable[..., PlanResult]:
    """The planner function called ``name``."""
    if name not in PLANNERS:
        raise ParameterError(f"planner: unknown planner {name!r} (allowed: {', '.join(PLANNERS)})")
    module, function = PLANNERS[name]
    try:
        planner: Callable[..., PlanResult] = getattr(import_module(module), function)
    except (ImportError, AttributeError):
        raise ParameterError(f"planner: {name!r} is not available in this build") from None
    return planner


def run_planner(name: str, world: World, **options: Any) -> PlanResult:
    """Run planner ``name`` on ``world`` with keyword ``options``."""
    return get_planner(name)(world, **options)
