"""Tangent Bug benchmark: analytic sensing against a dense ray fan, and planner run times.

Prints one JSON object:

* ``sensing``: for the problem set's disk world and the problem-2 polygon
  world, from the start, with R = 3 and R = inf: the time of one analytic
  :func:`~motionlab.planners.sensing.sense` plus ``closest_visible`` (d_reach)
  against the usual baseline, a fan of ``FAN`` exact ray casts with d_reach
  taken over points sampled along the rays; ``time_ratio`` is fan time /
  analytic time, ``d_reach_error`` is the fan's error against the exact value.
* ``planner``: motionlab's Tangent Bug time, length and status on both worlds
  for R in {0, 3, inf}, with the exact optimum's length and the ratio.
* ``scaling``: Tangent Bug round a regular 10-, 100- and 1000-gon and round
  a non-convex star of 100 and 1000 vertices (radii 2 and 2.3) for R in
  {0, 1, inf}, and one R = 1 sensing beside the fan at each size.

Run with ``PYTHONPATH=src python benchmarks/tangent_bug.py``.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from motionlab.geometry.intersect import ray_cast
from motionlab.planners.sensing import sense
from motionlab.planners.shortest import shortest_path
from motionlab.planners.tangent_bug import tangent_bug
from motionlab.worlds import World, default_world, load_world

FAN = 3600
RADIAL = 200


def best_time(fn: Callable[..., Any], *args: Any, repeats: int = 5, **kw: Any) -> tuple[float, Any]:
    """Smallest wall time of ``repeats`` calls ``fn(*args, **kw)``, and the last value."""
    best, value = math.inf, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        value = fn(*args, **kw)
        best = min(best, time.perf_counter() - t0)
    return best, value


def analytic_d_reach(
    world: World, x: np.ndarray, goal: np.ndarray, sensor_range: float
) -> tuple[float, tuple[float, float]]:
    """motionlab: exact sectors and endpoints, then the exact closest visible point."""
    return sense(world, x, sensor_range).closest_visible(goal)


def fan_d_reach(world: World, x: np.ndarray, goal: np.ndarray, sensor_range: float) -> float:
    """Baseline: ``FAN`` exact ray casts; d_reach over ``RADIAL`` samples per ray."""
    theta = np.linspace(0.0, 2 * math.pi, FAN, endpoint=False)
    v = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    rho = np.full(FAN, math.inf)
    for _, region in world.walls:
        rho = np.minimum(rho, ray_cast(region, np.broadcast_to(x, v.shape), v, sensor_range))
    reach = np.minimum(np.minimum(rho, sensor_range), 3 * world.scale)
    t = np.linspace(0.0, 1.0, RADIAL)[None, :] * reach[:, None]
    pts = x + t[..., None] * v[:, None, :]
    return float(np.min(np.linalg.norm(pts - goal, axis=-1)))


def main() -> None:
    root = Path(__file__).resolve().parents[1]
    worlds = {
        "disk": default_world(),
        "problem2": load_world(root / "examples" / "problem2_polygons.yaml"),
    }
    sensing_rows = []
    planner_rows = []
    for name, world in worlds.items():
        x = np.asarray(world.start, dtype=float)
        g = np.asarray(world.goal, dtype=float)
        for sensor_range in (3.0, math.inf):
            t_exact, exact = best_time(analytic_d_reach, world, x, g, sensor_range)
            t_fan, approx = best_time(fan_d_reach, world, x, g, sensor_range)
            sensing_rows.append(
                {
                    "world": name,
                    "sensor_range": str(sensor_range),
                    "analytic_s": t_exact,
                    "fan_s": t_fan,
                    "time_ratio": t_fan / t_exact,
                    "d_reach": exact[0],
                    "d_reach_error": approx - exact[0],
                }
            )
        optimum = shortest_path(world).length
        for sensor_range in (0.0, 3.0, math.inf):
            t_run, result = best_time(tangent_bug, world, repeats=3, sensor_range=sensor_range)
            planner_rows.append(
                {
                    "world": name,
                    "sensor_range": str(sensor_range),
                    "status": result.status.value,
                    "time_s": t_run,
                    "length": result.length,
                    "optimum": optimum,
                    "length_ratio": result.length / optimum,
                    "steps": result.steps,
                }
            )
    print(
        json.dumps(
            {
                "fan_rays": FAN,
                "sensing": sensing_rows,
                "planner": planner_rows,
                "scaling": scaling(),
            },
            allow_nan=False,
        )
    )


def scaling() -> dict[str, Any]:
    """Tangent Bug round regular polygons and round stars, R = 0, 1 and inf.

    Each planner row has the three times; ``sensing`` compares, per ``n``,
    one exact sensing with R = 1 from a point 0.5 off the polygon (the
    finite-range planner's inner call) with the fan baseline at the same
    point (``FAN`` ray casts over every edge), with the time ratio
    fan / motionlab.
    """
    from motionlab.geometry.shapes import Polygon
    from motionlab.worlds import BoxBoundary

    box = BoxBoundary((-10, -10), (10, 10))
    worlds = {}
    for n in (10, 100, 1000):
        theta = 2 * math.pi * np.arange(n) / n
        shape = Polygon(np.c_[2 * np.cos(theta), 2 * np.sin(theta)])
        worlds[f"n{n}"] = World([shape], box, (-9, 0.3), (9, 0.1))
    for n in (100, 1000):
        theta = 0.2 + 2 * math.pi * np.arange(n) / n
        radius = 2.0 + 0.3 * (np.arange(n) % 2)
        star = Polygon(np.c_[radius * np.cos(theta), radius * np.sin(theta)])
        start = (8 * math.cos(0.3), 8 * math.sin(0.3))
        goal = (8 * math.cos(3.3), 8 * math.sin(3.3))
        worlds[f"star{n}"] = World([star], box, start, goal)
    rows = []
    for sensor_range in (0.0, 1.0, math.inf):
        row: dict[str, Any] = {"sensor_range": str(sensor_range)}
        for name, world in worlds.items():
            t_run, result = best_time(tangent_bug, world, repeats=1, sensor_range=sensor_range)
            row[name] = {
                "time_s": t_run,
                "status": result.status.value,
                "length": result.length,
                "steps": result.steps,
            }
        rows.append(row)
    sensing_rows = {}
    for name, world in worlds.items():
        x = np.array([-2.5, 0.1])
        g = np.asarray(world.goal, dtype=float)
        t_exact, exact = best_time(analytic_d_reach, world, x, g, 1.0)
        t_fan, approx = best_time(fan_d_reach, world, x, g, 1.0)
        sensing_rows[name] = {
            "analytic_s": t_exact,
            "fan_s": t_fan,
            "time_ratio": t_fan / t_exact,
            "d_reach_error": approx - exact[0],
        }
    return {"polygons": rows, "sensing_R1": sensing_rows}


if __name__ == "__main__":
    main()
