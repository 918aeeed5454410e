"""Problem 2's world (a box, a triangle, a quadrilateral, a U, a pentagon): why its map
folded, and that the certificate now holds."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

import motionlab as ml
from motionlab.fields.field import Field
from motionlab.fields.star.beta import (
    PolygonFunction,
    drop_collinear,
    monotone_polygon,
    radial_slope,
)
from motionlab.fields.star.star_navigation import StarNavigationFunction, star_navigation_function
from motionlab.planners.result import Status
from motionlab.planners.star_navigation import star_navigation_descent
from motionlab.worlds import load_world

from ...budget import count
from .checks import (
    assert_descents_reach_the_goal,
    assert_phi_one_on_walls_zero_at_goal,
    random_free_starts,
)

WORLD = load_world("examples/problem2_polygons.yaml")
# The U's root piece as the decomposition cuts it: an L, with a vertex at (13.5, 7.5)
# between two collinear edges (the chord to the leaf and the rest of x = 13.5).
L_ROOT = np.array(
    [[13.5, 7.5], [13.5, 4.5], [11, 4.5], [11, 3], [15, 3], [15, 9], [13.5, 9]], dtype=float
)
L_CENTER = np.array([14.25, 3.75])


def rosettes(ring: np.ndarray, radii: np.ndarray, n: int = 1440) -> np.ndarray:
    """Points round every vertex of ``ring``, outside it by more than rounding."""
    angles = np.linspace(0, 2 * np.pi, n, endpoint=False)
    dirs = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    pts = (ring[:, None, None] + radii[None, :, None, None] * dirs[None, None]).reshape(-1, 2)
    poly = shapely.Polygon(ring)
    keep = shapely.distance(poly, shapely.points(pts)) > 1e-9
    return pts[keep]


def test_collinear_vertices_are_merged() -> None:
    assert drop_collinear(L_ROOT).tolist() == [
        [13.5, 4.5],
        [11, 4.5],
        [11, 3],
        [15, 3],
        [15, 9],
        [13.5, 9],
    ]
    square = np.array([[0, 0], [1, 0], [2, 0], [2, 2], [1, 2], [0, 2], [0, 1]], float)
    assert len(drop_collinear(square)) == 4
    # a spike back along an edge is a corner, not a straight vertex
    spike = np.array([[0, 0], [2, 0], [1, 0], [1, 1]], float)
    assert len(drop_collinear(spike)) == 4


def test_r0_conjunction_folds_at_a_grazing_corner_and_the_chosen_alpha_does_not() -> None:
    # Seen from the root's centre the corner (15, 9) is grazed at about 8 degrees:
    # R_0's beta decreases along those rays beside the edge x = 15, at every scale,
    # which made det Dh < 0 there for every lambda.
    pts = rosettes(drop_collinear(L_ROOT), np.geomspace(1e-6, 0.3, 10))
    r0 = PolygonFunction(center=L_CENTER, outer=False, vertices=L_ROOT)
    assert np.min(radial_slope(r0, pts)) < 0
    chosen = monotone_polygon(L_ROOT, L_CENTER, False)
    assert chosen.alpha > 0
    assert np.min(radial_slope(chosen, pts)) > 0
    # R_alpha keeps the zero set: zero on the boundary, signs inside and out
    on = chosen.sample_boundary_normals(200)[0]
    assert np.max(np.abs(chosen.value(on))) <= 1e-12
    inside = np.array([[14.5, 6.0], [12.0, 3.5]])
    assert np.all(chosen.value(inside) < 0) and np.all(chosen.value(pts) > 0)
    # against the exact distance: beta is a first-order distance next to an edge
    near = np.array([[15 + 1e-5, 6.0], [12.0, 4.5 + 1e-5]])
    np.testing.assert_allclose(chosen.value(near), 1e-5, rtol=1e-4)


def test_convex_polygons_keep_r0() -> None:
    tri = np.array([[3, 3], [6, 4.5], [3, 8]], float)
    wall = monotone_polygon(tri, np.array([4.0, 5.0]), False)
    assert wall.alpha == 0.0


@pytest.fixture(scope="module")
def nav() -> StarNavigationFunction:
    # the world file's lambda and kappa (64 still folds next to the box corner (0, 12))
    nav = WORLD.navigation
    assert nav is not None and (nav.lam, nav.kappa) == (128.0, 8.0)
    return star_navigation_function(WORLD, lam=nav.lam, kappa=nav.kappa, resolution=60)


def test_problem2_certificate_holds(nav: StarNavigationFunction) -> None:
    cert = nav.certificate
    assert cert is not None and cert.holds
    assert (cert.minima, cert.saddles, cert.maxima) == (1, 4, 0)
    assert cert.det_min > 0 and cert.det_margin > 0
    assert cert.boundary_error <= 1e-9


def test_problem2_det_positive_on_random_free_points(nav: StarNavigationFunction) -> None:
    rng = np.random.default_rng(7)
    pts = rng.uniform([0, 0], [20, 12], (6000, 2))
    pts = pts[WORLD.clearance(pts) > 1e-9][:3000]
    jac = nav.star_map.jacobian(pts)
    assert np.all(np.linalg.det(jac) > 0)
    phi = nav.value(pts)
    assert np.all((phi > 0) & (phi < 1))


def test_problem2_descent_from_the_shipped_start_reaches_the_goal(
    nav: StarNavigationFunction,
) -> None:
    result = star_navigation_descent(WORLD, nav=nav)
    assert result.status is Status.REACHED
    assert result.info["certified"] is True
    path = result.path
    assert np.all(WORLD.clearance(path) > 0)
    assert np.all(np.diff(nav.psi(path)) < 0)
    assert np.hypot(*(path[-1] - np.array(WORLD.goal))) <= result.params["tol"]
    # never shorter than the exact shortest path (Dijkstra on the visibility graph)
    shortest = ml.plan("shortest", WORLD)
    assert result.length >= shortest.length


def test_problem2_morse_count_through_the_field_api(nav: StarNavigationFunction) -> None:
    fld = Field("navigation", WORLD, nav)
    found = ml.critical_points(fld)
    assert found.morse is not None and found.morse.holds
    assert (found.morse.minima, found.morse.saddles, found.morse.maxima) == (1, 4, 0)
    assert found.points[0].kind == "minimum" and found.points[0].point == WORLD.goal
    for p in found.of_kind("saddle"):
        q = np.array(p.point)
        g = nav.psi_gradient(q)
        assert np.hypot(*g) <= 1e-6 * np.max(np.abs(nav.psi_hessian(q)))
    params = fld.parameters()
    assert params["lam"] == 128.0 and params["certificate"]["holds"] is True


def test_problem2_phi_one_on_walls_zero_at_goal(nav: StarNavigationFunction) -> None:
    assert_phi_one_on_walls_zero_at_goal(nav, WORLD)


# Starts (of the benchmark's seeded 100) from which the workspace-gradient rule did not
# reach the goal in 3000 steps (crept along the U or the pentagon, or stalled on a wall):
# the model-direction rule (planners.star_navigation.descend_starts) reaches it.
CREPT = np.array(
    [[15.155, 5.969], [15.159, 6.153], [10.586, 9.429], [9.999, 8.929], [10.149, 9.476]]
)


def test_problem2_descents_that_crept_now_reach_the_goal(nav: StarNavigationFunction) -> None:
    assert_descents_reach_the_goal(WORLD, nav, CREPT)


def test_problem2_descents_from_random_free_starts_reach_the_goal(
    nav: StarNavigationFunction,
) -> None:
    """Every seeded random free start reaches the goal along a free path with psi strictly
    decreasing (10 under CI, the issue's 1000 under HYPOTHESIS_PROFILE=deep). Before each
    purge had its own lambda and the descent its Newton-corrected steps, 168 of the
    benchmark's first 200 did (the others crept into the U's top arm's corners)."""
    starts = random_free_starts(WORLD, count(10, 1000), 3)
    assert nav.star_map.purges[0].lam == 2.0
    assert_descents_reach_the_goal(WORLD, nav, starts, max_steps=5000)
