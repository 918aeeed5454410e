"""Composite pictures for ``motionlab demo``, assembled from the other plotting modules.

Each function lays out several panels of drawings that already exist
(:mod:`~motionlab.plotting.world`, :mod:`~motionlab.plotting.bugs`,
:mod:`~motionlab.plotting.cspace`, :mod:`~motionlab.plotting.fields`) and
saves one file; none computes anything beyond what it is given.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motionlab.cspace.raster import CSpaceMap
from motionlab.fields.result import Box, FieldFn
from motionlab.geometry.polyline import segment_lengths
from motionlab.planners.result import PlanResult
from motionlab.plotting.bugs import draw_m_line
from motionlab.plotting.world import (
    draw_events,
    draw_path,
    draw_world,
    few_ticks,
    finish,
    in_view,
    plain_log_labels,
)
from motionlab.plotting.world import panels as layout
from motionlab.worlds import World

__all__ = [
    "PathPanel",
    "plot_attribution",
    "plot_components_flat",
    "plot_disk_surfaces",
    "plot_gradient_at",
    "plot_paths_grid",
    "plot_step_lengths",
]

FloatArray = NDArray[np.float64]

# Paths drawn together on one panel get these colours in turn.
PATH_COLORS = ("#D55E00", "#0072B2", "#009E73", "#CC79A7", "#E69F00", "#000000")
# A legend hung below a panel starts this many points under it, clear of the
# tick labels and the axis label.
LEGEND_DROP = 40.0


@dataclass(frozen=True, slots=True)
class PathPanel:
    """One panel of :func:`plot_paths_grid`: a world, a title and the paths on it.

    ``labels`` name the paths (same order as ``results``); ``m_line`` draws
    the start-goal segment; hit/leave events are marked for the first path.
    """

    world: World
    title: str
    results: tuple[PlanResult, ...]
    labels: tuple[str, ...] = ()
    m_line: bool = True


def _subplots(
    ax: Any, rows: int, cols: int, size: tuple[float, float], **kw: Any
) -> tuple[Any, Any]:
    """``(figure, axes (rows, cols))``: the caller's ``ax`` or a fresh grid."""
    specs = [(rows, cols, k + 1, kw) for k in range(rows * cols)]
    fig, axes = layout(ax, specs, size)
    return fig, np.asarray(axes, dtype=object).reshape(rows, cols)


# Room round each panel of a fixed layout, in inches: its title above, its
# tick labels to the left, a margin right and one below the hung legend.
TITLE_ROOM = 0.5
LEFT_ROOM = 0.75
RIGHT_ROOM = 0.25
BELOW_ROOM = 0.15


def _hang_legend(ax: Any, fontsize: float) -> Any:
    """A legend centred below ``ax``, ``LEGEND_DROP`` points under its bottom edge."""
    return ax.legend(
        loc="upper center",
        bbox_to_anchor=(0.5, 0.0),
        borderaxespad=LEGEND_DROP / fontsize,
        fontsize=fontsize,
        framealpha=0.9,
    )


def _room_for_legends_below(fig: Any, axes: Any, hung: Sequence[Any]) -> None:
    """Place a grid of panels whose legends ``hung`` (:func:`_hang_legend`) hang below them.

    A fixed layout from the legends' measured heights (their own text only):
    each row's panels end where its tallest hung legend leaves room to the
    row's bottom, so that nothing is drawn past the figure and saving draws it
    once (see :func:`motionlab.plotting.world.save_figure`). Matplotlib's
    constrained layout finds the same room by measuring every tick label of
    every panel, which costs about as much as drawing the figure.
    """
    from matplotlib.backends.backend_agg import RendererAgg

    # Text metrics only: a renderer of one pixel at the figure's dpi.
    renderer = RendererAgg(1, 1, fig.dpi)
    width, height = fig.get_size_inches()
    rows, cols = axes.shape
    slot_w, slot_h = width / cols, height / rows
    drop = LEGEND_DROP / 72.0
    for i, row in enumerate(axes):
        legends = [lg for lg in hung if any(lg.axes is ax for ax in row)]
        below = max((lg.get_window_extent(renderer).height / fig.dpi for lg in legends), default=0)
        below = below + drop if legends else 0.6
        panel_h = slot_h - TITLE_ROOM - below - BELOW_ROOM
        bottom = height - (i + 1) * slot_h + BELOW_ROOM + below
        panel_w = slot_w - LEFT_ROOM - RIGHT_ROOM
        for j, ax in enumerate(row):
            left = j * slot_w + LEFT_ROOM
            ax.set_position([left / width, bottom / height, panel_w / width, panel_h / height])


