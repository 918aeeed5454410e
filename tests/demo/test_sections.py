"""The demo's parts (demo/sections): every section and figure in the report, the key numbers
against the problem set, and which checks quote the sheet."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from PIL import Image

from motionlab.demo.sections import SECTIONS

from ..cli_run import run
from .report_page import AGG, report_page

KEYS = [
    "1a", "1b", "1c", "2a", "2b", "2c", "2nav", "3a", "3b", "3c", "4.1", "4.2", "4.3a", "4.3b",
]  # fmt: skip


@pytest.fixture(scope="module")
def demo(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, subprocess.CompletedProcess[str]]:
    out = tmp_path_factory.mktemp("demo") / "report"
    return out, run("demo", "--out", str(out), timeout=None, env=AGG)


@pytest.fixture(scope="module")
def results(demo: tuple[Path, Any]) -> dict[str, Any]:
    out, _ = demo
    data: dict[str, Any] = json.loads((out / "results.json").read_text(encoding="utf-8"))
    return data["sections"]


def test_the_sections_are_the_problem_set_parts_in_order() -> None:
    assert [s.key for s in SECTIONS] == KEYS


def test_the_demo_agrees_with_the_problem_set(demo: tuple[Path, Any]) -> None:
    out, proc = demo
    assert proc.returncode == 0, proc.stderr
    assert "every number agrees" in proc.stdout
    assert proc.stderr.count(f"{len(KEYS)}/{len(KEYS)} finished") == 1
    # The summary table lists every part.
    rows = [line.split()[0] for line in proc.stdout.splitlines()[1:-1]]
    assert rows == KEYS
    data = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert data["ok"] is True
    assert all(c["ok"] for s in data["sections"].values() for c in s["checks"])
    assert all(
        (c["source"] == "problem set") == (c["sheet"] is not None)
        for s in data["sections"].values()
        for c in s["checks"]
    )


def test_every_section_and_figure_is_in_the_report(demo: tuple[Path, Any]) -> None:
    out, _ = demo
    page = report_page(out)
    assert page.sections == KEYS
    assert page.scripts == 0
    assert len(page.images) >= len(KEYS)
    for src in page.images:
        assert not Path(src).is_absolute() and "/" not in src
        with Image.open(out / src) as image:
            assert image.width > 100 and image.height > 100
            if src.endswith(".gif"):
                assert 2 <= image.n_frames <= 80
    data = json.loads((out / "results.json").read_text(encoding="utf-8"))
    listed = sorted(f for s in data["sections"].values() for f in s["figures"])
    assert listed == sorted(page.images)
    for key in KEYS:
        assert any(f.startswith(f"{key}_") for f in data["sections"][key]["figures"])


def test_potential_value_gradient_and_critical_point(results: dict[str, Any]) -> None:
    b = results["3b"]["numbers"]
    assert b["value"] == pytest.approx(0.625, abs=1e-12)
    assert b["gradient"] == pytest.approx([4.5, 0.0], abs=1e-12)
    c = results["3c"]["numbers"]["beyond the obstacle"]
    assert c["point"] == pytest.approx([3.6823, 0.0], abs=5e-5)
    assert c["kind"] == "saddle"
    kinds = sorted(p["kind"] for p in results["3c"]["numbers"]["critical points"])
    assert kinds == ["minimum", "saddle"]


def test_cspace_components(results: dict[str, Any]) -> None:
    numbers = results["1b"]["numbers"]
    assert numbers["components"] == 3
    assert numbers["certification"]["certified"] is True
    reps = results["1c"]["numbers"]["representatives (q1, q2)"]
    assert sorted(reps) == ["C1", "C2", "C3"]
    assert all(0 <= q <= 2 * math.pi for rep in reps.values() for q in rep)


def test_bug2_disk_world_turning_right(results: dict[str, Any]) -> None:
    run = results["4.1"]["numbers"]["disk world, right"]
    # Obstacle (4, 1), r = 4 meets y = 0 at 4 -+ sqrt(15).
    root = math.sqrt(15)
    assert run["to hit"] == pytest.approx(13 - root, abs=1e-9)
    assert run["from leave"] == pytest.approx(5 - root, abs=1e-9)
    arc = 4 * (math.pi - 2 * math.asin(0.25))
    assert run["length"] == pytest.approx(13 - root + arc + 5 - root, abs=1e-9)
    assert run["status"] == "reached"


def test_navigation_kappas_and_statuses(results: dict[str, Any]) -> None:
    numbers = results["4.2"]["numbers"]
    assert numbers["statuses"] == ["reached", "local_minimum", "reached", "reached"]
    kappas = numbers["kappas"]
    assert kappas[:3] == [1.0, 1.0, 2.0]
    assert 1.0 < kappas[3] <= 2.0
    # The automatic kappa is the smallest success of the search (every smaller
    # kappa tried failed), on the 0.1 grid.
    search = numbers["4.2-2 automatic kappa"]["search"]
    assert search[-1]["kappa"] == kappas[3] and search[-1]["status"] == "reached"
    assert all(t["status"] != "reached" for t in search if t["kappa"] < kappas[3])
    assert any(t["kappa"] == pytest.approx(kappas[3] - 0.1) for t in search)
    assert round(kappas[3] * 10) == pytest.approx(kappas[3] * 10)
    stopped = numbers["4.2-2 kappa 1"]["stopped at"]
    assert stopped["kind"] == "minimum"


def test_problem2_beyond_the_sheet(results: dict[str, Any]) -> None:
    """The potential is stuck in front of the triangle; the navigation function reaches."""
    part = results["2nav"]
    assert part["title"].startswith("Beyond the sheet")
    numbers = part["numbers"]
    assert numbers["potential"]["status"] == "local_minimum"
    assert numbers["potential"]["kind"] == "minimum"
    assert numbers["potential"]["nearest obstacle"] == 0
    assert numbers["navigation"]["status"] == "reached"
    assert (numbers["lambda"], numbers["kappa"]) == (128.0, 8.0)  # as shipped
    assert numbers["certificate"]["holds"] is True
    assert numbers["critical points"] == {"minima": 1, "saddles": 4, "maxima": 0}
    assert [c["ok"] for c in part["checks"]] == [True] * 6
    assert sorted(part["figures"]) == [
        "2nav_descent.gif", "2nav_layers.png", "2nav_potential_vs_navigation.png",
    ]  # fmt: skip


def test_fixed_versus_adaptive_is_measured(results: dict[str, Any]) -> None:
    numbers = results["4.3a"]["numbers"]
    for key in ("navigation, world 4.2-1, kappa 1", "potential, problem 3"):
        runs = numbers[key]
        adaptive = next(r for label, r in runs.items() if label.startswith("adaptive"))
        assert adaptive["reached"] is True
        fixed = [r for label, r in runs.items() if label.startswith("fixed")]
        assert len(fixed) >= 2
        assert any(not r["reached"] for r in fixed)
        assert all(adaptive["steps"] < r["steps"] for r in fixed if r["reached"])
        assert all(r["steps"] <= numbers["step budget"] for r in fixed)


def test_only_the_sheets_answers_are_called_the_problem_sets(results: dict[str, Any]) -> None:
    """A check quotes the sheet where the sheet states the value; the rest are motionlab's own."""
    quoted = {c["name"] for s in results.values() for c in s["checks"] if c["sheet"] is not None}
    assert quoted == {
        "q1 where the triangle (obstacle 0) can be hit",
        "free components on the torus",
        "U(0.5, 0)",
        "∂U/∂x at (0.5, 0)",
        "∂U/∂y at (0.5, 0)",
        "critical point x",
        "critical point y",
        "4.2-1, κ = 1 reaches the goal",
        "4.2-2, κ = 1 stuck in a local minimum",
        "4.2-3, κ = 2 reaches the goal",
    }
    # The sheet's 4.1 and problem 2 answers are pictures: their lengths and
    # statuses are motionlab's own expectations.
    for key in ("2a", "2b", "2c", "2nav", "4.1", "4.3a"):
        assert all(c["source"] == "motionlab" for c in results[key]["checks"]), key


