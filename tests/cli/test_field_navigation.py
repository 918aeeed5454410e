"""``motionlab field --kind navigation`` and ``plan --planner navigation`` pictures, run
as real commands."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from motionlab.fields.navigation import navigation_function
from motionlab.worlds import default_world


def motionlab(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "motionlab", *args], capture_output=True, text=True, timeout=300
    )


def test_at_prints_value_gradient_hessian() -> None:
    out = motionlab("field", "--kind", "navigation", "--kappa", "3", "--at=-3,6", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    nav = navigation_function(default_world(), 3)
    q = np.array([-3.0, 6.0])
    assert data["value"] == float(nav.value(q))
    assert data["gradient"] == nav.gradient(q).tolist()
    assert data["hessian"] == nav.hessian(q).tolist()
    assert data["params"] == {"kappa": 3.0}


def test_critical_points_report_the_morse_relation() -> None:
    out = motionlab("field", "--kind", "navigation", "--kappa", "2", "--critical-points", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    kinds = [c["kind"] for c in data["critical_points"]]
    assert kinds.count("minimum") == data["minima"] == 2
    assert kinds.count("saddle") == data["saddles"] == 4
    assert data["morse_sum"] == data["morse_expected"] == -2
    assert data["morse_holds"] is True
    goal = data["critical_points"][0]
    assert (goal["point"], goal["kind"], goal["value"]) == ([9.0, 0.0], "minimum", 0.0)
    assert all(c["smooth"] for c in data["critical_points"])  # phi is smooth in free space


def test_field_and_plan_pictures(examples_dir, tmp_path) -> None:
    field_png = tmp_path / "field.png"
    out = motionlab("field", "--kind", "navigation", "--kappa", "2", "--plot", str(field_png))
    assert out.returncode == 0, out.stderr
    assert field_png.stat().st_size > 10_000
    plan_png, gif = tmp_path / "plan.png", tmp_path / "plan.gif"
    world = str(examples_dir / "problem4_2_2.yaml")
    out = motionlab(
        "plan", world, "--planner", "navigation", "--kappa", "2",
        "--plot", str(plan_png), "--animate", str(gif),
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert plan_png.stat().st_size > 10_000 and gif.stat().st_size > 10_000


def test_bad_input_exits_2_with_one_line(tmp_path) -> None:
    box = tmp_path / "box.yaml"
    box.write_text("boundary: {box: {min: [-5, -5], max: [5, 5]}}\nstart: [-4, 0]\ngoal: [4, 0]\n")
    cases = [
        ("field", "--kind", "navigation", "--kappa", "auto", "--at", "0,0"),
        ("field", "--kind", "navigation", "--kappa", "0.5", "--at", "0,0"),
        ("field", str(box), "--kind", "navigation", "--at", "0,0"),
        ("field", "--kind", "navigation", "--eta", "2", "--at", "0,0"),
        ("plan", "--planner", "navigation", "--zeta", "2"),
    ]
    for args in cases:
        out = motionlab(*args)
        assert out.returncode == 2, args
        lines = out.stderr.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in out.stderr, args
    png = tmp_path / "never.png"
    out = motionlab("plan", str(box), "--planner", "navigation", "--plot", str(png))
    assert out.returncode == 2 and "sphere world" in out.stderr and not png.exists()
