"""Potential field: motionlab's vectorised kernels and descent beside plain baselines.

Prints one JSON object:

- ``grid``: value + gradient on a 1000 x 1000 grid, motionlab (one vectorised
  call) beside a plain per-point Python loop (``math`` only). The loop is timed
  on a random subsample of the grid and extrapolated linearly to the full
  10^6 points (it is a fixed cost per point); the subsample's values are
  checked against motionlab's.
- ``descent``: a full ``potential_descent`` from start beside a grid-based
  planner of the kind popular script collections ship (the potential
  precomputed cell by cell on a grid, then an 8-neighbour descent), written
  plainly below; both times include everything from the world to the path.
- each for 1, 10 and 100 circular obstacles, so the scaling with the number
  of obstacles shows (both are linear in it: every obstacle adds one distance
  per point).

Run: ``python benchmarks/potential.py``.
"""

from __future__ import annotations

import itertools
import json
import math
import time

import numpy as np

from motionlab.fields.potential import PotentialField
from motionlab.geometry.shapes import Circle
from motionlab.planners.potential import potential_descent
from motionlab.worlds import PotentialParams, World

GRID = 1000
LOOP_SAMPLE = 20_000
GRID_RESOLUTION = 0.2  # baseline grid cell size: Q*/5


def random_world(n: int, seed: int = 7) -> World:
    """``n`` disjoint circles in a box sized for them; start and goal at opposite sides."""
    if n == 1:
        return World(
            obstacles=[Circle((2, 0), 1)],
            start=(6.0, 0.5),
            goal=(0.0, 0.0),
            potential=PotentialParams(),
        )
    rng = np.random.default_rng(seed)
    half = 2.0 * math.sqrt(n) + 3.0
    start, goal = (-half + 1.0, 0.3), (half - 1.0, -0.2)
    circles: list[Circle] = []
    while len(circles) < n:
        c = rng.uniform(-half + 2, half - 2, 2)
        r = float(rng.uniform(0.3, 0.8))
        if any(math.dist(c, o.center) < r + o.radius + 0.3 for o in circles):
            continue
        if min(math.dist(c, start), math.dist(c, goal)) < r + 0.5:
            continue
        circles.append(Circle(tuple(c), r))
    return World(obstacles=circles, start=start, goal=goal, potential=PotentialParams())


def box_of(world: World) -> tuple[float, float, float, float]:
    x0, y0, x1, y1 = world.bounds()
    return (x0 - 2, y0 - 2, x1 + 2, y1 + 2)


def loop_value_and_gradient(
    circles: list[tuple[float, float, float]], goal: tuple[float, float], x: float, y: float
) -> tuple[float, float, float]:
    """The textbook formula for one point, in plain Python (zeta = d* = eta = Q* = 1)."""
    dx, dy = x - goal[0], y - goal[1]
    d = math.hypot(dx, dy)
    if d <= 1.0:
        u, gx, gy = 0.5 * d * d, dx, dy
    else:
        u, gx, gy = d - 0.5, dx / d, dy / d
    for cx, cy, r in circles:
        vx, vy = x - cx, y - cy
        rho = math.hypot(vx, vy)
        dist = rho - r
        if dist <= 0:
            return math.inf, math.nan, math.nan
        if dist < 1.0:
            s = 1.0 / dist - 1.0
            u += 0.5 * s * s
            f1 = -s / (dist * dist)
            gx += f1 * vx / rho
            gy += f1 * vy / rho
    return u, gx, gy


def grid_planner(world: World, resolution: float, max_steps: int = 100_000) -> dict[str, object]:
    """The script-collection way: potential per cell in Python loops, then 8-neighbour descent."""
    t0 = time.perf_counter()
    circles = [(c.center[0], c.center[1], c.radius) for c in world.obstacles]
    assert world.start is not None and world.goal is not None
    xmin, ymin, xmax, ymax = box_of(world)
    nx = int((xmax - xmin) / resolution) + 1
    ny = int((ymax - ymin) / resolution) + 1
    pmap = [[0.0] * ny for _ in range(nx)]
    for ix in range(nx):
        x = xmin + ix * resolution
        for iy in range(ny):
            y = ymin + iy * resolution
            pmap[ix][iy] = loop_value_and_gradient(circles, world.goal, x, y)[0]
    ix = round((world.start[0] - xmin) / resolution)
    iy = round((world.start[1] - ymin) / resolution)
    gx = round((world.goal[0] - xmin) / resolution)
    gy = round((world.goal[1] - ymin) / resolution)
    path = [(xmin + ix * resolution, ymin + iy * resolution)]
    status = "max_steps"
    for _ in range(max_steps):
        if (ix, iy) == (gx, gy):
            status = "reached"
            break
        best, move = pmap[ix][iy], None
        for ddx in (-1, 0, 1):
            for ddy in (-1, 0, 1):
                jx, jy = ix + ddx, iy + ddy
                if (ddx or ddy) and 0 <= jx < nx and 0 <= jy < ny and pmap[jx][jy] < best:
                    best, move = pmap[jx][jy], (jx, jy)
        if move is None:
            status = "local_minimum"
            break
        ix, iy = move
        path.append((xmin + ix * resolution, ymin + iy * resolution))
    elapsed = time.perf_counter() - t0
    length = sum(math.dist(a, b) for a, b in itertools.pairwise(path))
    end_gap = math.dist(path[-1], world.goal)
    return {
        "elapsed_s": elapsed,
        "status": status,
        "length": length,
        "cells": nx * ny,
        "end_distance_to_goal": end_gap,
    }


