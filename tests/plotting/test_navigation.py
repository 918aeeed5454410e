"""Navigation pictures: each is written, has the expected size and is not blank."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from motionlab.planners.navigation import navigation_descent
from motionlab.plotting.navigation import (
    animate_navigation,
    plot_navigation_kappas,
    plot_navigation_plan,
)
from motionlab.worlds import load_world


def _not_blank(path) -> tuple[int, int]:
    with Image.open(path) as im:
        pixels = np.asarray(im.convert("RGB"), dtype=float)
        assert pixels.std() > 20  # many colours: contours, obstacles, path
        return im.size


def test_pictures(examples_dir, tmp_path) -> None:
    world = load_world(examples_dir / "problem4_2_2.yaml")
    results = [navigation_descent(world, kappa=k) for k in (1, 2)]
    side = tmp_path / "kappas.png"
    plot_navigation_kappas(world, (1, 2), side, results=results, critical=None)
    width, height = _not_blank(side)
    assert width > height  # two columns of two rows
    plan = tmp_path / "plan.png"
    plot_navigation_plan(world, results[1], plan)
    _not_blank(plan)
    gif = tmp_path / "descent.gif"
    animate_navigation(world, results[1], gif, frames=12)
    with Image.open(gif) as im:
        assert im.n_frames >= 10
        first = np.asarray(im.convert("RGB"), dtype=float)
        im.seek(im.n_frames - 1)
        last = np.asarray(im.convert("RGB"), dtype=float)
    assert np.abs(first - last).sum() > 0  # the robot moved


def test_kappa_columns_draw_phi_on_the_disk_and_its_level_sets(examples_dir) -> None:
    from matplotlib.contour import ContourSet
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from motionlab.fields.navigation import navigation_function
    from motionlab.plotting.navigation import surface_value

    world = load_world(examples_dir / "problem4_2_2.yaml")
    kappas = (1.0, 2.0)
    fig = plot_navigation_kappas(world, kappas)
    (cx, cy), radius = world.boundary.center, world.boundary.radius
    for col, kappa in enumerate(kappas):
        phi = surface_value(navigation_function(world, kappa))
        (surface,) = [c for c in fig.axes[col].collections if isinstance(c, Poly3DCollection)]
        faces = surface._faces  # (faces, 4 corners, xyz) of the polar mesh
        assert faces.shape == (39 * 80, 4, 3)
        r = np.hypot(faces[..., 0] - cx, faces[..., 1] - cy)
        assert r.max() == pytest.approx(radius) and np.all(r <= radius * (1 + 1e-12))
        # Rings crowd towards the rim: the outer ring is the thinnest.
        rings = np.unique(np.round(r, 9))
        assert np.diff(rings)[-1] < np.diff(rings)[0] / 10
        # The heights are phi at the corners (obstacles at 1), clipped at 1.
        with np.errstate(all="ignore"):
            expected = np.minimum(phi(faces[..., :2]), 1.0)
        np.testing.assert_allclose(faces[..., 2], expected, rtol=1e-12, atol=1e-15)
        contours = [c for c in fig.axes[len(kappas) + col].collections if isinstance(c, ContourSet)]
        filled, lines = contours
        assert filled.filled and len(filled.levels) > 20
        assert not lines.filled and len(lines.levels) > 10
