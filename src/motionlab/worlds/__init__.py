"""Worlds: boundaries, obstacles, start and goal, file I/O and validation.

Modules are imported when a name is first used.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from motionlab._lazy import lazy_exports

_NAMES = {
    "default_world": "io",
    "load_world": "io",
    "loads_world": "io",
    "parse_circles": "io",
    "save_world": "io",
    "world_from_dict": "io",
    "world_to_dict": "io",
    "random_disk_world": "random",
    "random_polygon_world": "random",
    "Boundary": "world",
    "BoxBoundary": "world",
    "DiskBoundary": "world",
    "NavigationParams": "world",
    "PolygonBoundary": "world",
    "PotentialParams": "world",
    "RRArm": "world",
    "World": "world",
    "check_world": "world",
}

__getattr__, __dir__ = lazy_exports(__name__, _NAMES)
__all__ = [
    "Boundary",
    "BoxBoundary",
    "DiskBoundary",
    "NavigationParams",
    "PolygonBoundary",
    "PotentialParams",
    "RRArm",
    "World",
    "check_world",
    "default_world",
    "load_world",
    "loads_world",
    "parse_circles",
    "random_disk_world",
    "random_polygon_world",
    "save_world",
    "world_from_dict",
    "world_to_dict",
]

if TYPE_CHECKING:
    from motionlab.worlds.io import (
        default_world,
        load_world,
        loads_world,
        parse_circles,
        save_world,
        world_from_dict,
        world_to_dict,
    )
    from motionlab.worlds.random import random_disk_world, random_polygon_world
    from motionlab.worlds.world import (
        Boundary,
        BoxBoundary,
        DiskBoundary,
        NavigationParams,
        PolygonBoundary,
        PotentialParams,
        RRArm,
        World,
        check_world,
    )
