"""``motionlab cspace`` run as a real command."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from motionlab.cspace.intervals import collides
from motionlab.cspace.raster import cspace_map
from motionlab.worlds import load_world

from ..cli_run import run


def test_problem1_certified_three_components(examples_dir: Path) -> None:
    out = run("cspace", str(examples_dir / "problem1_rr_arm.yaml"), "--certify", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert len(data["components"]) == 3
    assert data["certified"] is True
    assert data["conservative_components"] == data["optimistic_components"] == 3
    assert data["resolution"] == 256
    assert {o["index"] for o in data["obstacles"]} == {0, 1, 2, 3}
    assert sum(c["cells"] for c in data["components"]) == round(data["free_fraction"] * 256**2)


def test_at_and_save(examples_dir: Path, tmp_path: Path) -> None:
    world_file = examples_dir / "problem1_rr_arm.yaml"
    world = load_world(world_file)
    q = (4.0, 1.0)
    out = run("cspace", str(world_file), "--at", "4.0,1.0", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    hit, walls = collides(world, q)
    assert data["collides"] == hit and data["obstacles"] == list(walls) and hit
    npz = tmp_path / "c.npz"
    out = run("cspace", str(world_file), "--resolution", "64", "--save", str(npz))
    assert out.returncode == 0, out.stderr
    saved = np.load(npz)
    cmap = cspace_map(world, 64)
    np.testing.assert_array_equal(saved["occupied"], cmap.occupied)
    np.testing.assert_array_equal(saved["labels"], cmap.labels)


def test_path_and_pictures(examples_dir: Path, tmp_path: Path) -> None:
    files = [tmp_path / "c.png", tmp_path / "t.png", tmp_path / "a.gif"]
    out = run(
        "cspace",
        str(examples_dir / "problem1_rr_arm.yaml"),
        "--resolution", "64", "--path", "--json",
        "--plot", str(files[0]), "--torus", str(files[1]), "--animate", str(files[2]),
        "--torus-components",
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["path"]["status"] == "reached"
    assert all(f.stat().st_size > 1000 for f in files)


def test_bad_input_exits_2(tmp_path: Path, examples_dir: Path) -> None:
    out = run("cspace")  # the default world has no arm
    assert out.returncode == 2 and "arm" in out.stderr and "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
    for bad in ("0", "3", "-5", "abc", "2.5", "99999", "1e9", "nan", "inf", ""):
        out = run("cspace", str(examples_dir / "problem1_rr_arm.yaml"), "--resolution", bad)
        assert out.returncode == 2 and "--resolution" in out.stderr, (bad, out.stderr)
        assert len(out.stderr.strip().splitlines()) == 1 and not out.stdout
    for bad in ("1,2,3", "1", "", "nan,1", "a,b"):
        out = run("cspace", str(examples_dir / "problem1_rr_arm.yaml"), "--at", bad)
        assert out.returncode == 2 and "--at" in out.stderr, (bad, out.stderr)
        assert len(out.stderr.strip().splitlines()) == 1 and not out.stdout
    # The path graph is bounded: a huge resolution with --path is refused up front.
    out = run(
        "cspace", str(examples_dir / "problem1_rr_arm.yaml"), "--resolution", "8192", "--path"
    )
    assert out.returncode == 2 and "2048" in out.stderr
    world = tmp_path / "w.yaml"
    world.write_text(
        "arm: {base: [0, 0], links: [1, 1], start: [0, 0]}\n"
        "obstacles:\n  - {circle: {center: [1.5, 0], radius: 0.2}}\n"
    )
    out = run("cspace", str(world))
    assert out.returncode == 2 and "arm.start" in out.stderr
    png = tmp_path / "x.jpg"
    out = run("cspace", str(world), "--plot", str(png))
    assert out.returncode == 2 and not png.exists()


def test_nothing_occupied_gives_infinite_clearance_as_a_string(tmp_path: Path) -> None:
    world = tmp_path / "far.yaml"
    world.write_text(
        "arm: {base: [0, 0], links: [1, 1]}\n"
        "obstacles:\n  - {circle: {center: [5, 0], radius: 0.5}}\n"
    )
    out = run("cspace", str(world), "--resolution", "16", "--json", "--certify")
    assert out.returncode == 0, out.stderr
    # JSON has no infinity: non-finite numbers are the strings "inf", "-inf", "nan".
    assert "Infinity" not in out.stdout
    data = json.loads(out.stdout)
    assert data["free_fraction"] == 1.0 and data["certified"] is True
    assert data["components"] == [
        {"id": 1, "cells": 256, "representative": [np.pi / 16, np.pi / 16], "clearance": "inf"}
    ]


def test_torus_visibility() -> None:
    # Orthographic view from +x: the outer equator's near point is seen, its
    # far point (behind the tube and the hole) is not.
    from motionlab.plotting.cspace import _visible

    points = np.array([[2.9, 0.0, 0.0], [-2.9, 0.0, 0.0], [0.0, 2.9, 0.0]])
    seen = _visible(points, np.array([1.0, 0.0, 0.0]), 2.0, 0.9)
    assert seen.tolist() == [True, False, True]
