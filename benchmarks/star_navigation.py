"""Star-world navigation functions beside the potential field and Bug2, from random starts.

Prints one JSON object. On problem 2's world (its shipped kappa and lambda)
and on seeded random worlds of convex polygons in a box (lambda grown until
the certificate holds), the same seeded random free starts are descended by
motionlab's navigation function and planned by the attractive/repulsive
potential and by Bug2, all in this process (the potential, which can take
minutes a run on problem 2, from the first ``--potential-starts`` starts only,
with a budget of ``--potential-steps``, both in its entry: ``runs``,
``max_steps``). For each planner: the success rate, the mean ratio of path
length to the exact optimum (the shortest path, Dijkstra over the tangent
visibility graph) over the starts it reached, and the mean time per run (the
navigation function's descents run in lockstep, one batched evaluation per
step for all starts, so its time is the batch's over the starts, with the
count of each final status). The function is built once per world
(``build_s``, with the certificate's numbers). The baseline is the same
descent one start at a time (no evaluation shared between starts) on
``--baseline-starts`` starts of problem 2, measured in the same process;
``ratio`` is its time per descent over the lockstep one.

One descent as the demo and ``ml.plan`` run it (``one_descent``): problem 2's own
start, CPU seconds (best of ``--build-repeats``) of ``star_navigation_descent``,
whose line search then evaluates one candidate at a time on Python floats
(``motionlab_s``), beside the same descent with the line search on the array
kernels, all candidates of a round in one evaluation (``baseline_s``); ``ratio``
is baseline over motionlab, and ``same`` says whether both took the same steps,
evaluations and path (to 1e-12 of the world's size).

The build of problem 2's function with its certificate is timed on its own
(``build``: CPU seconds, best of ``--build-repeats``, each a cold build with no
cache): ``build_seconds`` beside ``naive_build_seconds``, the same build with
every wall evaluated by its own generic-jet ``beta`` (no shared edge layout, the
reference the tests compare the fast path with) and the det Dh check's starting
boxes as they were before (layer offsets in the ratio 1.166, layer rays one
grid spacing apart, rosettes of 48 directions: on problem 2 about 2.7 times the
evaluations, and the same det_min and margin to 1e-12), run once;
``ratio`` is naive over fast. The machine's load average is printed beside the
times (timings under load are upper bounds).

Usage: ``python benchmarks/star_navigation.py [--starts 1000] [--worlds 5]
[--world-starts 50] [--seed 0] [--max-steps 5000] [--baseline-starts 3]
[--potential-starts 20] [--potential-steps 1000] [--build-repeats 3]``.
The issue's figure is ``--starts 1000`` on problem 2; ``--starts 0 --worlds 0
--baseline-starts 0`` prints the build and the one descent only (the demo's part).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import time
from collections.abc import Iterator
from dataclasses import replace
from typing import Any

import numpy as np

import motionlab as ml
from motionlab.fields.star import beta as beta_module
from motionlab.fields.star import star_map as star_map_module
from motionlab.fields.star import star_navigation as star_navigation_module
from motionlab.fields.star import trees as trees_module
from motionlab.fields.star.jet import Jet
from motionlab.fields.star.star_navigation import (
    StarNavigationFunction,
    build_star_navigation_function,
    star_navigation_function,
)
from motionlab.planners import star_navigation as planner_module
from motionlab.planners.star_navigation import (
    descend_starts,
    resolve_star_choices,
    star_navigation_descent,
)
from motionlab.worlds import World, load_world
from motionlab.worlds.random import random_polygon_world


def free_starts(world: World, n: int, seed: int) -> np.ndarray:
    """``n`` seeded uniform starts with clearance above 1e-3 of the world's size."""
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = world.bounds()
    out: list[np.ndarray] = []
    for _ in range(1000):
        pts = rng.uniform([x0, y0], [x1, y1], (4 * n, 2))
        far = np.hypot(*(pts - np.array(world.goal)).T) > 1e-2 * world.scale
        out.extend(pts[(world.clearance(pts) > 1e-3 * world.scale) & far])
        if len(out) >= n:
            break
    return np.array(out[:n])


