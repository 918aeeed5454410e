"""Pictures of the Bug planners: the path with its m-line and events, a replay, Bug2's policy.

``plot_bug`` and ``animate_plan`` draw a finished :class:`PlanResult`;
``plot_bug2_vector_field`` draws problem 4.3 (b) of the problem set: Bug2's
policy as arrows along the m-line toward the goal and along each followed
boundary, in the following direction, from hit to leave.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motionlab.errors import ParameterError
from motionlab.geometry.polyline import cumulative_lengths, polyline_length
from motionlab.planners.result import PlanResult
from motionlab.plotting.animation import save_animation
from motionlab.plotting.world import (
    M_LINE_COLOR,
    draw_path,
    draw_world,
    finish,
    new_axes,
    path_points,
)
from motionlab.worlds import World

__all__ = ["animate_plan", "draw_m_line", "plot_bug", "plot_bug2_vector_field"]


def draw_m_line(world: World, ax: Any) -> Any:
    """The m-line (start to goal) as a dotted purple line on ``ax``."""
    start, goal = world.require_start_goal()
    ax.plot(
        [start[0], goal[0]],
        [start[1], goal[1]],
        linestyle=":",
        color=M_LINE_COLOR,
        linewidth=2.0,
        label="m-line",
        zorder=3,
    )
    return ax


def plot_bug(
    world: World, result: PlanResult, path: str | Path | None = None, *, ax: Any = None
) -> Any:
    """The path of a Bug planner over ``world``: m-line, hit/leave marked and labelled.

    Parameters
    ----------
    world : World
    result : PlanResult
    path : str or Path, optional
        Save the picture there (PNG, SVG or PDF by the suffix).
    ax : matplotlib Axes, optional
        Draw there instead of on a new figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_axes(ax=ax)
    draw_world(world, ax)
    draw_m_line(world, ax)
    draw_path(result, ax, world=world)
    # Placed after the event labels, so that the legend avoids them.
    ax.legend(loc="best", fontsize=9, framealpha=0.9)
    turn = result.params.get("turn")
    extra = f", turn {turn}" if turn else ""
    ax.set_title(f"{world.name or 'motionlab'}: {result.planner}{extra}")
    return finish(fig, path)


def _along(path: NDArray[np.float64], distances: NDArray[np.float64]) -> NDArray[np.float64]:
    """Points at the given cumulative polyline distances along ``path`` ``(N, 2)``."""
    if len(path) == 1:
        return np.repeat(path, len(distances), axis=0)
    cum = cumulative_lengths(path)
    x = np.interp(distances, cum, path[:, 0])
    y = np.interp(distances, cum, path[:, 1])
    return np.stack([x, y], axis=-1)


def animate_plan(
    world: World, result: PlanResult, path: str | Path, *, frames: int = 60, fps: int = 15
) -> None:
    """Replay ``result``'s motion as a GIF (any planner).

    The robot moves at constant speed along the exact path (arcs drawn on
    their circles, :func:`~motionlab.plotting.world.path_points`), leaving a trail. When
    ``result.params['sensor_range']`` is finite and positive (Tangent Bug),
    the sensed disk is drawn round the robot.
    """
    from matplotlib.patches import Circle as CirclePatch

    fig, ax = new_axes((5.0, 5.0))
    draw_world(world, ax)
    if result.planner.startswith("bug"):
        draw_m_line(world, ax)
    pts = path_points(result)
    ax.plot(pts[:, 0], pts[:, 1], color="#D55E00", alpha=0.2, linewidth=1.5)
    total = polyline_length(pts)
    stops = _along(pts, np.linspace(0.0, total, frames))
    (trail,) = ax.plot([], [], color="#D55E00", linewidth=2.2, zorder=4)
    (robot,) = ax.plot([], [], marker="o", color="black", markersize=8, zorder=8)
    sensor_range = result.params.get("sensor_range")
    disk = None
    if isinstance(sensor_range, (int, float)) and math.isfinite(sensor_range) and sensor_range > 0:
        disk = CirclePatch((0.0, 0.0), float(sensor_range), fill=True, alpha=0.15, color="#56B4E9")
        ax.add_patch(disk)
    ax.set_title(f"{result.planner}: {result.status.value}, length {result.length:.4f}")
    cum = cumulative_lengths(pts)

    def update(k: int) -> Any:
        done = cum <= total * k / max(frames - 1, 1)
        trail.set_data(np.append(pts[done, 0], stops[k, 0]), np.append(pts[done, 1], stops[k, 1]))
        robot.set_data([stops[k, 0]], [stops[k, 1]])
        if disk is not None:
            disk.center = (float(stops[k, 0]), float(stops[k, 1]))
        return trail, robot

    moving = (trail, robot) if disk is None else (trail, robot, disk)
    save_animation(fig, update, frames, path, fps=fps, artists=moving)


