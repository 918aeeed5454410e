"""``motionlab cspace``: the RR arm's configuration space on the torus."""

from __future__ import annotations

import argparse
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
from motionlab.errors import ParameterError
from motionlab.planners.registry import PLANNERS, run_planner
from motionlab.planners.result import PlanResult

__all__ = ["path_json", "register"]

_IMAGES = (".png", ".svg")


def register(sub: Any) -> None:
    """Add the ``cspace`` subcommand."""
    parser = sub.add_parser(
        "cspace",
        help="RR-arm configuration space: C-obstacles, torus components, paths",
        description="Exact C-space of the world's RR arm (world file key 'arm:'). "
        "Exit 0 on success, 1 when --path finds no path, 2 on bad input.",
    )
    add_world_arguments(parser, points=False)
    parser.add_argument(
        "--resolution",
        metavar="N",
        default="256",
        help="cells per axis, 4..8192 (at most 2048 with --path/--animate; default 256)",
    )
    parser.add_argument("--at", metavar="Q1,Q2", help="test one configuration (radians)")
    parser.add_argument(
        "--save", metavar="FILE.npz", help="write 'occupied' and 'labels' ((N, N), [i1, i2])"
    )
    parser.add_argument(
        "--certify",
        action="store_true",
        help="compare wholly-free and somewhere-free rasters' component counts",
    )
    parser.add_argument(
        "--path", action="store_true", help="shortest torus path from arm.start to arm.goal"
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument(
        "--plot", metavar="FILE", help="workspace, C-obstacles and components (PNG/SVG)"
    )
    parser.add_argument("--torus", metavar="FILE", help="the C-space drawn on a 3-D torus")
    parser.add_argument(
        "--torus-components",
        action="store_true",
        help="colour the free components on --torus instead of the C-obstacles",
    )
    parser.add_argument("--animate", metavar="FILE.gif", help="the arm moving along --path")
    parser.set_defaults(run=run)


def _resolution(text: str) -> int:
    value = parse_number(text, "--resolution", integer=True)
    from motionlab.cspace.raster import MAX_RESOLUTION, check_resolution

    try:
        return check_resolution(int(value))
    except ParameterError:
        raise CommandError(
            f"--resolution: must be a whole number from 4 to {MAX_RESOLUTION}, got {text!r}"
        ) from None


def run(args: argparse.Namespace) -> int:
    """Compute what the flags ask for, print it, save the files."""
    from motionlab.cspace.arm import require_arm
    from motionlab.cspace.intervals import collides

    n = _resolution(args.resolution)
    at = parse_point(args.at, "--at") if args.at is not None else None
    save = check_output(args.save, "--save", (".npz",))
    plot = check_output(args.plot, "--plot", _IMAGES)
    torus = check_output(args.torus, "--torus", _IMAGES)
    animate = check_output(args.animate, "--animate", (".gif",))
    world = world_from_args(args)
    source = args.world or "default world"
    # load_world has checked arm.start and arm.goal (World validation).
    arm = require_arm(world)
    want_path = args.path or animate is not None
    if want_path:
        # The torus path's own range (its spec), checked before any work.
        option = PLANNERS["torus-path"].option("resolution")
        assert option is not None
        option.check(n, "--resolution (with --path/--animate)")
    if want_path and (arm.start is None or arm.goal is None):
        raise CommandError(f"--path: {source} needs arm.start and arm.goal configurations")
    out: dict[str, Any] = {}
    if at is not None:
        hit, walls = collides(world, at)
        out.update({"q": list(at), "collides": hit, "obstacles": list(walls)})
    needs_map = at is None or any(
        x for x in (save, plot, torus, args.certify, want_path) if x not in (None, False)
    )
    cmap = None
    if needs_map:
        from motionlab.cspace.raster import cspace_map

        cmap = cspace_map(world, n)
        out.update(cmap.to_dict())
    if args.certify:
        from motionlab.cspace.certify import certify

        out.update(certify(world, n, sampled=cmap.occupied if cmap else None).to_dict())
    result = None
    if want_path:
        result = run_planner("torus-path", world, resolution=n)
        out["path"] = path_json(result)
    if save is not None and cmap is not None:
        np.savez_compressed(save, occupied=cmap.occupied, labels=cmap.labels)
    if cmap is not None and (plot or torus or animate):
        from motionlab.plotting import cspace as pictures

        if plot is not None:
            pictures.plot_cspace(world, cmap, plot, result=result)
        if torus is not None:
            pictures.plot_torus(cmap, torus, result=result, components=args.torus_components)
        if animate is not None and result is not None and result:
            pictures.animate_arm(world, result, animate)
    if args.json:
        emit_json(out)
    else:
        _print_text(out)
    return 1 if result is not None and not result else 0


def path_json(result: PlanResult) -> dict[str, Any]:
    """The ``path`` object of ``cspace --path --json`` (also the playground's torus path)."""
    return {
        "status": result.status.value,
        "length": result.length,
        "configurations": result.path.tolist(),
        **dict(result.info),
    }


def _print_text(out: dict[str, Any]) -> None:
    if "collides" in out:
        walls = ", ".join(str(i) for i in out["obstacles"]) or "none"
        print(f"q = {out['q']}: collides = {out['collides']} (obstacles: {walls})")
    if "resolution" in out:
        print(
            f"resolution {out['resolution']}: free fraction {out['free_fraction']:.4f}, "
            f"{len(out['components'])} component(s) on the torus"
        )
        for c in out["components"]:
            where = format_point(c["representative"], 4)
            print(f"  component {c['id']}: {c['cells']} cells, representative {where}")
    if "certified" in out:
        print(
            f"certified: {out['certified']} (conservative {out['conservative_components']}, "
            f"optimistic {out['optimistic_components']})"
        )
    if "path" in out:
        p = out["path"]
        print(f"path: {p['status']}, length {p['length']}, {len(p['configurations'])} configs")
