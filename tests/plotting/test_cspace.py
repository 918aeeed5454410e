"""Pictures of the arm's C-space: colours follow the attribution, the arm follows its kinematics,
paths break where they wrap, the torus hides what is behind it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from PIL import Image, ImageSequence

import motionlab as ml
from motionlab.cspace.arm import forward_kinematics, require_arm
from motionlab.cspace.torus import TWO_PI
from motionlab.plotting.cspace import (
    _component_layers,
    _draw_path_flat,
    _rgba_layers,
    _visible,
    animate_arm,
    draw_arm,
    plot_cspace,
    plot_torus,
)
from motionlab.plotting.world import obstacle_color


@pytest.fixture(scope="module")
def problem1(examples_dir: Path) -> ml.World:
    return ml.load_world(examples_dir / "problem1_rr_arm.yaml")


@pytest.fixture(scope="module")
def cmap(problem1: ml.World) -> ml.CSpaceMap:
    return ml.cspace(problem1, resolution=64)


def test_each_c_obstacle_has_its_obstacle_colour(cmap) -> None:
    image = _rgba_layers(cmap)
    assert image.shape == (64, 64, 4)
    free = ~cmap.occupied.T
    np.testing.assert_array_equal(image[free], np.broadcast_to(to_rgba("#FFFFFF"), (free.sum(), 4)))
    # the last mask drawn wins where C-obstacles overlap
    owner = np.full((64, 64), -2)
    for wall, mask in zip(cmap.walls, cmap.masks, strict=True):
        owner[mask.T] = wall
    for wall in cmap.walls:
        expected = to_rgba("#444444" if wall == -1 else obstacle_color(wall), 0.85)
        np.testing.assert_array_equal(
            image[owner == wall], np.broadcast_to(expected, ((owner == wall).sum(), 4))
        )


def test_components_are_coloured_and_obstacles_grey(cmap) -> None:
    image = _component_layers(cmap)
    labels = cmap.labels.T
    np.testing.assert_array_equal(
        image[labels == 0], np.broadcast_to(to_rgba("#555555"), ((labels == 0).sum(), 4))
    )
    colours = {tuple(image[labels == c.id][0]) for c in cmap.components}
    assert len(colours) == len(cmap.components) == 3
    for c in cmap.components:
        assert len(np.unique(image[labels == c.id], axis=0)) == 1


def test_the_arm_is_drawn_where_its_kinematics_put_it(problem1) -> None:
    ax = Figure().add_subplot()
    q = np.array([0.7, -1.2])
    draw_arm(problem1, q, ax)
    links, joints = ax.lines
    expected = forward_kinematics(require_arm(problem1), q)
    np.testing.assert_allclose(np.column_stack(links.get_data()), expected)
    np.testing.assert_allclose(np.column_stack(joints.get_data()), expected[:2])


def test_a_flat_path_breaks_where_it_wraps(problem1) -> None:
    result = ml.plan("torus-path", problem1, resolution=64)
    assert result
    # the path goes from q1 = 1.2 through 0 (it wraps) to the goal at q1 = 5.8
    assert np.min(result.path[:, 0]) < 0
    ax = Figure().add_subplot()
    _draw_path_flat(ax, result)
    pieces = [np.column_stack(line.get_data()) for line in ax.lines[:-2]]
    for piece in pieces:
        assert np.all((piece >= 0) & (piece < TWO_PI))
        assert np.all(np.abs(np.diff(piece, axis=0)) < np.pi)
    assert len(pieces) >= 2
    assert sum(len(p) for p in pieces) == 60 * (len(result.path) - 1)


def test_the_torus_hides_what_is_behind_it() -> None:
    big, small = 2.0, 0.8
    up = np.array([0.0, 0.0, 1.0])
    top = np.array([[big, 0.0, small], [0.0, -big, small]])
    bottom = np.array([[big, 0.0, -small], [0.0, -big, -small]])
    outer_rim = np.array([[big + small, 0.0, 0.0]])
    assert _visible(top, up, big, small).all()
    assert not _visible(bottom, up, big, small).any()
    assert _visible(outer_rim, np.array([1.0, 0.0, 0.0]), big, small).all()
    assert not _visible(outer_rim, np.array([-1.0, 0.0, 0.0]), big, small).all()


def test_the_three_panels_show_the_arms_the_c_obstacles_and_the_components(
    cmap, problem1, tmp_path: Path
) -> None:
    out = tmp_path / "cspace.png"
    fig = plot_cspace(problem1, cmap, out)
    assert isinstance(fig, Figure) and out.stat().st_size > 0
    workspace, flat, components = fig.axes[:3]
    # one arm (links + joints) per component's representative, at its kinematics
    arms = [line for line in workspace.lines if line.get_linestyle() == "-"]
    assert len(arms) == len(cmap.components) == 3
    for line, c in zip(arms, cmap.components, strict=True):
        expected = forward_kinematics(require_arm(problem1), np.asarray(c.representative))
        np.testing.assert_allclose(np.column_stack(line.get_data()), expected)
    np.testing.assert_array_equal(flat.images[0].get_array(), _rgba_layers(cmap))
    assert components.images


@pytest.mark.parametrize("components", [False, True])
def test_the_torus_is_titled_by_what_it_shows(cmap, components: bool) -> None:
    fig = plot_torus(cmap, components=components)
    title = fig.axes[0].get_title()
    assert title.startswith("3 free components" if components else "C-obstacles")


@pytest.mark.parametrize(("resolution", "faces"), [(64, 64), (128, 128), (256, 128), (300, 100)])
def test_the_torus_draws_at_most_128_faces_round_each_circle(
    problem1, resolution: int, faces: int
) -> None:
    # Every step-th cell of the square is a face (step = ceil(N / 128)).
    small = ml.cspace(problem1, resolution=resolution)
    fig = plot_torus(small, components=True)
    surface = fig.axes[0].collections[0]
    assert surface.get_facecolor().shape == (faces * faces, 4)


def test_the_arm_animation_has_the_frames_asked_for(problem1, tmp_path: Path) -> None:
    result = ml.plan("torus-path", problem1, resolution=64)
    assert result
    out = tmp_path / "arm.gif"
    animate_arm(problem1, result, out, frames=12)
    with Image.open(out) as gif:
        assert sum(1 for _ in ImageSequence.Iterator(gif)) == 12
