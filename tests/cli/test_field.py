"""``motionlab field`` through the real command."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ..cli_run import run


def problem3_field(examples_dir, *args: str):
    """``motionlab field examples/problem3_potential.yaml --kind potential ARGS``."""
    return run("field", str(examples_dir / "problem3_potential.yaml"), "--kind", "potential", *args)


def test_at_prints_problem3_numbers(examples_dir) -> None:
    out = problem3_field(
        examples_dir,
        "--at",
        "0.5,0",
        "--json",
    )
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert abs(data["value"] - 0.625) <= 1e-12
    np.testing.assert_allclose(data["gradient"], [4.5, 0.0], atol=1e-12)
    # d2U/dx2 = zeta + f''(D) = 1 + eta (3/D - 2/Q)/D^3 = 1 + 32; across: 1 + f'(D)/|q - c|.
    np.testing.assert_allclose(data["hessian"], [[33.0, 0.0], [0.0, 1 - 4 / 1.5]], atol=1e-12)
    assert data["smooth"] is True


def test_at_on_a_kink_reports_no_hessian(examples_dir) -> None:
    out = problem3_field(
        examples_dir,
        "--at",
        "0,-1",
        "--json",
    )
    data = json.loads(out.stdout)
    assert data["smooth"] is False and data["hessian"] is None
    assert any("d_star" in n for n in data["notes"])


def test_critical_points_json(examples_dir) -> None:
    out = problem3_field(
        examples_dir,
        "--critical-points",
        "--json",
    )
    assert out.returncode == 0, out.stderr
    points = json.loads(out.stdout)
    assert [p["kind"] for p in points] == ["minimum", "saddle"]
    assert points[1]["point"][0] == pytest.approx(3.682327803828, abs=1e-10)
    assert set(points[0]) == {"point", "kind", "value", "smooth"}
    # The goal lies on the obstacle's Q* shell, where the Hessian jumps: no Hessian there.
    assert [p["smooth"] for p in points] == [False, True]
    # The default region (the box of start, goal and obstacle grown by 2 Q*) holds
    # every critical point: beyond Q* of the obstacle only the attraction acts, whose
    # gradient vanishes at the goal alone. So the count is the plane-minus-one-disk
    # Morse relation: minima - saddles + maxima = 1 - 1.
    kinds = [p["kind"] for p in points]
    assert kinds.count("minimum") - kinds.count("saddle") + kinds.count("maximum") == 0


def test_critical_points_text_prints_the_goal_at_zero_without_a_minus_sign(examples_dir) -> None:
    # The search finds the goal's minimum a few 1e-15 off (0, 0); printed to 10 decimals
    # that is zero, and a "-0.0000000000" would read as a different point.
    out = problem3_field(examples_dir, "--critical-points")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0].startswith("minimum  (0.0000000000, 0.0000000000)  value ")
    assert lines[1].startswith("saddle   (3.6823278038, 0.0000000000)  value 3.29070609")
    assert "-0.0" not in out.stdout


def test_flags_override_world_parameters(examples_dir) -> None:
    out = problem3_field(
        examples_dir,
        "--at",
        "0.5,0",
        "--eta",
        "2",
        "--json",
    )
    assert json.loads(out.stdout)["value"] == pytest.approx(0.125 + 1.0, abs=1e-12)


def test_region_restricts_the_search(examples_dir) -> None:
    out = problem3_field(
        examples_dir,
        "--critical-points",
        "--region",
        "3,-1,5,1",
        "--json",
    )
    assert [p["kind"] for p in json.loads(out.stdout)] == ["saddle"]


def test_plot_writes_a_png(examples_dir, tmp_path) -> None:
    target = tmp_path / "field.png"
    out = problem3_field(
        examples_dir,
        "--plot",
        str(target),
    )
    assert out.returncode == 0, out.stderr
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--at", "1,x"], "--at"),
        (["--at", "1,1", "--zeta", "0"], "--zeta"),
        (["--critical-points", "--region", "1,0,0,1"], "--region"),
        (["--critical-points", "--region", "0,0,1e308,1"], "region"),
        (["--critical-points", "--region", "0,0,1000,1000"], "at most"),
        (["--plot", "out.txt"], "--plot"),
    ],
)
def test_bad_input_is_one_line_exit_2(examples_dir, tmp_path, args, needle) -> None:
    out = run("field", str(examples_dir / "problem3_potential.yaml"), "--kind", "potential", *args)
    assert out.returncode == 2
    assert needle in out.stderr and len(out.stderr.strip().splitlines()) == 1
    assert out.stdout == ""
