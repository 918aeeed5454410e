"""Pictures of the RR arm's C-space: workspace, flat C-space, components, torus, motion.

Each C-obstacle is drawn in the colour of the workspace obstacle that makes it
(:func:`motionlab.plotting.world.obstacle_color`), as in problem 1 (a).
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

import numpy as np

from motionlab.cspace.arm import forward_kinematics, require_arm
from motionlab.cspace.raster import CSpaceMap
from motionlab.cspace.torus import TWO_PI, wrap_angle
from motionlab.geometry.polyline import cumulative_lengths
from motionlab.planners.result import PlanResult
from motionlab.plotting.world import draw_world, finish, new_axes, obstacle_color, panels
from motionlab.worlds import World

__all__ = [
    "animate_arm",
    "draw_arm",
    "draw_components",
    "draw_cspace",
    "plot_cspace",
    "plot_torus",
]

_BOUNDARY_COLOR = "#444444"
_COMPONENT_COLORS = ("#B3D9FF", "#FFD9A8", "#B8E6C9", "#F2C4DE", "#D9D2E9", "#FFF2A8")


def _wall_color(index: int) -> str:
    return _BOUNDARY_COLOR if index == -1 else obstacle_color(index)


def draw_arm(
    world: World, q: Any, ax: Any, *, color: Any = "#222222", alpha: float = 1.0, label: str = ""
) -> Any:
    """Draw the arm at configuration ``q`` ``(2,)`` on workspace axes ``ax``."""
    arm = require_arm(world)
    pts = forward_kinematics(arm, np.asarray(q, dtype=float))
    width = 3.0 if arm.width == 0 else max(3.0, 2 * arm.width * 72 / max(world.scale, 1e-9))
    ax.plot(
        pts[:, 0],
        pts[:, 1],
        "-",
        color=color,
        alpha=alpha,
        linewidth=width,
        solid_capstyle="round",
        zorder=6,
        label=label or None,
    )
    ax.plot(pts[:2, 0], pts[:2, 1], "o", color=color, alpha=alpha, markersize=5, zorder=7)
    return ax


def _extent() -> list[float]:
    return [0.0, TWO_PI, 0.0, TWO_PI]


def _rgba_layers(cmap: CSpaceMap, free: str = "#FFFFFF") -> np.ndarray:
    """``(N, N, 4)`` colours indexed ``[i2, i1]`` (ready for ``imshow(origin='lower')``)."""
    from matplotlib.colors import to_rgba

    n = cmap.resolution
    image = np.empty((n, n, 4))
    image[:] = to_rgba(free)
    for wall, mask in zip(cmap.walls, cmap.masks, strict=True):
        image[mask.T] = to_rgba(_wall_color(wall), 0.85)
    return image


def _angle_axes(ax: Any) -> None:
    ticks = np.arange(5) * np.pi / 2
    names = ["0", "π/2", "π", "3π/2", "2π"]
    ax.set_xticks(ticks, names)
    ax.set_yticks(ticks, names)
    ax.set_xlabel("q1 (link 1, absolute)")
    ax.set_ylabel("q2 (link 2, relative to link 1)")
    ax.set_xlim(0, TWO_PI)
    ax.set_ylim(0, TWO_PI)
    ax.set_aspect("equal")


def _dense_path(result: PlanResult, per_segment: int = 60) -> np.ndarray:
    """The path's straight motions sampled densely, ``(M, 2)`` unwrapped."""
    q = np.asarray(result.path)
    t = np.linspace(0.0, 1.0, per_segment)[:, None]
    return np.concatenate([a + t * (b - a) for a, b in itertools.pairwise(q)])


def _draw_path_flat(ax: Any, result: PlanResult) -> None:
    # Wrap into the square and break the line where it leaves one edge and
    # re-enters at the opposite one.
    q = wrap_angle(_dense_path(result))
    jumps = np.flatnonzero(np.abs(np.diff(q, axis=0)).max(axis=1) > np.pi) + 1
    for piece in np.split(q, jumps):
        ax.plot(*piece.T, color="black", linewidth=1.8, zorder=5)
    ax.plot(*q[0], "o", color="#009E73", markersize=8, zorder=6, label="start")
    ax.plot(*q[-1], "s", color="#D55E00", markersize=8, zorder=6, label="goal")


