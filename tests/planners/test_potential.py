"""Gradient descent on the potential: outcomes, monotone potential, free path, budget."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import assume, given, reject, settings
from hypothesis import strategies as st

from motionlab.errors import ParameterError, WorldError
from motionlab.fields.potential import PotentialField
from motionlab.geometry.intersect import segment_enters
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.planners.potential import potential_descent
from motionlab.planners.result import Status
from motionlab.worlds import PotentialParams, World, default_world, load_world

from ..budget import examples
from ..cli_run import run


@pytest.fixture
def problem3(examples_dir) -> World:
    return load_world(examples_dir / "problem3_potential.yaml")


def assert_descent_invariants(world: World, result) -> None:
    field = PotentialField.from_world(
        world, **{k: result.params[k] for k in ("zeta", "d_star", "eta", "q_star")}
    )
    u = field.value(result.path)
    assert np.all(np.isfinite(u))
    assert np.all(np.diff(u) <= 0), "the potential increased along the path"
    assert np.all(world.clearance(result.path) > 0)
    for a, b in zip(result.path[:-1], result.path[1:], strict=True):
        for _, region in world.walls:
            assert not segment_enters(region, a, b)
    seg = np.linalg.norm(np.diff(result.path, axis=0), axis=1).sum()
    assert result.length == pytest.approx(seg, rel=1e-12)


def test_descent_from_off_axis_start_reaches_goal(problem3: World) -> None:
    result = potential_descent(problem3)
    assert result.status is Status.REACHED and bool(result)
    assert np.linalg.norm(result.path[-1] - np.asarray(problem3.goal)) <= 1e-6 * problem3.scale
    assert_descent_invariants(problem3, result)


def test_descent_on_axis_stops_at_the_saddle(problem3: World) -> None:
    result = potential_descent(replace(problem3, start=(6.0, 0.0)))
    # On y = 0 the gradient has no y component (symmetry), so the descent slides
    # along the axis into the saddle at 3 + root of D^3 + D - 1 = 0.
    assert result.status is Status.LOCAL_MINIMUM and not result
    real = next(r.real for r in np.roots([1, 0, 1, -1]) if abs(r.imag) < 1e-12)
    np.testing.assert_allclose(result.path[-1], [3 + real, 0.0], atol=1e-9)
    assert result.info["critical_kind"] == "saddle"
    assert_descent_invariants(problem3, result)


def test_default_world_stops_in_a_local_minimum() -> None:
    world = default_world()
    result = potential_descent(world)
    assert result.status is Status.LOCAL_MINIMUM
    assert result.info["critical_kind"] == "minimum"
    assert_descent_invariants(world, result)


def test_budget_is_reported() -> None:
    result = potential_descent(default_world(), max_steps=3)
    assert result.status is Status.MAX_STEPS and result.steps == 3


def test_bad_parameters() -> None:
    with pytest.raises(ParameterError, match="max_steps"):
        potential_descent(default_world(), max_steps=0)
    with pytest.raises(ParameterError, match="d_star"):
        potential_descent(default_world(), d_star=-1.0)


def coord(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_subnormal=False)


@settings(max_examples=examples(15))
@given(
    st.tuples(coord(-8, 8), coord(-8, 8)),
    st.tuples(coord(-3, 3), coord(-3, 3)),
    coord(0.5, 2.0),
    st.tuples(coord(3, 6), coord(-6, -3)),
)
def test_random_worlds_descent_invariants(start, centre, radius, square) -> None:
    sx, sy = square
    box = Polygon([(sx, sy), (sx + 1.5, sy), (sx + 1.5, sy + 1.0), (sx, sy + 1.0)])
    assume(np.hypot(*centre) > radius + 0.1)  # goal (0, 0) free
    try:
        world = World(
            obstacles=[Circle(centre, radius), box],
            start=start,
            goal=(0.0, 0.0),
            potential=PotentialParams(eta=0.5, q_star=1.5),
        )
    except WorldError:
        reject()  # overlapping obstacles or a start inside one
    result = potential_descent(world, max_steps=300)
    assert_descent_invariants(world, result)
    if result.status is Status.LOCAL_MINIMUM:
        assert result.info["final_gradient_norm"] <= 1e-6


def test_cli_plan_reaches_and_plots(examples_dir, tmp_path) -> None:
    target = tmp_path / "descent.png"
    out = run(
        "plan",
        str(examples_dir / "problem3_potential.yaml"),
        "--planner",
        "potential",
        "--json",
        "--plot",
        str(target),
    )
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["status"] == "reached"
    np.testing.assert_allclose(data["path"][-1], [0.0, 0.0], atol=1e-6)
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_plan_on_axis_exits_1(examples_dir) -> None:
    out = run(
        "plan",
        str(examples_dir / "problem3_potential.yaml"),
        "--planner",
        "potential",
        "--start",
        "6,0",
        "--json",
    )
    assert out.returncode == 1
    data = json.loads(out.stdout)
    assert data["status"] == "local_minimum"
    assert data["path"][-1][0] == pytest.approx(3.6823278038, abs=1e-9)


def test_cli_plan_flags(examples_dir) -> None:
    out = run(
        "plan",
        str(examples_dir / "problem3_potential.yaml"),
        "--planner",
        "potential",
        "--zeta",
        "2",
        "--json",
    )
    assert json.loads(out.stdout)["params"]["zeta"] == 2.0
    bad = run("plan", "--planner", "potential", "--kappa", "2")
    assert bad.returncode == 2 and "--kappa" in bad.stderr
    bad = run("plan", "--planner", "potential", "--eta", "-1")
    assert bad.returncode == 2 and "--eta" in bad.stderr