def _modules_imported_by(function: Any, functions: dict[str, Any]) -> set[str]:
    """Absolute ``from X import`` modules inside ``function`` and the module helpers it calls."""
    import ast

    found: set[str] = set()
    for node in ast.walk(function):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.add(node.module)
        called = (
            node.func.id if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) else ""
        )
        if called in functions and called != function.name:
            found |= _modules_imported_by(functions[called], functions)
    return found


def test_each_part_names_the_modules_it_imports() -> None:
    # run_demo imports a part's ``imports`` before the workers fork; a module
    # the builder imports itself but its spec leaves out would be imported
    # again in each worker. Planners come through run_planner by name.
    import ast
    import inspect

    import motionlab.demo.sections as sections
    from motionlab.planners.registry import get_planner

    tree = ast.parse(inspect.getsource(sections))
    functions = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    for spec in SECTIONS:
        builder = functions[spec.build.__name__]
        wanted = _modules_imported_by(builder, functions) - {"motionlab.demo.report"}
        planners = {
            get_planner(node.args[0].value).__module__
            for node in ast.walk(builder)
            if isinstance(node, ast.Call)
            and isinstance(node.func, ast.Name)
            and node.func.id == "run_planner"
            and isinstance(node.args[0], ast.Constant)
        }
        assert wanted | planners <= set(spec.imports), spec.key
        assert {"matplotlib.backends.backend_agg", "PIL.Image"} <= set(spec.imports)


def test_after_the_imports_a_part_imports_no_library_module(tmp_path: Path) -> None:
    # The cheap parts, in a fresh process: after run_demo's imports and
    # prepare_drawing, building them imports nothing more of the library or of
    # the packages it draws and computes with.
    code = (
        "import sys\n"
        "from pathlib import Path\n"
        "from motionlab.demo import report\n"
        "from motionlab.demo.sections import SECTIONS, prepare_drawing\n"
        "seen = {}\n"
        "def timed(spec, out):\n"
        "    before = set(sys.modules)\n"
        "    section = spec.build(out)\n"
        "    seen[spec.key] = sorted(m for m in set(sys.modules) - before if m.split('.')[0]\n"
        "        in {'motionlab', 'matplotlib', 'mpl_toolkits', 'PIL', 'scipy', 'shapely'})\n"
        "    return section\n"
        "report._timed_build = timed\n"
        f"out = Path({str(tmp_path)!r})\n"
        "report.run_demo(out, SECTIONS, only='1a,2c,3a,4.3b', prepare=prepare_drawing)\n"
        "assert seen == {'1a': [], '2c': [], '3a': [], '4.3b': []}, seen\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env={**os.environ, **AGG},
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
