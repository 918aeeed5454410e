"""The API's computations in-process: the same answers as the library's own entry points,
options checked by the specs, worlds by the files' loader, rasters run-length coded."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import motionlab as ml
from motionlab.errors import ParameterError, WorldError
from motionlab.planners.registry import run_planner
from motionlab.serve.compute import check, cspace, field, parse_world, plan, planner_options, rle
from motionlab.serve.limits import BudgetError, Limits
from motionlab.worlds import world_to_dict

from ..budget import examples


def decode(runs: list[int], size: int) -> np.ndarray:
    values, counts = np.array(runs[0::2]), np.array(runs[1::2])
    assert counts.sum() == size and np.all(counts > 0)
    # a run code never has two neighbouring runs of the same value
    assert np.all(values[1:] != values[:-1])
    return np.repeat(values, counts)


@given(arrays(np.int32, st.integers(0, 300), elements=st.integers(0, 3)))
@settings(max_examples=examples(60), deadline=None)
def test_rle_round_trip(data: np.ndarray) -> None:
    runs = rle(data)
    if data.size == 0:
        assert runs == []
    else:
        np.testing.assert_array_equal(decode(runs, data.size), data)


def test_planner_options_are_the_specs_checks() -> None:
    assert planner_options("tangent-bug", None) == {}
    assert planner_options("tangent-bug", {"sensor_range": "inf", "turn": "right"}) == {
        "sensor_range": math.inf,
        "turn": "right",
    }
    assert planner_options("tangent-bug", {"sensor_range": "", "step": None}) == {}
    assert planner_options("navigation", {"kappa": "auto"}) == {"kappa": "auto"}
    assert planner_options("bug2", {"max_steps": np.int64(7)}) == {"max_steps": 7}
    with pytest.raises(ParameterError, match=r"^options: expected a mapping, got \[1\]$"):
        planner_options("bug2", [1])
    with pytest.raises(
        ParameterError,
        match=r"^options\.warp: not an option of planner 'bug2' \(allowed: turn, max_steps\)$",
    ):
        planner_options("bug2", {"warp": 1})
    with pytest.raises(ParameterError, match=r"^options\.turn: "):
        planner_options("bug2", {"turn": "up"})
    with pytest.raises(ParameterError, match=r"^options\.max_steps: "):
        planner_options("bug2", {"max_steps": True})


def test_worlds_come_from_mappings_or_text_through_the_files_loader(examples_dir: Path) -> None:
    text = (examples_dir / "problem3_potential.yaml").read_text(encoding="utf-8")
    from_text = parse_world(text)
    from_mapping = parse_world(yaml.safe_load(text))
    assert from_text == from_mapping == ml.load_world(examples_dir / "problem3_potential.yaml")
    with pytest.raises(WorldError, match=r"^world: missing"):
        parse_world(None)
    with pytest.raises(WorldError, match=r"^world: "):
        parse_world({"obstacles": [{"circle": {"center": [0, 0], "radius": -1}}]})
    many = {"obstacles": [{"circle": {"center": [3 * k, 0], "radius": 1}} for k in range(5)]}
    with pytest.raises(BudgetError, match="obstacles"):
        parse_world(many, Limits(max_obstacles=4))
    assert len(parse_world(many, Limits(max_obstacles=5)).obstacles) == 5


def test_check_gives_the_world_back_as_yaml_that_loads_to_it() -> None:
    data = world_to_dict(ml.default_world())
    out = check(data)
    assert out["valid"] is True and out["summary"]
    assert parse_world(out["yaml"]) == ml.default_world()
    assert out["world"] == yaml.safe_load(out["yaml"])


@pytest.mark.parametrize(("planner", "options"), [("bug2", {"turn": "right"}), ("shortest", {})])
def test_plan_is_the_registrys_result(planner: str, options: dict[str, Any]) -> None:
    world = ml.default_world()
    served = plan(world_to_dict(world), planner, options)
    direct = run_planner(planner, world, **options).to_dict()
    served.pop("elapsed_s")
    direct.pop("elapsed_s")
    assert served == direct


def test_plan_budget_on_steps() -> None:
    with pytest.raises(BudgetError, match="max_steps"):
        plan(world_to_dict(ml.default_world()), "bug2", {"max_steps": 11}, Limits(max_steps=10))


def test_the_potential_field_grid_is_the_field_in_float32(examples_dir: Path) -> None:
    world = ml.load_world(examples_dir / "problem3_potential.yaml")
    out = field(world_to_dict(world), "potential", resolution=21, arrows=5, region=[-2, -3, 8, 3])
    assert out["region"] == [-2.0, -3.0, 8.0, 3.0] and out["resolution"] == 21
    xs, ys = np.linspace(-2, 8, 21), np.linspace(-3, 3, 21)
    grid = np.stack(np.meshgrid(xs, ys), axis=-1)
    pot = ml.field("potential", world)
    expected = np.where(world.clearance(grid) > 0, pot.value(grid), np.nan).ravel()
    got = np.array([np.nan if v is None else v for v in out["values"]])
    np.testing.assert_array_equal(np.isnan(got), np.isnan(expected))
    ok = ~np.isnan(expected)
    np.testing.assert_allclose(got[ok], expected[ok], rtol=2**-23)
    directions = np.array(out["gradient"]["directions"])
    np.testing.assert_allclose(np.linalg.norm(directions, axis=1), 1.0, rtol=1e-12)
    at = np.array(out["gradient"]["points"])
    g = -np.asarray(pot.gradient(at))
    np.testing.assert_allclose(directions, g / np.linalg.norm(g, axis=1, keepdims=True))
    kinds = sorted((c["kind"], round(c["point"][0], 4)) for c in out["critical_points"])
    assert kinds == [("minimum", 0.0), ("saddle", 3.6823)]
    assert out["descent"]["status"] == "reached"
    assert out["params"] == {"zeta": 1.0, "d_star": 1.0, "eta": [1.0], "q_star": [1.0]}


def test_field_parameters_are_the_kinds_own() -> None:
    data = world_to_dict(ml.default_world())
    with pytest.raises(
        ParameterError, match=r"^params\.kappa: not a parameter of kind 'potential'"
    ):
        field(data, "potential", params={"kappa": 2})
    with pytest.raises(ParameterError, match=r"^params\.kappa: the field needs a number >= 1"):
        field(data, "navigation", params={"kappa": "auto"}, critical=False)
    with pytest.raises(ParameterError, match=r"^params: expected a mapping"):
        field(data, "potential", params=[1])
    out = field(data, "navigation", params={"kappa": 3}, resolution=8, arrows=2, critical=False)
    assert out["params"] == {"kappa": 3.0} and out["critical_points"] is None


def test_cspace_raster_codes_decode_to_the_map(examples_dir: Path) -> None:
    world = ml.load_world(examples_dir / "problem1_rr_arm.yaml")
    out = cspace(world_to_dict(world), resolution=32)
    cmap = ml.cspace(world, resolution=32)
    labels = decode(out["labels"], 32 * 32).reshape(32, 32)
    np.testing.assert_array_equal(labels, cmap.labels)
    owner = decode(out["owner"], 32 * 32).reshape(32, 32)
    masks = np.asarray(cmap.masks)
    np.testing.assert_array_equal(owner == 0, ~masks.any(axis=0))
    hit = owner > 0
    # the owner is a wall in collision there, and no wall listed before it is
    assert np.all(masks[(owner[hit] - 1, *np.nonzero(hit))])
    earlier = np.arange(len(masks))[:, None, None] < (owner - 1)[None]
    assert not np.any(masks & earlier & hit[None])
    assert out["arm"]["links"] == [1.0, 1.2] and out["path"]["status"] == "reached"
    assert len(out["components"]) == 3
