"""``motionlab check`` and JSON output edge cases, through the real command."""

from __future__ import annotations

import json

from ..cli_run import run

ARM_WORLD = """
boundary: {circle: {center: [0, 0], radius: 10}}
obstacles:
  - {circle: {center: [3, 0], radius: 0.5}}
arm: {base: [0, 0], links: [2, 2], start: %s}
"""


def test_check_accepts_a_valid_world(tmp_path) -> None:
    world = tmp_path / "arm.yaml"
    world.write_text(ARM_WORLD % "[1.5, 0]")
    done = run("check", str(world), cwd=tmp_path)
    assert done.returncode == 0
    assert "valid world" in done.stdout


def test_check_rejects_an_arm_start_in_collision(tmp_path) -> None:
    # q = (0, 0): the arm lies along the x axis and its tip (4, 0) passes
    # through the circle at (3, 0).
    world = tmp_path / "arm.yaml"
    world.write_text(ARM_WORLD % "[0, 0]")
    done = run("check", str(world), cwd=tmp_path)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1
    assert "arm.start" in lines[0] and "obstacle 0" in lines[0] and str(world) in lines[0]


def test_cspace_json_of_an_obstacle_free_torus_is_valid_json(tmp_path) -> None:
    # With nothing in reach the clearance is unbounded: JSON has no inf, so it
    # is written as the string "inf" rather than crashing.
    world = tmp_path / "free.yaml"
    world.write_text("arm: {base: [0, 0], links: [1, 1]}\n")
    done = run("cspace", str(world), "--resolution", "32", "--json", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    data = json.loads(done.stdout)
    assert data["free_fraction"] == 1.0
    assert len(data["components"]) == 1
    assert data["components"][0]["cells"] == 32 * 32
