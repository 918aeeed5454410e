"""motionlab: exact planar motion planning.

Configuration space of a planar RR arm, the Bug family, attractive/repulsive
potential functions and sphere-world navigation functions, computed exactly
and drawn.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from motionlab._lazy import lazy_exports

# Eager: the subpackage ``motionlab.cspace`` has the entry point's name, and a
# submodule import would rebind ``motionlab.cspace`` to the package if the
# function were not bound first. ``cspace.entry`` imports nothing heavy.
from motionlab.cspace.entry import cspace
from motionlab.errors import MotionlabError, ParameterError, WorldError

__version__ = "0.1.0"

# Everything else is imported when first used, so that ``import motionlab``
# (and every command's start) does not pay for NumPy, YAML, shapely or SciPy
# before they are needed.
_NAMES = {
    "FIELDS": "fields.registry",
    "PLANNERS": "planners.registry",
    "Arc": "geometry.pieces",
    "BoxBoundary": "worlds.world",
    "Circle": "geometry.shapes",
    "CriticalPoints": "fields.field",
    "DiskBoundary": "worlds.world",
    "Event": "planners.result",
    "Field": "fields.field",
    "FieldValue": "fields.result",
    "PathCheck": "geometry.collision",
    "PlanResult": "planners.result",
    "Polygon": "geometry.shapes",
    "PolygonBoundary": "worlds.world",
    "RRArm": "worlds.world",
    "Segment": "geometry.pieces",
    "Status": "planners.result",
    "World": "worlds.world",
    "check_path": "geometry.collision",
    "critical_points": "fields.field",
    "default_world": "worlds.io",
    "field": "fields.field",
    "load_world": "worlds.io",
    "parse_circles": "worlds.io",
    "plan": "planners.registry:run_planner",
    "run_planner": "planners.registry",
    "save_world": "worlds.io",
}

__getattr__, __dir__ = lazy_exports(
    __name__,
    _NAMES,
    eager=("MotionlabError", "ParameterError", "WorldError", "__version__", "cspace"),
)

__all__ = [
    "FIELDS",
    "PLANNERS",
    "Arc",
    "BoxBoundary",
    "Circle",
    "CriticalPoints",
    "DiskBoundary",
    "Event",
    "Field",
    "FieldValue",
    "MotionlabError",
    "ParameterError",
    "PathCheck",
    "PlanResult",
    "Polygon",
    "PolygonBoundary",
    "RRArm",
    "Segment",
    "Status",
    "World",
    "WorldError",
    "__version__",
    "check_path",
    "critical_points",
    "cspace",
    "default_world",
    "field",
    "load_world",
    "parse_circles",
    "plan",
    "run_planner",
    "save_world",
]

if TYPE_CHECKING:
    from motionlab.fields.field import CriticalPoints, Field, critical_points, field
    from motionlab.fields.registry import FIELDS
    from motionlab.fields.result import FieldValue
    from motionlab.geometry.collision import PathCheck, check_path
    from motionlab.geometry.pieces import Arc, Segment
    from motionlab.geometry.shapes import Circle, Polygon
    from motionlab.planners.registry import PLANNERS, run_planner
    from motionlab.planners.registry import run_planner as plan
    from motionlab.planners.result import Event, PlanResult, Status
    from motionlab.worlds.io import default_world, load_world, parse_circles, save_world
    from motionlab.worlds.world import (
        BoxBoundary,
        DiskBoundary,
        PolygonBoundary,
        RRArm,
        World,
    )
