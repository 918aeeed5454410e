"""``motionlab demo``: the report's files, every section and figure, the key numbers, --only."""

from __future__ import annotations

import json
import math
import subprocess
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import pytest
from PIL import Image

from motionlab.demo.report import Section
from motionlab.demo.sections import SECTIONS

from ..cli_run import run

# The whole report takes minutes on a busy machine: its runs have no time limit.
AGG = {"MPLBACKEND": "Agg"}
KEYS = [
    "1a", "1b", "1c", "2a", "2b", "2c", "2nav", "3a", "3b", "3c", "4.1", "4.2", "4.3a", "4.3b",
]  # fmt: skip


class _Page(HTMLParser):
    """Collects section ids, image sources and script tags of the report."""

    def __init__(self) -> None:
        super().__init__()
        self.sections: list[str] = []
        self.images: list[str] = []
        self.scripts = 0

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if tag == "section" and a.get("id"):
            self.sections.append(str(a["id"]))
        if tag == "img":
            self.images.append(str(a["src"]))
        if tag == "script":
            self.scripts += 1


def _page(out: Path) -> _Page:
    page = _Page()
    page.feed((out / "index.html").read_text(encoding="utf-8"))
    return page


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
    page = _page(out)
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


def test_only_some_parts(tmp_path: Path) -> None:
    out = tmp_path / "some"
    # Given out of order and with a space: the report keeps the problem set's order.
    proc = run("demo", "--out", str(out), "--only", "4.1, 3b", timeout=None, env=AGG)
    assert proc.returncode == 0, proc.stderr
    assert _page(out).sections == ["3b", "4.1"]
    data = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert list(data["sections"]) == ["3b", "4.1"]
    written = {p.name for p in out.iterdir()} - {"index.html", "results.json"}
    assert written and all(name.startswith(("3b_", "4.1_")) for name in written)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--only", "3b,9z"], "--only: unknown part '9z'"),
        (["--only", ","], "--only: no part named in ','"),
        (["--only", ""], "--only: no part named in ''"),
        (["--out", ""], "--out: expected a folder name"),
        (["--out", "a-file.txt"], "--out: 'a-file.txt' exists and is not a folder"),
        (["--only"], "--only: expected one argument"),
        (["--workers", "0"], "--workers: must be >= 1"),
        (["--workers", "two"], "--workers: expected a number"),
        (["--workers", "1.5"], "--workers: expected a whole number"),
        (["--workers", "65"], "--workers: must be at most 64"),
    ],
)
def test_bad_flags_exit_2_in_one_line_in_process(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    args: list[str],
    needle: str,
) -> None:
    from motionlab.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "a-file.txt").write_text("x", encoding="utf-8")
    assert main(["demo", *args]) == 2
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert out == "" and len(lines) == 1 and needle in lines[0], err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-file.txt"]


def test_unknown_part_is_one_line_and_writes_nothing(tmp_path: Path) -> None:
    out = tmp_path / "none"
    proc = run("demo", "--out", str(out), "--only", "3b,9z", timeout=None, env=AGG)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1
    assert "9z" in lines[0] and "4.3b" in lines[0]
    assert "Traceback" not in proc.stderr
    assert not out.exists()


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


def test_a_number_that_disagrees_exits_1(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The exit code follows the checks: perturb U by 1e-3 and 3b fails, in process."""
    import dataclasses

    import motionlab.fields.potential as potential_module
    from motionlab.cli import main

    real = potential_module.potential

    def off_by_a_little(*args: Any, **kwargs: Any) -> Any:
        at = real(*args, **kwargs)
        return dataclasses.replace(at, value=at.value + 1e-3)

    monkeypatch.setattr(potential_module, "potential", off_by_a_little)
    out = tmp_path / "wrong"
    assert main(["demo", "--out", str(out), "--only", "3b"]) == 1
    data = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert data["ok"] is False
    value = next(c for c in data["sections"]["3b"]["checks"] if c["name"] == "U(0.5, 0)")
    assert value["ok"] is False and value["computed"] == pytest.approx(0.626)
    assert "FAILS" in (out / "index.html").read_text(encoding="utf-8")


def test_a_failing_own_check_also_fails_the_demo(tmp_path: Path) -> None:
    from motionlab.demo.report import Check, Section, SectionSpec, run_demo

    def build(out: Path) -> Section:
        return Section("x", "own", (), checks=(Check("invariant", True, False, False),))

    result = run_demo(tmp_path, [SectionSpec("x", "own", build)])
    assert result.ok is False
    assert '<span class="bad">FAILS</span>' in (tmp_path / "index.html").read_text("utf-8")


def test_runs_from_any_folder_with_the_default_out(tmp_path: Path) -> None:
    """Worlds come from the package data, not ./examples; --out defaults to ./motionlab-demo."""
    proc = run("demo", "--only", "3b", cwd=tmp_path, timeout=None, env=AGG)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "motionlab-demo" / "index.html").is_file()
    assert (tmp_path / "motionlab-demo" / "3b_gradient.png").is_file()
