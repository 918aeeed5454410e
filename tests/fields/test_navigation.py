"""The sphere-world navigation function against 50-digit mpmath, finite differences and its
defining properties (Rimon & Koditschek 1992)."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.errors import ParameterError, WorldError
from motionlab.fields.navigation import NavigationFunction, navigation_function
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.worlds import BoxBoundary, DiskBoundary, World, default_world

from ..budget import examples
from ..sphere_worlds import free_points, sphere_worlds

KAPPAS = (1, 2, 5, 20, 50)


def mp_phi(world: World, kappa: float, x: mp.mpf, y: mp.mpf) -> mp.mpf:
    """phi straight from its definition, in the current mpmath precision."""
    assert isinstance(world.boundary, DiskBoundary) and world.goal is not None
    (cx, cy), r0 = world.boundary.center, world.boundary.radius
    gamma = (x - world.goal[0]) ** 2 + (y - world.goal[1]) ** 2
    beta = mp.mpf(r0) ** 2 - ((x - cx) ** 2 + (y - cy) ** 2)
    for o in world.circles:
        beta *= (x - o.center[0]) ** 2 + (y - o.center[1]) ** 2 - mp.mpf(o.radius) ** 2
    return gamma / (gamma**kappa + beta) ** (mp.mpf(1) / kappa)


def mp_reference(world: World, kappa: float, p: np.ndarray) -> tuple[mp.mpf, mp.mpf, mp.mpf]:
    """Value and gradient (mpmath's numerical differentiation) with at least 50 significant digits.

    ``1 - phi`` can be ``1e-110`` (kappa = 50), so the working precision is 50
    digits beyond the number of leading nines of phi.
    """
    with mp.workdps(30):
        x, y = mp.mpf(p[0]), mp.mpf(p[1])
        phi = mp_phi(world, kappa, x, y)
        nines = 0 if phi < 0.5 else int(-mp.log10(1 - phi)) if phi < 1 else 200
    # Central differences with a step far below the distance to the goal and to
    # the nearest wall, so that they resolve the function even 1e-180 from the goal.
    reach = min(float(np.hypot(*(p - np.asarray(world.goal)))), float(world.clearance(p)), 1.0)
    with mp.workdps(80 + nines):
        x, y = mp.mpf(p[0]), mp.mpf(p[1])
        h = mp.mpf(reach) * mp.mpf(10) ** -25
        value = mp_phi(world, kappa, x, y)
        gx = mp.diff(lambda t: mp_phi(world, kappa, t, y), x, h=h)
        gy = mp.diff(lambda t: mp_phi(world, kappa, x, t), y, h=h)
    return value, gx, gy


@pytest.mark.parametrize("kappa", KAPPAS)
@settings(max_examples=examples(12))
@given(data=st.data())
def test_value_and_gradient_match_mpmath(kappa: int, data: st.DataObject) -> None:
    world = data.draw(sphere_worlds())
    p = data.draw(free_points(world))
    nav = navigation_function(world, kappa)
    value, gx, gy = mp_reference(world, kappa, p)
    got_v = nav.value(p)
    got_g = nav.gradient(p)
    # 1e-10 relative wherever the true number is a normal double (1e-10 relative
    # of a subnormal is not representable); below that, at most that small.
    tiny = 1e-290
    assert abs(mp.mpf(float(got_v)) - value) <= 1e-10 * value + tiny
    norm = mp.sqrt(gx**2 + gy**2)
    err = mp.sqrt((mp.mpf(float(got_g[0])) - gx) ** 2 + (mp.mpf(float(got_g[1])) - gy) ** 2)
    assert err <= 1e-10 * norm + tiny
    # No underflow to a zero gradient where the true gradient is representable.
    if norm > tiny:
        assert np.any(got_g != 0)


@pytest.mark.parametrize("kappa", KAPPAS)
def test_default_world_points_match_mpmath(kappa: int) -> None:
    """Fixed points: start, next to the goal, grazing each wall, and far from everything."""
    world = default_world()
    nav = navigation_function(world, kappa)
    points = [(-9, 0), (8.999, 1e-4), (9, 8e-10), (0, -1.99999999999), (9.9999999999, 0), (5, 5)]
    for p in np.array(points, dtype=float):
        value, gx, gy = mp_reference(world, kappa, p)
        assert abs(mp.mpf(float(nav.value(p))) - value) <= 1e-10 * value
        g = nav.gradient(p)
        err = mp.sqrt((mp.mpf(float(g[0])) - gx) ** 2 + (mp.mpf(float(g[1])) - gy) ** 2)
        assert err <= 1e-10 * mp.sqrt(gx**2 + gy**2)


@pytest.mark.parametrize("kappa", KAPPAS)
@settings(max_examples=examples(15))
@given(data=st.data())
def test_zero_at_goal_one_on_boundaries_between_inside(kappa: int, data: st.DataObject) -> None:
    world = data.draw(sphere_worlds())
    nav = navigation_function(world, kappa)
    assert nav.value(world.goal) == 0.0
    assert np.all(nav.gradient(world.goal) == 0.0)
    # Approaching every wall, beta_i -> 0 linearly, so -log(beta) (psi without its
    # kappa log(gamma) part) grows by log(10) per decade of clearance: psi -> inf,
    # i.e. phi -> 1.
    ang = data.draw(st.floats(0, 2 * math.pi))
    assert isinstance(world.boundary, DiskBoundary)
    walls = [(world.boundary.center, world.boundary.radius, -1.0)]
    walls += [(o.center, o.radius, 1.0) for o in world.circles]
    for (cx, cy), r, s in walls:
        gaps = np.array([1e-5, 1e-9]) * r
        ring = np.c_[cx + (r + s * gaps) * math.cos(ang), cy + (r + s * gaps) * math.sin(ang)]
        if np.min(np.linalg.norm(ring - world.goal, axis=1)) < 1e-3 * r:
            continue
        psi = nav.psi(ring) - kappa * 2 * np.log(np.linalg.norm(ring - world.goal, axis=1))
        assert abs((psi[1] - psi[0]) - 4 * math.log(10)) < 1e-2
    p = data.draw(free_points(world))
    value = float(nav.value(p))
    # phi in (0, 1) exactly <=> psi = log(gamma^kappa / beta) finite; phi itself can
    # round to 1.0 when 1 - phi < 1e-16 (large kappa far from the goal).
    psi = float(nav.psi(p))
    assert np.isfinite(psi)
    assert 0.0 <= value <= 1.0
    if psi / kappa > -690:  # phi ~ exp(psi / kappa) is a normal double
        assert value > 0.0
    if kappa <= 2 and psi < 30:
        assert value < 1.0


@pytest.mark.parametrize("kappa", KAPPAS)
@settings(max_examples=examples(12))
@given(data=st.data())
def test_hessian_matches_finite_differences_of_gradient(kappa: int, data: st.DataObject) -> None:
    world = data.draw(sphere_worlds())
    p = data.draw(free_points(world, min_clearance=0.02))
    nav = navigation_function(world, kappa)
    h = 1e-6 * world.scale
    fd = np.empty((2, 2))
    for j in range(2):
        e = np.zeros(2)
        e[j] = h
        fd[:, j] = (nav.gradient(p + e) - nav.gradient(p - e)) / (2 * h)
    hess = nav.hessian(p)
    size = np.abs(fd).max()
    assert size > 0
    assert np.allclose(hess, fd, rtol=0, atol=1e-5 * size)
    assert np.allclose(hess, hess.T, rtol=0, atol=1e-12 * size)


@pytest.mark.parametrize("kappa", KAPPAS)
def test_exactly_one_on_walls(kappa: int) -> None:
    """Points of the default world where some beta_i is exactly 0 in floating point."""
    nav = navigation_function(default_world(), kappa)
    walls = np.array([[10.0, 0.0], [0.0, -10.0], [-7.0, 4.0], [0.0, -2.0], [4.0, 5.0], [8.0, 1.0]])
    assert np.all(nav.value(walls) == 1.0)
    assert np.all(np.isfinite(nav.gradient(walls)))
    assert np.all(np.linalg.norm(nav.gradient(walls), axis=-1) > 0)


def test_vectorised_over_leading_axes() -> None:
    world = default_world()
    nav = navigation_function(world, 3)
    rng = np.random.default_rng(4)
    pts = rng.uniform(-10, 10, size=(3, 5, 2))
    pts = pts[world.clearance(pts) > 0.05].reshape(-1, 2)[:6].reshape(2, 3, 2)
    for method, shape in ((nav.value, ()), (nav.gradient, (2,)), (nav.hessian, (2, 2))):
        out = method(pts)
        assert out.shape == (2, 3, *shape)
        for idx in np.ndindex(2, 3):
            assert np.array_equal(out[idx], method(pts[idx]))


def _probe_points(nav: NavigationFunction) -> np.ndarray:
    """Random points (inside obstacles too: NaN), points within 1e-12..1e-6 of
    each wall (the double-double branch), the goal itself."""
    rng = np.random.default_rng(11)
    pts = [rng.uniform(-10, 10, (400, 2))]
    for (cx, cy), r in zip(nav.centers, nav.radii, strict=True):
        a = rng.uniform(0, 2 * np.pi, 40)
        rr = r + rng.choice([-1, 1], 40) * 10.0 ** rng.uniform(-12, -6, 40)
        pts.append(np.stack([cx + rr * np.cos(a), cy + rr * np.sin(a)], axis=1))
    pts.append(nav.goal[None, :])
    return np.concatenate(pts)


@pytest.mark.parametrize("kappa", KAPPAS)
def test_single_point_gradient_equals_the_vectorised_one(kappa: int) -> None:
    nav = navigation_function(default_world(), kappa)
    q = _probe_points(nav)
    grad = nav.gradient(q)
    one = np.array([nav.gradient_at(x, y) for x, y in q.tolist()])
    np.testing.assert_array_equal(np.isnan(one), np.isnan(grad))
    ok = np.all(np.isfinite(grad), axis=1)
    assert ok.sum() > 300
    # Relative to the gradient's size (0 at the goal, where both are exactly 0).
    norm = np.linalg.norm(grad[ok], axis=1, keepdims=True)
    scale = np.where(norm > 0, norm, 1.0)
    np.testing.assert_allclose(one[ok] / scale, grad[ok] / scale, rtol=0, atol=1e-12)


@pytest.mark.parametrize("kappa", KAPPAS)
def test_single_point_psi_hessian_equals_the_vectorised_one(kappa: int) -> None:
    nav = navigation_function(default_world(), kappa)
    q = _probe_points(nav)
    hess = nav.psi_hessian(q)
    one = np.array([nav.psi_hessian_at(x, y) for x, y in q.tolist()])
    assert one.shape == hess.shape
    np.testing.assert_array_equal(np.isnan(one), np.isnan(hess))
    ok = np.all(np.isfinite(hess), axis=(1, 2))
    assert ok.sum() > 300
    # Relative to the Hessian's size: next to a wall its entries reach 1e24.
    scale = np.linalg.norm(hess[ok], axis=(1, 2))[:, None, None]
    np.testing.assert_allclose(one[ok] / scale, hess[ok] / scale, rtol=0, atol=1e-12)


def _same_float(a: float, b: float) -> bool:
    return a == b or (math.isnan(a) and math.isnan(b))


@settings(max_examples=examples(25), deadline=None)
@given(data=st.data(), kappa=st.sampled_from([1.0, 2.5, 5.0, 50.0]))
def test_single_point_jets_equal_the_vectorised_kernels(data: st.DataObject, kappa: float) -> None:
    # The one-pass single-point kernels (descent_terms_at for the line search,
    # psi_jet_at for Newton) against the vectorised psi, psi_gradient,
    # psi_hessian and the world's clearance, on random sphere worlds, at free
    # points (often a hair off a wall: the double-double branch), inside an
    # obstacle (NaN) and at the goal.
    world = data.draw(sphere_worlds())
    nav = navigation_function(world, kappa)
    pts = [data.draw(free_points(world)) for _ in range(8)]
    pts += [np.array(world.goal), np.array(world.circles[0].center) if world.circles else pts[0]]
    for p in pts:
        x, y = float(p[0]), float(p[1])
        psi, gx, gy, clear = nav.descent_terms_at(x, y)
        (jx, jy), hess = nav.psi_jet_at(x, y)
        assert _same_float(jx, gx) and _same_float(jy, gy)
        assert _same_float(clear, nav.clearance_at(x, y))
        want_psi, want_g = float(nav.psi(p)), nav.psi_gradient(p)
        assert math.isnan(psi) == math.isnan(want_psi)
        if math.isfinite(want_psi):
            assert psi == pytest.approx(want_psi, rel=1e-12, abs=1e-12)
        if np.all(np.isfinite(want_g)):
            # Relative to the gradient's size (a component may cancel to ~0).
            tol = 1e-12 * float(np.linalg.norm(want_g))
            np.testing.assert_allclose((gx, gy), want_g, rtol=0, atol=tol)
        want_h = nav.psi_hessian(p)
        if np.all(np.isfinite(want_h)):
            tol = 1e-12 * float(np.linalg.norm(want_h))
            np.testing.assert_allclose(hess, want_h, rtol=0, atol=tol)
        assert clear == pytest.approx(float(world.clearance(p)), rel=0, abs=1e-12 * world.scale)


def test_psi_gradient_is_a_positive_multiple_of_the_gradient() -> None:
    nav = navigation_function(default_world(), 2)
    pts = np.array([[-9.0, 0.0], [5.0, 5.0], [0.0, 2.0], [8.0, -3.0]])
    g, gp = nav.gradient(pts), nav.psi_gradient(pts)
    cross = g[:, 0] * gp[:, 1] - g[:, 1] * gp[:, 0]
    assert np.allclose(cross, 0, atol=1e-12 * np.linalg.norm(g, axis=1) * np.linalg.norm(gp))
    assert np.all(np.einsum("ij,ij->i", g, gp) > 0)


def test_outside_free_space_is_nan() -> None:
    nav = navigation_function(default_world(), 1)
    assert np.isnan(nav.value([4.0, 1.0]))
    assert np.isnan(nav.value([11.0, 0.0]))


def test_non_sphere_worlds_are_rejected_naming_what_is_needed() -> None:
    box = World(boundary=BoxBoundary((-1, -1), (1, 1)), goal=(0, 0))
    with pytest.raises(WorldError, match=r"sphere world.*disk boundary"):
        navigation_function(box)
    poly = World(
        obstacles=(Polygon([(1, 1), (2, 1), (1.5, 2)]),),
        boundary=DiskBoundary((0, 0), 5),
        goal=(0, 0),
    )
    with pytest.raises(WorldError, match=r"obstacles\[0\].*every obstacle is a circle"):
        navigation_function(poly)
    with pytest.raises(WorldError, match="goal"):
        navigation_function(World(boundary=DiskBoundary((0, 0), 5)))
    for bad in (0.5, 0, float("nan"), "2", 2e6, float("inf")):
        with pytest.raises(ParameterError, match="kappa"):
            navigation_function(default_world(), bad)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("kappa", "spurious"), [(1, 1), (2, 1), (3, 1), (4, 1), (5, 0), (6, 0), (7, 0), (8, 0), (50, 0)]
)
def test_critical_points_of_default_world(kappa: int, spurious: int) -> None:
    """Every critical point is a true zero of the gradient, of the kind its
    neighbourhood shows, and the counts satisfy minima - saddles + maxima = 1 - 3.

    The spurious minimum for kappa <= 4 is where the independent fixed-step
    descent of ``tests/planners/test_navigation.py`` settles; for kappa >= 5
    that descent reaches the goal and no spurious minimum is found.
    """
    from motionlab.fields.navigation import navigation_critical_points

    from ..planners.test_navigation import DEFAULT_WORLD_MINIMA

    world = default_world()
    nav = navigation_function(world, kappa)
    morse = navigation_critical_points(world, kappa)
    assert morse.expected == -2
    assert morse.minima - morse.saddles + morse.maxima == -2 and morse.holds
    assert morse.maxima == 0  # phi = 1 on the boundary and < 1 inside
    assert len(morse.spurious_minima) == spurious
    assert morse.points[0].point == (9.0, 0.0) and morse.points[0].value == 0.0
    if spurious:
        (trap,) = morse.spurious_minima
        assert np.allclose(trap.point, DEFAULT_WORLD_MINIMA[kappa], atol=1e-3)
    # Fine in angle: at kappa = 50 a saddle's descending cone is only ~6 degrees wide.
    ang = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    for cp in morse.points[1:]:
        x = np.asarray(cp.point)
        g = nav.psi_gradient(x)
        assert np.linalg.norm(g) < 1e-8 * np.linalg.norm(nav.psi_gradient(world.start))
        # The kind seen from psi (phi's increasing transform) on a small circle.
        ring = x + 1e-3 * np.c_[np.cos(ang), np.sin(ang)]
        above = nav.psi(ring) > nav.psi(x)
        assert (cp.kind == "minimum") == bool(np.all(above))
        assert (cp.kind == "saddle") == bool(np.any(above) and not np.all(above))


def test_seeds_stalled_in_one_valley_are_retried_once(monkeypatch, examples_dir) -> None:
    """Just above the kappa where world 4.2-2's spurious minimum and its saddle merge and
    vanish, Newton seeds are drawn into the shallow valley of |grad psi| left behind; the
    search stops them there, retries one of them, and still finds every critical point."""
    import motionlab.fields.critical as critical
    from motionlab.fields.navigation import navigation_critical_points
    from motionlab.worlds import load_world

    world = load_world(examples_dir / "problem4_2_2.yaml")
    retried: list[object] = []
    refine = critical._refine

    def counted(*args, **kwargs):  # type: ignore[no-untyped-def]
        retried.append(args[3])
        return refine(*args, **kwargs)

    monkeypatch.setattr(critical, "_refine", counted)
    morse = navigation_critical_points(world, 1.4)
    assert (morse.minima, morse.saddles, morse.maxima) == (1, 2, 0)
    assert morse.holds and not morse.spurious_minima
    assert len(retried) <= 2
    # Every point reported (the goal aside) is a root of grad psi.
    nav = navigation_function(world, 1.4)
    for p in morse.points[1:]:
        assert np.linalg.norm(nav.psi_gradient(p.point)) < 1e-9


def test_no_extremum_is_searched_at_the_goal(monkeypatch) -> None:
    """The goal (psi = -inf) is a cell of index +1 without a root; it is not searched from
    values (it is added as the exact minimum phi = 0)."""
    import motionlab.fields.critical as critical
    from motionlab.fields.navigation import navigation_critical_points

    searched: list[object] = []
    monkeypatch.setattr(critical, "_kink_extremum", lambda *a, **k: searched.append(a[2]) or None)
    morse = navigation_critical_points(default_world(), 2.0)
    assert searched == []
    assert morse.points[0].value == 0.0 and morse.points[0].point == (9.0, 0.0)
    assert morse.holds


def _fine_grid_points(world: World, kappa: float) -> list[tuple[str, tuple[float, float]]]:
    """The critical points from one grid over the whole disk at the narrowest gap's spacing."""
    from motionlab.fields.critical import find_critical_points

    nav = navigation_function(world, kappa)
    assert isinstance(world.boundary, DiskBoundary)
    found = find_critical_points(
        nav.value,
        nav.psi_gradient,
        nav.psi_hessian,
        world.boundary.shape.bounds(),
        lambda p: np.asarray(nav.clearance(p) > 0),
        nav.length_scale(),
        samples_per_scale=4.0,
        singular=[(float(nav.goal[0]), float(nav.goal[1]))],
    )
    near = 1e-6 * world.scale
    return sorted((p.kind, p.point) for p in found if math.dist(p.point, tuple(nav.goal)) > near)


NECK_WORLD = World(
    obstacles=(Circle((-2.0, 0.0), 2.0), Circle((2.06, 0.5), 2.0), Circle((0.0, -6.0), 1.0)),
    boundary=DiskBoundary((0.0, 0.0), 10.0),
    start=(-8.0, 1.0),
    goal=(8.0, -1.0),
)


@pytest.mark.parametrize(
    ("world", "kappa"),
    [(default_world(), 1.0), (default_world(), 4.4), (default_world(), 8.0)]
    + [(NECK_WORLD, k) for k in (1.0, 2.0, 5.0)],
)
def test_neck_grids_find_what_one_fine_grid_finds(world: World, kappa: float) -> None:
    """A coarse grid plus a fine one in each narrow neck finds the same critical points as
    one grid over the whole disk at the narrowest gap's spacing."""
    from motionlab.fields.navigation import navigation_critical_points

    nav = navigation_function(world, kappa)
    coarse = nav.length_scale(gaps=False)
    assert nav.necks(coarse), "the world has a gap narrower than its other scales"
    got = sorted((p.kind, p.point) for p in navigation_critical_points(world, kappa).points[1:])
    want = _fine_grid_points(world, kappa)
    assert [k for k, _ in got] == [k for k, _ in want]
    for (_, a), (_, b) in zip(got, want, strict=True):
        assert math.dist(a, b) <= 1e-8 * world.scale


def test_neck_box_holds_every_point_near_both_obstacles() -> None:
    nav = navigation_function(NECK_WORLD, 2.0)
    scale = nav.length_scale(gaps=False)
    ((x0, y0, x1, y1), gap), *_ = nav.necks(scale)
    assert gap == pytest.approx(math.hypot(4.06, 0.5) - 4.0)
    rng = np.random.default_rng(5)
    pts = rng.uniform(-6, 6, (200_000, 2))
    d1 = np.hypot(*(pts - (-2.0, 0.0)).T) - 2.0
    d2 = np.hypot(*(pts - (2.06, 0.5)).T) - 2.0
    near = pts[(d1 >= 0) & (d2 >= 0) & (d1 <= scale) & (d2 <= scale)]
    assert len(near) > 100
    assert np.all((near[:, 0] >= x0) & (near[:, 0] <= x1) & (near[:, 1] >= y0) & (near[:, 1] <= y1))


def _vectorised_only_morse(world: World, kappa: float):  # type: ignore[no-untyped-def]
    """:func:`navigation_critical_points` as it ran before its shortcuts (the exhaustive
    reference): every single-point path switched off (each Newton iteration and every
    small batch in vectorised calls), each neck's grid seeded over its whole box and
    the cells round the goal seeded too."""
    import motionlab.fields.critical as critical
    import motionlab.fields.navigation as navigation
    from motionlab.fields.navigation import navigation_critical_points
    from motionlab.geometry.shapes import as_points

    def everywhere(self, q, walls, reach):  # type: ignore[no-untyped-def]
        return np.ones(as_points(q).shape[:-1], dtype=bool)

    with pytest.MonkeyPatch.context() as mp_:
        mp_.setattr(critical, "SEED_BY_SEED", 0)
        mp_.setattr(critical, "SMALL_BATCH", 0)
        mp_.setattr(NavigationFunction, "near_walls", everywhere)
        mp_.setattr(navigation, "_no_critical_point_near_goal", lambda nav, rho: False)
        return navigation_critical_points(world, kappa)


def _assert_same_critical_points(world: World, kappa: float) -> None:
    from motionlab.fields.navigation import navigation_critical_points

    fast = navigation_critical_points(world, kappa)
    slow = _vectorised_only_morse(world, kappa)
    assert [p.kind for p in fast.points] == [p.kind for p in slow.points]
    for a, b in zip(fast.points, slow.points, strict=True):
        assert math.dist(a.point, b.point) <= 1e-9 * world.scale
        assert a.value == pytest.approx(b.value, rel=1e-9, abs=1e-300)
    assert (fast.minima, fast.saddles, fast.maxima, fast.holds) == (
        slow.minima,
        slow.saddles,
        slow.maxima,
        slow.holds,
    )


@settings(max_examples=examples(10), deadline=None)
@given(world=sphere_worlds(), kappa=st.sampled_from([1.0, 1.4, 2.5, 4.4, 8.0]))
def test_the_search_finds_what_the_exhaustive_one_finds(world: World, kappa: float) -> None:
    # Newton seed by seed on the single-point kernels (once few seeds run) is
    # the vectorised iteration on Python floats, and a neck's seeds from where
    # both obstacles are near cover what its whole box gave: the same critical
    # points, of the same kinds, on random sphere worlds.
    _assert_same_critical_points(world, kappa)


@pytest.mark.parametrize(
    ("name", "kappa"),
    [
        ("problem4_disk_world", 4.4),
        ("problem4_disk_world", 1.0),
        ("problem4_2_1", 1.0),
        ("problem4_2_2", 1.0),
        ("problem4_2_2", 1.4),
        ("problem4_2_2", 2.0),
        ("neck", 1.0),
        ("neck", 2.0),
        ("neck", 5.0),
    ],
)
def test_the_search_on_the_problem_sets_worlds_finds_what_the_exhaustive_one_finds(
    name, kappa, examples_dir
) -> None:  # type: ignore[no-untyped-def]
    from motionlab.worlds import load_world

    world = NECK_WORLD if name == "neck" else load_world(examples_dir / f"{name}.yaml")
    _assert_same_critical_points(world, kappa)


@settings(max_examples=examples(30), deadline=None)
@given(world=sphere_worlds(), kappa=st.sampled_from([1.0, 2.5, 4.4, 8.0, 50.0]))
def test_no_critical_point_near_the_goal_where_the_bound_says_so(
    world: World, kappa: float
) -> None:
    # Where the bound holds, the walls' part of grad psi (grad psi minus the
    # goal's term, from the vectorised kernel) is shorter than the goal's term
    # at every sampled point of the punctured disk round the goal (200 radii
    # from 1e-9 rho to rho, 64 angles), so grad psi vanishes nowhere there.
    from motionlab.fields.navigation import _no_critical_point_near_goal

    nav = navigation_function(world, kappa)
    rho = nav.length_scale(gaps=False)  # 4 h at four samples per scale
    if not _no_critical_point_near_goal(nav, rho):
        return
    r = rho * np.geomspace(1e-9, 1.0, 200)[:, None]
    a = np.linspace(0, 2 * np.pi, 64, endpoint=False)[None, :]
    pts = np.stack([nav.goal[0] + r * np.cos(a), nav.goal[1] + r * np.sin(a)], axis=-1)
    rel = pts - nav.goal
    goal_term = 2.0 * kappa * rel / np.sum(rel * rel, axis=-1, keepdims=True)
    walls = np.linalg.norm(goal_term - nav.psi_gradient(pts), axis=-1)
    assert np.all(walls < np.linalg.norm(goal_term, axis=-1))
    assert np.all(np.linalg.norm(nav.psi_gradient(pts), axis=-1) > 0)


def test_the_default_worlds_goal_disk_is_left_out_of_the_coarse_grid() -> None:
    from motionlab.fields.navigation import _no_critical_point_near_goal

    nav = navigation_function(default_world(), 4.4)
    assert _no_critical_point_near_goal(nav, nav.length_scale(gaps=False))
    assert not _no_critical_point_near_goal(navigation_function(default_world(), 1.0), 2.0)
