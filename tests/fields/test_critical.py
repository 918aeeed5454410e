"""The generic critical-point finder against fields whose critical points are known."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.ndimage import maximum_filter, minimum_filter
from scipy.optimize import brentq

from motionlab.errors import ParameterError
from motionlab.fields.critical import _ring_extreme, find_critical_points, root_near
from motionlab.fields.potential import PotentialField
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.worlds import PotentialParams, World, load_world

from ..budget import examples
from ..sphere_worlds import sphere_worlds


def everywhere(pts: np.ndarray) -> np.ndarray:
    return np.ones(np.asarray(pts).shape[:-1], dtype=bool)


@settings(max_examples=examples(25))
@given(
    st.floats(0.5, 2.0),
    st.floats(0.5, 2.0),
    st.floats(1.0, 2.5),
    st.floats(1.0, 2.5),
    st.floats(0, 2 * np.pi),
    st.floats(0, 2 * np.pi),
)
def test_separable_cosines_every_critical_point_found(
    amp_x: float, amp_y: float, kx: float, ky: float, px: float, py: float
) -> None:
    # f = A cos(kx x + px) + B cos(ky y + py): critical exactly where both sines vanish,
    # x = (i pi - px)/kx, y = (j pi - py)/ky; f_xx = -A kx^2 (-1)^i, f_yy = -B ky^2 (-1)^j.
    region = (-3.0, -2.0, 3.0, 2.5)

    def value(p: np.ndarray) -> np.ndarray:
        p = np.asarray(p)
        return amp_x * np.cos(kx * p[..., 0] + px) + amp_y * np.cos(ky * p[..., 1] + py)

    def gradient(p: np.ndarray) -> np.ndarray:
        p = np.asarray(p)
        gx = -amp_x * kx * np.sin(kx * p[..., 0] + px)
        gy = -amp_y * ky * np.sin(ky * p[..., 1] + py)
        return np.stack([gx, gy], axis=-1)

    def hessian(p: np.ndarray) -> np.ndarray:
        p = np.asarray(p)
        hxx = -amp_x * kx**2 * np.cos(kx * p[..., 0] + px)
        hyy = -amp_y * ky**2 * np.cos(ky * p[..., 1] + py)
        zero = np.zeros_like(hxx)
        return np.stack([np.stack([hxx, zero], -1), np.stack([zero, hyy], -1)], -2)

    expected = []
    for i in range(-10, 12):
        x = (i * np.pi - px) / kx
        for j in range(-10, 12):
            y = (j * np.pi - py) / ky
            # Keep the box edges clear of critical points (a root on the edge is ambiguous).
            near_x = min(abs(x - region[0]), abs(x - region[2]))
            near_y = min(abs(y - region[1]), abs(y - region[3]))
            if region[0] <= x <= region[2] and region[1] <= y <= region[3]:
                assume(near_x > 1e-6 and near_y > 1e-6)
                sx, sy = -amp_x * (-1) ** i, -amp_y * (-1) ** j
                kind = (
                    "minimum" if sx > 0 and sy > 0 else "maximum" if sx < 0 and sy < 0 else "saddle"
                )
                expected.append((x, y, kind))
    # Shortest length of change: a quarter period of the faster cosine.
    scale = 0.5 * np.pi / max(kx, ky)
    found = find_critical_points(value, gradient, hessian, region, everywhere, scale)
    assert len(found) == len(expected)
    for wx, wy, wk in expected:
        match = min(found, key=lambda c: np.hypot(c.point[0] - wx, c.point[1] - wy))
        assert abs(match.point[0] - wx) <= 1e-10 and abs(match.point[1] - wy) <= 1e-10
        assert match.kind == wk


def test_close_minimum_saddle_pair_inside_one_cell() -> None:
    # f = x^3 - eps^2 x + y^2: a saddle at x = -eps/sqrt3 and a minimum at +eps/sqrt3,
    # 0.0115 apart in a grid of spacing 0.125: indices +1 and -1 cancel in one cell's
    # winding number, so only the gradient-norm seeds can find them.
    eps = 0.01

    def value(p: np.ndarray) -> np.ndarray:
        return p[..., 0] ** 3 - eps**2 * p[..., 0] + p[..., 1] ** 2

    def gradient(p: np.ndarray) -> np.ndarray:
        return np.stack([3 * p[..., 0] ** 2 - eps**2, 2 * p[..., 1]], axis=-1)

    def hessian(p: np.ndarray) -> np.ndarray:
        hxx = 6 * p[..., 0]
        zero = np.zeros_like(hxx)
        return np.stack([np.stack([hxx, zero], -1), np.stack([zero, 2 + zero], -1)], -2)

    found = find_critical_points(
        value, gradient, hessian, (-1.03, -1.01, 0.97, 0.99), everywhere, 1.0
    )
    x0 = eps / np.sqrt(3)
    # The grid cell [-0.03, 0.095] x [-0.01, 0.115] holds both: its winding number is 0.
    loop = np.array([(-0.03, -0.01), (0.095, -0.01), (0.095, 0.115), (-0.03, 0.115)])
    angles = np.arctan2(*gradient(loop).T[::-1])
    turns = np.angle(np.exp(1j * (np.roll(angles, -1) - angles)))
    assert abs(turns.sum()) < 1e-9
    assert [c.kind for c in sorted(found, key=lambda c: c.point)] == ["saddle", "minimum"]
    kinds = {c.kind: c.point for c in found}
    assert abs(kinds["minimum"][1]) <= 1e-10 and abs(kinds["saddle"][1]) <= 1e-10
    assert abs(kinds["minimum"][0] - x0) <= 1e-10 and abs(kinds["saddle"][0] + x0) <= 1e-10


def test_gaussian_sum_matches_brute_force_newton() -> None:
    rng = np.random.default_rng(11)
    centres = rng.uniform(-3, 3, size=(5, 2))
    weights = rng.choice([-1.0, 1.0], 5) * rng.uniform(0.5, 2.0, 5)
    s = 0.9

    def parts(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        diff = np.asarray(p)[..., None, :] - centres
        e = weights * np.exp(-np.einsum("...ck,...ck->...c", diff, diff) / (2 * s * s))
        return diff, e

    def value(p: np.ndarray) -> np.ndarray:
        return parts(p)[1].sum(axis=-1)

    def gradient(p: np.ndarray) -> np.ndarray:
        diff, e = parts(p)
        return -np.einsum("...c,...ck->...k", e, diff) / s**2

    def hessian(p: np.ndarray) -> np.ndarray:
        diff, e = parts(p)
        outer = np.einsum("...ck,...cl->...ckl", diff, diff) / s**4 - np.eye(2) / s**2
        return np.einsum("...c,...ckl->...kl", e, outer)

    region = (-4.0, -4.0, 4.0, 4.0)
    found = find_critical_points(value, gradient, hessian, region, everywhere, s)
    # Reference: plain damped Newton from every node of a finer grid, all at once.
    xs = np.linspace(-4, 4, 129)
    x = np.stack(np.meshgrid(xs, xs, indexing="ij"), axis=-1).reshape(-1, 2)
    for _ in range(60):
        step = np.linalg.solve(hessian(x), gradient(x)[..., None])[..., 0]
        x = x - np.clip(step, -0.2, 0.2)
    ok = (np.linalg.norm(gradient(x), axis=1) < 1e-12) & np.all(np.abs(x) <= 4, axis=1)
    roots = np.unique(np.round(x[ok], 6), axis=0)
    assert len(roots) >= 5  # minima, maxima and saddles between them
    assert len(found) == len(roots)
    for q in roots:
        assert min(np.linalg.norm(np.asarray(c.point) - q) for c in found) <= 2e-6
    for c in found:
        eig = np.linalg.eigvalsh(hessian(np.asarray(c.point)))
        assert c.kind == ("minimum" if eig[0] > 0 else "maximum" if eig[1] < 0 else "saddle")


def test_problem3_critical_points(examples_dir) -> None:
    world: World = load_world(examples_dir / "problem3_potential.yaml")
    field = PotentialField.from_world(world)

    def free(p: np.ndarray) -> np.ndarray:
        return np.asarray(world.clearance(p) > 0)

    found = find_critical_points(
        field.value, field.gradient, field.hessian, (-2, -2, 8, 3), free, field.length_scale
    )
    assert [c.kind for c in found] == ["minimum", "saddle"]
    goal, saddle = found
    assert goal.point == pytest.approx((0.0, 0.0), abs=1e-12) and goal.value <= 1e-24
    # The goal lies on the obstacle's Q* shell (its distance to the disk is 1 = Q*):
    # the repulsion's second derivative jumps there, from eta / Q*^4 = 1 inside the
    # shell to 0 outside, so no Hessian exists and the minimum is not smooth.
    assert world.clearance(np.array([0.0, 0.0])) == pytest.approx(1.0, abs=1e-15)
    assert goal.smooth is False and all(np.isnan(goal.eigenvalues))
    assert saddle.smooth is True
    # On the axis beyond the obstacle (d > d* = 1, D = x - 3 < Q* = 1) grad U = 0 reads
    # 1 = (1/D - 1)/D^2, i.e. D^3 + D - 1 = 0: its one real root, independently.
    real = [r.real for r in np.roots([1, 0, 1, -1]) if abs(r.imag) < 1e-12]
    assert saddle.point[0] == pytest.approx(3 + real[0], abs=1e-10)
    assert abs(saddle.point[1]) <= 1e-10
    assert saddle.point[0] == pytest.approx(3.6823, abs=5e-5)
    # Why a saddle: along the axis it is a minimum of the 1-D restriction (the conic
    # attraction pulls left at a constant rate, the repulsion's push grows toward the
    # obstacle: d2U/dx2 > 0). Across the axis the repulsion, whose level sets are circles
    # round the obstacle's centre, pushes the point round the obstacle: its transverse
    # curvature f'(D)/|q - c| < 0 beats the conic attraction's zeta d*/d > 0, so
    # d2U/dy2 < 0. One positive and one negative eigenvalue: a saddle.
    lo, hi = saddle.eigenvalues
    assert lo < 0 < hi
    h = field.hessian(np.array(saddle.point))
    d_star_zeta_over_d = 1.0 / saddle.point[0]
    dd = saddle.point[0] - 3
    f1 = -(1 / dd - 1) / dd**2
    assert h[1, 1] == pytest.approx(d_star_zeta_over_d + f1 / (dd + 1), rel=1e-12)
    assert h[1, 1] < 0 < h[0, 0]


def test_bad_region_and_scale() -> None:
    with pytest.raises(ParameterError, match="region"):
        find_critical_points(np.sum, np.sum, np.sum, (1, 0, 0, 1), everywhere, 1.0)
    with pytest.raises(ParameterError, match="length_scale"):
        find_critical_points(np.sum, np.sum, np.sum, (0, 0, 1, 1), everywhere, 0.0)
    with pytest.raises(ParameterError, match="at most"):
        find_critical_points(np.sum, np.sum, np.sum, (0, 0, 1, 1), everywhere, 1e-5)


def _potential_points(world: World, region: tuple[float, float, float, float]):
    field = PotentialField.from_world(world)

    def free(p: np.ndarray) -> np.ndarray:
        return np.asarray(world.clearance(p) > 0)

    return find_critical_points(
        field.value, field.gradient, field.hessian, region, free, field.length_scale
    )


@settings(max_examples=examples(40))
@given(st.integers(1, 6), st.integers(0, 10_000))
def test_morse_count_on_random_circle_worlds(n: int, seed: int) -> None:
    # The free plane minus n disjoint disks has Euler characteristic 1 - n; the
    # potential is proper (infinite at the obstacles and at infinity), so by Morse
    # theory #minima - #saddles + #maxima = 1 - n. A missed critical point breaks it.
    # Outside every Q* range the gradient is the attraction's, zero only at the goal,
    # so the box below holds them all.
    rng = np.random.default_rng(seed)
    circles: list[Circle] = []
    while len(circles) < n:
        c, r = rng.uniform(-4, 4, 2), float(rng.uniform(0.4, 1.2))
        if np.hypot(*c) > r + 0.2 and all(
            np.hypot(*(c - o.center_array)) > r + o.radius + 0.2 for o in circles
        ):
            circles.append(Circle(tuple(c), r))
    eta = float(rng.uniform(0.3, 2.0))
    q = float(rng.uniform(0.5, 1.5))
    world = World(obstacles=circles, goal=(0.0, 0.0), potential=PotentialParams(eta=eta, q_star=q))
    box = (-5.5 - q, -5.5 - q, 5.5 + q, 5.5 + q)
    found = _potential_points(world, box)
    kinds = [c.kind for c in found]
    assert kinds.count("minimum") - kinds.count("saddle") + kinds.count("maximum") == 1 - n
    assert kinds.count("maximum") == 0  # a repulsion-plus-attraction sum has no maxima here


def test_kink_minimum_in_a_hole_corner() -> None:
    # Goal far below-left of a square hole: the minimum inside the hole lies on the
    # hole's diagonal from corner (6, 1), where the distance has a kink (two walls tie),
    # so the gradient never vanishes there. On the diagonal q = (6 + t, 1 + t), D = t and
    # U(t) is smooth: its minimiser (a root of dU/dt, independently) is the kink minimum,
    # which the finder locates from values alone: to ~sqrt(eps), not 1e-10.
    frame = Polygon([(5, 0), (9, 0), (9, 4), (5, 4)], holes=[[(6, 1), (6, 3), (8, 3), (8, 1)]])
    params = PotentialParams(zeta=1.0, d_star=2.0, eta=1.0, q_star=0.8)
    world = World(obstacles=[frame], goal=(1.5, -3.0), potential=params)
    found = [c for c in _potential_points(world, (5.5, 0.5, 8.5, 3.5)) if c.kind == "minimum"]
    assert len(found) == 1 and found[0].smooth is False

    def du_diag(t: float) -> float:
        vx, vy = 4.5 + t, 4.0 + t  # q - goal; d* zeta = 2 on the conic part
        return 2.0 * (vx + vy) / np.hypot(vx, vy) - (1 / t - 1 / 0.8) / t**2

    t = brentq(du_diag, 0.1, 0.79, xtol=1e-15)
    np.testing.assert_allclose(found[0].point, [6 + t, 1 + t], atol=5e-8)
    u = 2.0 * np.hypot(4.5 + t, 4.0 + t) - 2.0 + 0.5 * (1 / t - 1 / 0.8) ** 2
    assert found[0].value == pytest.approx(u, abs=1e-12)


def _navigation_search(world: World, kappa: float, *, single_point: bool):
    from motionlab.fields.navigation import navigation_function

    nav = navigation_function(world, kappa)
    kernels = (
        {"gradient_at": nav.psi_gradient_at, "hessian_at": nav.psi_hessian_at}
        if single_point
        else {}
    )
    return find_critical_points(
        nav.value,
        nav.psi_gradient,
        nav.psi_hessian,
        world.boundary.shape.bounds(),  # type: ignore[union-attr]
        lambda p: np.asarray(nav.clearance(p) > 0),
        nav.length_scale(gaps=False),
        samples_per_scale=4.0,
        singular=[(float(nav.goal[0]), float(nav.goal[1]))],
        **kernels,
    )


@settings(max_examples=examples(8), deadline=None)
@given(sphere_worlds(), st.sampled_from([1.0, 2.5, 6.0]))
def test_single_point_kernels_find_the_same_points(world: World, kappa: float) -> None:
    # The single-point kernels equal the vectorised ones to rounding, so the
    # search that uses them on small batches finds the same points, of the
    # same kinds, to far below the search's own tolerance.
    fast = _navigation_search(world, kappa, single_point=True)
    slow = _navigation_search(world, kappa, single_point=False)
    assert [p.kind for p in fast] == [p.kind for p in slow]
    for a, b in zip(fast, slow, strict=True):
        assert np.hypot(*np.subtract(a.point, b.point)) <= 1e-9 * world.scale


def test_single_point_kernels_come_in_pairs() -> None:
    def gradient_at(x: float, y: float) -> tuple[float, float]:
        return x, y

    with pytest.raises(ParameterError, match="gradient_at, hessian_at"):
        find_critical_points(
            np.sum, np.sum, np.sum, (0, 0, 1, 1), everywhere, 1.0, gradient_at=gradient_at
        )


@settings(max_examples=examples(60))
@given(
    st.integers(1, 7),
    st.integers(1, 7),
    st.lists(st.sampled_from([0.0, 1.0, 2.5, -3.0, np.inf, 7.0]), min_size=49, max_size=49),
    st.integers(0, 2**32 - 1),
)
def test_ring_extreme_is_scipy_ndimage_ring_filter(
    rows: int, cols: int, pool: list[float], seed: int
) -> None:
    # The seeds' 8-neighbour minimum and maximum against scipy.ndimage's filters with
    # the same ring footprint and constant border, on arrays with ties and infinities.
    rng = np.random.default_rng(seed)
    values = rng.permutation(np.array(pool))[: rows * cols].reshape(rows, cols)
    ring = np.ones((3, 3), dtype=bool)
    ring[1, 1] = False
    for ours, theirs, outside in (
        (np.minimum, minimum_filter, np.inf),
        (np.maximum, maximum_filter, 0.0),
    ):
        expected = theirs(values, footprint=ring, mode="constant", cval=outside)
        np.testing.assert_array_equal(_ring_extreme(values, ours, outside), expected)


@settings(max_examples=examples(40))
@given(
    st.floats(0.5, 2.0),
    st.floats(1.0, 2.5),
    st.floats(1.0, 2.5),
    st.integers(-3, 3),
    st.integers(-3, 3),
    st.floats(-0.3, 0.3),
    st.floats(-0.3, 0.3),
)
def test_root_near_reaches_the_nearest_root_of_a_known_field(
    amp: float, kx: float, ky: float, i: int, j: int, dx: float, dy: float
) -> None:
    # grad f of f = amp cos(kx x) + cos(ky y) vanishes exactly at (i pi / kx, j pi / ky);
    # from within 0.3 / k of one (its basin is pi / (2 k) wide) Newton reaches it.
    root = np.array([i * np.pi / kx, j * np.pi / ky])
    seed = root + np.array([dx / kx, dy / ky])

    def gradient(p: np.ndarray) -> np.ndarray:
        p = np.asarray(p)
        return np.stack([-amp * kx * np.sin(kx * p[..., 0]), -ky * np.sin(ky * p[..., 1])], -1)

    def hessian(p: np.ndarray) -> np.ndarray:
        p = np.asarray(p)
        hxx, hyy = -amp * kx**2 * np.cos(kx * p[..., 0]), -(ky**2) * np.cos(ky * p[..., 1])
        zero = np.zeros_like(hxx)
        return np.stack([np.stack([hxx, zero], -1), np.stack([zero, hyy], -1)], -2)

    def gradient_at(x: float, y: float) -> tuple[float, float]:
        return -amp * kx * math.sin(kx * x), -ky * math.sin(ky * y)

    def hessian_at(x: float, y: float) -> tuple[tuple[float, float], tuple[float, float]]:
        return (-amp * kx**2 * math.cos(kx * x), 0.0), (0.0, -(ky**2) * math.cos(ky * y))

    kernels = (gradient_at, hessian_at, lambda x, y: True, None)
    vectorised = root_near(gradient, hessian, everywhere, seed, cap=0.1, xtol=1e-12)
    single = root_near(gradient, hessian, everywhere, seed, cap=0.1, xtol=1e-12, kernels=kernels)
    assert vectorised is not None and single is not None
    np.testing.assert_allclose(vectorised, root, rtol=0, atol=1e-10)
    # The same iteration on Python floats as on arrays: the same root to rounding.
    np.testing.assert_allclose(single, vectorised, rtol=0, atol=1e-12)


def test_root_near_gives_none_where_the_gradient_never_vanishes() -> None:
    # f = x + y^2: grad f = (1, 2y) is never zero, so neither Newton nor the fallback
    # (SciPy's hybrid method) can report a root.
    def gradient(p: np.ndarray) -> np.ndarray:
        p = np.asarray(p)
        return np.stack([np.ones(p.shape[:-1]), 2 * p[..., 1]], -1)

    def hessian(p: np.ndarray) -> np.ndarray:
        p = np.asarray(p)
        zero = np.zeros(p.shape[:-1])
        return np.stack([np.stack([zero, zero], -1), np.stack([zero, 2 + zero], -1)], -2)

    seed = np.array([0.3, 0.4])
    assert root_near(gradient, hessian, everywhere, seed, cap=1.0, xtol=1e-12) is None