def draw_cspace(cmap: CSpaceMap, ax: Any, *, path: PlanResult | None = None) -> Any:
    """The flat C-space with each C-obstacle in its obstacle's colour."""
    from matplotlib.patches import Patch

    ax.imshow(_rgba_layers(cmap), origin="lower", extent=_extent(), interpolation="nearest")
    handles = [
        Patch(color=_wall_color(w), label="boundary" if w == -1 else f"obstacle {w}")
        for w in cmap.walls
    ]
    if path is not None and path:
        _draw_path_flat(ax, path)
    ax.legend(handles=handles, loc="upper right", fontsize=8, framealpha=0.9)
    _angle_axes(ax)
    ax.set_title(f"C-obstacles ({cmap.resolution}×{cmap.resolution})")
    return ax


def draw_components(cmap: CSpaceMap, ax: Any) -> Any:
    """Free-space components on the torus, coloured, with their representatives."""
    from matplotlib.colors import to_rgba

    n = cmap.resolution
    image = np.ones((n, n, 4))
    image[cmap.occupied.T] = to_rgba("#555555", 1.0)
    for c in cmap.components:
        image[(cmap.labels == c.id).T] = to_rgba(_COMPONENT_COLORS[(c.id - 1) % 6], 1.0)
    ax.imshow(image, origin="lower", extent=_extent(), interpolation="nearest")
    for c in cmap.components:
        q1, q2 = c.representative
        ax.plot(q1, q2, "*", color="black", markersize=13, zorder=5)
        ax.annotate(
            f"C{c.id}",
            (q1, q2),
            xytext=(6, 6),
            textcoords="offset points",
            fontsize=11,
            fontweight="bold",
        )
    _angle_axes(ax)
    ax.set_title(f"{len(cmap.components)} free components on the torus (★ representatives)")
    return ax


def plot_cspace(
    world: World,
    cmap: CSpaceMap,
    file: str | Path | None = None,
    *,
    ax: Any = None,
    result: PlanResult | None = None,
) -> Any:
    """Workspace with the arm at each representative, C-obstacles, components.

    Parameters
    ----------
    world : World
        With an arm.
    cmap : CSpaceMap
    file : str or Path, optional
        Save the picture there.
    ax : sequence of 3 matplotlib Axes, optional
        Draw the three panels there instead of on a new figure.
    result : PlanResult, optional
        A torus path to draw in the C-space panel.

    Returns
    -------
    matplotlib.figure.Figure
    """
    arm = require_arm(world)
    fig, axes = panels(ax, [(1, 3, k, {}) for k in (1, 2, 3)], (19.0, 6.4))
    draw_world(world, axes[0])
    for c in cmap.components:
        color = _darken(_COMPONENT_COLORS[(c.id - 1) % 6])
        draw_arm(world, c.representative, axes[0], color=color, label=f"C{c.id} representative")
    if result is not None and result:
        draw_arm(world, result.path[0], axes[0], color="#009E73", alpha=0.6, label="start")
        draw_arm(world, result.path[-1], axes[0], color="#D55E00", alpha=0.6, label="goal")
    axes[0].plot(*arm.base, "ks", markersize=8, zorder=8)
    axes[0].legend(loc="lower left", fontsize=8)
    axes[0].set_title(world.name or "workspace")
    draw_cspace(cmap, axes[1], path=result)
    draw_components(cmap, axes[2])
    return finish(fig, file)


def _darken(color: str) -> tuple[float, float, float]:
    from matplotlib.colors import to_rgb

    r, g, b = to_rgb(color)
    return (0.55 * r, 0.55 * g, 0.55 * b)


