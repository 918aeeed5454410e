"""Pictures of star-world navigation functions: the layers of the construction, and phi itself.

Rimon & Koditschek build the navigation function of a world of polygons in
layers: the world, whose non-star obstacles are trees of stars; the *purged*
star world, where each leaf has been pushed into its parent (leaves first)
until every obstacle is a star; and the *model sphere world* of disks onto
which the star-to-sphere map ``h_lambda`` sends the star world. The composed
function is ``phi = phi_model o h``, so a level set of ``phi`` in the world is
carried by the purges onto a level set in the purged world and by ``h`` onto
the model function's level set of the same value. :func:`plot_star_layers`
draws the three side by side with the *same* levels, each layer on its own
regular grid with its own function: ``phi`` in the world, ``phi_model o
h_star`` in the purged world (``phi = phi_model o h_star o purges``, so its
level sets are the world's carried by the purges, without inverting them),
and the sphere-world function ``phi_model`` in the model world. That the
three agree (a descent drawn in each, mapped by that layer's map, crosses
the same levels) is the picture of ``phi = phi_model o h``.

Levels are values of ``psi = log(gamma^kappa / beta)``, which has the level
sets of ``phi`` (``phi = (1 + exp(-psi))^(-1/kappa)``, :func:`phi_of_psi`) but
does not round to 1 where ``phi`` does (kappa = 8 puts most of problem 2's
free space within ``1e-6`` of 1).

Nothing here builds a function, runs a planner or searches critical points:
every picture takes the function (``ml.field('navigation', world)
.implementation``), the descent (``ml.plan``) and the critical points
(``ml.critical_points``) from the caller. Grids are evaluated in one
vectorised call; forbidden cells are masked by the world's exact predicate
(:meth:`motionlab.worlds.World.is_free`) and, in the model world, by the
disks' exact clearance.

References
----------
.. [1] E. Rimon and D. E. Koditschek, "The construction of analytic
   diffeomorphisms for exact robot navigation on star worlds", Trans. AMS
   327(1) (1991) 71-116, doi:10.1090/S0002-9947-1991-1000144-1.
.. [2] E. Rimon and D. E. Koditschek, "Exact robot navigation using artificial
   potential functions", IEEE Trans. Robotics and Automation 8(5) (1992)
   501-518, doi:10.1109/70.163777.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.errors import ParameterError
from motionlab.fields.critical import CriticalPoint
from motionlab.fields.star.beta import (
    CircleFunction,
    ObstacleFunction,
    PolygonFunction,
    wall_jets,
)
from motionlab.fields.star.jet import Jet
from motionlab.fields.star.star_navigation import StarNavigationFunction
from motionlab.planners.result import PlanResult
from motionlab.plotting.fields import _grid as field_grid
from motionlab.plotting.fields import draw_field_contours, draw_field_surface
from motionlab.plotting.navigation import level_value, surface_value
from motionlab.plotting.world import draw_world, finish, obstacle_color, panels

__all__ = [
    "LEVEL_GID",
    "TreePiece",
    "animate_star_navigation",
    "draw_star_layers",
    "draw_star_navigation",
    "phi_of_psi",
    "plot_star_layers",
    "plot_star_navigation",
    "plot_star_overview",
    "purge_points",
    "star_levels",
    "tree_pieces",
]

FloatArray = NDArray[np.float64]

# The gid of every ContourSet of level sets (the same levels in each layer).
LEVEL_GID = "level sets"
# The gid of each layer's descent line.
DESCENT_GID = "descent"
DESCENT_COLOR = "#D55E00"


@dataclass(frozen=True, slots=True)
class TreePiece:
    """One piece of an obstacle decomposed into a tree of stars.

    Attributes
    ----------
    obstacle : int
        The world's obstacle index.
    vertices : (K, 2) ndarray
        The piece (a leaf with its tip into its parent).
    center : (2,) ndarray
        Its star centre.
    parent : (2,) ndarray or None
        The parent piece's centre (None for the root).
    """

    obstacle: int
    vertices: FloatArray
    center: FloatArray
    parent: FloatArray | None


def tree_pieces(nav: StarNavigationFunction) -> tuple[TreePiece, ...]:
    """The pieces of every tree of stars, read from the function's purges.

    Each purge pushes one leaf into its parent; the parent is the piece present
    at that stage that holds the leaf's centre (the centroid of the leaf's tip,
    which lies inside the parent). Following parents up to a wall of the
    purged star world names the obstacle; the roots are those walls.

    Parameters
    ----------
    nav : StarNavigationFunction

    Returns
    -------
    tuple of TreePiece
        The leaves in purge order, then the roots.
    """
    stars = nav.star_map.walls
    owner = {id(w): i - 1 for i, w in enumerate(stars) if i > 0}
    parent_of: dict[int, ObstacleFunction] = {}
    for purge in nav.star_map.purges:
        c = purge.leaf.center[None, :]
        holders = [
            w
            for k, w in enumerate(purge.walls)
            if k != purge.index and not w.outer and float(w.value(c)[0]) < 0
        ]
        parent_of[id(purge.leaf)] = holders[0]

    def root(w: ObstacleFunction) -> ObstacleFunction:
        while id(w) not in owner:
            w = parent_of[id(w)]
        return w

    leaves = [p.leaf for p in nav.star_map.purges]
    roots = {id(root(w)): root(w) for w in leaves}
    out = []
    for leaf in leaves:
        parent = parent_of[id(leaf)]
        piece = TreePiece(owner[id(root(leaf))], leaf.vertices, leaf.center, parent.center)
        out.append(piece)
    for top in roots.values():
        assert isinstance(top, PolygonFunction)
        out.append(TreePiece(owner[id(top)], top.vertices, top.center, None))
    return tuple(out)


def purge_points(nav: StarNavigationFunction, points: ArrayLike) -> FloatArray:
    """The purges alone, ``f_K o ... o f_1``, at ``points (..., 2)``: world to purged star world.

    The identity when no obstacle is a tree of stars. Points outside the free
    space come out as the formula gives them (meaningless there).
    """
    p = np.asarray(points, dtype=float)
    with np.errstate(all="ignore"):
        for purge in nav.star_map.purges:
            hx, hy = purge.jets(p, second=False)
            p = np.stack([hx.v, hy.v], axis=-1)
    return p


def phi_of_psi(psi: ArrayLike, kappa: float) -> FloatArray:
    """``phi = (1 + exp(-psi))^(-1/kappa)``: the navigation function's value at a ``psi`` level."""
    return np.asarray(np.exp(-np.logaddexp(0.0, -np.asarray(psi, dtype=float)) / kappa))


