"""Star-world navigation pictures: what each layer draws, checked against the construction."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import shapely
from matplotlib.contour import ContourSet
from matplotlib.patches import Circle as CirclePatch
from matplotlib.patches import Polygon as PolygonPatch
from PIL import Image

from motionlab.errors import ParameterError
from motionlab.fields.star.beta import kernel_center
from motionlab.fields.star.star_navigation import (
    StarNavigationFunction,
    star_morse_count,
    star_navigation_function,
)
from motionlab.planners.result import PlanResult
from motionlab.planners.star_navigation import star_navigation_descent
from motionlab.plotting.star import (
    DESCENT_GID,
    LEVEL_GID,
    _grid,
    _model_box,
    _purged_box,
    animate_star_navigation,
    phi_of_psi,
    plot_star_layers,
    plot_star_navigation,
    plot_star_overview,
    purge_points,
    star_levels,
    tree_pieces,
)
from motionlab.plotting.world import SAVE_DPI
from motionlab.worlds import World, load_world

from ..conftest import ROOT

# Problem 2 at its shipped lambda and kappa; a coarse certificate grid keeps the
# build short (the pictures need the function, not the certificate's grid).
RESOLUTION = 40


@pytest.fixture(scope="module")
def problem2() -> tuple[World, StarNavigationFunction, PlanResult]:
    world = load_world(ROOT / "examples" / "problem2_polygons.yaml")
    nav = star_navigation_function(world, lam=128, kappa=8, resolution=RESOLUTION)
    # A short descent: the pictures draw whatever path the planner sampled.
    result = star_navigation_descent(world, nav=nav, max_steps=40)
    return world, nav, result


def _by_gid(ax: Any, gid: str) -> list[Any]:
    return [a for a in ax.get_children() if a.get_gid() == gid]


def _levels(ax: Any) -> ContourSet:
    (cs,) = [c for c in _by_gid(ax, LEVEL_GID) if isinstance(c, ContourSet)]
    return cs


def _vertices(cs: ContourSet) -> list[np.ndarray]:
    """The line vertices of each level, one (K, 2) array per level."""
    out = []
    for path in cs.get_paths():
        out.append(np.asarray(path.vertices, dtype=float).reshape(-1, 2))
    return out


def _edge_nodes(v: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The two grid nodes of the grid edge each vertex ``v (K, 2)`` lies on."""
    tol = 1e-9 * (xs[-1] - xs[0])
    on_row = np.min(np.abs(v[:, 1, None] - ys[None, :]), axis=1) <= tol
    on_col = np.min(np.abs(v[:, 0, None] - xs[None, :]), axis=1) <= tol
    assert np.all(on_row | on_col)
    j = np.argmin(np.abs(v[:, 1, None] - ys[None, :]), axis=1)
    i = np.argmin(np.abs(v[:, 0, None] - xs[None, :]), axis=1)
    hi = np.clip(np.searchsorted(xs, v[:, 0]), 1, len(xs) - 1)
    hj = np.clip(np.searchsorted(ys, v[:, 1]), 1, len(ys) - 1)
    a = np.where(
        on_row[:, None],
        np.stack([xs[hi - 1], ys[j]], axis=-1),
        np.stack([xs[i], ys[hj - 1]], axis=-1),
    )
    b = np.where(
        on_row[:, None], np.stack([xs[hi], ys[j]], axis=-1), np.stack([xs[i], ys[hj]], axis=-1)
    )
    return a, b


def _descent(ax: Any) -> np.ndarray:
    (line,) = _by_gid(ax, DESCENT_GID)
    return np.asarray(line.get_xydata(), dtype=float)


def test_purges_then_star_map_is_the_composed_map(problem2: Any) -> None:
    """purge_points rebuilds the purges from public attributes: h_star o purges == h."""
    world, nav, _ = problem2
    rng = np.random.default_rng(3)
    x0, y0, x1, y1 = world.bounds()
    pts = rng.uniform([x0, y0], [x1, y1], size=(400, 2))
    pts = pts[world.clearance(pts) > 1e-3]
    purged = purge_points(nav, pts)
    np.testing.assert_allclose(nav.star_map.star(purged), nav.star_map(pts), rtol=0, atol=1e-12)
    np.testing.assert_allclose(
        nav.model.psi(nav.star_map.star(purged)), nav.psi(pts), rtol=1e-12, atol=1e-9
    )
    # Every purged point is free in the purged star world (every wall's beta > 0).
    for wall in nav.star_map.walls:
        assert np.all(wall.value(purged) > 0)
    # On every other wall (the box, obstacles 0, 1 and 3) the purge is the identity.
    for wall in (nav.star_map.walls[k] for k in (0, 1, 2, 4)):
        b = wall.sample_boundary(64)
        np.testing.assert_allclose(purge_points(nav, b), b, rtol=0, atol=1e-12)


