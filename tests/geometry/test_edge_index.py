"""The edge index proposes edges; the answers through it equal the dense tables' to the bit."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.geometry import distance
from motionlab.geometry.collision import entering, entering_from
from motionlab.geometry.edge_index import DENSE_EDGES, edges_near, edges_nearest
from motionlab.geometry.shapes import Outside, Polygon

from ..budget import examples


def _star(n: int, phase: float, depth: float, hole: bool = False) -> Polygon:
    th = phase + 2 * math.pi * np.arange(n) / n
    r = 2.0 + depth * (np.arange(n) % 2)
    shell = np.c_[r * np.cos(th), r * np.sin(th)]
    holes = [np.c_[0.5 * np.cos(-th[::7]), 0.5 * np.sin(-th[::7])]] if hole else []
    return Polygon(shell, holes=holes)


@st.composite
def stars_and_points(draw: st.DrawFn) -> tuple[Polygon, np.ndarray]:
    """A star of 100 ... 1000 vertices (maybe with a hole) and points at, on and near it."""
    n = draw(st.sampled_from([2 * (DENSE_EDGES + 1), 400, 1000]))
    polygon = _star(n, draw(st.floats(0, 1)), draw(st.floats(0.0, 0.5)), draw(st.booleans()))
    starts, ends = distance.polygon_edges(polygon)
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    k = len(starts)
    t = rng.uniform(0, 1, k)
    hair = 10.0 ** rng.uniform(-12, -6, (k, 1)) * rng.normal(size=(k, 2))
    points = np.concatenate(
        [
            starts,  # corners
            starts + t[:, None] * (ends - starts),  # on edges
            starts + t[:, None] * (ends - starts) + hair,  # a hair off them
            rng.uniform(-3, 3, (200, 2)),  # anywhere, deep inside included
        ]
    )
    return polygon, points


def _dense_closest(polygon: Polygon, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a, b = distance.polygon_edges(polygon)
    return distance._polygon_closest_dense(points, a, b)


@settings(max_examples=examples(12))
@given(case=stars_and_points())
def test_the_indexed_closest_point_is_the_dense_one_bit_for_bit(
    case: tuple[Polygon, np.ndarray],
) -> None:
    polygon, points = case
    assert distance._indexed(polygon, len(points))
    dist, foot = distance._polygon_closest(polygon, points)
    ref_dist, ref_foot = _dense_closest(polygon, points)
    np.testing.assert_array_equal(dist, ref_dist)
    np.testing.assert_array_equal(foot, ref_foot)


@settings(max_examples=examples(12))
@given(case=stars_and_points(), reach=st.sampled_from([0.0, 2e-8, 1e-3, 0.3]))
def test_signed_distance_within_is_signed_distance_near_the_boundary(
    case: tuple[Polygon, np.ndarray], reach: float
) -> None:
    polygon, points = case
    for region in (polygon, Outside(polygon)):
        full = distance.signed_distance(region, points)
        near = distance.signed_distance_within(region, points, reach)
        close = np.abs(full) <= reach
        np.testing.assert_array_equal(near[close], full[close])
        np.testing.assert_array_equal(near[~close], np.copysign(np.inf, full[~close]))


@settings(max_examples=examples(12))
@given(case=stars_and_points(), radius=st.sampled_from([0.0, 2e-8, 1e-3, 0.3]))
def test_the_index_proposes_every_edge_within_the_radius(
    case: tuple[Polygon, np.ndarray], radius: float
) -> None:
    polygon, points = case
    a, b = distance.polygon_edges(polygon)
    _, foot = distance.segment_projection(points[:, None, :], a[None], b[None])
    gap = np.hypot(*np.moveaxis(points[:, None, :] - foot, -1, 0))
    rows, edges = edges_near(polygon, points, radius)
    proposed = np.zeros(gap.shape, dtype=bool)
    proposed[rows, edges] = True
    assert not np.any((gap <= radius) & ~proposed)
    rows, edges = edges_nearest(polygon, points)
    proposed[:] = False
    proposed[rows, edges] = True
    assert not np.any((gap == gap.min(axis=1, keepdims=True)) & ~proposed)


@settings(max_examples=examples(12))
@given(case=stars_and_points(), tol=st.sampled_from([2e-8, 1e-6]))
def test_entering_from_through_the_index_is_entering_point_by_point(
    case: tuple[Polygon, np.ndarray], tol: float
) -> None:
    polygon, points = case
    rng = np.random.default_rng(len(points))
    some = points[rng.choice(len(points), 300, replace=False)]
    v = rng.normal(size=some.shape)
    for region in (polygon, Outside(polygon)):
        together = entering_from(region, some, v, tol)
        alone = [
            bool(entering(region, p, d[None, :], tol)[0]) for p, d in zip(some, v, strict=True)
        ]
        assert together.tolist() == alone