def star_levels(psi: ArrayLike, count: int = 9) -> FloatArray:
    """``count`` levels of ``psi`` spread over its finite values (quantiles 5 % to 95 %).

    Parameters
    ----------
    psi : array_like
        ``psi`` on a grid of the free space (NaN and infinities are ignored).
    count : int
        At most this many levels (equal quantiles are merged).

    Returns
    -------
    (L,) ndarray
        Increasing levels.
    """
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise ParameterError(f"count: expected a whole number >= 1, got {count!r}")
    values = np.asarray(psi, dtype=float)
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        raise ParameterError("psi: no finite value to take levels from (no free grid cell)")
    return np.unique(np.quantile(finite, np.linspace(0.05, 0.95, count)))


def _grid(box: tuple[float, float, float, float], resolution: int) -> FloatArray:
    """A ``(ny, nx, 2)`` grid over ``box`` (the field pictures' grid)."""
    return field_grid(box, resolution)[2]


def _purged_box(nav: StarNavigationFunction) -> tuple[float, float, float, float]:
    x0, y0, x1, y1 = nav.world.bounds()
    pad = 0.03 * max(x1 - x0, y1 - y0)
    return (x0 - pad, y0 - pad, x1 + pad, y1 + pad)


def _model_box(nav: StarNavigationFunction) -> tuple[float, float, float, float]:
    (cx, cy), r = nav.model.centers[0], float(nav.model.radii[0])
    pad = 0.03 * r
    return (cx - r - pad, cy - r - pad, cx + r + pad, cy + r + pad)


def _wall_patch(wall: ObstacleFunction, **style: Any) -> Any:
    from matplotlib.patches import Circle as CirclePatch
    from matplotlib.patches import Polygon as PolygonPatch

    if isinstance(wall, CircleFunction):
        return CirclePatch(tuple(wall.center), wall.radius, **style)
    assert isinstance(wall, PolygonFunction)
    return PolygonPatch(wall.vertices, closed=True, **style)


