"""``motionlab --help``, each command's ``--help``, and ``motionlab`` with no command."""

from __future__ import annotations

from pathlib import Path

import pytest

from motionlab.planners.registry import PLANNERS

from ..cli_run import run

COMMANDS = ("demo", "plan", "field", "cspace", "bench", "check")


def test_top_level_help_lists_every_command_and_the_exit_codes(tmp_path: Path) -> None:
    proc = run("--help", cwd=tmp_path)
    assert proc.returncode == 0 and proc.stderr == ""
    for command in COMMANDS:
        assert f"\n    {command} " in proc.stdout, command
    assert "Exit codes: 0 success, 1" in " ".join(proc.stdout.split())


def test_no_command_shows_help_and_fails_as_a_usage_error(tmp_path: Path) -> None:
    proc = run(cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stdout == run("--help", cwd=tmp_path).stdout
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and "no command given" in lines[0]
    assert all(command in lines[0] for command in COMMANDS)


@pytest.mark.parametrize("command", COMMANDS)
def test_each_command_has_help(command: str, tmp_path: Path) -> None:
    proc = run(command, "--help", cwd=tmp_path)
    assert proc.returncode == 0 and proc.stderr == ""
    assert proc.stdout.startswith(f"usage: motionlab {command}")


def test_plan_help_names_every_planner_and_flag(tmp_path: Path) -> None:
    text = " ".join(run("plan", "--help", cwd=tmp_path).stdout.split())
    assert "{" + ",".join(PLANNERS) + "}" in text
    for flag in ("--circles LIST", "--start X,Y", "--goal X,Y", "--json", "--plot FILE"):
        assert flag in text, flag
    # --plot accepts what the help says, and nothing else.
    assert "(.png, .svg or .pdf)" in text
    bad = run("plan", "--planner", "shortest", "--plot", "x.jpg", cwd=tmp_path)
    assert bad.returncode == 2 and ".png or .svg or .pdf" in bad.stderr
