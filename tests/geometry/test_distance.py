"""Signed distance, closest point and gradient against shapely and finite differences."""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import assume, example, given
from hypothesis import strategies as st

from motionlab.geometry.distance import (
    closest_point,
    distance_gradient,
    scalar_segment_parameter,
    segment_parameter,
    segment_projection,
    signed_distance,
    signed_distance_and_closest,
)
from motionlab.geometry.shapes import Circle, Outside, Polygon, Region

from .geometry_strategies import point, regions

points = st.lists(point, min_size=1, max_size=20).map(np.array)


def reference_signed_distance(region: Region, pts: np.ndarray) -> np.ndarray:
    """shapely (GEOS) distance to the boundary, signed by containment."""
    target = region.shape if isinstance(region, Outside) else region
    if isinstance(target, Circle):
        # Exact: the distance to the centre minus the radius, via shapely points.
        centre = shapely.Point(target.center)
        d = shapely.distance(centre, shapely.points(pts)) - target.radius
        inside = d < 0
        unsigned = np.abs(d)
    else:
        assert isinstance(target, Polygon)
        geom = target.to_shapely()
        unsigned = shapely.distance(geom.boundary, shapely.points(pts))
        inside = shapely.contains_xy(geom, pts[:, 0], pts[:, 1])
    sign = np.where(inside, -1.0, 1.0)
    return sign * unsigned * (-1.0 if isinstance(region, Outside) else 1.0)


@given(regions, points)
def test_signed_distance_matches_shapely(region: Region, pts: np.ndarray) -> None:
    assert np.allclose(
        signed_distance(region, pts), reference_signed_distance(region, pts), atol=1e-9
    )


@given(regions, points)
def test_closest_point_is_on_boundary_at_the_distance(region: Region, pts: np.ndarray) -> None:
    dist, closest = signed_distance_and_closest(region, pts)
    target = region.shape if isinstance(region, Outside) else region
    boundary = (
        shapely.Point(target.center).buffer(target.radius, 512).boundary
        if isinstance(target, Circle)
        else target.to_shapely().boundary
    )
    on_boundary = shapely.distance(boundary, shapely.points(closest))
    tol = 1e-4 * target.radius if isinstance(target, Circle) else 1e-9
    assert np.all(on_boundary <= tol)
    assert np.allclose(np.linalg.norm(pts - closest, axis=1), np.abs(dist), atol=1e-9)
    assert np.allclose(closest_point(region, pts), closest)


@given(regions, point)
def test_gradient_matches_finite_differences(region: Region, p: tuple[float, float]) -> None:
    q = np.array(p)
    h = 1e-6
    steps = np.array([[h, 0.0], [0.0, h]])
    fd = (signed_distance(region, q + steps) - signed_distance(region, q - steps)) / (2 * h)
    # Off the boundary and off the medial axis the distance is smooth with a
    # unit gradient; a finite difference shorter than 1 marks a kink.
    assume(abs(float(signed_distance(region, q))) > 1e-3)
    assume(abs(np.linalg.norm(fd) - 1.0) < 1e-6)
    assert np.allclose(distance_gradient(region, q), fd, atol=1e-5)


def test_shapes_broadcast_and_values() -> None:
    circle = Circle((0, 0), 1)
    grid = np.zeros((3, 4, 2))
    grid[..., 0] = 2.0
    assert signed_distance(circle, grid).shape == (3, 4)
    assert np.allclose(signed_distance(circle, grid), 1.0)
    assert float(signed_distance(Outside(circle), [0.5, 0.0])) == 0.5
    square = Polygon(
        [(0, 0), (2, 0), (2, 2), (0, 2)], [[(0.5, 0.5), (1.5, 0.5), (1.5, 1.5), (0.5, 1.5)]]
    )
    # Inside the hole is free space: positive, distance to the hole's ring.
    assert float(signed_distance(square, [1.0, 1.0])) == 0.5
    assert float(signed_distance(square, [0.25, 1.0])) == -0.25


