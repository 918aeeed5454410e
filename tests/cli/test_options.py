"""Flags generated from the specs (``motionlab.cli.options``), parsed in-process."""

from __future__ import annotations

import math

import pytest

from motionlab.cli.common import CommandError, OneLineParser
from motionlab.cli.options import add_option_flags, options_from_args
from motionlab.errors import ParameterError
from motionlab.planners.registry import PLANNERS


@pytest.fixture
def parser() -> OneLineParser:
    parser = OneLineParser(prog="motionlab plan")
    add_option_flags(parser, PLANNERS.values(), title="planner options", every="planner")
    return parser


def test_every_option_of_every_spec_has_exactly_one_flag(parser: OneLineParser) -> None:
    flags = {s for a in parser._actions for s in a.option_strings}
    wanted = {o.cli_flag for spec in PLANNERS.values() for o in spec.options}
    assert wanted <= flags
    helps = {a.option_strings[0]: a.help or "" for a in parser._actions if a.option_strings}
    # a flag every planner takes says so; one a few take names them
    assert helps["--max-steps"].startswith("[every planner] ")
    takers = [name for name, spec in PLANNERS.items() if spec.option("sensor_range")]
    assert helps["--sensor-range"].startswith(f"[{', '.join(takers)}] ")


def test_the_chosen_planner_gets_its_options_checked_and_typed(parser: OneLineParser) -> None:
    args = parser.parse_args(["--sensor-range", "inf", "--turn", "right", "--max-steps", "50"])
    options = options_from_args(args, PLANNERS["tangent-bug"], PLANNERS.values(), what="planner")
    assert options == {"sensor_range": math.inf, "turn": "right", "max_steps": 50}
    assert type(options["max_steps"]) is int
    assert (
        options_from_args(
            parser.parse_args([]), PLANNERS["bug1"], PLANNERS.values(), what="planner"
        )
        == {}
    )


def test_a_flag_of_another_planner_is_refused_naming_who_takes_it(parser: OneLineParser) -> None:
    args = parser.parse_args(["--sensor-range", "2"])
    takers = ", ".join(name for name, spec in PLANNERS.items() if spec.option("sensor_range"))
    with pytest.raises(CommandError) as caught:
        options_from_args(args, PLANNERS["bug1"], PLANNERS.values(), what="planner")
    assert (
        str(caught.value) == f"--sensor-range: not an option of planner 'bug1' (it is for {takers})"
    )


def test_a_bad_value_names_the_flag_and_the_range(parser: OneLineParser) -> None:
    args = parser.parse_args(["--max-steps", "0"])
    with pytest.raises(
        ParameterError, match=r"^--max-steps: must be a whole number >= 1, got '0'$"
    ):
        options_from_args(args, PLANNERS["bug2"], PLANNERS.values(), what="planner")
    with pytest.raises(CommandError, match="invalid choice: 'up'"):
        parser.parse_args(["--turn", "up"])