def plot_paths_grid(
    panels: Sequence[PathPanel],
    path: str | Path | None = None,
    *,
    ax: Any = None,
    cols: int = 2,
) -> Any:
    """Several worlds with their paths side by side (``cols`` per row).

    ``path`` saves the picture; ``ax`` (one Axes per grid cell) draws it there.
    Returns the matplotlib Figure.
    """
    rows = -(-len(panels) // cols)
    cols = min(cols, len(panels))
    given = ax is not None
    fig, axes = _subplots(ax, rows, cols, (6.0 * cols, 6.0 * rows))
    for ax in axes.ravel()[len(panels) :]:
        ax.set_visible(False)
    hung = []
    for ax, panel in zip(axes.ravel(), panels, strict=False):
        draw_world(panel.world, ax)
        if panel.m_line:
            draw_m_line(panel.world, ax)
        for k, result in enumerate(panel.results):
            label = panel.labels[k] if k < len(panel.labels) else None
            text = f"{label or result.planner}: {result.status.value}, length {result.length:.4f}"
            draw_path(result, ax, color=PATH_COLORS[k % len(PATH_COLORS)], label=text, events=False)
            if k > 0 and len(result.path):
                # Dashed and on top: paths that coincide (Tangent Bug with an
                # infinite range and the optimum) both stay visible.
                line = ax.lines[-1]
                line.set_linestyle((0, (5, 3)))
                line.set_zorder(4 + k)
        if panel.results:
            draw_events(panel.results[0], ax)
        # Below the panel, where it covers neither the world nor the event labels.
        hung.append(_hang_legend(ax, 10))
        ax.set_title(panel.title, fontsize=12)
    if given:
        fig.tight_layout()
    else:
        _room_for_legends_below(fig, axes, hung)
    return finish(fig, path)


def plot_attribution(
    world: World, cmap: CSpaceMap, path: str | Path | None = None, *, ax: Any = None
) -> Any:
    """Workspace (left) and flat C-space (right), each C-obstacle in its obstacle's colour.

    ``path`` saves the picture; ``ax`` (two Axes) draws it there. Returns the
    matplotlib Figure.
    """
    from motionlab.cspace.arm import require_arm
    from motionlab.plotting.cspace import draw_cspace

    fig, axes = _subplots(ax, 1, 2, (13.0, 6.2))
    draw_world(world, axes[0, 0])
    arm = require_arm(world)
    reach = sum(arm.links)
    circle = np.linspace(0, 2 * np.pi, 200)
    axes[0, 0].plot(
        arm.base[0] + reach * np.cos(circle),
        arm.base[1] + reach * np.sin(circle),
        ":",
        color="#777777",
        label="reach of the arm",
    )
    axes[0, 0].plot(*arm.base, "ks", markersize=8, zorder=8, label="base")
    axes[0, 0].legend(loc="lower left", fontsize=8)
    axes[0, 0].set_title("workspace: obstacles numbered and coloured")
    draw_cspace(cmap, axes[0, 1])
    axes[0, 1].set_title("C-space: each C-obstacle in its obstacle's colour")
    return finish(fig, path)


def plot_components_flat(cmap: CSpaceMap, path: str | Path | None = None, *, ax: Any = None) -> Any:
    """The free components on the flat torus square, coloured, with representatives.

    ``path`` saves the picture; ``ax`` draws it there. Returns the matplotlib Figure.
    """
    from motionlab.plotting.cspace import draw_components

    fig, axes = _subplots(ax, 1, 1, (6.6, 6.2))
    draw_components(cmap, axes[0, 0])
    return finish(fig, path)


def plot_gradient_at(
    value: FieldFn,
    gradient: FieldFn,
    region: Box,
    world: World,
    point: Sequence[float],
    grad: Sequence[float],
    path: str | Path | None = None,
    *,
    ax: Any = None,
    title: str = "",
) -> Any:
    """Contours of a field with the gradient vector ``grad`` drawn at ``point`` (to scale).

    ``path`` saves the picture; ``ax`` draws it there. Returns the matplotlib Figure.
    """
    from motionlab.plotting.fields import draw_field_contours

    fig, axes = _subplots(ax, 1, 1, (8.0, 6.5))
    ax = axes[0, 0]
    draw_field_contours(value, gradient, region, world, ax, arrows=16)
    ax.quiver(
        [point[0]],
        [point[1]],
        [grad[0]],
        [grad[1]],
        angles="xy",
        scale_units="xy",
        scale=1.0,
        color="#CC0000",
        width=0.008,
        zorder=9,
        label=f"∇U = ({grad[0]:.4g}, {grad[1]:.4g})",
    )
    ax.plot(*point, "o", color="#CC0000", markersize=8, zorder=10)
    ax.legend(loc="upper left", fontsize=9, framealpha=0.9)
    ax.set_title(title)
    return finish(fig, path)


def plot_disk_surfaces(
    fields: Sequence[tuple[str, FieldFn]],
    center: Sequence[float],
    radius: float,
    path: str | Path | None = None,
    *,
    ax: Any = None,
    clip: float | None = None,
    edge: float = 0.97,
) -> Any:
    """Fields on a disk (a sphere world's free space) as 3-D surfaces, side by side.

    A polar mesh over the disk of radius ``edge * radius`` leaves out the thin
    layer where a navigation function climbs to 1 at the boundary, which would
    otherwise stand as a wall hiding the inside. Values above ``clip`` (``inf``
    in obstacles) are drawn at ``clip``; by default each panel's ceiling is
    :func:`motionlab.plotting.fields.default_clip` of its values. ``path``
    saves the picture; ``ax`` (one 3-D Axes per field) draws it there. Returns
    the matplotlib Figure.
    """
    from motionlab.plotting.fields import default_clip

    # 90 x 45 faces (each one a path for matplotlib to build and fill): the
    # relief, the saddles and the spurious minimum's bowl read as at 90 x 89.
    r = edge * radius * np.sqrt(np.linspace(0.0, 1.0, 46))
    theta = np.linspace(0.0, 2 * np.pi, 91)
    rr, tt = np.meshgrid(r, theta)
    x = center[0] + rr * np.cos(tt)
    y = center[1] + rr * np.sin(tt)
    pts = np.stack([x, y], axis=-1)
    specs = [(1, len(fields), k + 1, {"projection": "3d"}) for k in range(len(fields))]
    fig, axes = layout(ax, specs, (5.5 * len(fields), 5.0))
    for k, (title, value) in enumerate(fields):
        with np.errstate(all="ignore"):
            z = np.asarray(value(pts), dtype=float)
        ceiling = default_clip(z) if clip is None else clip
        z = np.where(np.isfinite(z), np.minimum(z, ceiling), ceiling)
        ax = axes[k]
        ax.plot_surface(
            x,
            y,
            z,
            cmap="viridis",
            vmin=0.0,
            vmax=clip,
            linewidth=0,
            rcount=x.shape[0],
            ccount=x.shape[1],
            antialiased=False,
        )
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_zlim(0.0, ceiling)
        ax.set_zlabel(f"value (clipped at {ceiling:.3g})")
        ax.set_title(title)
        ax.view_init(elev=48, azim=-60)
        few_ticks(ax, 4)
    return finish(fig, path)


def _frame_paths(world: World, results: Sequence[PlanResult], ax: Any) -> None:
    """Widen an unbounded world's view to its paths, at most half its size on each side.

    Without a boundary the view would be the obstacles' and ends' bounding box
    alone, cutting off descents that swing round an obstacle; a step that
    overshoots far away is left running off the panel.
    """
    x0, y0, x1, y1 = world.bounds()
    pad = 0.5 * max(x1 - x0, y1 - y0)
    pts = np.concatenate([np.asarray(r.path, dtype=float) for r in results])
    lo = np.maximum(np.minimum(pts.min(axis=0), (x0, y0)), (x0 - pad, y0 - pad))
    hi = np.minimum(np.maximum(pts.max(axis=0), (x1, y1)), (x1 + pad, y1 + pad))
    margin = 0.05 * float(np.max(hi - lo))
    ax.set_xlim(lo[0] - margin, hi[0] + margin)
    ax.set_ylim(lo[1] - margin, hi[1] + margin)
    ax.set_aspect("equal")


def plot_step_lengths(
    world: World,
    results: Sequence[PlanResult],
    labels: Sequence[str],
    path: str | Path | None = None,
    *,
    ax: Any = None,
) -> Any:
    """Paths of several descents on the world (left) and their step lengths (right, log).

    ``path`` saves the picture; ``ax`` (two Axes) draws it there. Returns the
    matplotlib Figure.
    """
    from matplotlib.ticker import LogLocator

    given = ax is not None
    fig, axes = _subplots(ax, 1, 2, (14.0, 6.0))
    ax, steps = axes[0, 0], axes[0, 1]
    draw_world(world, ax)
    for k, (result, label) in enumerate(zip(results, labels, strict=True)):
        color = PATH_COLORS[k % len(PATH_COLORS)]
        text = f"{label}: {result.status.value}, {result.steps} steps"
        pts = np.asarray(result.path)
        # The first path (the adaptive descent) on top, thicker: the others often run under it.
        ax.plot(
            pts[:, 0],
            pts[:, 1],
            ".-",
            color=color,
            markersize=3,
            linewidth=2.4 if k == 0 else 1.2,
            zorder=6 + len(results) - k,
            label=text,
        )
        lengths = segment_lengths(pts)
        if len(lengths):
            # A run of one or two steps (a first step out of free space) is a marker.
            marker = "o" if len(lengths) < 3 else None
            steps.semilogy(
                np.arange(1, len(lengths) + 1), lengths, color=color, marker=marker, label=label
            )
    if world.boundary is None:
        _frame_paths(world, results, ax)
    # Below the panel: inside it the legend would hide the paths it names.
    hung = _hang_legend(ax, 9)
    ax.set_title(world.name or "descents")
    steps.set_xscale("log")
    plain_log_labels(steps)
    # Minor ticks (and grid lines) at 2 and 5 of each decade, not at 2 to 9:
    # each tick is a few artists to lay out, and nine decades of 2..9 made
    # the axis cost more than the rest of the figure.
    # Only the ticks in the view are made (in_view).
    locator = in_view(LogLocator)
    for axis in (steps.xaxis, steps.yaxis):
        axis.set_major_locator(locator())
        axis.set_minor_locator(locator(subs=(2.0, 5.0)))
    steps.set_xlabel("step number")
    steps.set_ylabel("step length")
    steps.grid(True, which="both", alpha=0.3)
    steps.legend(loc="lower left", fontsize=8)
    steps.set_title("step lengths: adaptive versus fixed")
    if not given:
        _room_for_legends_below(fig, axes, [hung])
    return finish(fig, path)
