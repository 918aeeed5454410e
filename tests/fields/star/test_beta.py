"""Obstacle functions: zero exactly on the boundary, signed by the exact inside test,
derivatives against finite differences and mpmath, no kink in free space."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from motionlab.errors import ParameterError
from motionlab.fields.star.beta import CircleFunction, PolygonFunction, kernel_center

from .mp_reference import mp_beta
from .out_of_reach import COMB


@st.composite
def convex_polygons(draw: st.DrawFn) -> np.ndarray:
    """Convex polygons: sorted angles on an ellipse round a random centre."""
    n = draw(st.integers(3, 8))
    angles = sorted(draw(st.lists(st.floats(0, 2 * math.pi), min_size=n, max_size=n, unique=True)))
    gaps = np.diff([*angles, angles[0] + 2 * math.pi])
    if np.max(gaps) >= math.pi - 0.1 or np.min(gaps) < 0.05:
        angles = list(np.linspace(0, 2 * math.pi, n, endpoint=False) + angles[0])
    a = draw(st.floats(0.5, 3.0))
    b = draw(st.floats(0.5, 3.0))
    c = np.array([draw(st.floats(-5, 5)), draw(st.floats(-5, 5))])
    return c + np.stack([a * np.cos(angles), b * np.sin(angles)], axis=-1)


def polygon_wall(verts: np.ndarray, outer: bool = False) -> PolygonFunction:
    return PolygonFunction(center=kernel_center(verts, "test"), outer=outer, vertices=verts)


def fd_check(wall: PolygonFunction | CircleFunction, pts: np.ndarray, scale: float) -> None:
    """Gradient and Hessian against central differences (step 1e-5 scale)."""
    jet = wall.jet(pts)
    e = 1e-5 * scale
    for k in range(2):
        d = np.zeros(2)
        d[k] = e
        plus, minus = wall.jet(pts + d), wall.jet(pts - d)
        fd_g = (plus.v - minus.v) / (2 * e)
        fd_h = (plus.g - minus.g) / (2 * e)
        np.testing.assert_allclose(jet.g[:, k], fd_g, rtol=1e-6, atol=1e-7)
        np.testing.assert_allclose(jet.H[:, :, k], fd_h, rtol=1e-5, atol=1e-5 / scale)


@given(convex_polygons(), st.integers(0, 2**32 - 1))
def test_polygon_beta_sign_zero_and_derivatives(verts: np.ndarray, seed: int) -> None:
    wall = polygon_wall(verts)
    poly = shapely.Polygon(verts)
    scale = float(np.max(np.ptp(verts, axis=0)))
    # zero exactly on the boundary (to rounding)
    assert np.max(np.abs(wall.value(wall.sample_boundary(200)))) <= 1e-12 * scale
    # the sign is the inside test; points at least 1e-3 scale from the boundary
    rng = np.random.default_rng(seed)
    lo, hi = verts.min(axis=0) - scale, verts.max(axis=0) + scale
    pts = rng.uniform(lo, hi, (300, 2))
    dist = shapely.distance(poly.exterior, shapely.points(pts))
    pts = pts[dist > 1e-3 * scale]
    inside = shapely.contains_xy(poly, pts[:, 0], pts[:, 1])
    beta = wall.value(pts)
    assert np.all((beta < 0) == inside)
    assert np.all(beta != 0)
    # smooth away from the boundary: derivatives against finite differences
    far = pts[shapely.distance(poly.exterior, shapely.points(pts)) > 0.05 * scale]
    fd_check(wall, far, scale)


def test_beta_is_first_order_distance_next_to_an_edge() -> None:
    verts = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]])
    wall = polygon_wall(verts)
    for d in (1e-3, 1e-5, 1e-7):
        pts = np.array([[2.0, -d], [4.0 + d, 1.0], [2.0, d]])
        jet = wall.jet(pts)
        # w = d + O(d^2) and |grad w| = 1 + O(d): the unit normal on the edge
        np.testing.assert_allclose(np.abs(jet.v), d, rtol=10 * d)
        np.testing.assert_allclose(np.hypot(*jet.g.T), 1.0, rtol=10 * d)
    assert wall.value(np.array([2.0, -0.1])) > 0 > wall.value(np.array([2.0, 0.1]))


def test_no_kink_where_extended_edges_meet_in_free_space() -> None:
    """The half-plane R-conjunction kinks where an extended edge meets the next edge's
    line; the segment version is smooth there (Hessian equals finite differences)."""
    verts = np.array([[0.0, 0.0], [4.0, 0.0], [3.0, 2.0], [1.0, 2.0]])
    # lines of edges 1 ((4,0)-(3,2)) and 3 ((1,2)-(0,0)) meet at (2, 4), in free space
    wall = polygon_wall(verts)
    apex = np.array([[2.0, 4.0], [2.0 + 1e-9, 4.0 - 1e-9]])
    fd_check(wall, apex, 4.0)


def test_against_mpmath() -> None:
    verts = np.array([[7.5, 7], [10, 8.5], [9.5, 11], [7, 10]], dtype=float)
    wall = polygon_wall(verts)
    rng = np.random.default_rng(3)
    pts = rng.uniform([5, 5], [12, 13], (12, 2))
    pts = pts[shapely.distance(shapely.Polygon(verts).exterior, shapely.points(pts)) > 0.1]
    jet = wall.jet(pts)
    inside = shapely.contains_xy(shapely.Polygon(verts), pts[:, 0], pts[:, 1])
    with mp.workdps(30):
        for p, s, v, g, h in zip(pts, inside, jet.v, jet.g, jet.H, strict=True):
            sign = -1 if s else 1

            def f(x: mp.mpf, y: mp.mpf, sign: int = sign) -> mp.mpf:
                return mp_beta(wall, x, y, sign)

            x, y = mp.mpf(float(p[0])), mp.mpf(float(p[1]))
            assert float(f(x, y)) == pytest.approx(v, rel=1e-13, abs=1e-14)
            grad = [float(mp.diff(f, (x, y), (1, 0))), float(mp.diff(f, (x, y), (0, 1)))]
            np.testing.assert_allclose(g, grad, rtol=1e-11, atol=1e-12)
            hxx = float(mp.diff(f, (x, y), (2, 0)))
            hxy = float(mp.diff(f, (x, y), (1, 1)))
            hyy = float(mp.diff(f, (x, y), (0, 2)))
            np.testing.assert_allclose(h, [[hxx, hxy], [hxy, hyy]], rtol=1e-10, atol=1e-11)


def test_boundary_sign_is_flipped() -> None:
    box = np.array([[0.0, 0.0], [20.0, 0.0], [20.0, 12.0], [0.0, 12.0]])
    wall = polygon_wall(box, outer=True)
    assert wall.value(np.array([10.0, 6.0])) > 0 > wall.value(np.array([21.0, 6.0]))
    assert np.max(np.abs(wall.value(wall.sample_boundary(400)))) <= 1e-12 * 20
    disk = CircleFunction(center=np.array([0.0, 0.0]), outer=True, radius=10.0)
    assert disk.value(np.array([1.0, 0.0])) > 0 > disk.value(np.array([11.0, 0.0]))
    np.testing.assert_allclose(disk.value(disk.sample_boundary(64)), 0.0, atol=1e-12)
    fd_check(disk, np.array([[1.0, 2.0], [-3.0, 5.0]]), 10.0)


def test_not_a_star_is_rejected() -> None:
    comb = np.array(COMB)
    with pytest.raises(ParameterError, match=r"obstacle 7.*not star-shaped"):
        kernel_center(comb, "obstacle 7")
    u = np.array(
        [[11, 3], [15, 3], [15, 9], [11, 9], [11, 7.5], [13.5, 7.5], [13.5, 4.5], [11, 4.5]],
        dtype=float,
    )
    with pytest.raises(ParameterError, match="not star-shaped"):
        kernel_center(u, "obstacles[2]")


@given(convex_polygons(), st.floats(0.01, 0.5), st.integers(0, 2**31))
def test_ring_distance_near_a_vertex_is_shapely_distance(
    verts: np.ndarray, fraction: float, seed: int
) -> None:
    """The rosette's distance to the ring measured against the edges near its vertex
    alone (monotone_polygon) equals shapely's distance to the whole ring."""
    from motionlab.fields.star.beta import _ring_distance

    ends = np.roll(verts, -1, axis=0)
    reach = fraction * float(np.min(np.hypot(*(ends - verts).T)))
    rng = np.random.default_rng(seed)
    k = int(rng.integers(0, len(verts)))
    angle = rng.uniform(0.0, 2.0 * np.pi, 300)
    radius = reach * rng.uniform(0.0, 1.0, 300)
    pts = verts[k] + radius[:, None] * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    ours = _ring_distance(pts, verts, ends, verts[k], 2.0 * reach)
    ring = shapely.LinearRing(verts)
    theirs = shapely.distance(ring, shapely.points(pts))
    np.testing.assert_allclose(ours, theirs, rtol=1e-9, atol=1e-12 * reach)


