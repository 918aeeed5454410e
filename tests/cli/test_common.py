"""The command line's shared pieces (``motionlab.cli.common``), called in-process.

(``tests/cli/test_errors.py`` and ``tests/cli/test_outputs.py`` run them as real commands.)
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motionlab.cli.common import (
    CommandError,
    OneLineParser,
    add_world_arguments,
    check_output,
    check_output_folder,
    emit_json,
    flag_errors,
    format_point,
    parse_number,
    parse_point,
    world_from_args,
)
from motionlab.errors import ParameterError, WorldError


def test_flag_errors_names_the_flag_and_keeps_the_error_class() -> None:
    with (
        pytest.raises(ParameterError, match=r"^--max-steps: must be >= 1, got 0$"),
        flag_errors("worlds", "max_steps"),
    ):
        raise ParameterError("max_steps: must be >= 1, got 0")
    with (
        pytest.raises(WorldError, match=r"^--circles\[1\]: radius must be > 0$"),
        flag_errors("circles"),
    ):
        raise WorldError("circles[1]: radius must be > 0")


def test_flag_errors_leaves_other_messages_and_errors_alone() -> None:
    # a longer name that starts with the parameter's is not the parameter
    with pytest.raises(ParameterError, match=r"^worlds_file: bad$"), flag_errors("worlds"):
        raise ParameterError("worlds_file: bad")
    with pytest.raises(KeyError), flag_errors("worlds"):
        raise KeyError("worlds")


def test_parser_errors_are_one_line_with_the_help_hint() -> None:
    parser = OneLineParser(prog="motionlab plan")
    parser.add_argument("--turn", choices=["left", "right"])
    with pytest.raises(CommandError) as caught:
        parser.parse_args(["--turn", "up"])
    message = str(caught.value)
    assert message.startswith("motionlab plan: argument --turn: invalid choice: 'up'")
    assert message.endswith("(see 'motionlab plan --help')") and "\n" not in message


@pytest.mark.parametrize("value", ["-5,0", "-.5", "-(1,2)", "-[1]", "-inf", "-NaN"])
def test_a_value_starting_with_a_minus_is_a_value(value: str) -> None:
    parser = OneLineParser(prog="p")
    parser.add_argument("--start")
    parser.add_argument("--verbose", action="store_true")
    assert parser.parse_args(["--start", value]).start == value
    # a flag without a value is never joined with what follows
    with pytest.raises(CommandError, match="unrecognized arguments"):
        parser.parse_args(["--verbose", value])


def test_parse_point() -> None:
    assert parse_point("(1.5, -2)", "--at") == (1.5, -2.0)
    for bad, why in [("1", "two numbers"), ("1,2,3", "two numbers"), ("a,b", "two numbers")]:
        with pytest.raises(CommandError, match=rf"^--at: expected {why} X,Y, got '{bad}'$"):
            parse_point(bad, "--at")
    with pytest.raises(CommandError, match=r"^--at: coordinates must be finite, got 'inf,0'$"):
        parse_point("inf,0", "--at")


def test_parse_number_states_the_rule_broken() -> None:
    assert parse_number("2.5", "--eta", minimum=0) == 2.5
    assert (
        parse_number("inf", "--sensor-range", minimum=0, strict=False, allow_inf=True) == math.inf
    )
    assert parse_number("0", "--sensor-range", minimum=0, strict=False) == 0.0
    cases = [
        (("x", "--eta"), {}, "expected a number, got 'x'"),
        (("nan", "--eta"), {}, "expected a finite number, got 'nan'"),
        (("nan", "--r"), {"allow_inf": True}, "expected a finite number or 'inf', got 'nan'"),
        (
            ("-inf", "--r"),
            {"allow_inf": True, "minimum": 0, "strict": False},
            "must be >= 0, got '-inf'",
        ),
        (("2.5", "--workers"), {"integer": True}, "expected a whole number, got '2.5'"),
        (("0", "--eta"), {"minimum": 0}, "must be > 0, got '0'"),
        (("-1", "--r"), {"minimum": 0, "strict": False}, "must be >= 0, got '-1'"),
    ]
    for args, options, message in cases:
        with pytest.raises(CommandError) as caught:
            parse_number(*args, **options)  # type: ignore[arg-type]
        assert str(caught.value) == f"{args[1]}: {message}"


def test_world_arguments_replace_obstacles_and_points_and_name_the_source() -> None:
    parser = OneLineParser(prog="p")
    add_world_arguments(parser)
    args = parser.parse_args(["--circles", "[((0, 0), 2)]", "--start", "-5,0"])
    world = world_from_args(args, need_start_goal=True)
    assert len(world.obstacles) == 1 and world.start == (-5.0, 0.0) and world.goal == (9.0, 0.0)
    inside = parser.parse_args(["--circles", "[((0, 0), 2)]", "--start", "1,0"])
    with pytest.raises(WorldError, match=r"^default world: .*start"):
        world_from_args(inside)
    bad_list = parser.parse_args(["--circles", "[((0, 0), -2)]"])
    with pytest.raises(WorldError, match=r"^--circles\[0\]: circle radius: must be .* got -2$"):
        world_from_args(bad_list)


def test_outputs_are_checked_before_any_work(tmp_path: Path) -> None:
    assert check_output(None, "--plot", (".png",)) is None
    assert check_output(str(tmp_path / "a.PNG"), "--plot", (".png", ".svg")) == tmp_path / "a.PNG"
    with pytest.raises(CommandError, match=r"^--plot: '.*a\.txt' must end in \.png or \.svg$"):
        check_output(str(tmp_path / "a.txt"), "--plot", (".png", ".svg"))
    (tmp_path / "dir.png").mkdir()
    with pytest.raises(CommandError, match="is a folder, expected a file name"):
        check_output(str(tmp_path / "dir.png"), "--plot", (".png",))
    with pytest.raises(CommandError, match=r"folder '.*missing' does not exist$"):
        check_output(str(tmp_path / "missing" / "a.png"), "--plot", (".png",))
    (tmp_path / "file").write_text("")
    with pytest.raises(CommandError, match=r"'.*file' is a file, not a folder$"):
        check_output(str(tmp_path / "file" / "a.png"), "--plot", (".png",))


def test_output_folders_may_be_new_but_not_files(tmp_path: Path) -> None:
    assert (
        check_output_folder(str(tmp_path / "new" / "deeper"), "--out")
        == tmp_path / "new" / "deeper"
    )
    (tmp_path / "file").write_text("")
    with pytest.raises(CommandError, match=r"^--out: '.*file' exists and is not a folder$"):
        check_output_folder(str(tmp_path / "file"), "--out")
    with pytest.raises(CommandError, match=r"^--out: expected a folder name, got ' '$"):
        check_output_folder(" ", "--out")


def test_emit_json_prints_one_object_with_non_finite_numbers_as_text(
    capsys: pytest.CaptureFixture[str],
) -> None:
    emit_json({"length": math.inf, "values": (1.0, math.nan)})
    out = capsys.readouterr().out
    assert out.endswith("\n") and out.count("\n") == 1
    assert json.loads(out) == {"length": "inf", "values": [1.0, "nan"]}


def test_add_world_arguments_without_points() -> None:
    parser = argparse.ArgumentParser()
    add_world_arguments(parser, points=False)
    assert {a.dest for a in parser._actions} >= {"world", "circles"}
    assert "start" not in {a.dest for a in parser._actions}


@given(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6), st.integers(0, 12))
def test_format_point_is_fixed_point_formatting_with_no_negative_zero(
    x: float, y: float, digits: int
) -> None:
    # Python's own formatting, independently, with its "-0.00" (a negative number that
    # rounds to zero) read as zero.
    def fixed(v: float) -> str:
        text = f"{v:.{digits}f}"
        return text[1:] if text.startswith("-") and float(text) == 0 else text

    assert format_point((x, y), digits) == f"({fixed(x)}, {fixed(y)})"


def test_format_point_examples() -> None:
    assert format_point((-5.2e-15, -1.6e-21), 10) == "(0.0000000000, 0.0000000000)"
    assert format_point((-0.00004, 3.68232780383), 4) == "(0.0000, 3.6823)"
    assert format_point((-0.00006, 2.0), 4) == "(-0.0001, 2.0000)"
