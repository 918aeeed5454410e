"""``motionlab plan --planner shortest`` through the real command."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from motionlab.planners.shortest import shortest_path
from motionlab.worlds import default_world, load_world

from ..cli_run import run


def test_json_keys_and_optimum(tmp_path: Path) -> None:
    proc = run("plan", "--planner", "shortest", "--json", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert {"planner", "status", "length", "path", "events", "elapsed_s"} <= set(data)
    assert data["planner"] == "shortest" and data["status"] == "reached"
    assert data["length"] == pytest.approx(shortest_path(default_world()).length, rel=1e-12)
    assert data["length"] == pytest.approx(19.345, abs=5e-4)
    path = np.array(data["path"])
    assert np.allclose(path[0], (-9, 0)) and np.allclose(path[-1], (9, 0))
    assert default_world().clearance(path).min() >= -1e-9 * default_world().scale


def test_example_file_equals_default(tmp_path: Path, examples_dir: Path) -> None:
    world_file = examples_dir / "problem4_disk_world.yaml"
    proc = run("plan", str(world_file), "--planner", "shortest", "--json", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["length"] == pytest.approx(
        shortest_path(load_world(world_file)).length, rel=1e-12
    )


def test_plot_writes_a_png(tmp_path: Path) -> None:
    proc = run("plan", "--planner", "shortest", "--plot", "shortest.png", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    data = (tmp_path / "shortest.png").read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    from PIL import Image

    with Image.open(tmp_path / "shortest.png") as image:
        assert min(image.size) >= 300
        # Not blank: the path, obstacles and boundary give many colours.
        assert len(image.convert("RGB").getcolors(maxcolors=1 << 20) or []) > 20


def test_unreachable_exits_1(tmp_path: Path) -> None:
    (tmp_path / "sealed.yaml").write_text(
        "boundary: {box: {min: [-5, -5], max: [5, 5]}}\nstart: [-4.5, 0]\ngoal: [0, 0]\n"
        "obstacles:\n  - polygon: {shell: [[-4, -4], [4, -4], [4, 4], [-4, 4]], "
        "holes: [[[-2, -2], [2, -2], [2, 2], [-2, 2]]]}\n",
        encoding="utf-8",
    )
    proc = run("plan", "sealed.yaml", "--planner", "shortest", "--json", cwd=tmp_path)
    assert proc.returncode == 1
    assert json.loads(proc.stdout)["status"] == "unreachable"


def test_circles_and_points_flags(tmp_path: Path) -> None:
    proc = run(
        "plan",
        "--planner",
        "shortest",
        "--circles",
        "[((0,0),2)]",
        "--start",
        "-5,0",
        "--goal",
        "5,0",
        "--json",
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    # Two tangents of length sqrt(25 - 4) and a half-turn less twice the
    # tangent angle acos(2 / 5), by hand.
    expected = 2 * np.sqrt(21) + 2 * (np.pi - 2 * np.arccos(2 / 5))
    assert json.loads(proc.stdout)["length"] == pytest.approx(expected, rel=1e-12)