def _component_layers(cmap: CSpaceMap) -> np.ndarray:
    """``(N, N, 4)`` colours indexed ``[i2, i1]``: components coloured, C-obstacles grey."""
    from matplotlib.colors import to_rgba

    palette = np.array([to_rgba("#555555")] + [to_rgba(c) for c in _COMPONENT_COLORS])
    ids = np.where(cmap.labels > 0, (cmap.labels - 1) % len(_COMPONENT_COLORS) + 1, 0)
    return np.asarray(palette[ids.T])


_ELEVATION, _AZIMUTH = 38.0, -60.0


def _view_direction(elev: float, azim: float) -> np.ndarray:
    e, a = np.radians(elev), np.radians(azim)
    return np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])


def _visible(points: np.ndarray, toward: np.ndarray, big: float, small: float) -> np.ndarray:
    """Whether each point ``(M, 3)`` sees the (orthographic) viewer past the solid torus.

    Sampled along the ray to the viewer against the implicit torus
    ``(sqrt(x^2 + y^2) - R)^2 + z^2 < r^2``; only decides solid or dashed.
    """
    t = np.linspace(0.05, 2 * (big + small), 400)
    ray = points[:, None, :] + t[None, :, None] * toward
    ring = np.hypot(ray[..., 0], ray[..., 1]) - big
    return np.asarray(~(ring**2 + ray[..., 2] ** 2 < small**2).any(axis=1))


