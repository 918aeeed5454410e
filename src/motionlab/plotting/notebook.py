"""SVG pictures for Jupyter: what ``World``, ``PlanResult``, ``CSpaceMap`` and fields show.

Each data class has a ``_repr_svg_`` method that calls one function here (so
matplotlib is imported only when a notebook asks for a picture). Paths are
drawn from their exact pieces, arcs on their circles
(:func:`motionlab.plotting.world.path_points`).
"""

from __future__ import annotations

import io
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from motionlab.plotting.world import draw_path, draw_world, new_axes

if TYPE_CHECKING:
    from motionlab.cspace.raster import CSpaceMap
    from motionlab.fields.result import FieldFn
    from motionlab.planners.result import PlanResult
    from motionlab.worlds import World

__all__ = ["cspace_svg", "field_svg", "navigation_svg", "plan_svg", "world_svg"]


def _svg(draw: Callable[[Any], None], figsize: tuple[float, float] = (5.0, 5.0)) -> str:
    fig, ax = new_axes(figsize)
    draw(ax)
    out = io.StringIO()
    fig.savefig(out, format="svg", bbox_inches="tight")
    return out.getvalue()


def world_svg(world: World) -> str:
    """The world as SVG text: boundary, numbered obstacles, start and goal."""

    def draw(ax: Any) -> None:
        draw_world(world, ax)
        ax.set_title(world.name or "world")

    return _svg(draw)


def plan_svg(result: PlanResult) -> str:
    """The result's exact path (arcs as arcs) and its events, as SVG text."""

    def draw(ax: Any) -> None:
        draw_path(result, ax)
        if result.pieces:
            ax.plot(*result.pieces[0].start, "o", color="#009E73", markersize=8, zorder=6)
            ax.plot(*result.pieces[-1].end, "s", color="#D55E00", markersize=7, zorder=6)
        ax.set_aspect("equal")
        ax.grid(True, alpha=0.25)

    return _svg(draw)


def cspace_svg(cmap: CSpaceMap) -> str:
    """The flat C-space, each C-obstacle in its obstacle's colour, as SVG text."""
    from motionlab.plotting.cspace import draw_cspace

    return _svg(lambda ax: draw_cspace(cmap, ax))


def field_svg(value: FieldFn, gradient: FieldFn, world: World, title: str = "") -> str:
    """Contours of a field over ``world`` with unit descent arrows, as SVG text."""
    from motionlab.plotting.fields import draw_field_contours

    x0, y0, x1, y1 = world.bounds()
    pad = 0.05 * max(x1 - x0, y1 - y0)
    region = (x0 - pad, y0 - pad, x1 + pad, y1 + pad)

    def draw(ax: Any) -> None:
        with np.errstate(all="ignore"):
            draw_field_contours(value, gradient, region, world, ax, resolution=80, arrows=16)
        ax.set_title(title)

    return _svg(draw, (6.0, 5.0))


def navigation_svg(nav: Any, world: World, title: str) -> str:
    """Level sets of a navigation function (sphere or star world) as SVG text.

    ``nav`` has ``psi``, ``psi_gradient`` and ``goal``; ``psi`` (``-inf`` at
    the goal) is floored just above the goal so the colour scale stays finite.
    """
    floor = float(nav.psi(np.asarray(nav.goal) + np.array([1e-3 * world.scale, 0.0])))

    def value(points: Any) -> Any:
        return np.maximum(nav.psi(points), floor)

    return field_svg(value, nav.psi_gradient, world, title)