@given(
    st.integers(1, 30),
    st.sampled_from([(1,), (255,), (256,), (257,), (700,), (3, 300), (0,)]),
    st.booleans(),
    st.sampled_from([0, 64, 1000]),
    st.integers(0, 2**31),
)
def test_segment_functions_in_blocks_are_the_one_pass_numbers(
    edges: int, shape: tuple[int, ...], second: bool, block: int, seed: int
) -> None:
    """segment_functions evaluates many points a block at a time (SEGMENT_BLOCK edges
    by points; also tried smaller, so that these shapes take several blocks): every
    array, its shape included, is bit for bit the one-pass evaluation's (each point
    alone), points on a segment (NaN derivatives) included."""
    from motionlab.fields.star import beta

    rng = np.random.default_rng(seed)
    a, b = rng.uniform(-5, 5, (edges, 2)), rng.uniform(-5, 5, (edges, 2))
    pts = rng.uniform(-6, 6, (*shape, 2))
    flat = pts.reshape(-1, 2)
    flat[: min(len(flat), edges)] = (0.5 * (a + b))[: len(flat)]
    kept = beta.SEGMENT_BLOCK
    try:
        beta.SEGMENT_BLOCK = block or kept
        with np.errstate(all="ignore"):
            blocks = beta.segment_functions(pts, a, b, second)
    finally:
        beta.SEGMENT_BLOCK = kept
    with np.errstate(all="ignore"):
        alone = [beta.segment_functions(p, a, b, second) for p in flat]
    for name in ("v", "gx", "gy", "hxx", "hxy", "hyy"):
        got = getattr(blocks, name)
        if not second and name.startswith("h"):
            assert got is None
            continue
        assert got.shape == (edges, *shape)
        columns = [getattr(j, name) for j in alone]
        want = np.stack(columns, axis=-1) if columns else np.zeros((edges, 0))
        np.testing.assert_array_equal(got, want.reshape(edges, *shape))


