"""Torus paths stay in free space, wrap, and are no longer than the grid path."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from motionlab.cspace.intervals import collides_many
from motionlab.cspace.path import torus_path
from motionlab.cspace.torus import torus_distance
from motionlab.errors import ParameterError
from motionlab.geometry.shapes import Circle
from motionlab.planners.result import Status
from motionlab.worlds import World, load_world
from motionlab.worlds.world import RRArm

from .reference import brute_collides


def _dense(path: np.ndarray, step: float = 2e-3) -> np.ndarray:
    out = [path[:1]]
    for a, b in itertools.pairwise(path):
        k = max(2, int(np.ceil(np.abs(b - a).max() / step)))
        t = np.linspace(0, 1, k)[1:, None]
        out.append(a + t * (b - a))
    return np.concatenate(out)


def test_problem1_path_is_free(examples_dir) -> None:  # type: ignore[no-untyped-def]
    world = load_world(examples_dir / "problem1_rr_arm.yaml")
    result = torus_path(world, resolution=96)
    assert result.status is Status.REACHED
    path = result.path
    np.testing.assert_allclose(path[0], world.arm.start)
    assert torus_distance(path[-1], world.arm.goal) < 1e-12
    dense = _dense(path)
    assert not collides_many(world, dense).any()
    assert not brute_collides(world, dense).any()
    steps = np.diff(path, axis=0)
    assert result.length == pytest.approx(np.hypot(*steps.T).sum())
    assert result.length <= result.info["grid_length"] + 4 * 2 * np.pi / 96
    assert result.length >= torus_distance(world.arm.start, world.arm.goal)


def test_path_uses_the_wrap() -> None:
    # An obstacle above the base blocks q1 near pi/2 for every q2, so going
    # from q1 = 0.3 to q1 = 2 pi - 0.3 must cross q1 = 0: straight, length 0.6.
    world = World(obstacles=[Circle((0.0, 0.6), 0.2)], arm=RRArm((0, 0), (1, 1)))
    result = torus_path(world, (0.3, 0.0), (2 * np.pi - 0.3, 0.0), resolution=64)
    assert result.status is Status.REACHED
    assert result.length == pytest.approx(0.6, abs=1e-9)


def test_different_components_are_unreachable() -> None:
    world = World(
        obstacles=[Circle((0.3536, 0.3536), 0.1), Circle((-0.3536, 0.3536), 0.1)],
        arm=RRArm((0, 0), (1.0, 0.3)),
    )
    result = torus_path(world, (1.5, 0.0), (3.5, 0.0), resolution=64)
    assert result.status is Status.UNREACHABLE and not result
    assert "different components" in result.info["reason"]


def test_colliding_start_is_rejected() -> None:
    world = World(obstacles=[Circle((1.5, 0.0), 0.2)], arm=RRArm((0, 0), (1, 1)))
    with pytest.raises(ParameterError, match="start"):
        torus_path(world, (0.0, 0.0), (3.0, 0.0), resolution=32)
