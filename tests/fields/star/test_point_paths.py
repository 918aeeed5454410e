"""The single-point paths on Python floats against the vectorised kernels: each wall's
``jet_at`` and the composed map's ``jets_at`` give the arrays' numbers bit for bit, the
certified point-in-ring test agrees with GEOS wherever it answers, and
``model_state_at`` equals ``model_state`` to 1e-12 with the same NaN pattern."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.fields.star.beta import CircleFunction, inside_ring, wall_jets
from motionlab.fields.star.jet import Jet, PointJet, point_coordinates
from motionlab.fields.star.star_navigation import (
    StarNavigationFunction,
    star_navigation_function,
    star_walls,
)
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.worlds import BoxBoundary, DiskBoundary, World, load_world

from .test_beta import convex_polygons, polygon_wall

PROBLEM2 = load_world("examples/problem2_polygons.yaml")
# a circle obstacle, a disk boundary and a polygon: every kind of wall and region
MIXED = World(
    obstacles=(Polygon([[-3, -1], [-1, -2], [-1, 1]]), Circle((2.5, 1.0), 1.2)),
    boundary=DiskBoundary((0.0, 0.0), 6.0),
    start=(-5.0, 0.0),
    goal=(4.5, -1.0),
)
BOXED = World(
    obstacles=(Polygon([[3, 1], [5, 2.5], [3, 4]]), Circle((6.5, 3.5), 0.8)),
    boundary=BoxBoundary([0, 0], [10, 6]),
    start=(1.5, 3),
    goal=(9, 2),
)


def points_around(world: World, n: int, seed: int) -> np.ndarray:
    """Uniform points over the world's bounds padded by a tenth: free and forbidden alike."""
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = world.bounds()
    pad = 0.1 * world.scale
    return rng.uniform([x0 - pad, y0 - pad], [x1 + pad, y1 + pad], (n, 2))


def assert_point_equals_row(point: PointJet, jet: Jet, row: int) -> None:
    for name in ("v", "gx", "gy"):
        a, b = getattr(point, name), float(getattr(jet, name)[row])
        assert a == b or (math.isnan(a) and math.isnan(b)), (name, a, b)


@pytest.fixture(scope="module", params=["problem2", "mixed"])
def nav(request: pytest.FixtureRequest) -> StarNavigationFunction:
    if request.param == "problem2":
        return star_navigation_function(PROBLEM2, lam=128.0, kappa=8.0, resolution=40)
    return star_navigation_function(MIXED, resolution=40)


def test_walls_at_a_point_equal_the_arrays_bit_for_bit() -> None:
    sw = star_walls(PROBLEM2)
    walls = sw.walls + sw.original + tuple(p for ps in sw.pieces.values() for p in ps)
    walls += (CircleFunction(center=np.array([1.0, 2.0]), outer=True, radius=3.0),)
    pts = points_around(PROBLEM2, 400, 1)
    jets = wall_jets(walls, pts, second=False)
    for k, wall in enumerate(walls):
        for row, (x, y) in enumerate(pts.tolist()):
            assert_point_equals_row(wall.jet_at(x, y), jets[k], row)


@settings(max_examples=40, deadline=None)
@given(st.lists(convex_polygons(), min_size=1, max_size=3), st.integers(0, 2**31))
def test_random_polygon_walls_at_a_point_equal_the_arrays(polys: list, seed: int) -> None:
    walls = tuple(polygon_wall(p, outer=bool(k % 2)) for k, p in enumerate(polys))
    pts = np.random.default_rng(seed).uniform(-8, 8, (60, 2))
    jets = wall_jets(walls, pts, second=False)
    for k, wall in enumerate(walls):
        for row, (x, y) in enumerate(pts.tolist()):
            assert_point_equals_row(wall.jet_at(x, y), jets[k], row)


