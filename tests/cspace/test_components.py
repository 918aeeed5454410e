"""Torus components: labelling with wrap-around, clearance and representatives."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.cspace.certify import certify
from motionlab.cspace.components import (
    RowRuns,
    _boundary_cells,
    labelled_components,
    representatives,
    torus_clearance,
    torus_components,
)
from motionlab.cspace.intervals import collides
from motionlab.cspace.raster import cspace_map
from motionlab.geometry.shapes import Circle
from motionlab.worlds import World
from motionlab.worlds.world import RRArm

from ..budget import examples


def _reference_count(free: np.ndarray) -> int:
    """Flood fill on the torus with 8-neighbours, one cell at a time (slow reference)."""
    n1, n2 = free.shape
    seen = np.zeros_like(free)
    count = 0
    for s1 in range(n1):
        for s2 in range(n2):
            if not free[s1, s2] or seen[s1, s2]:
                continue
            count += 1
            stack = [(s1, s2)]
            seen[s1, s2] = True
            while stack:
                a, b = stack.pop()
                for d1 in (-1, 0, 1):
                    for d2 in (-1, 0, 1):
                        c, d = (a + d1) % n1, (b + d2) % n2
                        if free[c, d] and not seen[c, d]:
                            seen[c, d] = True
                            stack.append((c, d))
    return count


@settings(max_examples=examples(40))
@given(st.integers(0, 2**32 - 1), st.floats(0.2, 0.8))
def test_labels_match_flood_fill(seed: int, density: float) -> None:
    free = np.random.default_rng(seed).random((13, 11)) > density
    labels, count = torus_components(free)
    assert count == _reference_count(free)
    assert (labels[~free] == 0).all() and (labels[free] > 0).all()
    assert set(np.unique(labels[free])) == set(range(1, count + 1))


@settings(max_examples=examples(40))
@given(st.integers(0, 2**32 - 1), st.floats(0.0, 1.0))
def test_sizes_counted_per_run_match_the_labels(seed: int, density: float) -> None:
    free = np.random.default_rng(seed).random((9, 14)) >= density
    labels, count, sizes = labelled_components(free)
    expected_labels, expected_count = torus_components(free)
    np.testing.assert_array_equal(labels, expected_labels)
    assert count == expected_count
    np.testing.assert_array_equal(sizes, np.bincount(labels.ravel(), minlength=count + 1))


@settings(max_examples=examples(60))
@given(st.integers(1, 12), st.integers(1, 12), st.integers(0, 2**32 - 1), st.floats(0.05, 0.95))
def test_boundary_cells_from_the_runs(n1: int, n2: int, seed: int, density: float) -> None:
    # The occupied cells with a free 4-neighbour on the torus, from np.roll of the raster.
    free = np.random.default_rng(seed).random((n1, n2)) > density
    near = np.zeros_like(free)
    for axis in (0, 1):
        for shift in (-1, 1):
            near |= np.roll(free, shift, axis=axis)
    expected = {tuple(c) for c in np.argwhere(~free & near).tolist()}
    runs = RowRuns.of(free)
    found = [tuple(c) for c in _boundary_cells(runs, n1, n2).astype(int).tolist()]
    assert found == sorted(expected)
    # The runs cover exactly the free cells, in row-major order.
    spans = zip(runs.rows.tolist(), runs.starts.tolist(), runs.ends.tolist(), strict=True)
    cells = [(r, c) for r, s, e in spans for c in range(s, e)]
    assert cells == [tuple(c) for c in np.argwhere(free).tolist()]


def _reference_labels(free: np.ndarray) -> np.ndarray:
    """Flood-fill labels on the torus (8-neighbours), numbered by first cell in row-major order."""
    n1, n2 = free.shape
    labels = np.zeros(free.shape, dtype=int)
    count = 0
    for s1 in range(n1):
        for s2 in range(n2):
            if not free[s1, s2] or labels[s1, s2]:
                continue
            count += 1
            labels[s1, s2] = count
            stack = [(s1, s2)]
            while stack:
                a, b = stack.pop()
                for d1 in (-1, 0, 1):
                    for d2 in (-1, 0, 1):
                        c, d = (a + d1) % n1, (b + d2) % n2
                        if free[c, d] and not labels[c, d]:
                            labels[c, d] = count
                            stack.append((c, d))
    return labels


@settings(max_examples=examples(60))
@given(st.integers(1, 14), st.integers(1, 14), st.integers(0, 2**32 - 1), st.floats(0.05, 0.95))
def test_labels_equal_flood_fill_cell_for_cell(n1: int, n2: int, seed: int, density: float) -> None:
    # Row runs of every length, runs touching both wrapped edges, one-row and
    # one-column tori: the labels and their numbering equal the flood fill's.
    free = np.random.default_rng(seed).random((n1, n2)) > density
    labels, count = torus_components(free)
    reference = _reference_labels(free)
    assert labels.dtype == np.int32 and labels.shape == free.shape
    assert count == int(reference.max())
    np.testing.assert_array_equal(labels, reference)


def test_labels_of_a_large_raster_equal_flood_fill() -> None:
    # Stripes and blobs on a 96 x 80 torus: long runs that merge across rows and edges.
    rng = np.random.default_rng(3)
    i, j = np.mgrid[0:96, 0:80]
    free = (np.sin(i / 7.0) + np.cos(j / 5.0) + 0.3 * rng.standard_normal((96, 80))) > 0.4
    labels, _ = torus_components(free)
    np.testing.assert_array_equal(labels, _reference_labels(free))


def test_wrap_merges_pieces_of_the_flat_square() -> None:
    # A free cross through the middle of an occupied square, plus free
    # borders: flat, the four corner blocks are separate; on the torus the
    # borders join each other and the cross.
    free = np.zeros((12, 12), dtype=bool)
    free[[0, 11], :] = True
    free[:, [0, 11]] = True
    free[2:5, 2:5] = True  # an island
    count = torus_components(free)[1]
    from scipy import ndimage

    assert ndimage.label(free, structure=np.ones((3, 3)))[1] == 2
    assert count == 2
    # Two vertical free stripes at the edges: two pieces flat, one torus component.
    free = np.zeros((10, 10), dtype=bool)
    free[0] = True
    free[9] = True
    assert ndimage.label(free)[1] == 2
    assert torus_components(free)[1] == 1
    # Diagonal neighbours across the corner count (8-connectivity).
    free = np.zeros((6, 6), dtype=bool)
    free[0, 0] = free[5, 5] = True
    assert torus_components(free)[1] == 1


def test_clearance_is_torus_distance() -> None:
    free = np.ones((20, 20), dtype=bool)
    free[0, 0] = False
    dist = torus_clearance(free)
    i1, i2 = np.meshgrid(np.arange(20), np.arange(20), indexing="ij")
    d1 = np.minimum(i1, 20 - i1)
    d2 = np.minimum(i2, 20 - i2)
    np.testing.assert_allclose(dist, np.hypot(d1, d2))
    labels, count = torus_components(free)
    cells, clearance = representatives(free, labels, count)
    assert cells.tolist() == [[10, 10]] and clearance.tolist() == [np.hypot(10, 10)]


def _brute_clearance(free: np.ndarray) -> np.ndarray:
    """Minimum-image distance from each free cell to every occupied cell (slow reference)."""
    n1, n2 = free.shape
    occupied = np.argwhere(~free)
    out = np.zeros(free.shape)
    for a, b in np.argwhere(free):
        d1 = np.abs(occupied[:, 0] - a)
        d2 = np.abs(occupied[:, 1] - b)
        out[a, b] = np.hypot(np.minimum(d1, n1 - d1), np.minimum(d2, n2 - d2)).min()
    return out


def _first_argmax(field: np.ndarray, labels: np.ndarray, count: int) -> np.ndarray:
    """Per label ``1..count``, the first cell (row-major) of largest value, ``(count, 2)``:
    cells sorted by label, then value descending, then position."""
    flat = labels.ravel()
    order = np.lexsort((np.arange(flat.size), -field.ravel(), flat))
    firsts = order[np.searchsorted(flat[order], np.arange(1, count + 1))]
    return np.stack(np.unravel_index(firsts, labels.shape), axis=1)


def _assert_representatives_are_the_deepest_cells(free: np.ndarray, reference: np.ndarray) -> int:
    """Each component's representative is its first deepest cell of ``reference`` (the
    torus clearance computed independently), with that clearance; returns the count."""
    labels, count = torus_components(free)
    cells, clearance = representatives(free, labels, count)
    np.testing.assert_array_equal(cells, _first_argmax(reference, labels, count))
    np.testing.assert_array_equal(clearance, reference[cells[:, 0], cells[:, 1]])
    return count


def _padded_clearance(free: np.ndarray) -> np.ndarray:
    """The torus clearance by SciPy's exact distance transform of the raster padded by
    ``N / 2 + 1`` on every side (wrapping), where padding is always exact."""
    from scipy import ndimage

    pad = free.shape[0] // 2 + 1
    wrapped = np.pad(free, pad, mode="wrap")
    return np.asarray(ndimage.distance_transform_edt(wrapped)[pad:-pad, pad:-pad])


@settings(max_examples=examples(40))
@given(st.integers(0, 2**32 - 1), st.integers(4, 40), st.integers(4, 40), st.floats(0.001, 0.9))
def test_clearance_and_representatives_match_brute_force(
    seed: int, n1: int, n2: int, density: float
) -> None:
    free = np.random.default_rng(seed).random((n1, n2)) > density
    if free.all():
        free[0, 0] = False
    labels, count = torus_components(free)
    ref = _brute_clearance(free)
    np.testing.assert_array_equal(torus_clearance(free), ref)
    _assert_representatives_are_the_deepest_cells(free, ref)
    # Labels follow the first appearance of each component in row-major order.
    values, first = np.unique(labels[free], return_index=True)
    assert values.tolist() == list(range(1, count + 1)) and (np.diff(first) > 0).all()


@pytest.mark.parametrize("seed", [0, 1])
def test_representatives_on_large_rasters_match_full_padding(seed: int) -> None:
    # Large enough that the branch and bound works on blocks of several
    # cells; the reference pads by N / 2 + 1, where padding is always exact.
    rng = np.random.default_rng(seed)
    n = 600
    i1, i2 = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    occupied = np.zeros((n, n), dtype=bool)
    for _ in range(4):
        c, r, w = rng.uniform(0, n, 2), rng.uniform(20, 150), rng.uniform(2, 15)
        occupied |= np.abs(np.hypot(i1 - c[0], i2 - c[1]) - r) < w
    row = int(rng.integers(0, n))
    occupied[np.arange(row, row + 12) % n] = True  # two bands: the torus is cut in two
    occupied[np.arange(row + n // 2, row + n // 2 + 7) % n] = True
    free = ~occupied
    ref = _padded_clearance(free)
    assert _assert_representatives_are_the_deepest_cells(free, ref) >= 2
    np.testing.assert_array_equal(torus_clearance(free), ref)


@pytest.mark.parametrize("seed", [0, 1])
def test_representatives_where_blocks_hold_two_components(seed: int) -> None:
    # Walls one cell thick every few rows and columns (closer than the branch
    # and bound's blocks of 4 cells at N = 512): most blocks hold cells of two
    # or more components, whose bounds differ (the rooms have random sizes).
    rng = np.random.default_rng(seed)
    n = 512
    occupied = np.zeros((n, n), dtype=bool)
    occupied[np.cumsum(rng.integers(3, 90, 20))[:10] % n] = True
    occupied[:, np.cumsum(rng.integers(3, 90, 20))[:10] % n] = True
    free = ~occupied
    assert _assert_representatives_are_the_deepest_cells(free, _padded_clearance(free)) >= 50


def test_band_world_components() -> None:
    # Two small circles within link 1's reach block two q1 bands (near pi/4 and 3pi/4): the torus
    # is cut into two annuli, which the flat square shows as three pieces.
    world = World(
        obstacles=[Circle((0.3536, 0.3536), 0.1), Circle((-0.3536, 0.3536), 0.1)],
        arm=RRArm((0, 0), (1.0, 0.3)),
    )
    cmap = cspace_map(world, 96)
    from scipy import ndimage

    assert ndimage.label(~cmap.occupied, structure=np.ones((3, 3)))[1] == 3
    assert len(cmap.components) == 2
    cert = certify(world, 96)
    assert cert.certified and cert.conservative_count == cert.optimistic_count == 2
    # Representatives are free configurations, each inside its own component.
    for c in cmap.components:
        assert not collides(world, c.representative)[0]
        assert cmap.labels[c.cell] == c.id
        assert c.clearance > 0


def test_no_obstacle_reachable_is_one_component() -> None:
    world = World(obstacles=[Circle((5.0, 0.0), 0.5)], arm=RRArm((0, 0), (1.0, 1.0)))
    cmap = cspace_map(world, 32)
    assert len(cmap.components) == 1 and cmap.free_fraction == 1.0
