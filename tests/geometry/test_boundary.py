"""Arc-length parametrisation against shapely's interpolate/project and orientation rules."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from motionlab.geometry.boundary import boundary_arclength, boundary_frame, rings
from motionlab.geometry.distance import signed_distance
from motionlab.geometry.shapes import Circle, Outside, Polygon, Region

from .geometry_strategies import circles, regions, star_polygons

fractions = st.lists(st.floats(0.0, 1.0, exclude_max=True), min_size=1, max_size=10).map(np.array)


def reference_rings(region: Region) -> list:
    """Each ring as a shapely LinearRing in the walking order the docs promise.

    Shells counter-clockwise and holes clockwise (the polygon's stored order),
    reversed for a world boundary; circles as analytic functions.
    """
    target = region.shape if isinstance(region, Outside) else region
    assert isinstance(target, Polygon)
    ordered = [target.vertices, *target.holes]
    if isinstance(region, Outside):
        ordered = [tuple(reversed(r)) for r in ordered]
    return [shapely.LinearRing(r) for r in ordered]


def _ring_choice(region: Region, draw_index: int) -> int:
    return draw_index % len(rings(region))


@given(
    st.one_of(star_polygons(), star_polygons(holes=False).map(Outside)),
    fractions,
    st.integers(0, 3),
)
def test_polygon_frame_matches_shapely_interpolate(region: Region, frac, k: int) -> None:
    ring = _ring_choice(region, k)
    reference = reference_rings(region)[ring]
    total = rings(region)[ring].length
    assert total == pytest.approx(reference.length, rel=1e-12)
    s = frac * total
    frame = boundary_frame(region, s, ring)
    # Shapely's ring starts at the first walking vertex; ours may start at the
    # last stored vertex when reversed, so match the start point first.
    start = np.asarray(boundary_frame(region, 0.0, ring).point)
    offset = reference.project(shapely.Point(start))
    expected = shapely.line_interpolate_point(reference, np.mod(s + offset, total))
    assert np.allclose(frame.point, shapely.get_coordinates(expected), atol=1e-9)


@given(regions, fractions, st.integers(0, 3))
def test_frame_tangent_normal_and_orientation(region: Region, frac, k: int) -> None:
    ring = _ring_choice(region, k)
    total = rings(region)[ring].length
    s = frac * total
    f = boundary_frame(region, s, ring)
    assert np.allclose(np.linalg.norm(f.tangent, axis=-1), 1.0)
    assert np.allclose(np.einsum("ij,ij->i", f.tangent, f.normal), 0.0)
    # Away from vertices (by far more than the steps below) the tangent is the
    # derivative of the point and a small push along -/+ normal lands
    # inside/outside the forbidden region.
    h = 1e-7 * total
    corners = rings(region)[ring].vertex_arclengths()
    to_corner = np.abs((s[:, None] - corners[None, :] + total / 2) % total - total / 2)
    smooth = np.all(to_corner > 1e-4 * total, axis=1) if corners.size else np.ones(len(s), bool)
    s, f_point, f_tangent, f_normal = (
        s[smooth],
        f.point[smooth],
        f.tangent[smooth],
        f.normal[smooth],
    )
    ahead = boundary_frame(region, s + h, ring).point
    assert np.allclose((ahead - f_point) / h, f_tangent, atol=1e-5)
    eps = 1e-9 * total
    assert np.all(signed_distance(region, f_point + eps * f_normal) > 0)
    assert np.all(signed_distance(region, f_point - eps * f_normal) < 0)
    # Forbidden region on the left: the normal is the tangent turned clockwise.
    assert np.allclose(f_normal, np.c_[f_tangent[:, 1], -f_tangent[:, 0]])


@given(circles, fractions)
def test_circle_frame_is_counter_clockwise_and_boundary_clockwise(circle: Circle, frac) -> None:
    s = frac * circle.perimeter
    theta = s / circle.radius
    f = boundary_frame(circle, s)
    expected = np.asarray(circle.center) + circle.radius * np.c_[np.cos(theta), np.sin(theta)]
    assert np.allclose(f.point, expected)
    g = boundary_frame(Outside(circle), s)
    expected_cw = np.asarray(circle.center) + circle.radius * np.c_[np.cos(theta), -np.sin(theta)]
    assert np.allclose(g.point, expected_cw)


@given(regions, fractions, st.integers(0, 3))
def test_arclength_inverts_frame(region: Region, frac, k: int) -> None:
    ring = _ring_choice(region, k)
    total = rings(region)[ring].length
    s = frac * total
    f = boundary_frame(region, s, ring)
    got, got_ring = boundary_arclength(region, f.point, ring)
    gap = np.abs(np.mod(got - s + total / 2, total) - total / 2)
    assert np.all(gap < 1e-7 * max(total, 1.0))
    assert np.all(got_ring == ring)


@given(
    st.one_of(star_polygons(), star_polygons(holes=False).map(Outside)),
    st.lists(st.tuples(st.floats(-6, 6), st.floats(-6, 6)), min_size=1, max_size=10),
)
def test_arclength_matches_shapely_project(region: Region, pts) -> None:
    pts = np.array(pts)
    s, ring = boundary_arclength(region, pts)
    references = reference_rings(region)
    for p, sk, rk in zip(pts, s, ring, strict=True):
        reference = references[rk]
        # The nearest ring is the one shapely finds nearest too.
        dists = [r.distance(shapely.Point(p)) for r in references]
        assert dists[rk] == pytest.approx(min(dists), abs=1e-9)
        projected = boundary_frame(region, sk, int(rk)).point
        # The frame at s is the nearest point: it is as near as shapely's.
        assert math.dist(projected, p) == pytest.approx(dists[rk], abs=1e-9)
        # And s is shapely's projection, up to the ring's starting vertex.
        start = np.asarray(boundary_frame(region, 0.0, int(rk)).point)
        offset = reference.project(shapely.Point(start))
        shapely_s = reference.project(shapely.Point(projected))
        gap = abs(
            (sk + offset - shapely_s + reference.length / 2) % reference.length
            - reference.length / 2
        )
        assert gap < 1e-7


@given(circles, st.floats(-12, 12), st.floats(-12, 12), st.booleans())
def test_one_point_on_a_circle_takes_the_batch_formula_to_the_bit(
    circle: Circle, x: float, y: float, outside: bool
) -> None:
    """boundary_arclength's one-point path (floats) equals its batch path (arrays)."""
    region: Region = Outside(circle) if outside else circle
    point = np.array([x, y])
    s, ring = boundary_arclength(region, point)
    batch_s, batch_ring = boundary_arclength(region, np.stack([point, point]))
    assert s.shape == ring.shape == ()
    assert float(s) == float(batch_s[0]) and int(ring) == int(batch_ring[0]) == 0
    assert float(boundary_arclength(region, (x, y))[0]) == float(s)
    # The ring's point at that arc length is the frame's (the one-point frame
    # to the bit; the batch one up to NumPy's cos and sin against the C library's).
    px, py, theta = rings(region)[0].circle_point(float(s))
    assert [px, py] == boundary_frame(region, float(s)).point.tolist()
    batch = boundary_frame(region, np.array([float(s)])).point[0]
    reach = abs(circle.center[0]) + abs(circle.center[1]) + circle.radius
    assert np.allclose(batch, [px, py], rtol=0, atol=4 * np.spacing(reach))
    assert math.isclose(theta * circle.radius, float(s) * (-1 if outside else 1), abs_tol=1e-12)
