"""Navigation function: vectorised kernel, descent and auto-kappa beside plain baselines.

Prints one JSON object, all on the problem set's disk world:

- ``grid``: phi on a 1000 x 1000 grid, motionlab (one vectorised call) beside a
  plain per-point Python loop over the literal formula (``math`` only). The
  loop is timed on a random subsample of the grid and extrapolated linearly to
  the full 10^6 points (its cost per point is fixed); the subsample's values
  are checked against motionlab's where the literal formula is accurate.
- ``descent``: ``navigation_descent`` at kappa = 5 (also warm medians beside
  the same descent on the vectorised kernels, one point per call) (the smallest integer
  kappa that reaches the goal on this world) beside fixed-step gradient
  descent written the way a course's reference solution is, ``q -= alpha *
  grad phi`` with the analytic gradient of the literal formula, for several
  alpha, each with a budget of 100 000 steps.
- ``auto``: ``navigation_descent(kappa='auto')`` (integer scan, 0.1 refinement,
  critical-point check) beside the same search on the vectorised kernels
  (each descent one point per NumPy call, the Morse check with every
  single-point path off and each neck's grid over its whole box: the search
  as it ran before its shortcuts) and beside the plain way of choosing kappa:
  try kappa = 1, 2, ..., 10 with the fixed-step descent until one reaches the
  goal; its Morse check (the critical points at the chosen kappa) beside the
  same search on one grid over the whole disk at the narrowest gap's spacing;
  best CPU times beside the wall medians (other processes lengthen these).
- ``machine``: the CPU time of a fixed pure-Python loop, best of 5, at the
  start and the end: this 2-core virtual machine runs the same code 1.5 to
  1.8 times slower at some times than at others (seen from process to
  process, on either core, in this process's CPU time too: the host's load),
  so figures of different runs compare only beside it.

Ratios are baseline / motionlab (above 1: motionlab is faster or takes fewer
steps). Run: ``python benchmarks/navigation.py``.
"""

from __future__ import annotations

import json
import math
import os
import statistics
import time
from typing import Any

import numpy as np

import motionlab.fields.critical as critical
from motionlab.fields.critical import find_critical_points
from motionlab.fields.navigation import (
    NavigationFunction,
    navigation_critical_points,
    navigation_function,
)
from motionlab.planners.navigation import _descend, navigation_descent
from motionlab.planners.registry import run_planner
from motionlab.worlds import default_world

WORLD = default_world()
OBSTACLES = [(c.center[0], c.center[1], c.radius) for c in WORLD.circles]
GOAL = (9.0, 0.0)
START = (-9.0, 0.0)
R0 = 10.0
TOL = 1e-6 * WORLD.scale
BASELINE_STEPS = 100_000


def plain_phi(x: float, y: float, kappa: float) -> float:
    """The literal formula, one point at a time."""
    gamma = (x - GOAL[0]) ** 2 + (y - GOAL[1]) ** 2
    beta = R0**2 - (x**2 + y**2)
    for cx, cy, r in OBSTACLES:
        beta *= (x - cx) ** 2 + (y - cy) ** 2 - r**2
    if beta < 0:
        return math.nan
    return gamma / (gamma**kappa + beta) ** (1 / kappa)


def plain_grad(x: float, y: float, kappa: float) -> tuple[float, float]:
    """grad phi = (gamma^k + beta)^(-1/k - 1) (beta grad gamma - gamma grad beta / k)."""
    gamma = (x - GOAL[0]) ** 2 + (y - GOAL[1]) ** 2
    gx, gy = 2 * (x - GOAL[0]), 2 * (y - GOAL[1])
    betas = [R0**2 - (x**2 + y**2)]
    grads = [(-2 * x, -2 * y)]
    for cx, cy, r in OBSTACLES:
        betas.append((x - cx) ** 2 + (y - cy) ** 2 - r**2)
        grads.append((2 * (x - cx), 2 * (y - cy)))
    beta = math.prod(betas)
    bx = by = 0.0
    for i, (dx, dy) in enumerate(grads):
        others = math.prod(b for j, b in enumerate(betas) if j != i)
        bx += dx * others
        by += dy * others
    d = gamma**kappa + beta
    f = d ** (-1 / kappa - 1)
    return f * (beta * gx - gamma * bx / kappa), f * (beta * gy - gamma * by / kappa)


def plain_descent(kappa: float, alpha: float) -> dict[str, Any]:
    """Fixed-step gradient descent, ``q -= alpha * grad phi``."""
    t0 = time.perf_counter()
    x, y = START
    status = "max_steps"
    steps = BASELINE_STEPS
    for n in range(BASELINE_STEPS):
        if math.hypot(x - GOAL[0], y - GOAL[1]) <= TOL:
            status, steps = "reached", n
            break
        gx, gy = plain_grad(x, y, kappa)
        x, y = x - alpha * gx, y - alpha * gy
        if not (math.isfinite(x) and math.isfinite(y)) or math.isnan(plain_phi(x, y, kappa)):
            status, steps = "collision", n + 1  # as Status.COLLISION
            break
    return {
        "alpha": alpha,
        "status": status,
        "steps": steps,
        "end": [x, y],
        "elapsed_s": time.perf_counter() - t0,
    }