def test_composed_map_at_a_point_equals_the_arrays_bit_for_bit(
    nav: StarNavigationFunction,
) -> None:
    pts = points_around(nav.world, 600, 2)
    pts = pts[nav.world.clearance(pts) > 1e-9 * nav.world.scale][:300]
    with np.errstate(all="ignore"):
        hx, hy = nav.star_map.jets(pts, second=False)
    for row, (x, y) in enumerate(pts.tolist()):
        px, py = nav.star_map.jets_at(x, y)
        assert_point_equals_row(px, hx, row)
        assert_point_equals_row(py, hy, row)


@settings(max_examples=60, deadline=None)
@given(convex_polygons(), st.integers(0, 2**31))
def test_inside_ring_agrees_with_geos(verts: np.ndarray, seed: int) -> None:
    ring = tuple((float(x), float(y)) for x, y in verts)
    poly = shapely.Polygon(verts)
    rng = np.random.default_rng(seed)
    lo, hi = verts.min(axis=0) - 1.0, verts.max(axis=0) + 1.0
    mids = 0.5 * (verts + np.roll(verts, -1, axis=0))
    pts = np.concatenate([rng.uniform(lo, hi, (200, 2)), verts, mids])
    answered = 0
    for x, y in pts.tolist():
        got = inside_ring(ring, x, y)
        if got is None:
            continue
        answered += 1
        assert got == bool(shapely.contains_xy(poly, x, y)), (x, y)
    # a random point is answered unless it is level with a vertex or on the ring
    assert answered >= 200


def test_inside_ring_leaves_the_boundary_to_geos() -> None:
    ring = ((0.0, 0.0), (4.0, 0.0), (4.0, 3.0), (0.0, 3.0))
    assert inside_ring(ring, 2.0, 1.5) is True
    assert inside_ring(ring, 5.0, 1.5) is False
    assert inside_ring(ring, 4.0, 1.5) is None  # on an edge
    assert inside_ring(ring, 1.0, 3.0) is None  # level with a vertex (and on an edge)


def test_model_state_at_a_point_equals_the_arrays(nav: StarNavigationFunction) -> None:
    pts = points_around(nav.world, 1500, 3)
    with np.errstate(all="ignore"):
        psi, point, jac, fm = nav.model_state(pts)
    rows = np.concatenate(
        [psi[:, None], point, jac.reshape(-1, 4), fm], axis=1
    )  # (n, 9) in PointState's order
    free = 0
    for row, (x, y) in enumerate(pts.tolist()):
        s = nav.model_state_at(x, y)
        got = np.array([s.psi, s.px, s.py, s.a, s.b, s.c, s.d, s.fx, s.fy])
        want = rows[row]
        np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
        np.testing.assert_array_equal(np.isinf(got), np.isinf(want))
        ok = np.isfinite(want)
        assert np.all(np.abs(got[ok] - want[ok]) <= 1e-12 * np.maximum(np.abs(want[ok]), 1.0))
        free += bool(np.isfinite(want[0]))
        # Dh^-1 grad psi_model as the planner's solve_2x2 gives it
        if np.isfinite(want[0]):
            back = np.linalg.solve(jac[row], fm[row])
            assert np.allclose(s.back(), back, rtol=1e-9, atol=1e-12)
    assert 300 <= free < len(pts)


def test_free_at_equals_is_free() -> None:
    for world in (PROBLEM2, MIXED, BOXED):
        nav = star_navigation_function(world, resolution=40) if world is not PROBLEM2 else None
        if nav is None:
            nav = star_navigation_function(PROBLEM2, lam=128.0, kappa=8.0, resolution=40)
        pts = points_around(world, 800, 4)
        # points on walls and a hair off them too
        walls = star_walls(world).original
        edge = np.concatenate([w.sample_boundary(40) for w in walls])
        pts = np.concatenate([pts, edge, edge + 1e-12, edge - 1e-7])
        want = world.is_free(pts)
        got = [nav._free_at(x, y) for x, y in pts.tolist()]
        np.testing.assert_array_equal(got, want)