@given(st.lists(point, min_size=1, max_size=10), point, point)
@example(pts=[(0.0, 0.0)], a=(0.0, 0.0), b=(0.0, 3.423137488280437e-234))
def test_segment_projection_is_the_nearest_point_of_the_segment(pts, a, b) -> None:
    p = np.array(pts)
    t, foot = segment_projection(p, np.array(a), np.array(b))
    assert np.all((t >= 0.0) & (t <= 1.0))
    if a == b:
        np.testing.assert_array_equal(foot, np.broadcast_to(a, p.shape))
        return
    got = np.hypot(*(p - foot).T)
    scale = 1.0 + np.abs(p).max() + max(map(abs, (*a, *b)))
    length = float(np.hypot(b[0] - a[0], b[1] - a[1]))
    if length**2 < np.finfo(float).tiny:
        # GEOS squares the length and divides by it (an invalid value once
        # the square underflows, as for a 3.4e-234 long segment): then the
        # distance to the segment is within its length of the distance to a.
        reference = np.hypot(*(p - np.array(a)).T)
        np.testing.assert_allclose(got, reference, rtol=1e-9, atol=length + 1e-9 * scale)
    else:
        # GEOS's distance from each point to the segment is attained at the foot.
        line = shapely.LineString([a, b])
        reference = shapely.distance(line, shapely.points(p))
        np.testing.assert_allclose(got, reference, rtol=1e-9, atol=1e-9 * scale)
    np.testing.assert_allclose(foot, np.array(a) + t[:, None] * (np.array(b) - a), atol=0)
    # Broadcast: every point against every segment of a polygon at once.
    square = np.array([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)])
    _, feet = segment_projection(p[:, None, :], square[None], np.roll(square, -1, axis=0)[None])
    assert feet.shape == (len(p), 4, 2)
    ring = shapely.LinearRing(square)
    nearest = np.min(np.hypot(*np.moveaxis(p[:, None, :] - feet, -1, 0)), axis=1)
    np.testing.assert_allclose(
        nearest, shapely.distance(ring, shapely.points(p)), atol=1e-9 * scale
    )


@given(st.lists(point, min_size=1, max_size=10), point, point)
# |b - a|^2 underflows to 0: the plain formula took the segment for a point (t = 0)
@example(pts=[(0.0, 1.0)], a=(0.0, 0.0), b=(0.0, 2.7544293053522133e-288))
def test_segment_parameter_is_the_unclipped_line_parameter(pts, a, b) -> None:
    p, a_, b_ = np.array(pts), np.array(a), np.array(b)
    t = segment_parameter(p, a_, b_)
    clipped, _ = segment_projection(p, a_, b_)
    np.testing.assert_array_equal(np.clip(t, 0.0, 1.0), clipped)
    if a == b:
        np.testing.assert_array_equal(t, 0.0)
        return
    # the foot a + t (b - a) on the line is where p - foot is normal to the line
    d = b_ - a_
    foot = a_ + t[:, None] * d
    scale = 1.0 + np.abs(p).max() + max(map(abs, (*a, *b)))
    residual = np.einsum("ij,j->i", p - foot, d) / np.hypot(*d)
    np.testing.assert_allclose(residual, 0.0, atol=1e-9 * scale)


tiny_or_far = st.one_of(
    st.floats(-6.0, 6.0),
    st.floats(-1e6, 1e6),
    st.sampled_from((0.0, -0.0, 5e-324, -8.9e-311, 2.7544293053522133e-288, 1e-160, -1e-155)),
)
xy = st.tuples(tiny_or_far, tiny_or_far)


@given(st.lists(st.tuples(xy, xy, xy), min_size=1, max_size=8))
@example(
    [((0.0, 1.0), (0.0, 0.0), (0.0, 2.7544293053522133e-288)), ((1.0, 2.0), (0.0, 0.0), (3.0, 1.0))]
)
def test_segment_parameter_per_element_and_scalar_form(rows) -> None:
    """Each segment's ``t`` does not depend on the others in the call, and the float form equals it.

    A batch holding a segment too short to square used to send every segment
    through the rescaled formula (another rounding); the scalar paths of
    ``geometry.intersect`` rely on the one-point form rounding as the batch does.
    """
    p, a, b = (np.array([row[k] for row in rows]) for k in range(3))
    with np.errstate(over="ignore"):
        batch = segment_parameter(p, a, b)
    for k, (pk, ak, bk) in enumerate(rows):
        with np.errstate(over="ignore"):
            alone = float(segment_parameter(np.array(pk), np.array(ak), np.array(bk)))
        scalar = scalar_segment_parameter(*pk, *ak, *bk)
        assert np.array_equal([batch[k], alone], [scalar, scalar], equal_nan=True), (pk, ak, bk)
