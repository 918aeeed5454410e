"""The star-to-sphere map and the composed navigation function: boundaries onto model
circles, det Dh > 0, derivatives against finite differences and mpmath, the certificate."""

from __future__ import annotations

from typing import Any

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.errors import ParameterError
from motionlab.fields.star.beta import PolygonFunction
from motionlab.fields.star.star_navigation import (
    StarNavigationFunction,
    star_navigation_function,
)
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.worlds import BoxBoundary, World, load_world

from ...budget import examples
from .checks import assert_descents_reach_the_goal, assert_phi_one_on_walls_zero_at_goal
from .mp_reference import mp_map
from .out_of_reach import COMB

WORLD = World(
    obstacles=(
        Polygon([[2, 1], [4, 2], [2, 4]]),
        Polygon([[5, 3.5], [7, 3.5], [7, 5], [5, 5]]),
        Circle((6, 1.5), 0.8),
    ),
    boundary=BoxBoundary([0, 0], [10, 6]),
    start=(0.5, 3),
    goal=(9, 3),
)


@pytest.fixture(scope="module")
def nav() -> StarNavigationFunction:
    return star_navigation_function(WORLD, resolution=60)


def free_points(nav: StarNavigationFunction, n: int, seed: int, margin: float) -> np.ndarray:
    rng = np.random.default_rng(seed)
    pts = rng.uniform([0, 0], [10, 6], (4 * n, 2))
    return pts[WORLD.clearance(pts) > margin][:n]


def test_certificate_holds_and_is_reported(nav: StarNavigationFunction) -> None:
    cert = nav.certificate
    assert cert is not None and cert.holds
    assert (cert.minima, cert.saddles, cert.maxima) == (1, 3, 0)
    assert cert.det_min > 0 and cert.det_margin > 0
    assert cert.boundary_error <= 1e-9
    # lambda was grown by doubling and every smaller one failed a check
    assert all(not t["holds"] for t in nav.trials[:-1])
    assert nav.trials[-1]["lambda"] == nav.lam
    params = nav.parameters()
    assert params["lambda"] == nav.lam and params["kappa"] == nav.kappa
    assert params["certificate"]["holds"] is True


