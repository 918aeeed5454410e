"""``python -m motionlab`` is the command line: version, usage errors as one line, exit codes."""

from __future__ import annotations

from motionlab import __version__

from .cli_run import run


def test_version() -> None:
    proc = run("--version")
    assert proc.returncode == 0 and proc.stdout.strip() == f"motionlab {__version__}"


def test_no_command_shows_the_commands_and_fails_as_a_usage_error() -> None:
    proc = run()
    assert proc.returncode == 2
    assert proc.stdout.startswith("usage: motionlab") and "serve" in proc.stdout
    assert proc.stderr.strip() == (
        "motionlab: error: no command given (choose from demo, plan, planners, field, "
        "cspace, bench, check, serve)"
    )


def test_an_unknown_command_is_one_line_naming_the_choices_once() -> None:
    proc = run("warp")
    assert proc.returncode == 2 and proc.stdout == ""
    (line,) = proc.stderr.strip().splitlines()
    assert line.startswith("motionlab: error: argument COMMAND: invalid choice: 'warp'")
    assert line.count("motionlab:") == 1 and line.endswith("(see 'motionlab --help')")
