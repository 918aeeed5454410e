"""Pictures of worlds, paths, fields and configuration spaces.

This is the only package that imports matplotlib, and it does so lazily
(inside the functions), so that the library's algorithms start fast and run
without a display. Plot functions take data and an optional ``ax``; they never
change the data.
"""

from __future__ import annotations

from motionlab.plotting.world import draw_path, draw_world, plot_plan, save_figure

__all__ = ["draw_path", "draw_world", "plot_plan", "save_figure"]
