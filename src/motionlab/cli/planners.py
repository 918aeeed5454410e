"""``motionlab planners``: every planner's spec (options, budget unit, reference)."""

from __future__ import annotations

import argparse
from typing import Any

from motionlab.cli.common import emit_json
from motionlab.planners.registry import planner_specs_json
from motionlab.specs import describe_range

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add the ``planners`` subcommand."""
    parser = sub.add_parser(
        "planners",
        help="list every planner with its options and budget unit",
        description="List the planners' declared specs: summary, options (type, default, "
        "choices or range, help), what one max_steps step is, and the paper. With --json: a "
        "list of {name, summary, budget_unit, reference, space, pictures, options: [{name, "
        "type, default, choices | min | max, help}]}. Exit 0.",
    )
    parser.add_argument("--json", action="store_true", help="print the specs as one JSON list")
    parser.set_defaults(run=run)


def _option_line(option: dict[str, Any]) -> str:
    if "choices" in option and option["type"] == "choice":
        allowed = "|".join(option["choices"])
    else:
        rule = describe_range(
            option.get("min"),
            float(option["max"]) if "max" in option else None,
            min_exclusive=bool(option.get("min_exclusive")),
        )
        words = " or ".join(repr(c) for c in option.get("choices", ()))
        if option.get("max") == "inf":
            words = " or ".join(w for w in (words, "'inf'") if w)
        allowed = " or ".join(p for p in (f"{option['type']} {rule}".strip(), words) if p)
    default = "auto" if option["default"] is None else option["default"]
    return f"  {option['flag']:<16} {allowed}; default {default}: {option['help']}"


def run(args: argparse.Namespace) -> int:
    """Print the specs."""
    specs = planner_specs_json()
    if args.json:
        emit_json(specs)
        return 0
    for spec in specs:
        print(f"{spec['name']}: {spec['summary']}")
        print(f"  budget unit: {spec['budget_unit']}")
        print(f"  reference: {spec['reference']}")
        for option in spec["options"]:
            print(_option_line(option))
    return 0
