"""Polyline lengths (motionlab.geometry.polyline), against math.dist and shapely."""

from __future__ import annotations

import itertools
import math

import numpy as np
import shapely
from hypothesis import given
from hypothesis import strategies as st

from motionlab.geometry.polyline import cumulative_lengths, polyline_length, segment_lengths

coordinate = st.floats(-1e3, 1e3, allow_nan=False)
polylines = st.lists(st.tuples(coordinate, coordinate), min_size=2, max_size=30)


@given(polylines)
def test_lengths_equal_the_distances_between_consecutive_vertices(points) -> None:
    edges = segment_lengths(points)
    expected = [math.dist(p, q) for p, q in itertools.pairwise(points)]
    np.testing.assert_allclose(edges, expected, rtol=1e-15, atol=0)
    cum = cumulative_lengths(points)
    assert cum[0] == 0.0 and len(cum) == len(points)
    np.testing.assert_allclose(np.diff(cum), edges, rtol=1e-12, atol=1e-12)
    reference = shapely.LineString(points).length
    assert math.isclose(polyline_length(points), reference, rel_tol=1e-12, abs_tol=1e-9)


def test_fewer_than_two_points_have_no_length() -> None:
    assert segment_lengths([]).shape == (0,) and segment_lengths([(1, 2)]).shape == (0,)
    assert polyline_length([(1, 2)]) == 0.0 and polyline_length(np.zeros((0, 2))) == 0.0
    assert cumulative_lengths([(1, 2)]).tolist() == [0.0]
    assert cumulative_lengths(np.zeros((0, 2))).shape == (0,)
    # No overflow where the squares would: hypot per edge.
    assert math.isclose(polyline_length([(0, 0), (3e200, 4e200)]), 5e200, rel_tol=1e-15)
