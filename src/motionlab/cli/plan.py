"""``motionlab plan``: run one planner on a world and report the result."""

from __future__ import annotations

import argparse
import functools
from collections.abc import Callable
from pathlib import Path
from typing import Any

from motionlab.cli import field
from motionlab.cli.common import (
    CommandError,
    add_world_arguments,
    check_output,
    emit_json,
    format_point,
    world_from_args,
)
from motionlab.cli.options import add_option_flags, options_from_args
from motionlab.planners.registry import PLANNERS, run_planner
from motionlab.planners.result import PlanResult
from motionlab.worlds import World

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add the ``plan`` subcommand; its planner flags come from the specs."""
    parser = sub.add_parser(
        "plan",
        help="plan a path with one planner",
        description="Plan a path from start to goal. Exit 0 when the goal is reached, "
        "1 when the planner stops without it (the status says why), 2 on bad input. "
        "'motionlab planners' lists every planner with its options and budget unit.",
    )
    add_world_arguments(parser)
    parser.add_argument(
        "--planner", required=True, choices=list(PLANNERS), help="which planner to run"
    )
    add_option_flags(
        parser, PLANNERS.values(), title="planner options (from the specs)", every="planner"
    )
    parser.add_argument(
        "--vector-field", metavar="FILE", help="[bug2] draw the policy as a vector field (PNG)"
    )
    parser.add_argument("--json", action="store_true", help="print the result as one JSON object")
    parser.add_argument(
        "--plot", metavar="FILE", help="draw the path over the world (.png, .svg or .pdf)"
    )
    parser.add_argument("--animate", metavar="FILE", help="replay the motion as a GIF")
    parser.set_defaults(run=run)


Picture = Callable[[World, PlanResult, Path], None]


def _plot_path(world: World, result: PlanResult, path: Path) -> None:
    from motionlab.plotting import plot_plan

    plot_plan(world, result, path)


def _plot_bug(world: World, result: PlanResult, path: Path) -> None:
    from motionlab.plotting.bugs import plot_bug

    plot_bug(world, result, path)


@functools.cache
def _navigation_field(world: World, kappa: float, lam: float | None) -> Any:
    """The descended function, built once for both ``--plot`` and ``--animate``."""
    from motionlab.fields.field import field

    return field("navigation", world, kappa=kappa, lam=lam)


def _plot_navigation(world: World, result: PlanResult, path: Path) -> None:
    from motionlab.fields.field import critical_points
    from motionlab.fields.star.star_navigation import StarNavigationFunction
    from motionlab.plotting.navigation import plot_navigation_plan

    phi = _navigation_field(world, float(result.params["kappa"]), result.params.get("lam"))
    found = critical_points(phi).points
    if isinstance(phi.implementation, StarNavigationFunction):
        from motionlab.plotting.star import plot_star_overview

        plot_star_overview(phi.implementation, path, result=result, critical_points=found)
        return
    plot_navigation_plan(world, result, path, critical_points=found, nav=phi.implementation)


def _plot_cspace(world: World, result: PlanResult, path: Path) -> None:
    from motionlab.cspace.raster import cspace_map
    from motionlab.plotting.cspace import plot_cspace

    plot_cspace(world, cspace_map(world, int(result.params["resolution"])), path, result=result)


def _animate_path(world: World, result: PlanResult, path: Path) -> None:
    from motionlab.plotting.bugs import animate_plan

    animate_plan(world, result, path)


def _animate_navigation(world: World, result: PlanResult, path: Path) -> None:
    from motionlab.fields.star.star_navigation import StarNavigationFunction

    if not world.is_sphere_world:
        from motionlab.plotting.star import animate_star_navigation

        phi = _navigation_field(world, float(result.params["kappa"]), result.params.get("lam"))
        assert isinstance(phi.implementation, StarNavigationFunction)
        animate_star_navigation(phi.implementation, result, path)
        return
    from motionlab.plotting.navigation import animate_navigation

    animate_navigation(world, result, path)


def _animate_arm(world: World, result: PlanResult, path: Path) -> None:
    from motionlab.plotting.cspace import animate_arm

    if result:
        animate_arm(world, result, path)


# The pictures a spec's ``plot`` and ``animation`` name.
PLOTS: dict[str, Picture] = {
    "path": _plot_path,
    "bug": _plot_bug,
    "potential": field.plot_potential_plan,
    "navigation": _plot_navigation,
    "cspace": _plot_cspace,
}
ANIMATIONS: dict[str, Picture] = {
    "path": _animate_path,
    "navigation": _animate_navigation,
    "arm": _animate_arm,
}


def _print_text(result: PlanResult) -> None:
    print(f"planner   {result.planner}")
    print(f"status    {result.status.value}")
    print(f"length    {result.length:.6f}")
    print(f"events    {len(result.events)}")
    for event in result.events:
        where = format_point(event.point, 4)
        obstacle = "" if event.obstacle is None else f" obstacle {event.obstacle}"
        note = f" ({event.note})" if event.note else ""
        print(f"  {event.kind:<8}{where}{obstacle} at s={event.s:.4f}{note}")
    print(f"elapsed   {result.elapsed_s:.4f} s")


def run(args: argparse.Namespace) -> int:
    """Validate everything, run the planner once, print and draw."""
    spec = PLANNERS[args.planner]
    plot = check_output(args.plot, "--plot", (".png", ".svg", ".pdf"))
    animate = check_output(args.animate, "--animate", (".gif",))
    if args.vector_field is not None and "vector-field" not in spec.extra_pictures:
        takers = ", ".join(n for n, s in PLANNERS.items() if "vector-field" in s.extra_pictures)
        raise CommandError(
            f"--vector-field: not a picture of planner {spec.name!r} (it is for {takers})"
        )
    check_output(args.vector_field, "--vector-field", (".png", ".svg", ".pdf"))
    options = options_from_args(args, spec, PLANNERS.values(), what="planner")
    world = world_from_args(args, need_start_goal=spec.space == "workspace")
    result = run_planner(args.planner, world, **options)
    if args.json:
        emit_json(result.to_dict())
    else:
        _print_text(result)
    if plot is not None:
        PLOTS[spec.plot](world, result, plot)
    if animate is not None:
        ANIMATIONS[spec.animation](world, result, animate)
    if args.vector_field is not None:
        from motionlab.plotting.bugs import plot_bug2_vector_field

        # --vector-field is a bug2 flag: ``result`` is the policy's own run.
        plot_bug2_vector_field(world, result, args.vector_field)
    return 0 if result else 1
