"""The fast evaluation paths against the reference ones: all walls' betas evaluated
together (closed-form conjunction partials, chunked points) against each wall's own
generic-jet ``beta``, and the composed function built on either, on random points."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from motionlab.fields.star import beta as beta_module
from motionlab.fields.star import star_map as star_map_module
from motionlab.fields.star import trees as trees_module
from motionlab.fields.star.beta import wall_jets
from motionlab.fields.star.jet import Jet
from motionlab.fields.star.star_navigation import star_navigation_function, star_walls
from motionlab.worlds import load_world

from .test_beta import convex_polygons, polygon_wall

WORLD = load_world("examples/problem2_polygons.yaml")
PARTS = ("v", "gx", "gy", "hxx", "hxy", "hyy")


def reference_wall_jets(walls: tuple, points: np.ndarray, second: bool = True) -> list[Jet]:
    """Each wall's own :meth:`jet`: the generic-jet path the fast one must equal."""
    with np.errstate(all="ignore"):
        return [w.jet(np.asarray(points, dtype=float), second) for w in walls]


def assert_jets_close(fast: list[Jet], slow: list[Jet], second: bool) -> None:
    for f, s in zip(fast, slow, strict=True):
        # the values come from the same floating-point operations: equal
        np.testing.assert_array_equal(f.v, s.v)
        for name in PARTS[1:] if second else PARTS[1:3]:
            a, b = getattr(f, name), getattr(s, name)
            scale = np.maximum(np.abs(b), 1.0)
            assert np.all(np.abs(a - b) <= 1e-12 * scale), name


