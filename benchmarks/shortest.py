"""Exact shortest path vs the searches a user would otherwise reach for.

Prints one JSON object: time and length of motionlab's exact optimum on the
problem set's disk world, beside (a) 8- and 16-connected grid Dijkstra
searches (scipy) at two resolutions, run in this process, and (b) OMPL's
RRT* with a fixed time budget, when an interpreter with the ``ompl`` package
is given by ``--ompl-python`` (OMPL lives in its own virtual environment, so
it runs as a child process of this run). Ratios are baseline / motionlab.
``scaling`` times the optimum round a regular 10-, 100- and 1000-gon beside
the all-pairs construction it replaced, and round non-convex stars of 100
and 1000 vertices beside the same candidate edges each checked by GEOS's
DE-9IM relate (ratio baseline / motionlab).

Usage: ``python benchmarks/shortest.py [--ompl-python PATH] [--ompl-time 1.0]``;
for OMPL, ``python -m venv venv-ompl && venv-ompl/bin/pip install ompl`` (the
PyPI wheel, OMPL 2.0) and pass ``--ompl-python venv-ompl/bin/python``.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from grid_baseline import OFFSETS_8, OFFSETS_16, grid_graph, grid_length
from motionlab.geometry.intersect import segments_enter
from motionlab.planners.shortest import shortest_path
from motionlab.worlds import DiskBoundary, World, default_world


def best_time(fn: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    """Smallest wall time over ``repeats`` calls, and the last result."""
    best = math.inf
    out = None
    for _ in range(repeats):
        began = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - began)
    return best, out


def grid_search(world: World, h: float, offsets: tuple[tuple[int, int], ...]) -> float:
    """Shortest path length on a grid of spacing ``h`` (free nodes, free edges)."""
    nodes, s, d = grid_graph(world, h, offsets)
    free_node = world.clearance(nodes) > 0
    keep = free_node[s] & free_node[d]
    s, d = s[keep], d[keep]
    for _, region in world.walls:
        clear = ~segments_enter(region, nodes[s], nodes[d], tol=0.0)
        s, d = s[clear], d[clear]
    return grid_length(nodes, s, d)


OMPL_SCRIPT = r"""
import json, math, sys, time
from ompl import base as ob
from ompl import geometric as og

spec = json.loads(sys.argv[1])
circles = spec["circles"]
R = spec["boundary_radius"]

def valid(state):
    x, y = state[0], state[1]
    if x * x + y * y >= R * R:
        return False
    return all((x - cx) ** 2 + (y - cy) ** 2 > r * r for (cx, cy), r in circles)