def plot_bug2_vector_field(
    world: World,
    result: PlanResult,
    path: str | Path | None = None,
    *,
    ax: Any = None,
    spacing: float | None = None,
) -> Any:
    """Bug2's policy as a vector field (problem 4.3 b), from a Bug2 result's exact pieces.

    Arrows along the free parts of the m-line point toward the goal; along
    each followed boundary (the pieces walked between a hit and its leave,
    or round the whole loop when Bug2 found the goal unreachable there) they
    point in the following direction, tangent to the exact segment or arc.

    Parameters
    ----------
    world : World
    result : PlanResult
        A ``bug2`` result on ``world`` (run it with ``ml.plan("bug2", world, turn=...)``).
    path : str or Path, optional
        Save the picture there.
    ax : matplotlib Axes, optional
        Draw there instead of on a new figure.
    spacing : float, optional
        Distance between arrows; ``world.scale / 40`` by default.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if result.planner != "bug2":
        raise ParameterError(f"result: expected a bug2 result, got planner {result.planner!r}")
    turn = result.params.get("turn", "left")
    start, goal = world.require_start_goal()
    step = world.scale / 40 if spacing is None else spacing
    fig, ax = new_axes(ax=ax)
    draw_world(world, ax, alpha=0.35)
    draw_m_line(world, ax)
    a, g = np.asarray(start), np.asarray(goal)
    n = max(2, math.ceil(math.dist(start, goal) / step))
    line = a + np.linspace(0, 1, n, endpoint=False)[:, None] * (g - a)
    line = line[world.clearance(line) > 0]
    unit = (g - a) / np.linalg.norm(g - a)
    size = 0.8 * step
    style = {"angles": "xy", "scale_units": "xy", "scale": 1.0, "width": 0.005, "zorder": 6}
    ax.quiver(line[:, 0], line[:, 1], size * unit[0], size * unit[1], color=M_LINE_COLOR, **style)
    hits = [e.s for e in result.events_of("hit")]
    leaves = [e.s for e in result.events_of("leave")]
    # The followed stretches, in travelled distance: each hit to its leave.
    stretches = [(h, leaves[k] if k < len(leaves) else result.length) for k, h in enumerate(hits)]
    travelled = 0.0
    points, tangents = [], []
    for piece in result.pieces:
        lo, hi = travelled, travelled + piece.length
        travelled = hi
        for s0, s1 in stretches:
            a0, a1 = max(lo, s0), min(hi, s1)
            if a1 - a0 <= 1e-12 * world.scale:
                continue
            s = np.arange(a0 - lo, a1 - lo, step)
            points.append(piece.point_at(s))
            tangents.append(piece.tangent_at(s))
    if points:
        pts, tan = np.concatenate(points), np.concatenate(tangents)
        ax.quiver(
            pts[:, 0], pts[:, 1], size * tan[:, 0], size * tan[:, 1], color="#D55E00", **style
        )
    draw_path(result, ax, color="#BBBBBB", label=f"bug2 path, turn {turn}", world=world)
    ax.set_title(f"{world.name or 'motionlab'}: Bug2 vector field, turn {turn}")
    return finish(fig, path)
