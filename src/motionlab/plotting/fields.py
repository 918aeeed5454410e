"""Pictures of scalar fields: clipped 3-D surfaces, contours with gradient arrows.

Generic over the field: every function takes vectorised callables over
``(..., 2)`` arrays and evaluates its whole grid in one call.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motionlab.fields.critical import CriticalPoint
from motionlab.fields.result import Box, FieldFn
from motionlab.plotting.world import draw_world, few_ticks, finish, new_axes, panels
from motionlab.specs import check_box
from motionlab.worlds import World

__all__ = [
    "FieldPanel",
    "draw_field_contours",
    "draw_field_surface",
    "plot_field",
    "plot_field_contours",
    "plot_field_surface",
    "plot_fields_side_by_side",
]

FloatArray = NDArray[np.float64]

# contourpy's algorithm for every contour picture: "serial" traces the same
# level sets as matplotlib's default "mpl2014" (they differ only along masked
# edges, by antialiasing) in two thirds of the time (a 200 x 200 grid with 30
# filled levels and 15 lines: 33 instead of 46 ms).
CONTOUR_ALGORITHM = "serial"

# Marker and colour per critical-point kind (same in every picture).
KIND_STYLE = {
    "minimum": ("o", "#009E73"),
    "saddle": ("X", "#E69F00"),
    "maximum": ("^", "#CC0000"),
}


@dataclass(frozen=True, slots=True)
class FieldPanel:
    """One field to draw in :func:`plot_fields_side_by_side`."""

    title: str
    value: FieldFn
    gradient: FieldFn
    critical_points: Sequence[CriticalPoint] = ()
    descent: FloatArray | None = None
    clip: float | None = None


def _grid(region: Box, resolution: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    # The one box order (xmin, ymin, xmax, ymax), checked: a box given as
    # (xmin, xmax, ymin, ymax) would draw a reversed, mostly empty view.
    xmin, ymin, xmax, ymax = check_box(region, "region")
    span = max(xmax - xmin, ymax - ymin)
    nx = max(int(resolution * (xmax - xmin) / span), 2)
    ny = max(int(resolution * (ymax - ymin) / span), 2)
    xs, ys = np.meshgrid(np.linspace(xmin, xmax, nx), np.linspace(ymin, ymax, ny))
    return xs, ys, np.stack([xs, ys], axis=-1)


def default_clip(values: FloatArray) -> float:
    """A ceiling that keeps repulsive peaks from flattening the rest.

    ``values`` is a ``(ny, nx)`` grid over the picture's box. The peaks (tending
    to infinity at obstacles) cover a small part of the box, while the
    attraction is largest on the box's border: the ceiling is the larger of
    the 95th percentile of all finite values and the 90th percentile of the
    finite values on the border, so peaks are cut there and show as plateaus.
    """
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        return 1.0
    border = np.concatenate([values[0], values[-1], values[:, 0], values[:, -1]])
    border = border[np.isfinite(border)]
    top = float(np.percentile(finite, 95))
    if border.size:
        top = max(top, float(np.percentile(border, 90)))
    low = float(finite.min())
    return top if top > low else low + 1.0


def _clipped(values: FloatArray, clip: float | None) -> tuple[FloatArray, float]:
    ceiling = default_clip(values) if clip is None else float(clip)
    out = np.where(np.isfinite(values), np.minimum(values, ceiling), ceiling)
    return out, ceiling


def draw_field_surface(
    value: FieldFn,
    region: Box,
    ax: Any,
    *,
    clip: float | None = None,
    resolution: int = 160,
    critical_points: Sequence[CriticalPoint] = (),
    mesh: tuple[FloatArray, FloatArray] | None = None,
) -> float:
    """Draw the clipped field as a 3-D surface on ``ax`` (a 3-D axes); return the clip.

    Values above the ceiling, ``+inf`` included (repulsive peaks, the inside
    of obstacles), are cut flat at it, so the rest of the landscape keeps its
    relief; where ``value`` is NaN (not defined: e.g. outside the world) the
    surface has a hole instead of a plateau hiding what lies behind. Critical
    points are marked on the surface by kind, as in :func:`draw_field_contours`.
    ``mesh`` (two ``(m, n)`` arrays of x and y) replaces the box grid, e.g. a
    polar mesh whose rim follows a disk boundary exactly.
    """
    if mesh is None:
        xs, ys, pts = _grid(region, resolution)
    else:
        xs, ys = mesh
        pts = np.stack([xs, ys], axis=-1)
    with np.errstate(all="ignore"):
        raw = np.asarray(value(pts), dtype=float)
        z, ceiling = _clipped(raw, clip)
    z = np.where(np.isnan(raw), np.nan, z)
    ax.plot_surface(
        xs,
        ys,
        z,
        cmap="viridis",
        vmin=float(np.nanmin(z)) if np.isfinite(z).any() else 0.0,
        vmax=ceiling,
        linewidth=0,
        antialiased=False,
        rcount=xs.shape[0],
        ccount=xs.shape[1],
    )
    # One scatter per kind, not per point: each 3-D scatter rescales the
    # axes' data limits and is drawn as its own collection (~8 ms apiece).
    for kind, (marker, color) in KIND_STYLE.items():
        points = [cp for cp in critical_points if cp.kind == kind]
        if points:
            ax.scatter(
                [cp.point[0] for cp in points], [cp.point[1] for cp in points],
                [min(cp.value, ceiling) for cp in points], marker=marker, s=90, c=color,
                edgecolors="black", depthshade=False, zorder=10,
            )  # fmt: skip
    # Seen from the goal's far side, low and oblique: the relief behind the
    # obstacles (where saddles sit) faces the camera.
    ax.view_init(elev=45, azim=-55)
    # Markers on top of the surface, not sorted behind it by depth.
    ax.computed_zorder = False
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel(f"value (clipped at {ceiling:.3g})")
    few_ticks(ax, 4)
    return ceiling


def draw_field_contours(
    value: FieldFn,
    gradient: FieldFn,
    region: Box,
    world: World | None,
    ax: Any,
    *,
    critical_points: Sequence[CriticalPoint] = (),
    descent: FloatArray | None = None,
    clip: float | None = None,
    resolution: int = 240,
    arrows: int = 24,
) -> Any:
    """Contours of the clipped field, unit descent arrows, critical points and a path.

    Arrows show ``-grad f / |grad f|`` (the descent direction) on a coarser
    grid; critical points are marked by kind (circle: minimum, cross: saddle,
    triangle: maximum).
    """
    xs, ys, pts = _grid(region, resolution)
    with np.errstate(all="ignore"):
        z, ceiling = _clipped(np.asarray(value(pts), dtype=float), clip)
    filled = ax.contourf(xs, ys, z, levels=30, cmap="viridis", algorithm=CONTOUR_ALGORITHM)
    ax.contour(
        xs,
        ys,
        z,
        levels=15,
        colors="white",
        linewidths=0.4,
        alpha=0.6,
        algorithm=CONTOUR_ALGORITHM,
    )
    ax.figure.colorbar(filled, ax=ax, shrink=0.8, label=f"value (clipped at {ceiling:.3g})")
    ax2, ay2, apts = _grid(region, arrows)
    with np.errstate(all="ignore"):
        g = np.asarray(gradient(apts), dtype=float)
        norm = np.linalg.norm(g, axis=-1)
        unit = np.where((norm > 0)[..., None], -g / np.where(norm > 0, norm, 1)[..., None], 0.0)
    ok = np.all(np.isfinite(unit), axis=-1)
    ax.quiver(ax2[ok], ay2[ok], unit[ok][:, 0], unit[ok][:, 1], color="white", alpha=0.8)
    if world is not None:
        draw_world(world, ax, alpha=0.8)
    if descent is not None and len(descent):
        path = np.asarray(descent)
        ax.plot(path[:, 0], path[:, 1], color="#D55E00", linewidth=2.2, label="descent", zorder=9)
    seen: set[str] = set()
    for cp in critical_points:
        marker, color = KIND_STYLE[cp.kind]
        label = cp.kind if cp.kind not in seen else None
        seen.add(cp.kind)
        ax.plot(
            *cp.point,
            marker=marker,
            color=color,
            markersize=11,
            markeredgecolor="black",
            linestyle="none",
            label=label,
            zorder=8,
        )
    xmin, ymin, xmax, ymax = region
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    if seen or descent is not None:
        ax.legend(loc="upper left", fontsize=9, framealpha=0.9)
    return ax


def plot_field_surface(
    value: FieldFn,
    region: Box,
    path: str | Path | None = None,
    *,
    ax: Any = None,
    clip: float | None = None,
    title: str = "",
    resolution: int = 160,
) -> Any:
    """The clipped 3-D surface of a field.

    ``path`` saves the picture; ``ax`` (a 3-D Axes) draws it there;
    ``resolution`` grid points along the region's longer side (each face
    costs matplotlib a path). Returns the matplotlib Figure.
    """
    fig, (ax,) = panels(ax, [(1, 1, 1, {"projection": "3d"})], (8, 6))
    draw_field_surface(value, region, ax, clip=clip, resolution=resolution)
    ax.set_title(title)
    return finish(fig, path)


def plot_field_contours(
    value: FieldFn,
    gradient: FieldFn,
    region: Box,
    world: World | None,
    critical_points: Sequence[CriticalPoint],
    path: str | Path | None = None,
    descent: FloatArray | None = None,
    *,
    ax: Any = None,
    clip: float | None = None,
    title: str = "",
) -> Any:
    """Contours, descent arrows, critical points (found by the caller) and an optional path.

    ``path`` saves the picture; ``ax`` draws it there. Returns the matplotlib Figure.
    """
    fig, ax = new_axes((8, 7), ax=ax)
    draw_field_contours(
        value,
        gradient,
        region,
        world,
        ax,
        critical_points=critical_points,
        descent=descent,
        clip=clip,
    )
    ax.set_title(title)
    return finish(fig, path)


def plot_field(
    value: FieldFn,
    gradient: FieldFn,
    region: Box,
    world: World | None,
    critical_points: Sequence[CriticalPoint],
    path: str | Path | None = None,
    *,
    ax: Any = None,
    clip: float | None = None,
    title: str = "",
) -> Any:
    """A surface (left) and contours with arrows and critical points (right).

    The critical points are the caller's (``ml.critical_points``); nothing is
    searched here. ``path`` saves the picture; ``ax`` (a 3-D Axes and a 2-D
    one) draws it there. Returns the matplotlib Figure.
    """
    fig, (ax3, ax) = panels(ax, [(1, 2, 1, {"projection": "3d"}), (1, 2, 2, {})], (15, 6.5))
    draw_field_surface(value, region, ax3, clip=clip, critical_points=critical_points)
    ax3.set_title(f"{title}: surface (clipped)")
    draw_field_contours(
        value, gradient, region, world, ax, critical_points=critical_points, clip=clip
    )
    ax.set_title("contours, arrows -grad/|grad|, critical points")
    return finish(fig, path)


def plot_fields_side_by_side(
    fields: Sequence[FieldPanel],
    region: Box,
    world: World | None,
    path: str | Path | None = None,
    *,
    ax: Any = None,
) -> Any:
    """Several fields' contour pictures side by side (e.g. one per kappa).

    ``path`` saves the picture; ``ax`` (one Axes per field) draws it there.
    Returns the matplotlib Figure.
    """
    specs: list[tuple[int, int, int, dict[str, Any]]] = [
        (1, len(fields), k + 1, {}) for k in range(len(fields))
    ]
    fig, axes = panels(ax, specs, (7 * len(fields), 6.5))
    for ax, panel in zip(axes, fields, strict=True):
        draw_field_contours(
            panel.value,
            panel.gradient,
            region,
            world,
            ax,
            critical_points=panel.critical_points,
            descent=panel.descent,
            clip=panel.clip,
        )
        ax.set_title(panel.title)
    return finish(fig, path)