def test_the_tree_of_stars_of_the_u(problem2: Any) -> None:
    world, nav, _ = problem2
    pieces = tree_pieces(nav)
    assert {p.obstacle for p in pieces} == {2}  # only the U is not a star
    roots = [p for p in pieces if p.parent is None]
    leaves = [p for p in pieces if p.parent is not None]
    assert len(roots) == 1 and len(leaves) == len(nav.star_map.purges) >= 1
    root = shapely.Polygon(roots[0].vertices)
    for leaf in leaves:
        assert leaf.parent is not None
        np.testing.assert_array_equal(leaf.parent, roots[0].center)
        # the leaf's centre (its tip's centroid) lies in the parent: leaf and parent overlap
        assert root.contains(shapely.Point(leaf.center))
        kernel_center(leaf.vertices, "leaf")  # each piece is a star
    kernel_center(roots[0].vertices, "root")
    union = shapely.union_all([shapely.Polygon(p.vertices) for p in pieces])
    u = shapely.Polygon(world.obstacles[2].vertices)
    # the pieces cover the U; the leaf's tip reaches into the root only
    assert union.symmetric_difference(u).area < 1e-9 * u.area
    with pytest.raises(ParameterError):
        kernel_center(np.asarray(world.obstacles[2].vertices), "U")


def test_layers_draw_the_same_level_sets_in_each_layer(problem2: Any, tmp_path: Path) -> None:
    world, nav, result = problem2
    file = tmp_path / "layers.png"
    fig = plot_star_layers(nav, file, result=result, resolution=60)
    ax_world, ax_purged, ax_model = fig.axes[:3]
    sets = [_levels(ax) for ax in (ax_world, ax_purged, ax_model)]
    levels = np.asarray(sets[0].levels)
    assert len(levels) >= 5 and np.all(np.diff(levels) > 0)
    for cs in sets[1:]:
        np.testing.assert_array_equal(cs.levels, levels)
    # Each layer's lines are its own function's level sets: every vertex lies
    # on an edge of that layer's grid whose two nodes' values (evaluated here,
    # independently) bracket the level (marching squares' invariant).
    layers = (
        (nav.psi, world.bounds()),
        (lambda p: nav.model.psi(nav.star_map.star(p)), _purged_box(nav)),
        (nav.model.psi, _model_box(nav)),
    )
    for cs, (f, box) in zip(sets, layers, strict=True):
        grid = _grid(box, 60)
        xs, ys = grid[0, :, 0], grid[:, 0, 1]
        drawn = 0
        for level, v in zip(levels, _vertices(cs), strict=True):
            if not len(v):
                continue
            drawn += 1
            a, b = _edge_nodes(v, xs, ys)
            fa, fb = f(a), f(b)
            assert np.all(np.isfinite(fa) & np.isfinite(fb))  # both nodes free
            assert np.all((np.minimum(fa, fb) <= level) & (level <= np.maximum(fa, fb)))
        assert drawn >= len(levels) - 1
    # The levels are the psi quantiles of the free grid (no obstacle cell counts).
    assert np.all(phi_of_psi(levels, nav.kappa) > 0) and np.all(phi_of_psi(levels, 8) < 1)
    # One model disk per obstacle after purging, at the model's centres and radii.
    disks = [p for p in _by_gid(ax_model, "model disk") if isinstance(p, CirclePatch)]
    assert len(disks) == len(nav.star_map.walls) - 1 == len(world.obstacles) == 4
    for disk, c, r in zip(disks, nav.model.centers[1:], nav.model.radii[1:], strict=True):
        assert disk.center == pytest.approx(tuple(c)) and disk.radius == pytest.approx(r)
    # The purged world: four star obstacles; the U became its root piece.
    stars = [p for p in _by_gid(ax_purged, "star obstacle") if isinstance(p, PolygonPatch)]
    assert len(stars) == 4
    root = next(p for p in tree_pieces(nav) if p.parent is None)
    np.testing.assert_allclose(stars[2].get_xy()[:-1], root.vertices)
    # The world: the tree's pieces dashed and its edges.
    assert len(_by_gid(ax_world, "tree piece")) == len(tree_pieces(nav))
    assert len(_by_gid(ax_world, "tree edge")) == len(nav.star_map.purges)
    # The descent in each layer, mapped by that layer's map.
    np.testing.assert_array_equal(_descent(ax_world), result.path)
    np.testing.assert_allclose(_descent(ax_purged), purge_points(nav, result.path))
    np.testing.assert_allclose(_descent(ax_model), nav.star_map(result.path))
    with Image.open(file) as im:
        width, height = im.size
    assert 0.8 * 19.5 * SAVE_DPI < width <= 19.5 * SAVE_DPI
    assert height < width / 2.2  # one row of three panels


