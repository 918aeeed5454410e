"""ml.field and ml.critical_points: one entry point per field capability."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import motionlab as ml
from motionlab.fields.navigation import navigation_function
from motionlab.worlds.world import NavigationParams


def test_potential_value_at_a_point_is_the_problem_sets(examples_dir) -> None:
    world = ml.load_world(examples_dir / "problem3_potential.yaml")
    fld = ml.field("potential", world)
    assert fld.evaluate([0.5, 0]).value == 0.625
    assert fld.parameters() == {"zeta": 1.0, "d_star": 1.0, "eta": [1.0], "q_star": [1.0]}
    assert fld.length_scale == 1.0


def test_evaluate_is_vectorised_and_agrees_with_its_parts_and_finite_differences(
    examples_dir,
) -> None:
    for kind, name in (("potential", "problem3_potential.yaml"), ("navigation", None)):
        world = ml.load_world(examples_dir / name) if name else ml.default_world()
        fld = ml.field(kind, world, **({"kappa": 3} if kind == "navigation" else {}))
        pts = np.array([[[-1.5, 0.7], [2.2, -1.1]], [[4.0, 1.5], [0.3, 2.4]]])
        got = fld.evaluate(pts)
        assert got.value.shape == (2, 2) and got.gradient.shape == (2, 2, 2)
        assert got.hessian.shape == (2, 2, 2, 2)
        np.testing.assert_array_equal(got.value, fld.value(pts))
        np.testing.assert_allclose(got.gradient, fld.gradient(pts), rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(got.hessian, fld.hessian(pts), rtol=1e-12, atol=1e-15)
        h = 1e-6
        for axis in range(2):
            step = np.zeros(2)
            step[axis] = h
            fd = (fld.value(pts + step) - fld.value(pts - step)) / (2 * h)
            np.testing.assert_allclose(got.gradient[..., axis], fd, rtol=1e-6, atol=1e-8)


def test_critical_points_of_the_problem_set_potential(examples_dir) -> None:
    world = ml.load_world(examples_dir / "problem3_potential.yaml")
    found = ml.critical_points(ml.field("potential", world))
    kinds = sorted((p.kind, round(p.point[0], 4), round(p.point[1], 4)) for p in found)
    assert kinds == [("minimum", 0.0, 0.0), ("saddle", 3.6823, 0.0)]
    saddle = found.of_kind("saddle")[0]
    assert math.isclose(saddle.point[0], 3.682327803828, abs_tol=1e-9)
    assert found.morse is None and found.region == (-2.0, -3.0, 8.0, 3.0)
    assert "morse_holds" not in found.to_dict()


def test_navigation_critical_points_carry_the_morse_check() -> None:
    found = ml.critical_points(ml.field("navigation", ml.default_world(), kappa=6))
    assert found.morse is not None and found.morse.holds
    n = len(ml.default_world().obstacles)
    assert found.morse.minima - found.morse.saddles + found.morse.maxima == 1 - n
    assert found.points[0].value == 0.0 and found.points[0].kind == "minimum"


def test_kappa_auto_resolves_as_plan_does(examples_dir) -> None:
    trap = ml.load_world(examples_dir / "problem4_2_2.yaml")
    planned = ml.plan("navigation", trap, kappa="auto").params["kappa"]
    assert ml.field("navigation", trap, kappa="auto").parameters()["kappa"] == planned
    # A world whose file says kappa: auto resolves the same way, through both.
    auto_world = dataclasses.replace(trap, navigation=NavigationParams(None))
    assert ml.field("navigation", auto_world).parameters()["kappa"] == planned
    assert ml.plan("navigation", auto_world).params["kappa"] == planned
    # The kernel no longer silently takes 1 for it.
    with pytest.raises(ml.ParameterError, match=r"navigation\.kappa is 'auto'"):
        navigation_function(auto_world)


def test_bad_field_arguments_are_one_line_errors() -> None:
    world = ml.default_world()
    with pytest.raises(ml.ParameterError, match=r"^kind: unknown field 'heat'"):
        ml.field("heat", world)
    with pytest.raises(ml.ParameterError, match=r"^kappa: not an option of field 'potential'"):
        ml.field("potential", world, kappa=2)
    with pytest.raises(ml.ParameterError, match=r"^q_star: must be a number from 1e-06 to 10000"):
        ml.field("potential", world, q_star=1e12)
    with pytest.raises(ml.ParameterError, match=r"^region: need xmin < xmax"):
        ml.critical_points(ml.field("potential", world), (1, 0, 0, 1))
    with pytest.raises(ml.ParameterError, match=r"^field: expected a motionlab Field"):
        ml.critical_points("potential")  # type: ignore[arg-type]