def plot_torus(
    cmap: CSpaceMap,
    file: str | Path | None = None,
    *,
    ax: Any = None,
    result: PlanResult | None = None,
    components: bool = False,
    azim: float = _AZIMUTH,
) -> Any:
    """The C-space on a torus in 3-D (q1 round the big circle, q2 round the tube).

    Parameters
    ----------
    cmap : CSpaceMap
    file : str or Path, optional
        Save the picture there (PNG or SVG).
    ax : matplotlib 3-D Axes, optional
        Draw there (``projection="3d"``) instead of on a new figure.
    result : PlanResult, optional
        A torus path, drawn just off the surface: solid where it faces the
        viewer, dashed where the torus hides it.
    components : bool
        Colour the free components (and mark their representatives) instead
        of the C-obstacles.
    azim : float
        The camera's azimuth round the ring, in degrees.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    big, small = 2.0, 0.9
    # At most 128 faces round each circle (the cap is kept for any N, so
    # N = 256 draws 128 x 128 faces, not 256 x 256); a cell of the torus
    # square stands for each face, every ``step``-th one.
    step = -(-cmap.resolution // 128)
    layers = _component_layers(cmap) if components else _rgba_layers(cmap, free="#D8E2EE")
    colors = layers[::step, ::step].transpose(1, 0, 2).copy()  # [i1, i2]
    k1, k2 = colors.shape[:2]
    u = np.linspace(0, TWO_PI, k1 + 1)
    v = np.linspace(0, TWO_PI, k2 + 1)
    # Lambert shading at the face centres, so the torus reads as a solid.
    uc, vc = np.meshgrid((u[:-1] + u[1:]) / 2, (v[:-1] + v[1:]) / 2, indexing="ij")
    normal = np.stack([np.cos(vc) * np.cos(uc), np.cos(vc) * np.sin(uc), np.sin(vc)], axis=-1)
    light = np.array([-0.4, -0.6, 0.7]) / np.linalg.norm([-0.4, -0.6, 0.7])
    shade = 0.55 + 0.45 * np.clip(normal @ light, 0.0, 1.0)
    colors[..., :3] *= shade[..., None]
    uu, vv = np.meshgrid(u, v, indexing="ij")
    x = (big + small * np.cos(vv)) * np.cos(uu)
    y = (big + small * np.cos(vv)) * np.sin(uu)
    z = small * np.sin(vv)
    # Depth between the surface and the path is decided here, not by
    # matplotlib's per-artist ordering, which put the path behind the surface.
    fig, (ax,) = panels(ax, [(1, 1, 1, {"projection": "3d", "computed_zorder": False})], (9, 7))
    ax.computed_zorder = False
    ax.set_proj_type("ortho")
    # The faces as one collection with an (F, 4) colour array: what
    # plot_surface(facecolors=...) draws, without converting each face's
    # colour on its own (a quarter of a million calls at 160 x 160 faces).
    corners = np.stack([x, y, z], axis=-1)
    quads = np.stack(
        [corners[:-1, :-1], corners[1:, :-1], corners[1:, 1:], corners[:-1, 1:]], axis=2
    ).reshape(-1, 4, 3)
    surface = Poly3DCollection(
        quads,
        facecolors=colors.reshape(-1, 4),
        edgecolors="none",
        linewidths=0,
        antialiased=False,
        zorder=1,
    )
    ax.add_collection3d(surface)
    ax.auto_scale_xyz(x, y, z)

    def on_torus(q: np.ndarray, lift: float) -> np.ndarray:
        r = big + small * lift * np.cos(q[:, 1])
        return np.stack(
            [r * np.cos(q[:, 0]), r * np.sin(q[:, 0]), small * lift * np.sin(q[:, 1])], 1
        )

    toward = _view_direction(_ELEVATION, azim)
    if result is not None and result:
        pts = on_torus(_dense_path(result, 200), 1.03)
        seen = _visible(pts, toward, big, small)
        for visible, style in ((True, "-"), (False, ":")):
            shown = np.where((seen == visible)[:, None], pts, np.nan)
            ax.plot(*shown.T, style, color="black", linewidth=2.4 if visible else 1.2, zorder=3)
        for q, marker, colour in (
            (result.path[0], "o", "#009E73"),
            (result.path[-1], "s", "#D55E00"),
        ):
            p = on_torus(np.asarray(q, dtype=float)[None], 1.03)
            ax.scatter(*p.T, marker=marker, color=colour, s=60, zorder=4, depthshade=False)
    if components:
        reps = np.array([c.representative for c in cmap.components]).reshape(-1, 2)
        p = on_torus(reps, 1.03)
        seen = _visible(p, toward, big, small)
        ax.scatter(*p[seen].T, marker="*", color="black", s=120, zorder=4, depthshade=False)
        for c, point, visible in zip(cmap.components, p, seen, strict=True):
            if visible:
                ax.text(*point, f"  C{c.id}", fontsize=11, fontweight="bold", zorder=5)
    ax.set_box_aspect((1, 1, 0.45))
    ax.set_axis_off()
    ax.view_init(elev=_ELEVATION, azim=azim)
    what = f"{len(cmap.components)} free components" if components else "C-obstacles"
    ax.set_title(f"{what} on the torus: q1 round the ring, q2 round the tube")
    return finish(fig, file)


def animate_arm(world: World, result: PlanResult, path: str | Path, *, frames: int = 90) -> None:
    """A GIF of the arm moving along ``result``'s configurations (constant torus speed)."""
    from motionlab.plotting.animation import save_animation

    q = np.asarray(result.path)
    s = cumulative_lengths(q)
    t = np.linspace(0.0, s[-1], frames)
    samples = np.stack([np.interp(t, s, q[:, 0]), np.interp(t, s, q[:, 1])], axis=1)
    arm = require_arm(world)
    pts = forward_kinematics(arm, samples)
    fig, ax = new_axes()
    draw_world(world, ax)
    ax.plot(pts[:, 2, 0], pts[:, 2, 1], ":", color="#888888", linewidth=1, zorder=3)
    (line,) = ax.plot([], [], "-o", color="#222222", linewidth=3, markersize=5, zorder=6)
    title = ax.set_title("")

    def update(k: int) -> Any:
        line.set_data(pts[k, :, 0], pts[k, :, 1])
        title.set_text(f"q = ({wrap_angle(samples[k, 0]):.2f}, {wrap_angle(samples[k, 1]):.2f})")
        return line

    save_animation(fig, update, frames, path, fps=15, artists=(line, title))