def test_levels_from_quantiles_and_bad_count() -> None:
    psi = np.array([[np.nan, 1.0, 2.0], [3.0, np.inf, 4.0]])
    levels = star_levels(psi, 3)
    np.testing.assert_allclose(levels, np.quantile([1.0, 2.0, 3.0, 4.0], [0.05, 0.5, 0.95]))
    with pytest.raises(ParameterError, match="count: expected a whole number >= 1, got 0"):
        star_levels(psi, 0)
    with pytest.raises(ParameterError, match="psi: no finite value"):
        star_levels(np.full(3, np.nan))
    np.testing.assert_allclose(phi_of_psi([0.0], 2.0), [0.5**0.5])


def test_surface_and_contours_with_descent_and_critical_points(
    problem2: Any, tmp_path: Path
) -> None:
    world, nav, result = problem2
    found = star_morse_count(nav)
    assert (found.minima, found.saddles, found.maxima) == (1, 4, 0)
    file = tmp_path / "phi.png"
    fig = plot_star_navigation(
        nav, file, result=result, critical_points=found.points, resolution=50
    )
    ax3, ax2 = fig.axes[:2]
    assert ax3.name == "3d" and ax3.get_zlim() == (0.0, 1.0)
    # the surface, then one collection of marks per kind, one mark per point
    marked = sorted(
        (float(x), float(y))
        for mark in ax3.collections[1:]
        for x, y in zip(*mark._offsets3d[:2], strict=True)
    )
    np.testing.assert_allclose(marked, sorted(cp.point for cp in found.points))
    (descent,) = [line for line in ax2.get_lines() if line.get_label() == "descent"]
    np.testing.assert_array_equal(descent.get_xydata(), result.path)
    marks = {"o": [], "X": []}
    for line in ax2.get_lines():
        if line.get_linestyle() == "None" and line.get_marker() in marks:
            marks[line.get_marker()].append(line.get_xydata()[0])
    assert len(marks["X"]) == 4 and len(marks["o"]) == 1
    np.testing.assert_allclose(marks["o"][0], world.goal)
    saddles = [p.point for p in found.points if p.kind == "saddle"]
    np.testing.assert_allclose(sorted(map(tuple, marks["X"])), sorted(saddles))
    assert "1 minimum(s), 4 saddle(s), 0 maximum(s)" in ax2.get_title()
    with Image.open(file) as im:
        assert im.size[0] > im.size[1] > 300


def test_overview_holds_both_pictures(problem2: Any) -> None:
    _, nav, result = problem2
    fig = plot_star_overview(nav, result=result, resolution=40)
    assert len(fig.axes) == 6  # three layers, the surface, the contours and its colour bar
    assert [ax.name for ax in fig.axes[:5]] == ["rectilinear"] * 3 + ["3d", "rectilinear"]
    assert "levels of psi" in fig._suptitle.get_text()


def test_descent_gif(problem2: Any, tmp_path: Path) -> None:
    _, nav, result = problem2
    gif = tmp_path / "descent.gif"
    animate_star_navigation(nav, result, gif, frames=6, resolution=40)
    with Image.open(gif) as im:
        assert im.n_frames == 6
        assert im.size[0] > im.size[1] > 200
        first = np.asarray(im.convert("RGB"), dtype=float)
        im.seek(im.n_frames - 1)
        last = np.asarray(im.convert("RGB"), dtype=float)
    assert np.abs(first - last).sum() > 0  # the robot moved


def test_purged_grid_reuses_the_walls_betas_for_the_same_psi(problem2: Any) -> None:
    """The purged layer's grid: the free cells' betas, computed once for the free
    mask, give psi_model o h_star there bit for bit (the star map's own evaluation)."""
    from motionlab.fields.star.beta import wall_jets
    from motionlab.plotting.star import _purged_grid

    _, nav, _ = problem2
    g = _purged_grid(nav, 30)
    free = np.ones(g.points.shape[:-1], dtype=bool)
    with np.errstate(all="ignore"):
        for beta in wall_jets(nav.star_map.walls, g.points, second=False):
            free &= beta.v > 0
        psi = nav.model.psi(nav.star_map.star(g.points[free]))
    np.testing.assert_array_equal(g.free, free)
    np.testing.assert_array_equal(g.psi[free], np.where(np.isfinite(psi), psi, np.nan))
    assert np.isnan(g.psi[~free]).all() and np.isfinite(g.psi[free]).mean() > 0.9
