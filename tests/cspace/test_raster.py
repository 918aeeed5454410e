"""The exact raster equals a per-cell shapely reference, cell for cell."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.cspace.components import representatives, torus_components
from motionlab.cspace.intervals import AngleIntervals
from motionlab.cspace.raster import (
    cell_centers,
    cspace_map,
    occupied_mask,
    rasterise_intervals,
    wall_masks,
)
from motionlab.cspace.torus import TWO_PI
from motionlab.errors import ParameterError
from motionlab.geometry.shapes import Circle
from motionlab.worlds import World
from motionlab.worlds.world import RRArm

from ..budget import examples
from .reference import arm_worlds, brute_collides, unambiguous


def _grid(n: int) -> np.ndarray:
    c = cell_centers(n)
    return np.stack(np.meshgrid(c, c, indexing="ij"), axis=-1).reshape(-1, 2)


@settings(max_examples=examples(25))
@given(arm_worlds())
def test_raster_equals_brute_force(world: World) -> None:
    n = 48
    cmap = cspace_map(world, n)
    q = _grid(n)
    ref = brute_collides(world, q).reshape(n, n, -1)
    ok = unambiguous(world, q).reshape(n, n)
    for j in range(len(world.walls)):
        np.testing.assert_array_equal(cmap.masks[j][ok], ref[..., j][ok])
    np.testing.assert_array_equal(cmap.occupied[ok], ref.any(axis=-1)[ok])
    # The exclusion is a thin boundary layer, never most of the raster.
    assert ok.mean() > 0.9


@settings(max_examples=examples(8))
@given(arm_worlds(boundary=True))
def test_raster_with_box_boundary_equals_brute_force(world: World) -> None:
    n = 40
    cmap = cspace_map(world, n)
    q = _grid(n)
    ref = brute_collides(world, q).any(axis=1).reshape(n, n)
    ok = unambiguous(world, q).reshape(n, n)
    np.testing.assert_array_equal(cmap.occupied[ok], ref[ok])
    assert cmap.walls[-1] == -1


def test_rasterise_wraps_and_fills() -> None:
    n = 8
    h = TWO_PI / n
    # [7.2h, 9.6h] covers centres 7.5h (cell 7) and 8.5h = 0.5h (cell 0), 9.5h (cell 1).
    iv = AngleIntervals(np.array([[7.2 * h, 0.0, 0.0]]), np.array([[2.4 * h, -1.0, TWO_PI]]))
    row = rasterise_intervals(iv, n)[0]
    assert row.all()
    iv = AngleIntervals(np.array([[7.2 * h]]), np.array([[2.4 * h]]))
    assert rasterise_intervals(iv, n)[0].tolist() == [1, 1, 0, 0, 0, 0, 0, 1]
    # A zero-length interval exactly on a centre covers that one cell.
    iv = AngleIntervals(np.array([[2.5 * h]]), np.array([[0.0]]))
    assert rasterise_intervals(iv, n)[0].tolist() == [0, 0, 1, 0, 0, 0, 0, 0]


def test_attribution_is_per_obstacle() -> None:
    world = World(
        obstacles=[Circle((1.5, 0.0), 0.2), Circle((-1.5, 0.0), 0.2)],
        arm=RRArm((0, 0), (1, 1)),
    )
    cmap = cspace_map(world, 64)
    a, b = cmap.mask(0), cmap.mask(1)
    assert a.any() and b.any() and not (a & b).any()
    np.testing.assert_array_equal(cmap.occupied, a | b)
    # Obstacle 1 is the mirror image of obstacle 0: its C-obstacle is obstacle
    # 0's shifted by pi in q1 (half the raster).
    np.testing.assert_array_equal(np.roll(a, 32, axis=0), b)


@pytest.mark.parametrize("bad", [0, 3, 9000, 2.5, True, "64"])
def test_bad_resolution(bad: object) -> None:
    world = World(arm=RRArm((0, 0), (1, 1)))
    with pytest.raises(ParameterError, match="resolution"):
        cspace_map(world, bad)  # type: ignore[arg-type]


@settings(max_examples=examples(60))
@given(
    st.integers(0, 2**32 - 1),
    st.integers(4, 97),
    st.integers(1, 6),
)
def test_rasterise_equals_per_cell_contains(seed: int, n: int, k: int) -> None:
    # Random rows of intervals (wrapping, overlapping, empty, full) against the
    # slow per-cell test AngleIntervals.contains at every cell centre, away
    # from the ends where rounding decides.
    rng = np.random.default_rng(seed)
    rows = 12
    start = rng.uniform(0, TWO_PI, (rows, k))
    length = np.where(rng.random((rows, k)) < 0.2, -1.0, rng.uniform(0, TWO_PI, (rows, k)))
    length[rng.random((rows, k)) < 0.05] = TWO_PI
    iv = AngleIntervals(start, length)
    c = cell_centers(n)
    ref = iv.contains(np.broadcast_to(c, (rows, n)).T).T
    h = TWO_PI / n
    ends = np.concatenate([start, start + np.maximum(length, 0)], axis=1)
    gap = np.abs(((c[None, :, None] - ends[:, None, :]) + np.pi) % TWO_PI - np.pi).min(axis=2)
    ok = gap > 1e-9 * h
    np.testing.assert_array_equal(rasterise_intervals(iv, n)[ok], ref[ok])


@settings(max_examples=examples(25))
@given(arm_worlds(), st.integers(8, 90))
def test_map_from_the_runs_equals_the_raster_path(world: World, n: int) -> None:
    # cspace_map labels and picks representatives from the runs of the exact
    # intervals; the same from the written raster alone must agree exactly.
    cmap = cspace_map(world, n)
    masks = wall_masks(world, n)
    np.testing.assert_array_equal(cmap.masks, masks)
    np.testing.assert_array_equal(cmap.occupied, masks.any(axis=0))
    np.testing.assert_array_equal(occupied_mask(world, n), masks.any(axis=0))
    labels, count = torus_components(~cmap.occupied)
    np.testing.assert_array_equal(cmap.labels, labels)
    cells, clearance = representatives(~cmap.occupied, labels, count)
    assert [c.cell for c in cmap.components] == [tuple(c) for c in cells.tolist()]
    assert [c.clearance for c in cmap.components] == (clearance * (TWO_PI / n)).tolist()
    assert [c.cells for c in cmap.components] == np.bincount(labels.ravel())[1:].tolist()


@settings(max_examples=examples(10))
@given(arm_worlds(boundary=True), st.floats(0.0, 0.1), st.floats(0.0, 0.2))
def test_occupied_mask_is_the_union_of_the_wall_masks(world: World, w1: float, w2: float) -> None:
    n = 40
    union = wall_masks(world, n, widths=(w1, w2)).any(axis=0)
    np.testing.assert_array_equal(occupied_mask(world, n, widths=(w1, w2)), union)


def test_a_world_without_walls_is_one_free_component() -> None:
    cmap = cspace_map(World(arm=RRArm((0, 0), (1, 1))), 16)
    assert cmap.masks.shape == (0, 16, 16) and not cmap.occupied.any()
    assert [(c.id, c.cells, c.cell, c.clearance) for c in cmap.components] == [
        (1, 256, (0, 0), np.inf)
    ]
