"""Pictures of worlds, paths, fields and configuration spaces.

This is the only package that imports matplotlib, and it does so lazily
(inside the functions), so that the library's algorithms start fast and run
without a display. Plot functions take data and an optional ``ax``; they never
change the data.

Modules are imported when a name is first used.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from motionlab._lazy import lazy_exports

_NAMES = {
    "draw_path": "world",
    "draw_world": "world",
    "plot_plan": "world",
    "save_figure": "world",
}

__getattr__, __dir__ = lazy_exports(__name__, _NAMES)
__all__ = ["draw_path", "draw_world", "plot_plan", "save_figure"]

if TYPE_CHECKING:
    from motionlab.plotting.world import draw_path, draw_world, plot_plan, save_figure