space = ob.RealVectorStateSpace(2)
bounds = ob.RealVectorBounds(2)
bounds.setLow(-R)
bounds.setHigh(R)
space.setBounds(bounds)
si = ob.SpaceInformation(space)
si.setStateValidityChecker(valid)
si.setStateValidityCheckingResolution(0.001)
si.setup()
start, goal = space.allocState(), space.allocState()
start[0], start[1] = spec["start"]
goal[0], goal[1] = spec["goal"]
pdef = ob.ProblemDefinition(si)
pdef.setStartAndGoalStates(start, goal, 1e-3)
pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
planner = og.RRTstar(si)
planner.setProblemDefinition(pdef)
planner.setup()
began = time.perf_counter()
solved = planner.solve(spec["time"])
elapsed = time.perf_counter() - began
length = pdef.getSolutionPath().length() if pdef.hasExactSolution() else math.inf
print(json.dumps({"elapsed_s": elapsed, "length": length, "exact": bool(pdef.hasExactSolution())}))
"""


def run_ompl(world: World, python: str, budget: float, runs: int) -> dict[str, Any]:
    """OMPL RRT* in the given interpreter, ``runs`` times with a fixed time budget."""
    assert isinstance(world.boundary, DiskBoundary)
    spec = {
        "circles": [[list(c.center), c.radius] for c in world.circles],
        "boundary_radius": world.boundary.radius,
        "start": list(world.start or ()),
        "goal": list(world.goal or ()),
        "time": budget,
    }
    results = []
    for _ in range(runs):
        proc = subprocess.run(
            [python, "-c", OMPL_SCRIPT, json.dumps(spec)],
            capture_output=True,
            text=True,
            timeout=60 + 5 * budget,
            check=False,
        )
        if proc.returncode != 0:
            return {"error": proc.stderr.strip().splitlines()[-1:] or ["failed"]}
        results.append(json.loads(proc.stdout.strip().splitlines()[-1]))
    lengths = [r["length"] for r in results]
    return {
        "time_budget_s": budget,
        "runs": runs,
        "elapsed_s": float(np.median([r["elapsed_s"] for r in results])),
        "length_median": float(np.median(lengths)),
        "length_best": float(min(lengths)),
    }


def regular_polygon_world(n: int) -> World:
    """A regular ``n``-gon of radius 2 in the box [-10, 10]^2, start and goal either side."""
    from motionlab.geometry.shapes import Polygon
    from motionlab.worlds import BoxBoundary

    theta = 2 * math.pi * np.arange(n) / n
    shape = Polygon(np.c_[2 * np.cos(theta), 2 * np.sin(theta)])
    return World([shape], BoxBoundary((-10, -10), (10, 10)), (-9, 0.3), (9, 0.1))


def star_polygon_world(n: int) -> World:
    """A star of ``n`` vertices (radii 2 and 2.3 alternating) in the box [-10, 10]^2."""
    from motionlab.geometry.shapes import Polygon
    from motionlab.worlds import BoxBoundary

    theta = 0.3 + 2 * math.pi * np.arange(n) / n
    radius = 2.0 + 0.3 * (np.arange(n) % 2)
    shape = Polygon(np.c_[radius * np.cos(theta), radius * np.sin(theta)])
    return World([shape], BoxBoundary((-10, -10), (10, 10)), (8, 0), (-8, 0.5))


def _turning_points(world: World) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Start, goal and every turning vertex, with each one's two ring neighbours."""
    from motionlab.planners.shortest import _turning_vertices

    ends = np.array([world.start, world.goal], dtype=float)
    xy, before, after = [ends], [ends], [ends]
    for _, region in world.walls:
        for ring, prev, nxt in _turning_vertices(region):
            xy.append(ring)
            before.append(prev)
            after.append(nxt)
    p, pb, pa = (np.concatenate(part) for part in (xy, before, after))
    return p, pb, pa


