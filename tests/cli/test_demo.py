"""``motionlab demo`` as a command: flags, the parts chosen, exit codes, where it writes."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from ..cli_run import run
from ..demo.report_page import AGG, report_page


def test_only_some_parts(tmp_path: Path) -> None:
    out = tmp_path / "some"
    # Given out of order and with a space: the report keeps the problem set's order.
    proc = run("demo", "--out", str(out), "--only", "4.1, 3b", timeout=None, env=AGG)
    assert proc.returncode == 0, proc.stderr
    assert report_page(out).sections == ["3b", "4.1"]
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


def test_runs_from_any_folder_with_the_default_out(tmp_path: Path) -> None:
    """Worlds come from the package data, not ./examples; --out defaults to ./motionlab-demo."""
    proc = run("demo", "--only", "3b", cwd=tmp_path, timeout=None, env=AGG)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "motionlab-demo" / "index.html").is_file()
    assert (tmp_path / "motionlab-demo" / "3b_gradient.png").is_file()


def test_the_summary_prints_each_parts_tallies_and_time(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from motionlab.cli import main

    out = tmp_path / "summary"
    assert main(["demo", "--out", str(out), "--only", "3b", "--workers", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["part", "sheet", "own", "time", "title"]
    key, sheet, own, time, *title = lines[1].split()
    data = json.loads((out / "results.json").read_text(encoding="utf-8"))["sections"]["3b"]
    checks = data["checks"]
    quoted = [c for c in checks if c["sheet"] is not None]
    assert key == "3b" and sheet == f"{sum(c['ok'] for c in quoted)}/{len(quoted)}"
    mine = [c for c in checks if c["sheet"] is None]
    assert own == (f"{sum(c['ok'] for c in mine)}/{len(mine)}" if mine else "-")
    assert time == f"{data['elapsed_s']:.2f}s" and " ".join(title) == data["title"]
    assert lines[2].endswith("(every number agrees with the problem set and every own check holds)")