def test_boundaries_map_onto_model_circles(nav: StarNavigationFunction) -> None:
    smap = nav.star_map
    rng = np.random.default_rng(1)
    for i, wall in enumerate(smap.walls):
        pts = wall.sample_boundary(500)
        if hasattr(wall, "vertices"):
            # random points along random edges, beyond the sampled ones
            v = wall.vertices
            k = rng.integers(0, len(v), 200)
            s = rng.uniform(0, 1, (200, 1))
            pts = np.concatenate([pts, v[k] + s * (np.roll(v, -1, axis=0)[k] - v[k])])
        r = np.hypot(*(smap(pts) - smap.centers[i]).T)
        np.testing.assert_allclose(r, smap.radii[i], rtol=0, atol=1e-9 * WORLD.scale)
        phi = nav.value(pts)
        np.testing.assert_allclose(phi, 1.0, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(smap(nav.goal), nav.goal)
    assert nav.value(nav.goal) == 0.0


def test_model_disks_disjoint_and_inside(nav: StarNavigationFunction) -> None:
    c, r = nav.model.centers, nav.model.radii
    for i in range(1, len(r)):
        assert np.hypot(*(c[i] - c[0])) + r[i] < r[0]
        # each model disk lies inside its obstacle
        assert WORLD.clearance(c[i]) < -r[i] + 1e-12
        for j in range(1, i):
            assert np.hypot(*(c[i] - c[j])) > r[i] + r[j]


def test_det_positive_and_phi_in_unit_interval(nav: StarNavigationFunction) -> None:
    pts = free_points(nav, 3000, 2, 1e-6)
    det = np.linalg.det(nav.star_map.jacobian(pts))
    assert np.all(det > 0)
    phi = nav.value(pts)
    assert np.all((phi > 0) & (phi < 1))
    # the image is in the model's free space
    p = nav.star_map(pts)
    c, r = nav.model.centers, nav.model.radii
    assert np.all(np.hypot(*(p - c[0]).T) < r[0])
    for i in range(1, len(r)):
        assert np.all(np.hypot(*(p - c[i]).T) > r[i])


def test_jacobian_against_mpmath(nav: StarNavigationFunction) -> None:
    pts = free_points(nav, 6, 3, 0.05)
    jac = nav.star_map.jacobian(pts)
    with mp.workdps(30):
        for p, j in zip(pts, jac, strict=True):
            x, y = mp.mpf(float(p[0])), mp.mpf(float(p[1]))
            ref = np.array(
                [
                    [
                        float(
                            mp.diff(lambda a, b, k=k: mp_map(nav.star_map.star, a, b)[k], (x, y), d)
                        )
                        for d in ((1, 0), (0, 1))
                    ]
                    for k in range(2)
                ]
            )
            value = mp_map(nav.star_map.star, x, y)
            np.testing.assert_allclose(nav.star_map(p), [float(v) for v in value], rtol=1e-12)
            np.testing.assert_allclose(j, ref, rtol=1e-9, atol=1e-10)


def test_derivatives_against_finite_differences(nav: StarNavigationFunction) -> None:
    pts = free_points(nav, 200, 4, 0.2)
    e = 1e-6
    for f, grad, hess in (
        (nav.value, nav.gradient, nav.hessian),
        (nav.psi, nav.psi_gradient, nav.psi_hessian),
    ):
        g, h = grad(pts), hess(pts)
        for k in range(2):
            d = np.zeros(2)
            d[k] = e
            fd = (f(pts + d) - f(pts - d)) / (2 * e)
            scale_g = np.max(np.abs(g), axis=-1)
            np.testing.assert_allclose(g[:, k], fd, rtol=1e-5, atol=1e-6 * np.max(scale_g))
            fdh = (grad(pts + d) - grad(pts - d)) / (2 * e)
            scale_h = np.max(np.abs(h))
            np.testing.assert_allclose(h[:, :, k], fdh, rtol=1e-4, atol=1e-5 * scale_h)


def test_critical_points_are_critical_and_classified(nav: StarNavigationFunction) -> None:
    cert = nav.certificate
    assert cert is not None
    points = cert.critical_points
    assert points[0].kind == "minimum" and points[0].point == tuple(WORLD.goal)
    for p in points[1:]:
        q = np.array(p.point)
        assert WORLD.clearance(q) > 0
        g = nav.psi_gradient(q)
        assert np.hypot(*g) <= 1e-6 * np.max(np.abs(nav.psi_hessian(q)))
        eig = np.linalg.eigvalsh(nav.psi_hessian(q))
        assert eig[0] < 0 < eig[1]
        assert 0 < p.value < 1


def test_budget_spent_is_a_status_not_a_guess() -> None:
    nav = star_navigation_function(WORLD, resolution=30, lambda_max=4e-3)
    assert nav.certificate is not None and not nav.certificate.holds
    assert [t["lambda"] for t in nav.trials] == [1e-3, 2e-3, 4e-3]


def test_outside_the_method_reach() -> None:
    from motionlab.worlds import PolygonBoundary

    world = World(boundary=PolygonBoundary(COMB), goal=(4.5, 2.5))
    with pytest.raises(ParameterError, match=r"boundary.*not star-shaped"):
        star_navigation_function(world, lam=1.0, kappa=2)
    ring = Polygon([[2, 1], [8, 1], [8, 5], [2, 5]], holes=[[[3, 2], [7, 2], [7, 4], [3, 4]]])
    world = World(obstacles=(ring,), boundary=BoxBoundary([0, 0], [10, 6]), goal=(5, 3))
    with pytest.raises(ParameterError, match=r"obstacles\[0\].*goal lies in hole 0"):
        star_navigation_function(world, lam=1.0, kappa=2)
    with pytest.raises(ParameterError, match="bounded workspace"):
        star_navigation_function(World(obstacles=(ring,), goal=(9, 9)), lam=1.0)
    with pytest.raises(ParameterError, match="lambda"):
        star_navigation_function(WORLD, lam=-1.0, kappa=2)


def test_one_build_per_world_and_parameters() -> None:
    """Worlds are hashable and the function immutable: plan and field of one world in
    one process share the function built (and certified) once."""
    import motionlab as ml

    first = star_navigation_function(WORLD, resolution=60)
    assert star_navigation_function(WORLD, resolution=60) is first
    field = ml.field("navigation", WORLD)
    plan = ml.plan("navigation", WORLD, max_steps=5)
    assert plan.params["lam"] == field.implementation.lam
    assert star_navigation_function(WORLD) is field.implementation
    # an argument that cannot be a cache key still gets the clean error
    with pytest.raises(ParameterError, match="lambda"):
        star_navigation_function(WORLD, lam=[1.0])  # type: ignore[arg-type]


def test_phi_one_on_walls_zero_at_goal(nav: StarNavigationFunction) -> None:
    assert_phi_one_on_walls_zero_at_goal(nav, WORLD)


def test_descents_from_random_free_starts_reach_the_goal(nav: StarNavigationFunction) -> None:
    """Every seeded random free start reaches the goal (from these 30 the workspace-gradient
    rule brought 11 there in 3000 steps; the others crept along the walls)."""
    starts = free_points(nav, examples(30), 11, 1e-3 * WORLD.scale)
    assert_descents_reach_the_goal(WORLD, nav, starts)


@st.composite
def worlds_and_near_points(draw: st.DrawFn) -> tuple[Any, np.ndarray, np.ndarray, float]:
    """A random polygon world (convex and not), a centre (a vertex, or anywhere: free,
    inside an obstacle or outside the box) and points within ``reach`` of it, some on
    its rays toward every vertex (along the edges, from a vertex)."""
    from motionlab.worlds.random import random_polygon_world

    seed = draw(st.integers(0, 2**32 - 1))
    world = random_polygon_world(seed, n_obstacles=(1, 4), nonconvex_fraction=0.5)
    rng = np.random.default_rng(seed)
    vertices = np.concatenate([np.asarray(o.vertices, dtype=float) for o in world.obstacles])
    x0, y0, x1, y1 = world.bounds()
    kind = draw(st.sampled_from(["vertex", "anywhere"]))
    if kind == "vertex":
        center = vertices[draw(st.integers(0, len(vertices) - 1))]
    else:
        center = rng.uniform([x0 - 1, y0 - 1], [x1 + 1, y1 + 1])
    reach = draw(st.floats(1e-6, 3.0))
    radii = reach * rng.uniform(0.0, 1.0, 300)
    angles = rng.uniform(0.0, 2.0 * np.pi, 300)
    points = center + radii[:, None] * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    # points on the rays from the centre through its neighbours (on an edge, if a vertex)
    ahead = vertices - center
    gaps = np.hypot(*ahead.T)
    toward = ahead[gaps > 0] / gaps[gaps > 0, None]
    along = center + (reach * rng.uniform(0.0, 1.0, (len(toward), 1))) * toward
    return world, center, np.concatenate([points, along]), reach


@settings(max_examples=examples(60), deadline=None)
@given(worlds_and_near_points())
def test_rosettes_free_test_is_the_world_clearance_test(case: tuple[Any, Any, Any, float]) -> None:
    """The samples' free test, each wall measured only where it may decide it
    (clearance_exceeds, as _free_boxes uses it), keeps exactly the points the world's
    clearance keeps: points round a vertex, within reach of it."""
    from motionlab.fields.star.star_navigation import FREE_MARGIN
    from motionlab.geometry.collision import clearance_exceeds

    world, _, points, _ = case
    want = world.clearance(points) > FREE_MARGIN * world.scale
    np.testing.assert_array_equal(clearance_exceeds(world, points, FREE_MARGIN * world.scale), want)


def test_rosettes_are_the_vertices_free_points_by_the_world_clearance() -> None:
    """Problem 2's certificate rosettes, for several grids: the free points of every
    rosette by the world's own clearance, in order."""
    from motionlab.fields.star.star_navigation import (
        FREE_MARGIN,
        ROSETTE_DIRECTIONS,
        ROSETTE_RADII,
        _cells_and_rosettes,
        star_walls,
    )

    world = load_world("examples/problem2_polygons.yaml")
    walls = star_walls(world).original
    x0, y0, x1, y1 = world.bounds()
    angles = np.linspace(0.0, 2.0 * np.pi, ROSETTE_DIRECTIONS, endpoint=False)
    dirs = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    for n in (16, 64, 160):
        delta = max(x1 - x0, y1 - y0) / n
        radii = np.geomspace(1e-7 * world.scale, delta, ROSETTE_RADII)
        every = np.concatenate(
            [
                (v + radii[:, None, None] * dirs[None]).reshape(-1, 2)
                for w in walls
                if isinstance(w, PolygonFunction)
                for v in w.vertices
            ]
        )
        want = every[world.clearance(every) > FREE_MARGIN * world.scale]
        _, rosettes = _cells_and_rosettes(world, walls, n)
        np.testing.assert_array_equal(rosettes[0], want)
