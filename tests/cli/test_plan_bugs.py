"""``motionlab plan`` with the Bug planners: the real command, exit codes, pictures."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from ..cli_run import run as motionlab

RING_WORLD = """\
boundary: {box: {min: [-10, -10], max: [10, 10]}}
start: [-8, 0.5]
goal: [0, 0]
obstacles:
  - polygon:
      shell: [[-3, -3], [3, -3], [3, 3], [-3, 3]]
      holes: [[[-1, -1], [1, -1], [1, 1], [-1, 1]]]
"""


def test_bug2_turn_right_json() -> None:
    run = motionlab("plan", "--planner", "bug2", "--turn", "right", "--json")
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    x_hit, x_leave = 4 - math.sqrt(15), 4 + math.sqrt(15)
    arc = 4 * ((math.atan2(-1, x_leave - 4) - math.atan2(-1, x_hit - 4)) % (2 * math.pi))
    assert out["status"] == "reached"
    assert out["length"] == pytest.approx(x_hit + 9 + arc + 9 - x_leave, rel=1e-9)
    assert [e["kind"] for e in out["events"]] == ["hit", "m_line", "leave"]
    assert out["params"]["turn"] == "right"


@pytest.mark.parametrize(
    "args",
    [
        ["--planner", "bug1"],
        ["--planner", "bug2", "--turn", "right"],
        ["--planner", "tangent-bug", "--sensor-range", "0"],
        ["--planner", "tangent-bug", "--sensor-range", "2"],
        ["--planner", "tangent-bug", "--sensor-range", "inf"],
    ],
)
def test_goal_in_a_ring_exits_1(tmp_path: Path, args: list[str]) -> None:
    world = tmp_path / "ring.yaml"
    world.write_text(RING_WORLD)
    run = motionlab("plan", str(world), *args, "--json")
    assert run.returncode == 1, run.stderr
    out = json.loads(run.stdout)
    assert out["status"] == "unreachable"
    assert out["steps"] <= 10  # quickly: one approach and one loop round the shell


def test_bug1_return_reverse_is_passed() -> None:
    run = motionlab(
        "plan", "--planner", "bug1", "--bug1-return", "reverse", "--turn", "right", "--json"
    )
    assert run.returncode == 0
    assert json.loads(run.stdout)["params"]["return_mode"] == "reverse"


@pytest.mark.parametrize(
    ("args", "flag"),
    [
        (["--planner", "bug2", "--sensor-range", "2"], "--sensor-range"),
        (["--planner", "bug2", "--bug1-return", "reverse"], "--bug1-return"),
        (["--planner", "bug1", "--vector-field", "{tmp}/x.png"], "--vector-field"),
        (["--planner", "bug1", "--kappa", "2"], "--kappa"),
    ],
)
def test_flags_of_other_planners_are_rejected(tmp_path: Path, args: list[str], flag: str) -> None:
    run = motionlab(
        "plan", *(a.format(tmp=tmp_path) for a in args), "--plot", str(tmp_path / "p.png")
    )
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and flag in lines[0] and "Traceback" not in run.stderr
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_pictures_are_written(tmp_path: Path) -> None:
    files = [tmp_path / n for n in ("path.png", "replay.gif", "field.png")]
    run = motionlab(
        "plan",
        "--planner",
        "bug2",
        "--plot",
        str(files[0]),
        "--animate",
        str(files[1]),
        "--vector-field",
        str(files[2]),
    )
    assert run.returncode == 0, run.stderr
    assert files[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert files[1].read_bytes()[:6] == b"GIF89a"
    assert files[2].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
