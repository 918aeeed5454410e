"""Pictures of sphere-world navigation functions: what kappa does to the landscape.

Surfaces show ``phi`` itself (a plateau at 1 with a well at the goal that
narrows as kappa grows). Contour panels draw the level sets of ``phi``; they
are coloured by ``psi = log(gamma^kappa / beta)``, an increasing function of
``phi`` with the same level sets, because for kappa >= 4 the interesting part
of ``phi`` lies within ``1e-10`` of 1 and a linear colour scale would show one
flat colour. Arrows are the unit descent direction, the path is the planner's.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from motionlab.fields.critical import CriticalPoint
from motionlab.fields.navigation import (
    NavigationFunction,
    navigation_function,
)
from motionlab.fields.result import Box
from motionlab.planners.result import PlanResult
from motionlab.plotting.fields import CONTOUR_ALGORITHM, draw_field_contours, draw_field_surface
from motionlab.plotting.world import draw_world, finish, new_axes, panels
from motionlab.worlds import DiskBoundary, World

if TYPE_CHECKING:
    from motionlab.fields.star.star_navigation import StarNavigationFunction

__all__ = [
    "animate_navigation",
    "level_value",
    "plot_navigation_kappas",
    "plot_navigation_plan",
    "surface_value",
]

FloatArray = NDArray[np.float64]


def _region(world: World) -> Box:
    b = world.boundary
    assert isinstance(b, DiskBoundary)
    (cx, cy), r = b.center, b.radius
    pad = 0.03 * r
    return (cx - r - pad, cy - r - pad, cx + r + pad, cy + r + pad)


def level_value(nav: NavigationFunction | StarNavigationFunction, world: World) -> Any:
    """``psi``, floored just above the goal's ``-inf`` so the colour scale stays finite."""
    floor = float(nav.psi(nav.goal + np.array([1e-3 * world.scale, 0.0])))

    def value(pts: FloatArray) -> FloatArray:
        return np.maximum(nav.psi(pts), floor)

    return value


def surface_value(nav: NavigationFunction | StarNavigationFunction) -> Any:
    """``phi`` with the obstacles as plateaus at 1, their boundary value."""

    def value(pts: FloatArray) -> FloatArray:
        phi = nav.value(pts)
        return np.where(np.isnan(phi), 1.0, phi)

    return value


def _disk_mesh(world: World, rings: int = 40, spokes: int = 81) -> tuple[FloatArray, FloatArray]:
    """A polar mesh of the outer disk, its last ring on the boundary (where phi = 1).

    Rings crowd towards the rim, where phi climbs to 1 in a thin layer that a
    square grid would cut into spikes. 39 x 80 faces (each one a path for
    matplotlib to build, sort by depth and fill): the rim's wall, the
    obstacles' plateaus and the bowl read as at 59 x 120, and at 89 x 179
    (five times the faces).
    """
    b = world.boundary
    assert isinstance(b, DiskBoundary)
    t = np.linspace(0.0, 1.0, rings)
    radius = b.radius * (1.0 - (1.0 - t) ** 2)
    angle = np.linspace(0.0, 2 * np.pi, spokes)
    rr, aa = np.meshgrid(radius, angle, indexing="ij")
    return b.center[0] + rr * np.cos(aa), b.center[1] + rr * np.sin(aa)


def _draw_contours(
    world: World,
    nav: NavigationFunction,
    ax: Any,
    result: PlanResult | None,
    critical: Sequence[CriticalPoint],
) -> None:
    points = tuple(critical)
    draw_field_contours(
        level_value(nav, world),
        nav.psi_gradient,
        _region(world),
        world,
        ax,
        critical_points=points,
        descent=None if result is None else np.asarray(result.path),
        resolution=200,
        arrows=22,
    )


def _status_text(result: PlanResult | None) -> str:
    if result is None:
        return ""
    return f": {result.status.value}, length {result.length:.2f}, {result.steps} steps"