def bench_grid(world: World) -> dict[str, object]:
    field = PotentialField.from_world(world)
    xmin, ymin, xmax, ymax = box_of(world)
    xs, ys = np.meshgrid(np.linspace(xmin, xmax, GRID), np.linspace(ymin, ymax, GRID))
    pts = np.stack([xs, ys], axis=-1)
    times = []
    # Best of 3 after one warm-up call (first touches of the big arrays page-fault).
    with np.errstate(all="ignore"):
        value, _ = field.value_and_gradient(pts)
        for _ in range(3):
            t0 = time.perf_counter()
            field.value_and_gradient(pts)
            times.append(time.perf_counter() - t0)
    fast = min(times)
    rng = np.random.default_rng(0)
    flat = pts.reshape(-1, 2)
    sample = flat[rng.choice(len(flat), LOOP_SAMPLE, replace=False)]
    circles = [(c.center[0], c.center[1], c.radius) for c in world.obstacles]
    assert world.goal is not None
    t0 = time.perf_counter()
    loop = [loop_value_and_gradient(circles, world.goal, float(x), float(y)) for x, y in sample]
    loop_s = (time.perf_counter() - t0) * len(flat) / LOOP_SAMPLE
    with np.errstate(all="ignore"):
        ref = field.value(sample)
    got = np.array([v[0] for v in loop])
    ok = np.isfinite(ref)
    agree = bool(np.allclose(got[ok], ref[ok], rtol=1e-9) and np.all(~np.isfinite(got[~ok])))
    return {
        "points": int(value.size),
        "motionlab_s_best_of_3": fast,
        "python_loop_s_extrapolated": loop_s,
        "python_loop_sample_points": LOOP_SAMPLE,
        "speedup": loop_s / fast,
        "values_agree": agree,
    }


def bench_descent(world: World) -> dict[str, object]:
    potential_descent(world, max_steps=20_000)  # warm-up (imports, caches)
    t0 = time.perf_counter()
    result = potential_descent(world, max_steps=20_000)
    fast = time.perf_counter() - t0
    assert world.goal is not None
    base = grid_planner(world, GRID_RESOLUTION)
    base_s = float(base["elapsed_s"])  # type: ignore[arg-type]
    return {
        "motionlab_s": fast,
        "motionlab_status": result.status.value,
        "motionlab_steps": result.steps,
        "motionlab_length": result.length,
        "motionlab_end_distance_to_goal": float(np.linalg.norm(result.path[-1] - world.goal)),
        "grid_planner_s": base_s,
        "grid_planner": base,
        "grid_resolution": GRID_RESOLUTION,
        "speedup": base_s / fast,
    }


def main() -> None:
    out: dict[str, object] = {
        "benchmark": "potential",
        "notes": "python_loop_s_extrapolated: a plain per-point loop timed on "
        f"{LOOP_SAMPLE} random grid points, scaled to {GRID * GRID}; the grid planner "
        "precomputes the potential per cell in Python loops (cell size "
        f"{GRID_RESOLUTION}) then moves to the lowest of 8 neighbours.",
        "by_obstacles": {},
    }
    by: dict[str, object] = {}
    for n in (1, 10, 100):
        world = random_world(n)
        by[str(n)] = {"grid": bench_grid(world), "descent": bench_descent(world)}
    out["by_obstacles"] = by
    # How each side scales with the number of obstacles (time at n / time at 1 obstacle).
    out["scaling"] = {
        side: {n: by[n][part][key] / by["1"][part][key] for n in by}  # type: ignore[index]
        for side, part, key in (
            ("grid_motionlab", "grid", "motionlab_s_best_of_3"),
            ("grid_python_loop", "grid", "python_loop_s_extrapolated"),
            ("descent_motionlab", "descent", "motionlab_s"),
            ("descent_grid_planner", "descent", "grid_planner_s"),
        )
    }
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