def run_starts(
    world: World,
    nav: StarNavigationFunction,
    starts: np.ndarray,
    max_steps: int,
    potential_starts: int,
    potential_steps: int,
) -> dict[str, Any]:
    """Every planner from every start: success rate, length / optimum, time per run.

    The navigation function's descents run in lockstep (``descend_starts``), so
    their time per descent is the batch's time over the starts; the other
    planners run one start at a time through ``ml.plan``, the potential from the
    first ``potential_starts`` starts only, with ``potential_steps`` steps.
    """
    planners = ("potential", "bug2")
    stats: dict[str, dict[str, list[float]]] = {
        p: {"reached": [], "ratio": [], "time": []} for p in ("navigation", *planners)
    }
    optima: list[float | None] = []
    for k, start in enumerate(starts):
        w = replace(world, start=(float(start[0]), float(start[1])))
        optimum = ml.plan("shortest", w)
        optima.append(optimum.length if optimum.status.value == "reached" else None)
        for planner in planners:
            if planner == "potential" and k >= potential_starts:
                continue
            began = time.perf_counter()
            budget = {"max_steps": potential_steps} if planner == "potential" else {}
            result = ml.plan(planner, w, **budget)
            stats[planner]["time"].append(time.perf_counter() - began)
            reached = result.status.value == "reached"
            stats[planner]["reached"].append(float(reached))
            if reached and optima[-1]:
                stats[planner]["ratio"].append(result.length / optima[-1])
    began = time.perf_counter()
    descents = descend_starts(world, nav, starts, max_steps=max_steps)
    per_descent = (time.perf_counter() - began) / max(1, len(starts))
    ends: dict[str, int] = {}
    for (status, path, _, _, _), best in zip(descents, optima, strict=True):
        reached = status.value == "reached"
        ends[status.value] = ends.get(status.value, 0) + 1
        stats["navigation"]["reached"].append(float(reached))
        stats["navigation"]["time"].append(per_descent)
        if reached and best:
            length = float(np.sum(np.hypot(*np.diff(path, axis=0).T)))
            stats["navigation"]["ratio"].append(length / best)
    out: dict[str, Any] = {
        planner: {
            "success_rate": float(np.mean(s["reached"])) if s["reached"] else None,
            "length_over_optimum": float(np.mean(s["ratio"])) if s["ratio"] else None,
            "time_per_run_s": float(np.mean(s["time"])) if s["time"] else None,
            "runs": len(s["reached"]),
        }
        for planner, s in stats.items()
    }
    out["navigation"]["statuses"] = ends
    out["navigation"]["max_steps"] = max_steps
    out["potential"]["max_steps"] = potential_steps
    return out


def one_world(
    world: World, starts: int, seed: int, max_steps: int, potential: tuple[int, int]
) -> dict[str, Any]:
    """Build the function (timed, with its certificate), then run every start."""
    kappa, lam = resolve_star_choices(world, None, None)
    began = time.perf_counter()
    nav = star_navigation_function(world, lam=lam, kappa=kappa)
    build = time.perf_counter() - began
    cert = nav.certificate
    out: dict[str, Any] = {
        "build_s": build,
        "kappa": nav.kappa,
        "lambda": nav.lam,
        "certificate": None if cert is None else cert.to_dict(),
        "starts": starts,
    }
    if cert is not None and cert.holds and starts > 0:
        points = free_starts(world, starts, seed)
        out["planners"] = run_starts(world, nav, points, max_steps, *potential)
    return out


def sequential_baseline(world: World, starts: np.ndarray, max_steps: int) -> float:
    """Seconds per descent of the same rule one start at a time (``descend_starts``
    called per start, so no evaluation is shared between starts), same function."""
    kappa, lam = resolve_star_choices(world, None, None)
    nav = star_navigation_function(world, lam=lam, kappa=kappa)
    began = time.perf_counter()
    for start in starts:
        descend_starts(world, nav, start[None, :], max_steps=max_steps)
    return (time.perf_counter() - began) / max(1, len(starts))


def one_descent(world: World, repeats: int) -> dict[str, Any]:
    """CPU seconds of one descent from the world's start (best of ``repeats``): the
    single-point line search beside the array one (module notes)."""
    kappa, lam = resolve_star_choices(world, None, None)
    nav = star_navigation_function(world, lam=lam, kappa=kappa)

    def best() -> tuple[float, Any]:
        runs = []
        for _ in range(max(1, repeats)):
            began = time.process_time()
            result = star_navigation_descent(world, nav=nav)
            runs.append((time.process_time() - began, result))
        return min(runs, key=lambda r: r[0])

    fast, ours = best()
    single = planner_module._line_search
    planner_module._line_search = planner_module._line_search_batch  # type: ignore[assignment]
    try:
        slow, theirs = best()
    finally:
        planner_module._line_search = single  # type: ignore[assignment]
    same = (
        ours.status is theirs.status
        and ours.steps == theirs.steps
        and ours.info["evaluations"] == theirs.info["evaluations"]
        and ours.path.shape == theirs.path.shape
        and bool(np.all(np.abs(ours.path - theirs.path) <= 1e-12 * world.scale))
    )
    return {
        "status": ours.status.value,
        "steps": ours.steps,
        "evaluations": ours.info["evaluations"],
        "motionlab_s": fast,
        "baseline_s": slow,
        "ratio": slow / fast,
        "same": same,
        "load_average": list(os.getloadavg()),
    }