def _draw_walls(ax: Any, walls: Sequence[ObstacleFunction], gid: str) -> None:
    """Wall 0 (the boundary) as an outline, the others filled in their obstacle's colour."""
    ax.add_patch(_wall_patch(walls[0], fill=False, edgecolor="black", linewidth=1.5))
    for i, wall in enumerate(walls[1:]):
        patch = _wall_patch(
            wall, facecolor=obstacle_color(i), edgecolor="black", alpha=0.8, linewidth=1, zorder=3
        )
        patch.set_gid(gid)
        ax.add_patch(patch)


def _draw_model(ax: Any, nav: StarNavigationFunction) -> None:
    from matplotlib.patches import Circle as CirclePatch

    m = nav.model
    ax.add_patch(
        CirclePatch(tuple(m.centers[0]), float(m.radii[0]), fill=False, ec="black", lw=1.5)
    )
    for i, (c, r) in enumerate(zip(m.centers[1:], m.radii[1:], strict=True)):
        disk = CirclePatch(
            tuple(c), float(r), facecolor=obstacle_color(i), edgecolor="black", alpha=0.8, zorder=3
        )
        disk.set_gid("model disk")
        ax.add_patch(disk)


def _draw_tree(ax: Any, pieces: Sequence[TreePiece]) -> None:
    """Each piece's outline (dashed), its centre (+) and its tree edge to the parent's centre."""
    from matplotlib.patches import Polygon as PolygonPatch

    for piece in pieces:
        outline = PolygonPatch(
            piece.vertices, closed=True, fill=False, ec="black", ls="--", lw=1.2, zorder=4
        )
        outline.set_gid("tree piece")
        ax.add_patch(outline)
        ax.plot(*piece.center, marker="+", color="black", markersize=10, mew=2, zorder=6)
        if piece.parent is not None:
            (edge,) = ax.plot(
                [piece.center[0], piece.parent[0]],
                [piece.center[1], piece.parent[1]],
                color="black",
                lw=1.6,
                marker="o",
                markersize=3,
                zorder=6,
            )
            edge.set_gid("tree edge")


def _level_sets(ax: Any, xs: Any, ys: Any, z: Any, levels: FloatArray) -> Any:
    """Filled bands and lines of ``z`` at ``levels`` over a (possibly curvilinear) grid."""
    masked = np.ma.masked_invalid(z)
    ax.contourf(xs, ys, masked, levels=levels, cmap="viridis", extend="both", alpha=0.9)
    # Lines leave out every quad with a forbidden corner (no corner triangles):
    # each vertex then lies on a grid edge between two free nodes.
    lines = ax.contour(
        xs, ys, masked, levels=levels, colors="white", linewidths=0.8, linestyles="solid",
        corner_mask=False,
    )  # fmt: skip
    lines.set_gid(LEVEL_GID)
    return lines


def _descent_line(ax: Any, points: FloatArray) -> None:
    (line,) = ax.plot(points[:, 0], points[:, 1], color=DESCENT_COLOR, lw=2.2, zorder=7)
    line.set_gid(DESCENT_GID)
    line.set_label("descent")


@dataclass(frozen=True, slots=True)
class _Grid:
    """``psi`` on a grid of a layer's box, NaN on forbidden cells (and on walls)."""

    points: FloatArray
    psi: FloatArray
    free: NDArray[np.bool_]

    def __post_init__(self) -> None:
        # kept by the caches of the grids below: read-only, so no caller changes them
        for a in (self.points, self.psi, self.free):
            a.flags.writeable = False


@functools.lru_cache(maxsize=4)
def _world_grid(nav: StarNavigationFunction, resolution: int) -> _Grid:
    """``psi`` on the world's grid; kept for the last few functions (a function is
    immutable and hashed by identity), so the layers and the GIF of one function
    evaluate it once."""
    grid = _grid(nav.world.bounds(), resolution)
    free = nav.free(grid)
    psi = np.full(free.shape, np.nan)
    with np.errstate(all="ignore"):
        psi[free] = nav.psi(grid[free])
    return _Grid(grid, np.where(np.isfinite(psi), psi, np.nan), free)


