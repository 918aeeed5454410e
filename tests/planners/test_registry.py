"""The one entry point ml.plan: options resolved through the specs, one timer, lazy imports."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import motionlab as ml
from motionlab.planners.registry import PLANNERS, WORKSPACE_PLANNERS, planner_spec

EXAMPLE_WORLDS = {"torus-path": "problem1_rr_arm.yaml"}


def _world(name: str, examples_dir) -> ml.World:
    if name in EXAMPLE_WORLDS:
        return ml.load_world(examples_dir / EXAMPLE_WORLDS[name])
    return ml.default_world()


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_params_hold_every_option_resolved(name: str, examples_dir) -> None:
    spec = PLANNERS[name]
    # A small budget: the point is the params, not the run.
    result = ml.plan(name, _world(name, examples_dir), max_steps=np.int64(3))
    assert set(result.params) >= {o.name for o in spec.options}
    assert result.params["max_steps"] == 3 and type(result.params["max_steps"]) is int
    for option in spec.options:
        value = result.params[option.name]
        if option.name in ("step", "tol", "grad_tol", "zeta", "d_star", "eta", "q_star", "kappa"):
            # Resolved by the planner from the world: a number, never None.
            assert value is not None, option.name
        elif option.name == "lam":
            # a sphere world (the default world) has no star-to-sphere map
            assert value is None
        else:
            assert value == option.default or option.name == "max_steps", option.name
    assert result.budget_unit == spec.budget_unit and result.elapsed_s > 0
    assert result.to_dict()["budget_unit"] == spec.budget_unit


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_one_timer_in_the_registry(name: str, examples_dir) -> None:
    world = _world(name, examples_dir)
    direct = planner_spec(name).load()(world, max_steps=3)
    assert direct.elapsed_s == 0.0  # the planner itself does not time the run
    through = ml.plan(name, world, max_steps=3)
    assert through.elapsed_s > 0
    # The registry's stamp changes only params, time and budget unit.
    assert through.pieces == direct.pieces and through.length == direct.length
    assert through.events == direct.events and through.steps == direct.steps
    assert np.array_equal(through.path, direct.path) and not through.path.flags.writeable


def test_kappa_auto_resolves_to_a_number_in_params() -> None:
    result = ml.plan("navigation", ml.default_world(), kappa="auto")
    assert isinstance(result.params["kappa"], float) and result.params["kappa"] >= 1


def test_bad_options_are_refused_before_the_planner_runs() -> None:
    world = ml.default_world()
    with pytest.raises(
        ml.ParameterError, match=r"^sensor_rang: not an option of planner 'tangent-bug'"
    ):
        ml.plan("tangent-bug", world, sensor_rang=2)
    with pytest.raises(ml.ParameterError, match=r"^max_steps: .*whole number >= 1, got True$"):
        ml.plan("bug1", world, max_steps=True)
    with pytest.raises(ml.ParameterError, match=r"^max_steps: .*got 'x'$"):
        ml.plan("shortest", world, max_steps="x")
    with pytest.raises(ml.ParameterError, match=r"^zeta: must be a number from 1e-06 to 1e\+06"):
        ml.plan("potential", world, zeta=1e308)
    with pytest.raises(ml.ParameterError, match=r"^world: expected a motionlab World"):
        ml.plan("bug2", None)  # type: ignore[arg-type]
    with pytest.raises(ml.ParameterError, match=r"^planner: unknown planner 'bug3'"):
        planner_spec("bug3")


@pytest.mark.parametrize("name", sorted(WORKSPACE_PLANNERS))
def test_numpy_budgets_run_as_python_ones(name: str) -> None:
    world = ml.default_world()
    spec = PLANNERS[name]
    via_numpy = ml.plan(name, world, max_steps=np.int64(500))
    plain = ml.plan(name, world, max_steps=500)
    assert via_numpy.status is plain.status and via_numpy.length == plain.length
    # The function itself, called directly, takes NumPy budgets the same way.
    direct = spec.load()(world, max_steps=np.int64(500))
    assert direct.status is plain.status and direct.length == plain.length
    with pytest.raises(ml.ParameterError, match=r"^max_steps: expected a whole number >= 1"):
        spec.load()(world, max_steps=True)


def test_the_torus_path_uses_the_arms_start_and_goal(examples_dir) -> None:
    world = ml.load_world(examples_dir / "problem1_rr_arm.yaml")
    result = ml.plan("torus-path", world, resolution=64)
    assert world.arm is not None and result
    assert np.allclose(result.path[0], world.arm.start) and result.params["resolution"] == 64
    assert "torus-path" not in WORKSPACE_PLANNERS
    with pytest.raises(
        ml.ParameterError, match=r"^resolution: must be a whole number from 4 to 2048"
    ):
        ml.plan("torus-path", world, resolution=4096)


def test_importing_motionlab_imports_no_planner_or_kernel_module() -> None:
    code = (
        "import json, sys, motionlab, motionlab.planners.registry, motionlab.fields.registry;"
        "prefixes = ('motionlab.planners.', 'motionlab.fields.', 'motionlab.cspace');"
        "mods = lambda: [m for m in sys.modules if m.startswith(prefixes)];"
        "before = mods(); motionlab.field; motionlab.plan;"
        "print(json.dumps([before, mods()]))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    lazy, used = (set(m) for m in json.loads(out.stdout))
    # No planner module and no field or C-space kernel is imported by the entry points.
    kernels = {spec.module for spec in PLANNERS.values()} | {
        "motionlab.fields.potential",
        "motionlab.fields.navigation",
        "motionlab.fields.critical",
        "motionlab.cspace.raster",
        "motionlab.cspace.intervals",
    }
    # The registries (imported by name) are loaded; the entry point ml.field is
    # imported when first used (import motionlab is lazy), and even then no kernel is.
    assert {"motionlab.planners.registry", "motionlab.fields.registry"} <= lazy
    assert "motionlab.fields.field" not in lazy and "motionlab.fields.field" in used
    for loaded in (lazy, used):
        assert not loaded & kernels, loaded & kernels