def generic_wall_jets(walls: tuple[Any, ...], points: np.ndarray, second: bool = True) -> list[Jet]:
    """Each wall's own :meth:`jet`, one wall at a time: the naive evaluation."""
    with np.errstate(all="ignore"):
        return [w.jet(np.asarray(points, dtype=float), second) for w in walls]


@contextlib.contextmanager
def naive_build() -> Iterator[None]:
    """The build with :func:`generic_wall_jets` and the earlier starting boxes."""
    modules = (beta_module, star_map_module, trees_module, star_navigation_module)
    saved = [m.wall_jets for m in modules]
    earlier = {"LAYER_RATIO": 1.166, "LAYER_SPREAD": 1, "ROSETTE_DIRECTIONS": 48}
    kept = {name: getattr(star_navigation_module, name) for name in earlier}
    try:
        for m in modules:
            m.wall_jets = generic_wall_jets  # type: ignore[attr-defined]
        for name, value in earlier.items():
            setattr(star_navigation_module, name, value)
        yield
    finally:
        for m, f in zip(modules, saved, strict=True):
            m.wall_jets = f  # type: ignore[attr-defined]
        for name, value in kept.items():
            setattr(star_navigation_module, name, value)


def build_timing(world: World, repeats: int) -> dict[str, Any]:
    """CPU seconds of a cold build with its certificate: best of ``repeats``, and the
    naive build once (:func:`naive_build`), with both certificates' numbers."""
    kappa, lam = resolve_star_choices(world, None, None)

    def once() -> tuple[float, StarNavigationFunction]:
        began = time.process_time()
        nav = build_star_navigation_function(world, lam=lam, kappa=kappa)
        return time.process_time() - began, nav

    runs = [once() for _ in range(max(1, repeats))]
    best, nav = min(runs, key=lambda r: r[0])
    with naive_build():
        naive, slow = once()
    cert, ref = nav.certificate, slow.certificate
    return {
        "build_seconds": best,
        "naive_build_seconds": naive,
        "ratio": naive / best,
        "repeats": len(runs),
        "certificate": None if cert is None else cert.to_dict(),
        "naive_certificate": None if ref is None else ref.to_dict(),
        "load_average": list(os.getloadavg()),
    }


def main() -> None:
    """Parse the arguments and print the one JSON object."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--starts", type=int, default=1000, help="random starts on problem 2")
    parser.add_argument("--worlds", type=int, default=5, help="random convex-polygon worlds")
    parser.add_argument("--world-starts", type=int, default=50, help="starts per random world")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--max-steps", type=int, default=5000, help="descent steps")
    parser.add_argument("--baseline-starts", type=int, default=3)
    parser.add_argument(
        "--potential-starts", type=int, default=20, help="starts per world for the potential"
    )
    parser.add_argument("--potential-steps", type=int, default=1000, help="potential's budget")
    parser.add_argument("--build-repeats", type=int, default=3, help="cold builds timed")
    args = parser.parse_args()
    potential = (args.potential_starts, args.potential_steps)
    world2 = load_world("examples/problem2_polygons.yaml")
    build = build_timing(world2, args.build_repeats)
    descent = one_descent(world2, args.build_repeats)
    problem2 = one_world(world2, args.starts, args.seed, args.max_steps, potential)
    randoms = []
    for k in range(args.worlds):
        world = random_polygon_world(args.seed + k, n_obstacles=(2, 4), nonconvex_fraction=0.0)
        randoms.append(
            one_world(world, args.world_starts, args.seed + k, args.max_steps, potential)
        )
    nav = problem2.get("planners", {}).get("navigation", {})
    pot_rate = problem2.get("planners", {}).get("potential", {}).get("success_rate")
    few = free_starts(world2, args.baseline_starts, args.seed)
    baseline = sequential_baseline(world2, few, args.max_steps) if len(few) else None
    lockstep = nav.get("time_per_run_s")
    print(
        json.dumps(
            {
                "build": build,
                "one_descent": descent,
                "problem2": problem2,
                "random_convex_worlds": randoms,
                "motionlab": {
                    "navigation_success_rate": nav.get("success_rate"),
                    "lockstep_s_per_descent": lockstep,
                },
                "baseline": {
                    "sequential_s_per_descent": baseline,
                    "baseline_starts": args.baseline_starts,
                    "potential_success_rate": pot_rate,
                },
                "ratio": None if not (lockstep and baseline) else baseline / lockstep,
            }
        )
    )


if __name__ == "__main__":
    main()