def _purged_grid(nav: StarNavigationFunction, resolution: int) -> _Grid:
    """The purged star world's own grid and function, ``psi_model o h_star``.

    ``phi = phi_model o h_star o (purges)``: the level sets of ``phi`` carried
    by the purges are those of ``phi_model o h_star`` on the purged world,
    evaluated here directly (no inverse of the purges is needed). Free cells:
    every wall's ``beta > 0`` (its sign is the exact point-in-polygon test).
    """
    grid = _grid(_purged_box(nav), resolution)
    free = np.ones(grid.shape[:-1], dtype=bool)
    star = nav.star_map.star
    with np.errstate(all="ignore"):
        betas = wall_jets(star.walls, grid, second=False)
        for beta in betas:
            free &= beta.v > 0
        # the free cells' betas, as the star map would compute them there again
        kept = [Jet(beta.v[free], beta.gx[free], beta.gy[free]) for beta in betas]
        hx, hy = star.jets(grid[free], second=False, betas=kept)
    psi = np.full(free.shape, np.nan)
    with np.errstate(all="ignore"):
        psi[free] = nav.model.psi(np.stack([hx.v, hy.v], axis=-1))
    return _Grid(grid, np.where(np.isfinite(psi), psi, np.nan), free)


@functools.lru_cache(maxsize=4)
def _model_grid(nav: StarNavigationFunction, resolution: int) -> _Grid:
    """``psi_model`` on the model world's grid, kept like :func:`_world_grid`'s."""
    grid = _grid(_model_box(nav), resolution)
    free = nav.model.clearance(grid) > 0
    psi = np.full(free.shape, np.nan)
    with np.errstate(all="ignore"):
        psi[free] = nav.model.psi(grid[free])
    return _Grid(grid, np.where(np.isfinite(psi), psi, np.nan), free)


def _frame(ax: Any, box: tuple[float, float, float, float]) -> None:
    """The purged and model layers' view of ``box``, equal aspect, without ticks: the
    purged world has the world panel's coordinates beside it, the model world's carry
    no meaning of their own, and each tick is a label, a line and a grid line to lay
    out (0.1-0.15 s of CPU in each of the layers picture and the GIF)."""
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_xlim(box[0], box[2])
    ax.set_ylim(box[1], box[3])
    ax.set_aspect("equal")


def _title(ax: Any, text: str) -> None:
    """A layer's title at the top of its axes (``y = 1``, matplotlib's place for it when
    no tick label or offset text is above the axes, as in every layer): given, it is
    not placed again at each draw, which measures every tick label's extent first."""
    ax.set_title(text, fontsize=10, y=1.0)


def _draw_world_layer(ax: Any, nav: StarNavigationFunction, g: _Grid, levels: FloatArray) -> None:
    _level_sets(ax, g.points[..., 0], g.points[..., 1], g.psi, levels)
    draw_world(nav.world, ax, alpha=0.8)
    pieces = tree_pieces(nav)
    _draw_tree(ax, pieces)
    trees = len({p.obstacle for p in pieces})
    _title(ax, f"the world: {trees} tree(s) of stars (pieces dashed, + centres)")


def _draw_model_layer(ax: Any, nav: StarNavigationFunction, g: _Grid, levels: FloatArray) -> None:
    _level_sets(ax, g.points[..., 0], g.points[..., 1], g.psi, levels)
    _draw_model(ax, nav)
    _frame(ax, _model_box(nav))
    _title(ax, f"model sphere world (lambda = {nav.lam:g}, kappa = {nav.kappa:g})")


def draw_star_layers(
    nav: StarNavigationFunction,
    axes: Sequence[Any],
    *,
    result: PlanResult | None = None,
    levels: ArrayLike | None = None,
    resolution: int = 140,
) -> FloatArray:
    """Draw the world with its trees of stars, the purged star world and the model world.

    Parameters
    ----------
    nav : StarNavigationFunction
    axes : sequence of three matplotlib Axes
    result : PlanResult, optional
        A descent; drawn in each layer, mapped through that layer's map.
    levels : array_like, optional
        Levels of ``psi`` (default :func:`star_levels` of the world grid).
    resolution : int
        Grid cells along each layer's longer side.

    Returns
    -------
    (L,) ndarray
        The levels of ``psi`` drawn (the same in every layer).
    """
    g = _world_grid(nav, resolution)
    drawn = star_levels(g.psi) if levels is None else np.asarray(levels, dtype=float)
    ax_world, ax_purged, ax_model = axes
    _draw_world_layer(ax_world, nav, g, drawn)
    purged = _purged_grid(nav, resolution)
    _level_sets(ax_purged, purged.points[..., 0], purged.points[..., 1], purged.psi, drawn)
    _draw_walls(ax_purged, nav.star_map.walls, "star obstacle")
    _frame(ax_purged, _purged_box(nav))
    _title(
        ax_purged,
        f"purged star world ({len(nav.star_map.purges)} leaf/leaves pushed into parents)",
    )
    _draw_model_layer(ax_model, nav, _model_grid(nav, resolution), drawn)
    if result is not None:
        path = np.asarray(result.path, dtype=float)
        _descent_line(ax_world, path)
        with np.errstate(all="ignore"):
            _descent_line(ax_purged, purge_points(nav, path))
            _descent_line(ax_model, nav.star_map(path))
    return drawn