def reference_free_rosettes(
    vertices: np.ndarray, center: np.ndarray, outer: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """free_rosettes as written before its offsets were bounded by the edges' lines:
    every rosette point measured by _ring_distance; and how many the hair dropped."""
    from motionlab.fields.star.beta import _ring_distance, rosettes

    ring, ends, shortest, radii, _, roses = rosettes(vertices)
    rose = roses.reshape(-1, 2)
    hair = 1e-9 * shortest
    off = np.concatenate(
        [
            _ring_distance(r.reshape(-1, 2), ring, ends, v, 2.0 * radii[-1] + hair)
            for v, r in zip(ring, roses, strict=True)
        ]
    )
    inside = PolygonFunction(center=center, outer=outer, vertices=ring).inside(rose)
    free = (inside == outer) & (off > hair)
    return ring, rose[free], inside[free], int(np.sum((inside == outer) & (off <= hair)))


def assert_same_rosettes(verts: np.ndarray, outer: bool) -> int:
    from motionlab.fields.star.beta import free_rosettes

    center = kernel_center(verts, "test")
    ring, rose, inside = free_rosettes(verts, center, outer)
    ref_ring, ref_rose, ref_inside, dropped = reference_free_rosettes(verts, center, outer)
    np.testing.assert_array_equal(ring, ref_ring)
    np.testing.assert_array_equal(rose, ref_rose)
    np.testing.assert_array_equal(inside, ref_inside)
    return dropped


@given(convex_polygons(), st.booleans())
def test_free_rosettes_equal_the_reference_on_convex_polygons(
    verts: np.ndarray, outer: bool
) -> None:
    assert_same_rosettes(verts, outer)


def test_free_rosettes_equal_the_reference_where_rays_run_along_edges() -> None:
    """Axis-aligned edges (the box, problem 2's U and its pieces) put rosette rays on
    the walls: the hair drops them, and the same points as before."""
    from motionlab.fields.star.star_navigation import star_walls
    from motionlab.worlds import load_world

    world = load_world("examples/problem2_polygons.yaml")
    sw = star_walls(world)
    walls = [*sw.walls, *(p for pieces in sw.pieces.values() for p in pieces)]
    dropped = [
        assert_same_rosettes(w.vertices, w.outer) for w in walls if isinstance(w, PolygonFunction)
    ]
    assert len(dropped) >= 6 and min(dropped) > 0
    sliver = np.array([[0.0, 0.0], [6.0, 0.0], [6.2, 0.4], [0.0, 0.3]])
    far = np.array([[1e4, 1e4], [1e4 + 1e-2, 1e4], [1e4 + 1e-2, 1e4 + 1e-2], [1e4, 1e4 + 1e-2]])
    for verts, outer in ((sliver, False), (sliver, True), (far, False)):
        assert_same_rosettes(verts, outer)
