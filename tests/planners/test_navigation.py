"""Navigation-function descent: invariants on random sphere worlds, the problem set's
examples, and the default world's behaviour for kappa = 1..8 against an independent
fixed-step reference."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.errors import ParameterError
from motionlab.fields.navigation import (
    NavigationFunction,
    navigation_critical_points,
    navigation_function,
)
from motionlab.jsonable import to_jsonable
from motionlab.planners.navigation import auto_kappa, navigation_descent
from motionlab.planners.result import Status
from motionlab.worlds import BoxBoundary, PolygonBoundary, World, default_world, load_world

from ..budget import examples
from ..cli_run import run
from ..sphere_worlds import sphere_worlds


def check_descent_invariants(world: World, result, kappa: float) -> None:
    """phi never increases, psi strictly decreases, every step stays in free space."""
    nav = navigation_function(world, kappa)
    path = np.asarray(result.path)
    assert np.array_equal(path[0], world.start)
    phi = nav.value(path)
    psi = nav.psi(path)
    assert np.all(np.diff(phi) <= 0)
    assert np.all(np.diff(psi) < 0)
    # Each straight step is shorter than the clearance at its start, so it lies in
    # the free disk round that point: the whole polyline is in free space.
    clearance = world.clearance(path)
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    assert np.all(clearance > 0)
    assert np.all(steps < clearance[:-1])
    assert result.length == pytest.approx(steps.sum(), rel=1e-12)


@settings(max_examples=examples(25))
@given(world=sphere_worlds(with_start=True), kappa=st.sampled_from([1, 2, 3, 6, 20]))
def test_descent_invariants_on_random_sphere_worlds(world: World, kappa: int) -> None:
    result = navigation_descent(world, kappa=kappa, max_steps=5000)
    check_descent_invariants(world, result, kappa)
    assert result.params["kappa"] == kappa
    end = result.path[-1]
    nav = navigation_function(world, kappa)
    if result.status is Status.REACHED:
        assert np.linalg.norm(end - np.asarray(world.goal)) <= result.params["tol"]
    else:
        assert result.status is Status.LOCAL_MINIMUM
        # Stopped at a critical point of psi (hence of phi) other than the goal.
        cp = result.info["critical_point"]
        assert np.linalg.norm(np.asarray(cp["point"]) - end) < 1e-5 * world.scale
        assert np.linalg.norm(np.asarray(cp["point"]) - np.asarray(world.goal)) > 1e-3
        g = nav.psi_gradient(np.asarray(cp["point"]))
        assert np.linalg.norm(g) < 1e-6 * np.linalg.norm(nav.psi_gradient(world.start))


def test_max_steps_budget() -> None:
    result = navigation_descent(default_world(), kappa=6, max_steps=5)
    assert result.status is Status.MAX_STEPS
    assert result.steps == 5 and len(result.path) == 6


def reference_descent(kappas: np.ndarray, step: float = 2e-3, n_steps: int = 20_000):
    """Plain fixed-step Euler on the normalised gradient, written independently.

    The log-ratio log(gamma^kappa / beta) is computed literally (beta a plain
    product; safe for kappa <= 8 on this world) and differentiated by central
    differences; one batch for every kappa. Stops when every walker is within
    two steps of the goal or has drifted less than ten steps in the last 1000
    (it oscillates round a minimum). Returns the end points, which reached the
    goal, and the last drift.
    """
    obstacles = np.array([[-7, 2, 2], [0, -5, 3], [4, 1, 4]], dtype=float)
    goal = np.array([9.0, 0.0])

    def log_ratio(q: np.ndarray) -> np.ndarray:
        gamma = ((q - goal) ** 2).sum(-1)
        beta = 100 - (q**2).sum(-1)
        for cx, cy, r in obstacles:
            beta = beta * ((q[..., 0] - cx) ** 2 + (q[..., 1] - cy) ** 2 - r**2)
        return kappas * np.log(gamma) - np.log(beta)

    q = np.tile([-9.0, 0.0], (len(kappas), 1))
    done = np.zeros(len(kappas), dtype=bool)
    e = 1e-7
    stencil = np.array([[e, 0], [-e, 0], [0, e], [0, -e]])[:, None, :]
    before = q.copy()
    for n in range(n_steps):
        f = log_ratio(q + stencil)
        g = np.stack([f[0] - f[1], f[2] - f[3]], axis=-1) / (2 * e)
        g /= np.linalg.norm(g, axis=-1, keepdims=True)
        done |= np.linalg.norm(q - goal, axis=-1) < 2 * step
        q = np.where(done[:, None], q, q - step * g)
        if n % 1000 == 999:
            drift = np.linalg.norm(q - before, axis=-1)
            if np.all(done | (drift < 10 * step)):
                break  # every walker arrived or oscillates within steps of a minimum
            before = q.copy()
    return q, done, drift


# What reference_descent gives on the default world (it runs in the slow test
# below, which re-derives every number of this table):
#   kappa 1..4 and 4.1..4.3 stop in the spurious minimum between obstacles 0 and 1
#   and the boundary, which moves with kappa; kappa 4.4, 4.5, 5, 6, 7, 8 reach the goal.
DEFAULT_WORLD_MINIMA = {
    1: (-6.2626, -5.5757),
    2: (-5.7385, -5.8091),
    3: (-5.2368, -5.9643),
    4: (-4.8492, -5.9335),
}
FIRST_INTEGER_SUCCESS = 5
AUTO_KAPPA = 4.4


def test_default_world_kappa_1_to_8_and_auto_match_independent_reference() -> None:
    kappas = np.array([1, 2, 3, 4, 4.1, 4.2, 4.3, 4.4, 5, 6, 7, 8])
    ends, reached, drift = reference_descent(kappas)
    world = default_world()
    for k, end, ok, dr in zip(kappas, ends, reached, drift, strict=True):
        result = navigation_descent(world, kappa=float(k))
        check_descent_invariants(world, result, float(k))
        if ok:
            assert result.status is Status.REACHED, k
        else:
            assert dr < 2e-2  # the reference settled
            assert result.status is Status.LOCAL_MINIMUM, k
            assert np.linalg.norm(result.path[-1] - end) < 5e-3, k
            assert result.info["critical_point"]["kind"] == "minimum"
            if k in DEFAULT_WORLD_MINIMA:
                assert np.allclose(result.path[-1], DEFAULT_WORLD_MINIMA[int(k)], atol=1e-3)
    integer_ok = [int(k) for k, ok in zip(kappas, reached, strict=True) if ok and k == int(k)]
    assert min(integer_ok) == FIRST_INTEGER_SUCCESS
    first = min(k for k, ok in zip(kappas, reached, strict=True) if ok)
    assert first == AUTO_KAPPA

    auto = navigation_descent(world, kappa="auto")
    assert auto.status is Status.REACHED
    assert auto.params["kappa"] == AUTO_KAPPA
    tried = [(t["kappa"], t["status"]) for t in auto.info["kappa_search"]]
    assert tried[:5] == [
        (1.0, "local_minimum"),
        (2.0, "local_minimum"),
        (3.0, "local_minimum"),
        (4.0, "local_minimum"),
        (5.0, "reached"),
    ]
    assert tried[5:] == [
        (4.1, "local_minimum"),
        (4.2, "local_minimum"),
        (4.3, "local_minimum"),
        (4.4, "reached"),
    ]
    # At kappa 4.4 the start escapes, but phi still has a spurious minimum.
    assert auto.info["has_spurious_minima"] is True
    assert auto.info["morse_holds"] is True
    (spurious,) = auto.info["spurious_minima"]
    assert spurious["point"][1] < -5 and spurious["kind"] == "minimum"


def test_problem_4_2_examples(examples_dir) -> None:
    good = load_world(examples_dir / "problem4_2_1.yaml")
    result = navigation_descent(good)
    assert result.params["kappa"] == 1.0
    assert result.status is Status.REACHED
    check_descent_invariants(good, result, 1.0)
    # A sensible path: it never turns back (x increases from start to goal), passes
    # on one side of obstacle 0, and is at most 1.5 times the (blocked) straight line.
    straight = np.linalg.norm(np.subtract(good.goal, good.start))
    assert result.length < 1.5 * straight
    assert np.all(np.diff(result.path[:, 0]) > 0)

    trap = load_world(examples_dir / "problem4_2_2.yaml")
    stuck = navigation_descent(trap)
    assert stuck.params["kappa"] == 1.0
    assert stuck.status is Status.LOCAL_MINIMUM
    assert stuck.info["critical_point"]["kind"] == "minimum"
    check_descent_invariants(trap, stuck, 1.0)
    escape = navigation_descent(trap, kappa=2)
    assert escape.status is Status.REACHED
    check_descent_invariants(trap, escape, 2.0)
    assert navigation_descent(trap, kappa="auto").params["kappa"] <= 2.0


def test_box_worlds_use_the_star_construction() -> None:
    # A box world is no sphere world: its navigation function is phi_model o h_lambda,
    # with lambda grown until the certificate holds (fields/star).
    box = World(boundary=BoxBoundary((-1, -1), (1, 1)), start=(0, 0), goal=(0.5, 0))
    result = navigation_descent(box)
    assert result.status is Status.REACHED
    assert result.info["certified"] is True and result.info["certificate"]["holds"] is True
    lam = result.params["lam"]
    assert isinstance(lam, float) and lam == result.info["certificate"]["lambda"]
    assert result.info["lambda_search"][-1]["lambda"] == lam
    assert np.all(box.clearance(result.path) > 0)
    assert np.hypot(*(result.path[-1] - np.array(box.goal))) <= result.params["tol"]


def test_worlds_out_of_the_star_construction_reach() -> None:
    comb = [[0, 0], [5, 0], [5, 3], [4, 3], [4, 1], [3, 1], [3, 3], [2, 3], [2, 1], [0, 1]]
    world = World(boundary=PolygonBoundary(comb), start=(0.5, 0.5), goal=(4.5, 2.5))
    with pytest.raises(ParameterError, match=r"boundary.*not star-shaped"):
        navigation_descent(world)
    with pytest.raises(ParameterError, match="bounded workspace"):
        navigation_descent(World(start=(0, 0), goal=(1, 0)))


def test_bad_input() -> None:
    with pytest.raises(ParameterError, match="kappa"):
        navigation_descent(default_world(), kappa="big")
    with pytest.raises(ParameterError, match="kappa"):
        navigation_descent(default_world(), kappa=0.5)
    with pytest.raises(ParameterError, match="max_steps"):
        navigation_descent(default_world(), max_steps=0)


def test_cli_plan_navigation(examples_dir, tmp_path) -> None:
    ok = run(
        "plan",
        str(examples_dir / "problem4_2_2.yaml"),
        "--planner",
        "navigation",
        "--kappa",
        "2",
        "--json",
    )
    assert ok.returncode == 0, ok.stderr
    data = json.loads(ok.stdout)
    assert data["status"] == "reached" and data["params"]["kappa"] == 2.0
    stuck = run(
        "plan", str(examples_dir / "problem4_2_2.yaml"), "--planner", "navigation", "--json"
    )
    assert stuck.returncode == 1
    assert json.loads(stuck.stdout)["status"] == "local_minimum"
    for bad in ("0.5", "abc", "nan"):
        r = run("plan", "--planner", "navigation", "--kappa", bad)
        assert r.returncode == 2 and "--kappa" in r.stderr and "Traceback" not in r.stderr
        assert len(r.stderr.strip().splitlines()) == 1
    box = tmp_path / "box.yaml"
    box.write_text("boundary: {box: {min: [-5, -5], max: [5, 5]}}\nstart: [-4, 0]\ngoal: [4, 0]\n")
    r = run("plan", str(box), "--planner", "navigation", "--json")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["status"] == "reached" and data["info"]["certified"] is True
    assert data["params"]["lam"] == data["info"]["certificate"]["lambda"] > 0
    fixed = run("plan", str(box), "--planner", "navigation", "--lambda", "2", "--json")
    assert fixed.returncode == 0, fixed.stderr
    assert json.loads(fixed.stdout)["params"]["lam"] == 2.0
    for bad in ("0", "-1", "abc"):
        r = run("plan", str(box), "--planner", "navigation", "--lambda", bad)
        assert r.returncode == 2 and "--lambda" in r.stderr and "Traceback" not in r.stderr
    comb = tmp_path / "comb.yaml"
    comb.write_text(
        "boundary: {polygon: [[0, 0], [5, 0], [5, 3], [4, 3], [4, 1], [3, 1], [3, 3], [2, 3], "
        "[2, 1], [0, 1]]}\nstart: [0.5, 0.5]\ngoal: [4.5, 2.5]\n"
    )
    r = run("plan", str(comb), "--planner", "navigation")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "boundary" in r.stderr and "not star-shaped" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def _reference_descent(world: World, kappa: float, max_steps: int = 20_000):  # type: ignore[no-untyped-def]
    """The same line search on the vectorised kernels (the slow reference)."""
    from motionlab.planners.navigation import _descend

    nav = navigation_function(world, kappa)
    return _descend(
        world,
        nav,
        max_steps=max_steps,
        tol=1e-6 * world.scale,
        psi=lambda x, y: float(nav.psi((x, y))),
        gradient=lambda x, y: tuple(float(v) for v in nav.psi_gradient((x, y))),
        clearance=lambda x, y: float(world.clearance((x, y))),
    )


@settings(max_examples=examples(15))
@given(world=sphere_worlds(with_start=True), kappa=st.sampled_from([1, 2.5, 5, 20]))
def test_single_point_descent_equals_the_vectorised_reference(world: World, kappa: float) -> None:
    fast = navigation_descent(world, kappa=kappa, max_steps=3000)
    status, path, steps, evaluations, info = _reference_descent(world, kappa, 3000)
    assert fast.status is status
    if status is Status.LOCAL_MINIMUM:
        # Where the gradient vanishes, rounding (libm's log beside NumPy's) decides
        # how many ever shorter steps are taken; both stop at the same critical point.
        a, b = fast.info.get("critical_point"), info.get("critical_point")
        if a is None or b is None:  # Newton did not converge from either stall
            assert a is None and b is None
            np.testing.assert_allclose(
                fast.info["stopped_at"], info["stopped_at"], atol=1e-6 * world.scale
            )
            return
        assert a["kind"] == b["kind"]
        np.testing.assert_allclose(a["point"], b["point"], rtol=0, atol=1e-9 * world.scale)
        return
    assert (fast.steps, fast.info["evaluations"]) == (steps, evaluations)
    np.testing.assert_allclose(fast.path, path, rtol=0, atol=1e-12 * world.scale)


def test_single_point_kernels_equal_the_vectorised_ones() -> None:
    world = default_world()
    rng = np.random.default_rng(7)
    # Random points, points within 1e-9 of each wall (the double-double branch), the goal.
    pts = [rng.uniform(-10, 10, (400, 2))]
    nav = navigation_function(world, 5.0)
    for (cx, cy), r in zip(nav.centers, nav.radii, strict=True):
        a = rng.uniform(0, 2 * np.pi, 50)
        rr = r + rng.choice([-1, 1], 50) * 10.0 ** rng.uniform(-12, -6, 50)
        pts.append(np.stack([cx + rr * np.cos(a), cy + rr * np.sin(a)], axis=1))
    pts.append(nav.goal[None, :])
    q = np.concatenate(pts)
    for kappa in (1.0, 5.0, 50.0):
        nav = navigation_function(world, kappa)
        psi = nav.psi(q)
        grad = nav.psi_gradient(q)
        clear = world.clearance(q)
        one = np.array([nav.psi_at(x, y) for x, y in q.tolist()])
        one_g = np.array([nav.psi_gradient_at(x, y) for x, y in q.tolist()])
        one_c = np.array([nav.clearance_at(x, y) for x, y in q.tolist()])
        np.testing.assert_array_equal(np.isnan(one), np.isnan(psi))
        finite = np.isfinite(psi)
        np.testing.assert_array_equal(one[~finite & ~np.isnan(psi)], psi[~finite & ~np.isnan(psi)])
        np.testing.assert_allclose(one[finite], psi[finite], rtol=1e-12, atol=1e-12)
        ok = np.all(np.isfinite(grad), axis=1)
        np.testing.assert_allclose(one_g[ok], grad[ok], rtol=1e-12, atol=0)
        np.testing.assert_allclose(one_c, clear, rtol=0, atol=1e-12 * world.scale)


def test_auto_kappa_runs_no_descent_twice(monkeypatch) -> None:
    import motionlab.planners.navigation as planner

    calls: list[float] = []
    original = planner._descend

    def counted(world, nav, **kw):  # type: ignore[no-untyped-def]
        calls.append(nav.kappa)
        return original(world, nav, **kw)

    monkeypatch.setattr(planner, "_descend", counted)
    result = navigation_descent(default_world(), kappa="auto")
    trials = [t["kappa"] for t in result.info["kappa_search"]]
    assert calls == trials and len(set(calls)) == len(calls)
    assert result.params["kappa"] == trials[-1] and result.status is Status.REACHED
    assert result.steps == result.info["kappa_search"][-1]["steps"]


def test_auto_kappa_descends_the_field_it_is_given() -> None:
    # A builder of any DescentField: here the sphere-world function, counted,
    # so the search must run on it and choose what the default search chooses.
    world = default_world()
    built: list[float] = []

    def field(kappa: float) -> NavigationFunction:
        built.append(kappa)
        return navigation_function(world, kappa)

    found, trials = auto_kappa(world, field=field)
    assert (found, trials) == auto_kappa(world)
    assert built == [t["kappa"] for t in trials]
    assert found == trials[-1]["kappa"] == 4.4 and trials[-1]["status"] == "reached"


@pytest.mark.parametrize("name", ["default", "problem4_2_1", "problem4_2_2"])
def test_auto_kappa_equals_the_explicit_run_at_the_kappa_it_chose(name, examples_dir) -> None:
    # The automatic path reuses the search's descent at the chosen kappa and
    # runs the Morse check once: its result is the explicit run's, value for
    # value, plus the search's record and the Morse check at that kappa.
    world = default_world() if name == "default" else load_world(examples_dir / f"{name}.yaml")
    auto = navigation_descent(world, kappa="auto")
    k = auto.params["kappa"]
    explicit = navigation_descent(world, kappa=k)
    assert auto.params == explicit.params
    assert auto.status is explicit.status and auto.steps == explicit.steps
    np.testing.assert_array_equal(auto.path, explicit.path)
    assert auto.length == explicit.length
    for key, value in explicit.info.items():
        assert auto.info[key] == value, key
    morse = navigation_critical_points(world, k)
    spurious = [p.to_dict() for p in morse.spurious_minima]
    assert to_jsonable(auto.info["spurious_minima"]) == to_jsonable(spurious)
    assert auto.info["morse_holds"] is morse.holds
    assert auto.info["kappa_search"][-1] == {
        "kappa": k,
        "status": explicit.status.value,
        "steps": explicit.steps,
    }