def plot_star_layers(
    nav: StarNavigationFunction,
    path: str | Path | None = None,
    *,
    ax: Any = None,
    result: PlanResult | None = None,
    levels: ArrayLike | None = None,
    resolution: int = 140,
) -> Any:
    """The three layers side by side, the same level sets of ``phi`` in each (module notes).

    Parameters
    ----------
    nav : StarNavigationFunction
        ``ml.field('navigation', world).implementation`` on a polygon world.
    path : str or Path, optional
        Save the picture there.
    ax : sequence of three matplotlib Axes, optional
        Draw there instead of on a new figure.
    result : PlanResult, optional
        A descent to draw in each layer.
    levels : array_like, optional
        Levels of ``psi``; default nine spread over the free space.
    resolution : int
        Grid cells along each layer's longer side.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = panels(ax, [(1, 3, k + 1, {}) for k in range(3)], (19.5, 5.6))
    drawn = draw_star_layers(nav, axes, result=result, levels=levels, resolution=resolution)
    fig.suptitle(
        f"{nav.world.name or 'star world'}: phi = phi_model o h, the same level sets in "
        f"each layer ({_levels_text(drawn)})",
        fontsize=10,
    )
    return finish(fig, path)


def _levels_text(levels: FloatArray) -> str:
    """The levels as values of ``psi`` (``phi`` rounds to 1 at most of them)."""
    return "levels of psi = log(gamma^kappa / beta): " + ", ".join(f"{v:.3g}" for v in levels)


def _status(result: PlanResult | None) -> str:
    if result is None:
        return ""
    return f": {result.status.value}, length {result.length:.2f}, {result.steps} steps"


def draw_star_navigation(
    nav: StarNavigationFunction,
    ax_surface: Any,
    ax_contours: Any,
    *,
    result: PlanResult | None = None,
    critical_points: Sequence[CriticalPoint] = (),
    resolution: int = 120,
) -> None:
    """Draw ``phi``'s surface (3-D Axes) and its level sets with arrows, critical points by
    kind (circle: the goal's minimum, cross: saddles) and the descent (2-D Axes)."""
    world = nav.world
    box = world.bounds()
    draw_field_surface(
        surface_value(nav),
        box,
        ax_surface,
        clip=1.0,
        resolution=resolution,
        critical_points=critical_points,
    )
    ax_surface.set_zlim(0, 1)
    ax_surface.set_box_aspect((1.0, (box[3] - box[1]) / (box[2] - box[0]), 0.4))
    ax_surface.set_zlabel("phi")
    ax_surface.set_title(f"phi, kappa = {nav.kappa:g}, lambda = {nav.lam:g}")
    draw_field_contours(
        level_value(nav, world),
        nav.psi_gradient,
        box,
        world,
        ax_contours,
        critical_points=critical_points,
        descent=None if result is None else np.asarray(result.path),
        resolution=resolution,
        arrows=20,
    )
    kinds = [c.kind for c in critical_points]
    counts = ", ".join(f"{kinds.count(k)} {k}(s)" for k in ("minimum", "saddle", "maximum"))
    ax_contours.set_title(
        f"level sets of phi (colour: log(gamma^kappa/beta)){_status(result)}\n"
        f"critical points: {counts}",
        fontsize=10,
    )


def plot_star_navigation(
    nav: StarNavigationFunction,
    path: str | Path | None = None,
    *,
    ax: Any = None,
    result: PlanResult | None = None,
    critical_points: Sequence[CriticalPoint] = (),
    resolution: int = 120,
) -> Any:
    """``phi``'s surface (left) and contours with the descent and the critical points (right).

    Parameters
    ----------
    nav : StarNavigationFunction
    path : str or Path, optional
        Save the picture there.
    ax : sequence of a 3-D and a 2-D matplotlib Axes, optional
        Draw there instead of on a new figure.
    result : PlanResult, optional
        The descent to draw (``ml.plan('navigation', world)``).
    critical_points : sequence of CriticalPoint
        From ``ml.critical_points``; none by default.
    resolution : int
        Grid cells along the world's longer side.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax3, ax2) = panels(ax, [(1, 2, 1, {"projection": "3d"}), (1, 2, 2, {})], (16, 6.5))
    draw_star_navigation(
        nav, ax3, ax2, result=result, critical_points=critical_points, resolution=resolution
    )
    return finish(fig, path)


def plot_star_overview(
    nav: StarNavigationFunction,
    path: str | Path | None = None,
    *,
    ax: Any = None,
    result: PlanResult | None = None,
    critical_points: Sequence[CriticalPoint] = (),
    levels: ArrayLike | None = None,
    resolution: int = 120,
) -> Any:
    """The layers (top row) above ``phi``'s surface and contours (bottom row), one figure.

    What ``motionlab field WORLD --kind navigation --plot FILE`` draws on a
    polygon world. Parameters as :func:`plot_star_layers` and
    :func:`plot_star_navigation`; ``ax`` is five Axes (three 2-D, a 3-D, a 2-D).

    Returns
    -------
    matplotlib.figure.Figure
    """
    specs: list[tuple[int, int, int, dict[str, Any]]] = [(2, 3, k + 1, {}) for k in range(3)]
    specs += [(2, 2, 3, {"projection": "3d"}), (2, 2, 4, {})]
    fig, axes = panels(ax, specs, (19.5, 12.5))
    drawn = draw_star_layers(nav, axes[:3], result=result, levels=levels, resolution=resolution)
    draw_star_navigation(
        nav,
        axes[3],
        axes[4],
        result=result,
        critical_points=critical_points,
        resolution=resolution,
    )
    fig.suptitle(
        f"{nav.world.name or 'star world'}: navigation function, layers with the same "
        f"level sets ({_levels_text(drawn)})",
        fontsize=10,
    )
    return finish(fig, path)


def animate_star_navigation(
    nav: StarNavigationFunction,
    result: PlanResult,
    path: str | Path,
    *,
    frames: int = 24,
    fps: int = 8,
    resolution: int = 90,
) -> None:
    """A GIF of the descent in the world (left) and, mapped by ``h``, in the model world (right).

    Frames are spaced evenly in arc length along ``result.path``; the
    background (level sets, walls) is drawn once (:mod:`motionlab.plotting.animation`).
    """
    from motionlab.plotting.animation import frame_path_indices, frame_title, save_animation

    fig, (ax_world, ax_model) = panels(None, [(1, 2, 1, {}), (1, 2, 2, {})], (12, 5.2))
    g = _world_grid(nav, resolution)
    levels = star_levels(g.psi)
    _draw_world_layer(ax_world, nav, g, levels)
    _draw_model_layer(ax_model, nav, _model_grid(nav, resolution), levels)
    pts = np.asarray(result.path, dtype=float)
    with np.errstate(all="ignore"):
        images = nav.star_map(pts)
    idx = frame_path_indices(pts, frames)
    style = {"marker": "o", "color": "white", "markeredgecolor": "black", "markersize": 10}
    trails, robots = [], []
    for ax in (ax_world, ax_model):
        (trail,) = ax.plot([], [], color=DESCENT_COLOR, lw=2.2, zorder=8)
        (robot,) = ax.plot([], [], zorder=9, **style)
        trails.append(trail)
        robots.append(robot)
    fixed = f"descent of phi (kappa = {nav.kappa:g}, lambda = {nav.lam:g}, {result.status.value}): "
    step = frame_title(fig, 0.5, 0.98, fixed, va="top", fontsize="large")
    phis = nav.value(pts)

    def update(k: int) -> Any:
        i = int(idx[k])
        for trail, robot, p in zip(trails, robots, (pts, images), strict=True):
            trail.set_data(p[: i + 1, 0], p[: i + 1, 1])
            robot.set_data([p[i, 0]], [p[i, 1]])
        step.set_text(f"step {i}/{len(pts) - 1}, phi = {phis[i]:.6g}")
        return (*trails, *robots, step)

    save_animation(fig, update, frames, path, fps=fps, artists=(*trails, *robots, step))