def random_points(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = WORLD.bounds()
    return rng.uniform([x0, y0], [x1, y1], (n, 2))


@pytest.mark.parametrize("second", [True, False])
def test_problem2_walls_fast_equals_reference(second: bool) -> None:
    sw = star_walls(WORLD)
    walls = sw.walls + tuple(p for pieces in sw.pieces.values() for p in pieces)
    pts = random_points(3000, 11)  # inside and outside obstacles alike
    assert_jets_close(
        wall_jets(walls, pts, second), reference_wall_jets(walls, pts, second), second
    )
    # the points' own shape is kept
    grid = pts[:12].reshape(3, 4, 2)
    jets = wall_jets(walls, grid, second)
    assert all(j.v.shape == (3, 4) for j in jets)


@given(st.lists(convex_polygons(), min_size=1, max_size=4), st.integers(0, 2**31))
def test_random_polygons_fast_equals_reference(polys: list, seed: int) -> None:
    walls = tuple(polygon_wall(p) for p in polys)
    rng = np.random.default_rng(seed)
    pts = rng.uniform(-8, 8, (200, 2))
    assert_jets_close(wall_jets(walls, pts, True), reference_wall_jets(walls, pts, True), True)


def test_problem2_function_fast_equals_reference(monkeypatch: pytest.MonkeyPatch) -> None:
    nav = star_navigation_function(WORLD, lam=128.0, kappa=8.0, resolution=40)
    rng = np.random.default_rng(3)
    pts = random_points(12000, 5)
    pts = pts[WORLD.clearance(pts) > 1e-6][: 5000 + int(rng.integers(0, 100))]
    fast = nav.evaluate(pts)
    fast_psi_grad = nav.psi_gradient(pts)
    monkeypatch.setattr(star_map_module, "wall_jets", reference_wall_jets)
    monkeypatch.setattr(trees_module, "wall_jets", reference_wall_jets)
    assert beta_module.wall_jets is not reference_wall_jets
    slow = nav.evaluate(pts)
    np.testing.assert_allclose(fast.value, slow.value, rtol=1e-12, atol=0)
    np.testing.assert_allclose(
        fast.gradient, slow.gradient, rtol=1e-12, atol=1e-12 * np.max(np.abs(slow.gradient))
    )
    np.testing.assert_allclose(
        fast.hessian, slow.hessian, rtol=1e-12, atol=1e-12 * np.max(np.abs(slow.hessian))
    )
    np.testing.assert_allclose(
        fast_psi_grad, nav.psi_gradient(pts), rtol=1e-12, atol=1e-12 * np.max(np.abs(fast_psi_grad))
    )


def test_problem2_certificate_fast_equals_reference(monkeypatch: pytest.MonkeyPatch) -> None:
    """The whole build (walls' alphas, det Dh check, boundary check, critical points) on
    the fast wall evaluation and on each wall's own generic jet: the same certificate."""
    from motionlab.fields.star import star_navigation as nav_module
    from motionlab.fields.star.star_navigation import build_star_navigation_function

    fast = build_star_navigation_function(WORLD, lam=128.0, kappa=8.0, resolution=40)
    for module in (beta_module, star_map_module, trees_module, nav_module):
        monkeypatch.setattr(module, "wall_jets", reference_wall_jets)
    slow = build_star_navigation_function(WORLD, lam=128.0, kappa=8.0, resolution=40)
    a, b = fast.certificate, slow.certificate
    assert a is not None and b is not None and a.holds and b.holds
    assert (a.lam, a.kappa, a.samples, a.spacing) == (b.lam, b.kappa, b.samples, b.spacing)
    assert (a.minima, a.saddles, a.maxima) == (b.minima, b.saddles, b.maxima) == (1, 4, 0)
    assert a.det_min == pytest.approx(b.det_min, rel=1e-12, abs=0)
    # the margin is det - 2 |grad det| r: a difference of numbers of order det_min,
    # equal to 1e-12 of them
    assert abs(a.det_margin - b.det_margin) <= 1e-12 * b.det_min
    assert a.boundary_error <= 1e-9 and abs(a.boundary_error - b.boundary_error) <= 1e-12
    scale = WORLD.scale
    for p, q in zip(a.critical_points, b.critical_points, strict=True):
        assert p.kind == q.kind
        assert np.hypot(*np.subtract(p.point, q.point)) <= 1e-12 * scale
        assert p.value == pytest.approx(q.value, rel=1e-12, abs=1e-300)


def test_boundary_error_in_one_evaluation_is_the_per_wall_number() -> None:
    """Every wall's boundary samples mapped together: the largest error of mapping each
    wall's samples on their own, bit for bit (problem 2's U is a purged tree)."""
    from motionlab.fields.star.star_navigation import _boundary_error

    nav = star_navigation_function(WORLD, lam=128.0, kappa=8.0, resolution=40)
    original = star_walls(WORLD).original
    per_wall = []
    for i, wall in enumerate(original):
        hb = nav.star_map(wall.sample_boundary(160))
        r = np.hypot(*(hb - nav.star_map.centers[i]).T)
        per_wall.append(float(np.max(np.abs(r - nav.star_map.radii[i]))) / WORLD.scale)
    assert _boundary_error(nav.star_map, original, 160, WORLD.scale) == max(per_wall)
    assert 0.0 < max(per_wall) <= 1e-9


@pytest.mark.parametrize("chunk", [1000, 4096, 100_000])
def test_composed_map_in_chunks_is_the_one_pass_numbers(
    monkeypatch: pytest.MonkeyPatch, chunk: int
) -> None:
    """ComposedMap.jets evaluates CHUNK points per pass: any chunking gives the numbers
    of one pass over every point, bit for bit (problem 2: a purge, then the star map)."""
    from motionlab.fields.star import star_navigation as module

    nav = star_navigation_function(WORLD, lam=128.0, kappa=8.0, resolution=40)
    pts = random_points(9000, 8)
    pts = pts[WORLD.clearance(pts) > 0]
    monkeypatch.setattr(module, "CHUNK", chunk)
    with np.errstate(all="ignore"):
        ours = nav.star_map.jets(pts, second=True)
        whole = nav.star_map._jets(pts, True, None)
    for a, b in zip(ours, whole, strict=True):
        for name in PARTS:
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