def bench_grid() -> dict[str, Any]:
    nav = navigation_function(WORLD, 5)
    xs = np.linspace(-10, 10, 1000)
    grid = np.stack(np.meshgrid(xs, xs), axis=-1)
    fast = math.inf
    for _ in range(3):  # best of three warm calls
        t0 = time.perf_counter()
        values = nav.value(grid)
        fast = min(fast, time.perf_counter() - t0)
    rng = np.random.default_rng(0)
    sample = grid.reshape(-1, 2)[rng.choice(grid.size // 2, 20_000, replace=False)]
    t0 = time.perf_counter()
    plain = [plain_phi(float(x), float(y), 5) for x, y in sample]
    slow = (time.perf_counter() - t0) * (grid.size // 2) / len(sample)
    ours = nav.value(sample)
    both = np.isfinite(ours) & np.isfinite(plain) & (ours < 1 - 1e-6)
    rel = np.abs(np.asarray(plain)[both] - ours[both]) / ours[both]
    return {
        "points": int(grid.size // 2),
        "motionlab_s": fast,
        "motionlab_timing": "best of 3 calls",
        "baseline_s": slow,
        "baseline_extrapolated_from": len(sample),
        "time_ratio": slow / fast,
        "finite_values": int(np.isfinite(values).sum()),
        "max_rel_difference_where_plain_is_accurate": float(rel.max()),
    }


def _median_s(fn, runs: int = 5) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def vectorised_descent(kappa: float) -> Any:
    """The same line search on the vectorised kernels, one (1, 2) array per call:
    the per-point NumPy path the single-point kernels replace."""
    nav = navigation_function(WORLD, kappa)
    return _descend(
        WORLD,
        nav,
        max_steps=20_000,
        tol=1e-6 * WORLD.scale,
        psi=lambda x, y: float(nav.psi((x, y))),
        gradient=lambda x, y: tuple(float(v) for v in nav.psi_gradient((x, y))),
        clearance=lambda x, y: float(WORLD.clearance((x, y))),
    )


def bench_descent() -> dict[str, Any]:
    result = run_planner("navigation", WORLD, kappa=5)  # the registry times the run
    # Warm medians: one descent at kappa = 5, single-point kernels beside the
    # vectorised ones (the same steps, see tests/planners/test_navigation.py).
    fast_s = _median_s(lambda: navigation_descent(WORLD, kappa=5))
    # This process's CPU time, best of 30: what the descent costs when the
    # machine's other jobs leave it a core (the wall-time median counts them).
    cpu = []
    for _ in range(30):
        t0 = time.process_time()
        navigation_descent(WORLD, kappa=5)
        cpu.append(time.process_time() - t0)
    vector_s = _median_s(lambda: vectorised_descent(5.0))
    vector_cpu = _best_cpu_s(lambda: vectorised_descent(5.0))
    baselines = [plain_descent(5, alpha) for alpha in (1e-2, 1.0, 1e2, 1e4)]
    out: dict[str, Any] = {
        "kappa": 5,
        "motionlab": {
            "status": result.status.value,
            "steps": result.steps,
            "evaluations": result.info["evaluations"],
            "elapsed_s": result.elapsed_s,
            "length": result.length,
        },
        "baselines": baselines,
        "warm_median_s": fast_s,
        "warm_best_cpu_s": min(cpu),
        "target_s": 0.010,
        "meets_target": fast_s <= 0.010,
        "vectorised_kernels_median_s": vector_s,
        "vectorised_kernels_best_cpu_s": vector_cpu,
        "speedup_vs_vectorised_kernels": vector_s / fast_s,
        "cpu_speedup_vs_vectorised_kernels": vector_cpu / min(cpu),
    }
    for b in baselines:
        b["time_ratio"] = b["elapsed_s"] / result.elapsed_s
        b["step_ratio"] = b["steps"] / max(result.steps, 1)
    return out


def _best_cpu_s(fn, runs: int = 5) -> float:  # type: ignore[no-untyped-def]
    """This process's CPU time, best of ``runs``: the cost when the machine leaves it a core."""
    times = []
    for _ in range(runs):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return min(times)


def one_grid_morse(kappa: float) -> int:
    """The Morse check's search on one grid over the whole disk at the narrowest gap's
    spacing (before the necks got their own grids); the number of points found."""
    nav = navigation_function(WORLD, kappa)
    found = find_critical_points(
        nav.value,
        nav.psi_gradient,
        nav.psi_hessian,
        WORLD.boundary.shape.bounds(),  # type: ignore[union-attr]
        lambda p: np.asarray(nav.clearance(p) > 0),
        nav.length_scale(),
        samples_per_scale=4.0,
        singular=[(float(nav.goal[0]), float(nav.goal[1]))],
    )
    return len(found)


def _everywhere(self: NavigationFunction, q: Any, walls: Any, reach: Any) -> Any:
    return np.ones(np.shape(q)[:-1], dtype=bool)


def vectorised_auto(trials: list[float], kappa: float) -> int:
    """The kappa search on the vectorised kernels: each of its descents one point per
    NumPy call, then the Morse check at the chosen kappa with every single-point path
    switched off and each neck seeded over its whole box (the search as it ran before
    its shortcuts, the reference its tests compare it with); the points found."""
    for k in trials:
        vectorised_descent(k)
    saved = critical.SEED_BY_SEED, critical.SMALL_BATCH, NavigationFunction.near_walls
    critical.SEED_BY_SEED = critical.SMALL_BATCH = 0
    NavigationFunction.near_walls = _everywhere  # type: ignore[method-assign]
    try:
        return len(navigation_critical_points(WORLD, kappa).points)
    finally:
        critical.SEED_BY_SEED, critical.SMALL_BATCH = saved[:2]
        NavigationFunction.near_walls = saved[2]  # type: ignore[method-assign]


def machine_speed() -> float:
    """CPU time of a fixed pure-Python loop, best of 5 (the machine's speed just now)."""

    def loop() -> float:
        total = 0.0
        for i in range(200_000):
            total += i * 0.5
        return total

    return _best_cpu_s(loop)


def bench_auto() -> dict[str, Any]:
    result = run_planner("navigation", WORLD, kappa="auto")
    # Warm: the second and later calls in this process, median of 9 (wall) and
    # best of 9 (this process's CPU time).
    warm_s = _median_s(lambda: navigation_descent(WORLD, kappa="auto"), runs=9)
    k = float(result.params["kappa"])
    morse_s = _median_s(lambda: navigation_critical_points(WORLD, k), runs=3)
    warm_cpu = _best_cpu_s(lambda: navigation_descent(WORLD, kappa="auto"), runs=9)
    morse_cpu = _best_cpu_s(lambda: navigation_critical_points(WORLD, k))
    one_grid_cpu = _best_cpu_s(lambda: one_grid_morse(k))
    trials = [float(t["kappa"]) for t in result.info["kappa_search"]]
    same = vectorised_auto(trials, k) == len(navigation_critical_points(WORLD, k).points)
    vector_s = _median_s(lambda: vectorised_auto(trials, k), runs=3)
    vector_cpu = _best_cpu_s(lambda: vectorised_auto(trials, k), runs=3)
    t0 = time.perf_counter()
    tried = []
    found = None
    for kappa in range(1, 11):
        run = plain_descent(kappa, 1.0)
        tried.append({"kappa": kappa, "status": run["status"], "steps": run["steps"]})
        if run["status"] == "reached":
            found = kappa
            break
    slow = time.perf_counter() - t0
    steps = sum(t["steps"] for t in tried)
    search = result.info["kappa_search"]
    # The chosen kappa's descent is one of the search's (it is not run again).
    again = all(t["kappa"] != result.params["kappa"] for t in search)
    ours = sum(t["steps"] for t in search) + (result.steps if again else 0)
    return {
        "motionlab": {
            "kappa": result.params["kappa"],
            "status": result.status.value,
            "descents": len(search) + again,
            "steps": ours,
            "elapsed_s": result.elapsed_s,
            "warm_median_s": warm_s,
            "warm_runs": 9,
            "warm_best_cpu_s": warm_cpu,
            "target_s": 0.150,
            "meets_target": warm_s <= 0.150,
            "morse_check_median_s": morse_s,
            "morse_check_best_cpu_s": morse_cpu,
            "morse_one_fine_grid_best_cpu_s": one_grid_cpu,
            "morse_speedup_vs_one_fine_grid": one_grid_cpu / morse_cpu,
            "has_spurious_minima": result.info["has_spurious_minima"],
        },
        "vectorised_kernels": {
            "what": "the same descents one point per NumPy call, the Morse check without "
            "its single-point paths and with whole neck boxes",
            "warm_median_s": vector_s,
            "warm_best_cpu_s": vector_cpu,
            "runs": 3,
            "same_number_of_critical_points": same,
        },
        "speedup_vs_vectorised_kernels": vector_s / warm_s,
        "cpu_speedup_vs_vectorised_kernels": vector_cpu / warm_cpu,
        "baseline": {
            "alpha": 1.0,
            "kappa": found,
            "tried": tried,
            "steps": steps,
            "elapsed_s": slow,
        },
        "time_ratio": slow / result.elapsed_s,
        "warm_time_ratio": slow / warm_s,
        "step_ratio": steps / ours,
    }


def main() -> None:
    load = os.getloadavg()[0]
    print(
        json.dumps(
            {
                "benchmark": "navigation",
                "world": WORLD.name,
                "load_average_1min": load,
                "machine_loop_best_cpu_s_start": machine_speed(),
                "grid": bench_grid(),
                "descent": bench_descent(),
                "auto": bench_auto(),
                "machine_loop_best_cpu_s_end": machine_speed(),
                "load_average_1min_end": os.getloadavg()[0],
            },
            indent=2,
        )
    )


if __name__ == "__main__":
    main()
