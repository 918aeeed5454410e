"""The package errors (motionlab.errors): library messages name parameters, never flags."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

import motionlab as ml
from motionlab.bench.runner import BenchConfig
from motionlab.cli.common import CommandError, flag_errors
from motionlab.demo.report import select_sections
from motionlab.demo.sections import SECTIONS

SRC = Path(ml.__file__).parent


def _raised_messages(path: Path) -> list[tuple[int, str]]:
    """The literal text of every ``raise SomeError(...)`` message in a module."""
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call) and node.exc.args:
            first = node.exc.args[0]
            parts = first.values if isinstance(first, ast.JoinedStr) else [first]
            text = "".join(
                p.value for p in parts if isinstance(p, ast.Constant) and isinstance(p.value, str)
            )
            out.append((node.lineno, text))
    return out


def test_no_library_message_names_a_command_line_flag() -> None:
    # The command line (motionlab.cli) adds the flag hint; the library, used from
    # Python, names its parameters. Each module outside cli/ is read as source.
    flag = re.compile(r"(?<![\w-])--[a-z]")
    offenders = [
        f"{path.relative_to(SRC)}:{line}: {text}"
        for path in sorted(SRC.rglob("*.py"))
        if "cli" not in path.relative_to(SRC).parts
        for line, text in _raised_messages(path)
        if flag.search(text)
    ]
    assert offenders == []


def test_library_errors_name_the_parameter() -> None:
    with pytest.raises(ml.WorldError, match=r"^circles\[0\]: expected \(\(x, y\), r\)"):
        ml.parse_circles("[((1, 2),)]")
    with pytest.raises(ml.ParameterError, match=r"^worlds: must be a whole number from 1 to"):
        BenchConfig(worlds=0)
    with pytest.raises(ml.ParameterError, match=r"^planners: give at least one planner$"):
        BenchConfig(planners=())
    with pytest.raises(ml.ParameterError, match=r"^only: unknown part '9z' \(allowed: 1a, "):
        select_sections(SECTIONS, "3b,9z")


def test_the_command_line_rewords_a_parameter_as_its_flag() -> None:
    with (
        pytest.raises(ml.WorldError, match=r"^--circles\[0\]: expected") as err,
        flag_errors("circles"),
    ):
        ml.parse_circles("[((1, 2),)]")
    assert err.value.__cause__ is None
    with pytest.raises(ml.ParameterError, match=r"^--max-steps: must be"), flag_errors("max_steps"):
        raise ml.ParameterError("max_steps: must be a whole number >= 1, got 0")
    # Only the parameter named at the start is reworded; other errors pass unchanged.
    for message, names in (
        ("worldsx: not a parameter", ("worlds",)),
        ("obstacle 2 overlaps obstacle 1", ("obstacles",)),
        ("seed: must be >= 0", ("worlds",)),
    ):
        with pytest.raises(ml.ParameterError) as kept, flag_errors(*names):
            raise ml.ParameterError(message)
        assert str(kept.value) == message
    with pytest.raises(CommandError, match=r"^--only: bad$"), flag_errors("only"):
        raise CommandError("only: bad")