def plot_navigation_kappas(
    world: World,
    kappas: Sequence[float],
    path: str | Path | None = None,
    *,
    ax: Any = None,
    results: Sequence[PlanResult | None] | None = None,
    critical: Sequence[Sequence[CriticalPoint]] | None = None,
) -> Any:
    """Surfaces (top row) and contours with descent paths (bottom row), one column per kappa.

    Parameters
    ----------
    world : World
        A sphere world.
    kappas : sequence of float
        E.g. ``(1, 2, 4, 8)``.
    path : str or Path, optional
        Save the picture there.
    ax : sequence of matplotlib Axes, optional
        Draw there instead of on a new figure: per kappa a 3-D Axes (the
        surface), then per kappa a 2-D one (the contours).
    results : sequence of PlanResult or None, optional
        One descent per kappa to draw (``None``: no path in that panel).
    critical : sequence of sequences of CriticalPoint, optional
        Critical points to mark (one sequence per kappa), found by the caller
        (``ml.critical_points``); none by default.

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = len(kappas)
    results = list(results) if results is not None else [None] * n
    marks = [()] * n if critical is None else [tuple(c) for c in critical]
    # One kappa: surface and contours side by side; several: one column each.
    rows, cols = (1, 2) if n == 1 else (2, n)
    specs = [(rows, cols, col + 1, {"projection": "3d"}) for col in range(n)]
    specs += [(rows, cols, 2 if n == 1 else n + col + 1, {}) for col in range(n)]
    fig, axes = panels(ax, specs, (7.5 * cols, 6.5) if n == 1 else (5.6 * n, 10.5))
    for col, (kappa, result) in enumerate(zip(kappas, results, strict=True)):
        nav = navigation_function(world, kappa)
        ax3 = axes[col]
        draw_field_surface(
            surface_value(nav),
            _region(world),
            ax3,
            clip=1.0,
            critical_points=marks[col],
            mesh=_disk_mesh(world),
        )
        ax3.set_zlim(0, 1)
        # phi = 1 on the whole rim: a flat box seen from high above looks over
        # the rim's wall into the bowl.
        ax3.set_box_aspect((1.0, 1.0, 0.35))
        ax3.view_init(elev=58, azim=-60)
        ax3.set_zlabel("phi")
        ax3.set_title(f"phi, kappa = {kappa:g}")
        _draw_contours(world, nav, axes[n + col], result, marks[col])
        ax = axes[n + col]
        ax.set_title(f"kappa = {kappa:g}{_status_text(result)}", fontsize=10)
    several = "for several kappa " if n > 1 else ""
    fig.suptitle(
        f"{world.name or 'sphere world'}: navigation function {several}"
        "(contours: level sets of phi, coloured by log(gamma^kappa / beta))"
    )
    return finish(fig, path)


def plot_navigation_plan(
    world: World,
    result: PlanResult,
    path: str | Path | None = None,
    *,
    ax: Any = None,
    critical_points: Sequence[CriticalPoint] = (),
    nav: Any = None,
) -> Any:
    """Contours of phi's level sets, descent arrows, critical points and the path.

    Parameters
    ----------
    world : World
        A sphere world, or a star world with ``nav`` given.
    result : PlanResult
        A ``navigation`` result (its ``params['kappa']`` picks the function).
    path : str or Path, optional
        Save the picture there.
    ax : matplotlib Axes, optional
        Draw there instead of on a new figure.
    critical_points : sequence of CriticalPoint
        Found by the caller (``ml.critical_points``); none by default.
    nav : NavigationFunction or StarNavigationFunction, optional
        The function descended (default: the sphere world's at ``params['kappa']``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_axes((8.5, 7.5), ax=ax)
    if nav is None:
        nav = navigation_function(world, float(result.params["kappa"]))
    _draw_contours(world, nav, ax, result, critical_points)
    ax.set_title(f"navigation, kappa = {nav.kappa:g}{_status_text(result)}")
    return finish(fig, path)


def animate_navigation(
    world: World, result: PlanResult, path: str | Path, *, frames: int = 40, fps: int = 10
) -> None:
    """A GIF of the robot descending phi: the world, phi's level sets and a growing trail.

    Frames are spaced evenly in arc length along ``result.path``.
    """
    from motionlab.plotting.animation import frame_path_indices, frame_title, save_animation

    fig, ax = new_axes((7, 7))
    nav = navigation_function(world, float(result.params["kappa"]))
    values = level_value(nav, world)
    x0, y0, x1, y1 = _region(world)
    xs, ys = np.meshgrid(np.linspace(x0, x1, 110), np.linspace(y0, y1, 110))
    with np.errstate(all="ignore"):
        z = values(np.stack([xs, ys], axis=-1))
    finite = np.isfinite(z)
    top = float(np.percentile(z[finite], 95)) if finite.any() else 1.0
    # Forbidden space stays blank (NaN is not filled).
    ax.contourf(
        xs,
        ys,
        np.where(finite, np.minimum(z, top), np.nan),
        levels=16,
        cmap="viridis",
        algorithm=CONTOUR_ALGORITHM,
    )
    draw_world(world, ax, alpha=0.85)
    pts = np.asarray(result.path)
    idx = frame_path_indices(pts, frames)
    (trail,) = ax.plot([], [], color="#D55E00", linewidth=2.2, zorder=6)
    (robot,) = ax.plot([], [], marker="o", color="white", markeredgecolor="black", markersize=11)
    fixed = f"kappa = {nav.kappa:g} ({result.status.value}): "
    step = frame_title(ax, 0.5, 1.02, fixed, va="bottom", transform=ax.transAxes, fontsize="large")
    phis = nav.value(pts)

    def update(k: int) -> Any:
        i = int(idx[k])
        trail.set_data(pts[: i + 1, 0], pts[: i + 1, 1])
        robot.set_data([pts[i, 0]], [pts[i, 1]])
        step.set_text(f"step {i}/{len(pts) - 1}, phi = {phis[i]:.6g}")
        return trail, robot, step

    save_animation(fig, update, frames, path, fps=fps, artists=(trail, robot, step))
