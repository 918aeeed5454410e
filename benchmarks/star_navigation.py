"""Star-world navigation functions beside the potential field and Bug2, from random starts.

Prints one JSON object. On problem 2's world (its shipped kappa and lambda)
and on seeded random worlds of convex polygons in a box (lambda grown until
the certificate holds), the same seeded random free starts are descended by
motionlab's navigation function and planned by the attractive/repulsive
potential and by Bug2, all in this process. For each planner: the success
rate, the mean ratio of path length to the exact optimum (the shortest
path, Dijkstra over the tangent visibility graph) over the starts it
reached, and the mean time per run. ``ratio`` is the navigation function's
success rate over the potential field's (the baseline). The function is
built once per world (``build_s``, with the certificate's numbers).

Usage: ``python benchmarks/star_navigation.py [--starts 1000] [--worlds 5]
[--world-starts 50] [--seed 0]``. The issue's figure is ``--starts 1000`` on
problem 2; a descent takes seconds on a loaded machine, so that run is long.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace
from typing import Any

import numpy as np

import motionlab as ml
from motionlab.fields.star.star_navigation import StarNavigationFunction, star_navigation_function
from motionlab.planners.star_navigation import resolve_star_choices, star_navigation_descent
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


def run_starts(world: World, nav: StarNavigationFunction, starts: np.ndarray) -> dict[str, Any]:
    """Every planner from every start: success rate, length / optimum, time per run."""
    stats: dict[str, dict[str, list[float]]] = {
        p: {"reached": [], "ratio": [], "time": []} for p in ("navigation", "potential", "bug2")
    }
    for start in starts:
        w = replace(world, start=(float(start[0]), float(start[1])))
        optimum = ml.plan("shortest", w)
        for planner in stats:
            began = time.perf_counter()
            if planner == "navigation":
                result = star_navigation_descent(w, nav=nav)
            else:
                result = ml.plan(planner, w)
            stats[planner]["time"].append(time.perf_counter() - began)
            reached = result.status.value == "reached"
            stats[planner]["reached"].append(float(reached))
            if reached and optimum.status.value == "reached" and optimum.length > 0:
                stats[planner]["ratio"].append(result.length / optimum.length)
    return {
        planner: {
            "success_rate": float(np.mean(s["reached"])) if s["reached"] else None,
            "length_over_optimum": float(np.mean(s["ratio"])) if s["ratio"] else None,
            "time_per_run_s": float(np.mean(s["time"])) if s["time"] else None,
        }
        for planner, s in stats.items()
    }


def one_world(world: World, starts: int, seed: int) -> dict[str, Any]:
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
        out["planners"] = run_starts(world, nav, free_starts(world, starts, seed))
    return out


def main() -> None:
    """Parse the arguments and print the one JSON object."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--starts", type=int, default=1000, help="random starts on problem 2")
    parser.add_argument("--worlds", type=int, default=5, help="random convex-polygon worlds")
    parser.add_argument("--world-starts", type=int, default=50, help="starts per random world")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    problem2 = one_world(load_world("examples/problem2_polygons.yaml"), args.starts, args.seed)
    randoms = []
    for k in range(args.worlds):
        world = random_polygon_world(args.seed + k, n_obstacles=(2, 4), nonconvex_fraction=0.0)
        randoms.append(one_world(world, args.world_starts, args.seed + k))
    nav_rate = problem2.get("planners", {}).get("navigation", {}).get("success_rate")
    pot_rate = problem2.get("planners", {}).get("potential", {}).get("success_rate")
    print(
        json.dumps(
            {
                "problem2": problem2,
                "random_convex_worlds": randoms,
                "motionlab": {"navigation_success_rate": nav_rate},
                "baseline": {"potential_success_rate": pot_rate},
                "ratio": None if not pot_rate or nav_rate is None else nav_rate / pot_rate,
            }
        )
    )


if __name__ == "__main__":
    main()