def _graph_length(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    weight = np.linalg.norm(p[b] - p[a], axis=1)
    matrix = coo_matrix((weight, (a, b)), shape=(len(p), len(p))).tocsr()
    return float(dijkstra(matrix, directed=False, indices=0)[1])


def relate_length(world: World) -> float:
    """Baseline: the supporting-line candidates, each checked by GEOS's DE-9IM relate.

    What a user with shapely would write: every candidate segment is a free
    graph edge when its interior meets no wall's interior
    (``relate_pattern(..., "T********")`` false; the boundary: ``covered_by``).
    """
    import shapely

    from motionlab.geometry.shapes import Outside
    from motionlab.planners.shortest import _supporting

    p, pb, pa = _turning_points(world)
    a, b = np.triu_indices(len(p), k=1)
    keep = _supporting(p[a], pb[a], pa[a], p[b]) & _supporting(p[b], pb[b], pa[b], p[a])
    a, b = a[keep], b[keep]
    lines = shapely.linestrings(np.stack([p[a], p[b]], axis=1))
    free = np.ones(len(a), dtype=bool)
    for _, region in world.walls:
        if isinstance(region, Outside):
            free &= shapely.covered_by(lines, region.shape.to_shapely())
        else:
            free &= ~shapely.relate_pattern(region.to_shapely(), lines, "T********")
    return _graph_length(p, a[free], b[free])


def all_pairs_length(world: World) -> float:
    """Baseline: the graph as built before the convexity shortcut, on polygon worlds.

    Every pair of start, goal and turning vertices goes through the
    supporting-line filter (about ``V^2 / 2`` pairs) and every kept pair is
    checked against every wall; then the same Dijkstra.
    """
    from motionlab.planners.shortest import _supporting

    p, pb, pa = _turning_points(world)
    a, b = np.triu_indices(len(p), k=1)
    keep = _supporting(p[a], pb[a], pa[a], p[b]) & _supporting(p[b], pb[b], pa[b], p[a])
    a, b = a[keep], b[keep]
    free = np.ones(len(a), dtype=bool)
    for _, region in world.walls:
        free &= ~segments_enter(region, p[a], p[b], tol=1e-9 * world.scale)
    return _graph_length(p, a[free], b[free])


def scaling() -> dict[str, Any]:
    """The optimum round regular and star polygons of many vertices, beside a baseline.

    Each row: motionlab's time and length, the baseline's, and the time
    ratio baseline / motionlab; the lengths agree. Regular 10-, 100- and
    1000-gons: the same supporting filter over all vertex pairs, every
    candidate checked against every wall by motionlab's exact test (the
    construction before the convexity shortcut). Stars of 100 and 1000
    vertices (non-convex: every pair of tips is a candidate): the same
    candidates, each checked by GEOS's DE-9IM relate (:func:`relate_length`).
    """
    # (name, world, baseline, its label, its repeats: GEOS relate over the
    # 1000-vertex star's candidates takes about a minute, so it runs once)
    cases: list[tuple[str, World, Callable[[World], float], str, int]] = [
        (f"regular_{n}gon", regular_polygon_world(n), all_pairs_length, "baseline_all_pairs", 3)
        for n in (10, 100, 1000)
    ]
    cases += [
        (f"star_{n}gon", star_polygon_world(n), relate_length, "baseline_geos_relate", 1)
        for n in (100, 1000)
    ]
    rows = {}
    for name, world, baseline, label, repeats in cases:
        t, result = best_time(lambda w=world: shortest_path(w), repeats=3)
        t_base, base = best_time(lambda w=world, f=baseline: f(w), repeats=repeats)
        rows[name] = {
            "elapsed_s": t,
            "status": result.status.value,
            "length": result.length,
            "candidate_edges": result.steps,
            f"{label}_s": t_base,
            "baseline_length": base,
            "time_ratio": t_base / t,
        }
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ompl-python", help="python interpreter that has the ompl package")
    parser.add_argument("--ompl-time", type=float, default=1.0, help="RRT* time budget (s)")
    parser.add_argument("--ompl-runs", type=int, default=3)
    args = parser.parse_args()

    world = default_world()
    exact_time, exact = best_time(lambda: shortest_path(world), repeats=20)
    out: dict[str, Any] = {
        "world": world.name,
        "motionlab_shortest": {"elapsed_s": exact_time, "length": exact.length},
        "baselines": {},
    }
    for name, offsets in (("grid8", OFFSETS_8), ("grid16", OFFSETS_16)):
        for h in (0.1, 0.05):
            t, length = best_time(lambda o=offsets, hh=h: grid_search(world, hh, o), repeats=3)
            out["baselines"][f"{name}_h{h}"] = {
                "elapsed_s": t,
                "length": length,
                "time_ratio": t / exact_time,
                "length_ratio": length / exact.length,
            }
    if args.ompl_python:
        ompl = run_ompl(world, args.ompl_python, args.ompl_time, args.ompl_runs)
        if "elapsed_s" in ompl:
            ompl["time_ratio"] = ompl["elapsed_s"] / exact_time
            ompl["length_ratio"] = ompl["length_median"] / exact.length
        out["baselines"]["ompl_rrtstar"] = ompl
    else:
        out["baselines"]["ompl_rrtstar"] = {"skipped": "no --ompl-python given"}
    out["scaling"] = scaling()
    json.dump(out, sys.stdout, indent=2)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