def test_point_jet_rules() -> None:
    """PointJet's arithmetic against Jet's on one-element arrays, and NumPy's rules at 0."""
    x, y = point_coordinates(1.5, -0.5)
    expr = ((x * y + 2.0) / (x.square() + 1.0)).sqrt() - (3.0 - y) * 0.25
    xa = Jet(np.array([1.5]), np.ones(1), np.zeros(1))
    ya = Jet(np.array([-0.5]), np.zeros(1), np.ones(1))
    ea = ((xa * ya + 2.0) / (xa.square() + 1.0)).sqrt() - (3.0 - ya) * 0.25
    assert_point_equals_row(expr, ea, 0)
    zero = PointJet(0.0, 1.0, 0.0)
    assert zero.reciprocal().v == math.inf and zero.sqrt().gx == math.inf
    assert math.isnan(PointJet(-1.0, 1.0, 0.0).sqrt().v)


def test_critical_points_are_preimages_of_the_model_ones(nav: StarNavigationFunction) -> None:
    """The certificate's points (Newton on h(q) = p, one point on floats) map by the
    vectorised h onto the model's critical points, strictly inside free space."""
    from motionlab.fields.navigation import navigation_critical_points

    cert = nav.certificate
    assert cert is not None and cert.holds
    model = navigation_critical_points(
        World(
            obstacles=tuple(
                Circle(c, r)
                for c, r in zip(nav.model.centers[1:], nav.model.radii[1:], strict=True)
            ),
            boundary=DiskBoundary(nav.model.centers[0], float(nav.model.radii[0])),
            goal=tuple(nav.goal),
        ),
        nav.kappa,
    ).points
    found = [np.array(p.point) for p in cert.critical_points if p.value != 0.0]
    wanted = [np.array(p.point) for p in model if p.value != 0.0]
    assert len(found) == len(wanted) == nav.obstacle_count
    images = nav.star_map(np.array(found))
    for image in images:
        gaps = [np.hypot(*(image - w)) for w in wanted]
        assert min(gaps) <= 1e-11 * nav.world.scale
    assert np.all(nav.world.clearance(np.array(found)) > 0)


def reference_alpha(vertices: np.ndarray, center: np.ndarray, outer: bool) -> float:
    """The alpha ladder as written before the segment terms were shared between alphas:
    each alpha's own wall and its :func:`radial_slope` on the free rosette points."""
    from motionlab.fields.star.beta import ALPHAS, PolygonFunction, free_rosettes, radial_slope

    ring, rose, _ = free_rosettes(vertices, center, outer)
    for alpha in ALPHAS:
        wall = PolygonFunction(center=center, outer=outer, vertices=ring, alpha=alpha)
        if bool(np.all(radial_slope(wall, rose) > 0)):
            return alpha
    return ALPHAS[-1]


def test_monotone_polygon_picks_the_alpha_of_the_reference_ladder() -> None:
    from motionlab.fields.star.beta import kernel_center, monotone_polygon

    sw = star_walls(PROBLEM2)
    rings = [w for w in sw.walls + tuple(p for ps in sw.pieces.values() for p in ps)]
    picked = [w.alpha for w in rings if hasattr(w, "alpha")]
    assert 0.99 in picked and 0.0 in picked  # both a first and a later rung
    for w in rings:
        if hasattr(w, "alpha"):
            assert w.alpha == reference_alpha(w.vertices, w.center, w.outer)
    # a sliver seen at grazing angles, and a box boundary
    sliver = np.array([[0.0, 0.0], [6.0, 0.0], [6.2, 0.4], [0.0, 0.3]])
    box = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 6.0], [0.0, 6.0]])
    for verts, outer in ((sliver, False), (box, True)):
        c = kernel_center(verts, "test")
        assert monotone_polygon(verts, c, outer).alpha == reference_alpha(verts, c, outer)
