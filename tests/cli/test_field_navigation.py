"""``motionlab field --kind navigation`` and ``plan --planner navigation`` pictures, run
as real commands."""

from __future__ import annotations

import json

import numpy as np
from PIL import Image

from motionlab.fields.navigation import navigation_function
from motionlab.worlds import default_world

from ..cli_run import run


def test_at_prints_value_gradient_hessian() -> None:
    out = run("field", "--kind", "navigation", "--kappa", "3", "--at=-3,6", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    nav = navigation_function(default_world(), 3)
    q = np.array([-3.0, 6.0])
    assert data["value"] == float(nav.value(q))
    assert data["gradient"] == nav.gradient(q).tolist()
    assert data["hessian"] == nav.hessian(q).tolist()
    assert data["params"] == {"kappa": 3.0, "lam": None}


def test_morse_reports_the_relation() -> None:
    out = run("field", "--kind", "navigation", "--kappa", "2", "--morse", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    kinds = [c["kind"] for c in data["critical_points"]]
    assert kinds.count("minimum") == data["minima"] == 2
    assert kinds.count("saddle") == data["saddles"] == 4
    assert kinds.count("maximum") == data["maxima"] == 0
    assert data["morse_sum"] == data["morse_expected"] == -2
    assert data["morse_holds"] is True and data["region_covers_disk"] is True
    goal = data["critical_points"][0]
    assert (goal["point"], goal["kind"], goal["value"]) == ([9.0, 0.0], "minimum", 0.0)
    assert all(c["smooth"] for c in data["critical_points"])  # phi is smooth in free space
    text = run("field", "--kind", "navigation", "--kappa", "2", "--morse")
    assert text.returncode == 0, text.stderr
    lines = text.stdout.splitlines()
    assert lines[:3] == ["minima    2", "saddles   4", "maxima    0"]
    assert lines[3].startswith("spurious  minimum at (-5.73853")
    assert lines[-1].startswith("morse") and lines[-1].endswith("= -2: holds")


def test_critical_points_json_is_the_section6_list() -> None:
    # DESIGN.md section 6: a list of {point, kind, value} for every field kind.
    out = run("field", "--kind", "navigation", "--kappa", "6", "--critical-points", "--json")
    assert out.returncode == 0, out.stderr
    points = json.loads(out.stdout)
    assert isinstance(points, list)
    assert all({"point", "kind", "value"} <= set(p) for p in points)
    assert [p["kind"] for p in points] == ["minimum", "saddle", "saddle", "saddle"]
    text = run("field", "--kind", "navigation", "--kappa", "6", "--critical-points")
    assert text.returncode == 0, text.stderr
    lines = text.stdout.splitlines()
    assert [line.split()[0] for line in lines[:-1]] == [p["kind"] for p in points]
    assert lines[-1] == (
        "morse     minima - saddles + maxima = 1 - 3 + 0 = -2; expected 1 - obstacles = -2: holds"
    )


def test_morse_on_part_of_the_disk_is_not_a_check() -> None:
    out = run(
        "field", "--kind", "navigation", "--kappa", "6", "--morse", "--region", "0,-10,10,10",
        "--json",
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["region_covers_disk"] is False and data["morse_holds"] is False


def test_field_and_plan_pictures(examples_dir, tmp_path) -> None:
    field_png = tmp_path / "field.png"
    out = run("field", "--kind", "navigation", "--kappa", "2", "--plot", str(field_png))
    assert out.returncode == 0, out.stderr
    assert field_png.stat().st_size > 10_000
    plan_png, gif = tmp_path / "plan.png", tmp_path / "plan.gif"
    world = str(examples_dir / "problem4_2_2.yaml")
    out = run(
        "plan", world, "--planner", "navigation", "--kappa", "2",
        "--plot", str(plan_png), "--animate", str(gif),
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert plan_png.stat().st_size > 10_000 and gif.stat().st_size > 10_000


def test_bad_input_exits_2_with_one_line(tmp_path) -> None:
    # a box world is a star world now; a comb-shaped boundary is out of the method's reach
    box = tmp_path / "comb.yaml"
    box.write_text(
        "boundary: {polygon: [[0, 0], [5, 0], [5, 3], [4, 3], [4, 1], [3, 1], [3, 3], [2, 3], "
        "[2, 1], [0, 1]]}\nstart: [0.5, 0.5]\ngoal: [4.5, 2.5]\n"
    )
    cases = [
        ("field", "--kind", "navigation", "--kappa", "xyz", "--at", "0,0"),
        ("field", "--kind", "navigation", "--kappa", "0.5", "--at", "0,0"),
        ("field", "--kind", "navigation", "--kappa", "1e308", "--at", "0,0"),
        ("field", str(box), "--kind", "navigation", "--at", "0,0"),
        ("field", "--kind", "navigation", "--eta", "2", "--at", "0,0"),
        ("plan", "--planner", "navigation", "--zeta", "2"),
        ("field", "--kind", "potential", "--morse"),
        ("field", "--kind", "navigation", "--morse", "--at", "0,0"),
    ]
    for args in cases:
        out = run(*args)
        assert out.returncode == 2, args
        lines = out.stderr.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in out.stderr, args
    png = tmp_path / "never.png"
    out = run("plan", str(box), "--planner", "navigation", "--plot", str(png))
    assert out.returncode == 2 and "not star-shaped" in out.stderr and not png.exists()


def test_star_world_pictures(examples_dir, tmp_path) -> None:
    """Polygon worlds: field --plot draws the layers and phi; plan --plot adds the descent,
    --animate replays it in the world and the model world."""
    world = str(examples_dir / "problem2_polygons.yaml")
    field_png = tmp_path / "layers.png"
    out = run("field", world, "--kind", "navigation", "--plot", str(field_png), "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["plot"] == str(field_png)
    assert (data["minima"], data["saddles"], data["maxima"]) == (1, 4, 0)
    with Image.open(field_png) as im:
        width, height = im.size
    # two rows: the three layers over the surface and the contours
    assert width > 1500 and 0.5 * width < height < width
    plan_png, gif = tmp_path / "plan.png", tmp_path / "plan.gif"
    out = run(
        "plan", world, "--planner", "navigation", "--max-steps", "25",
        "--plot", str(plan_png), "--animate", str(gif),
    )  # fmt: skip
    assert out.returncode == 1, out.stderr  # 25 steps do not reach the goal: max_steps
    assert "Traceback" not in out.stderr
    with Image.open(plan_png) as im:
        assert im.size == (width, height)
    with Image.open(gif) as im:
        # evenly spaced frames of a 26-point path: repeated frames are merged
        assert 2 <= im.n_frames <= 24 and im.size[0] > im.size[1]
