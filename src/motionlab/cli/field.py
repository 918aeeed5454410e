"""``motionlab field``: evaluate a field at a point, list its critical points, or draw it.

Parse, call :func:`motionlab.field` / :func:`motionlab.critical_points` once,
print. The field kinds and their parameters come from the specs
(:data:`motionlab.fields.registry.FIELDS`).
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from motionlab.cli.common import (
    CommandError,
    add_world_arguments,
    check_output,
    emit_json,
    format_point,
    parse_number,
    parse_point,
    world_from_args,
)
from motionlab.cli.options import add_option_flags, options_from_args
from motionlab.fields.field import CriticalPoints, Field, critical_points, field
from motionlab.fields.registry import FIELDS
from motionlab.fields.result import Box
from motionlab.specs import check_box
from motionlab.worlds import World

__all__ = ["plot_potential_plan", "register"]


def parse_region(text: str) -> Box:
    """``"xmin,ymin,xmax,ymax"`` for ``--region`` (the order of ``World.bounds``)."""
    parts = text.split(",")
    if len(parts) != 4:
        raise CommandError(f"--region: expected xmin,ymin,xmax,ymax, got {text!r}")
    return check_box(
        [parse_number(p, "--region") for p in parts], "--region", error=CommandError, shown=text
    )


def register(sub: Any) -> None:
    """Add the ``field`` subcommand."""
    parser = sub.add_parser(
        "field",
        help="evaluate, analyse or draw a potential or navigation function",
        description="Evaluate a field at a point (--at), list all its critical points in a "
        "region (--critical-points), check a navigation function's critical points against the "
        "Morse relation (--morse) or draw it (--plot). Exit 0 on success, 2 on bad input.",
    )
    add_world_arguments(parser)
    parser.add_argument("--kind", required=True, choices=list(FIELDS), help="which field")
    action = parser.add_mutually_exclusive_group(required=True)
    action.add_argument("--at", metavar="X,Y", help="value, gradient and Hessian at a point")
    action.add_argument(
        "--critical-points", action="store_true", help="every critical point in the region"
    )
    action.add_argument("--plot", metavar="FILE", help="surface and contour picture (PNG/SVG)")
    action.add_argument(
        "--morse",
        action="store_true",
        help="--kind navigation: count the critical points by kind and check the Morse "
        "relation minima - saddles + maxima = 1 - (number of obstacles)",
    )
    add_option_flags(
        parser,
        FIELDS.values(),
        title="field parameters (override the world file; from the specs)",
        every="field kind",
    )
    parser.add_argument(
        "--region",
        metavar="XMIN,YMIN,XMAX,YMAX",
        help="box for --critical-points and --plot; default: the world's boundary, else the "
        "box of start, goal and obstacles grown by 2 Q* on each side",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(run=run)


def _at(fld: Field, point: tuple[float, float], as_json: bool) -> None:
    result = fld.evaluate(np.asarray(point, dtype=float))
    value = float(result.value)
    finite = bool(np.isfinite(value))
    data: dict[str, Any] = {
        "point": list(point),
        "value": value if finite else None,
        "gradient": result.gradient.tolist() if finite else None,
        "hessian": result.hessian.tolist() if bool(result.smooth) else None,
        "smooth": bool(result.smooth),
        "notes": list(result.notes),
        "params": fld.parameters(),
    }
    if as_json:
        emit_json(data)
        return
    print(f"point     ({point[0]:g}, {point[1]:g})")
    print(f"value     {value:.12g}")
    if finite:
        g = result.gradient
        print(f"gradient  ({g[0]:.12g}, {g[1]:.12g})")
    if data["hessian"] is not None:
        h = result.hessian
        print(f"hessian   [[{h[0, 0]:.12g}, {h[0, 1]:.12g}], [{h[1, 0]:.12g}, {h[1, 1]:.12g}]]")
    for note in result.notes:
        print(f"note      {note}")


def _plot(fld: Field, found: CriticalPoints, path: Path) -> None:
    from motionlab.fields.navigation import NavigationFunction
    from motionlab.fields.star.star_navigation import StarNavigationFunction

    if isinstance(fld.implementation, StarNavigationFunction):
        from motionlab.plotting.star import plot_star_overview

        plot_star_overview(fld.implementation, path, critical_points=list(found.points))
        return
    if isinstance(fld.implementation, NavigationFunction):
        from motionlab.plotting.navigation import plot_navigation_kappas

        kappa = float(fld.parameters()["kappa"])
        plot_navigation_kappas(fld.world, (kappa,), path, critical=[list(found.points)])
        return
    from motionlab.plotting.fields import plot_field

    plot_field(
        fld.value, fld.gradient, found.region, fld.world, list(found.points), path, title=fld.title
    )


def run(args: argparse.Namespace) -> int:
    """Validate everything, then evaluate, search or draw once."""
    plot = check_output(args.plot, "--plot", (".png", ".svg", ".pdf"))
    point = parse_point(args.at, "--at") if args.at else None
    region = parse_region(args.region) if args.region else None
    if args.morse and args.kind != "navigation":
        raise CommandError(
            f"--morse: the Morse-relation check is for --kind navigation, "
            f"not --kind {args.kind}; use --critical-points"
        )
    options = options_from_args(args, FIELDS[args.kind], FIELDS.values(), what="field")
    world = world_from_args(args)
    fld = field(args.kind, world, **options)
    if point is not None:
        _at(fld, point, args.json)
        return 0
    found = critical_points(fld, region)
    report = found.to_dict()
    if plot is not None:
        _plot(fld, found, plot)
        if args.json:
            emit_json({"plot": str(plot), **report})
        return 0
    points = report["critical_points"]
    if args.morse:
        if args.json:
            del report["region"]
            emit_json(report)
        else:
            for kind in ("minima", "saddles", "maxima"):
                print(f"{kind:<9} {report[kind]}")
            for c in found.points:
                if c.kind == "minimum" and c.value > 0:
                    print(f"spurious  minimum at {format_point(c.point, 10)}")
            print(_morse_line(report))
        return 0
    if args.json:
        # DESIGN.md section 6: a list of {point, kind, value} for every kind.
        emit_json(points)
        return 0
    for c in found.points:
        print(f"{c.kind:<8} {format_point(c.point, 10)}  value {c.value:.10g}")
    if found.morse is not None:
        print(_morse_line(report))
    return 0


def _morse_line(report: Mapping[str, Any]) -> str:
    """One line: the Morse count, what a sphere world needs, and whether it holds."""
    if report["morse_holds"]:
        verdict = "holds"
    elif not report["region_covers_disk"]:
        verdict = "not checked (the region does not cover the whole disk)"
    else:
        verdict = "does NOT hold"
    return (
        f"morse     minima - saddles + maxima = {report['minima']} - {report['saddles']} + "
        f"{report['maxima']} = {report['morse_sum']}; expected 1 - obstacles = "
        f"{report['morse_expected']}: {verdict}"
    )


def plot_potential_plan(world: World, result: Any, path: Any) -> None:
    """``plan --planner potential --plot``: the descent path on the potential's contours."""
    from motionlab.plotting.fields import plot_field_contours

    keys = ("zeta", "d_star", "eta", "q_star")
    fld = field("potential", world, **{k: result.params[k] for k in keys})
    box = fld.region
    descent = np.asarray(result.path)
    # Grow the box to hold the whole path.
    box = (
        min(box[0], float(descent[:, 0].min())),
        min(box[1], float(descent[:, 1].min())),
        max(box[2], float(descent[:, 0].max())),
        max(box[3], float(descent[:, 1].max())),
    )
    found = critical_points(fld, box)
    title = f"potential descent: {result.status.value} after {result.steps} steps"
    plot_field_contours(
        fld.value, fld.gradient, box, world, list(found.points), path, descent, title=title
    )
