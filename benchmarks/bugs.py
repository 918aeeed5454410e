"""Bug2 benchmark: motionlab's exact Bug2 against roboticstoolbox-python's grid Bug2.

Prints one JSON object:

* ``peer``: for occupancy grids of the problem set's disk world at 0.1 and
  0.05 cells, roboticstoolbox-python's ``Bug2`` (8-connected moves between
  cell centres) against motionlab's exact Bug2, turning the same way, as
  ``time_ratio`` (peer time / motionlab time) and ``length_ratio`` (peer path
  length / motionlab's exact length). When roboticstoolbox is not importable
  here, ``peer.available`` is false and says why.
* ``scaling``: motionlab's Bug2 time for 10, 100 and 1000 random disjoint
  small circles near the m-line.

Run it with a Python that has motionlab importable (``PYTHONPATH=src``) and,
for the peer figures, ``pip install roboticstoolbox-python`` (it is not a
motionlab dependency; use a separate virtualenv).
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from motionlab.geometry.shapes import Circle
from motionlab.planners.bug2 import bug2
from motionlab.worlds import BoxBoundary, World, default_world


def best_time(fn: Callable[[], Any], repeats: int = 3) -> tuple[float, Any]:
    """Smallest wall time of ``repeats`` calls, and the last value returned."""
    best, value = math.inf, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t0)
    return best, value


def occupancy(world: World, cell: float) -> tuple[np.ndarray, tuple[float, float]]:
    """Grid (rows = y) of cells whose centre is not free, and the centre of cell (0, 0)."""
    x0, y0, x1, y1 = world.bounds()
    nx = math.ceil((x1 - x0) / cell)
    ny = math.ceil((y1 - y0) / cell)
    origin = (x0 + cell / 2, y0 + cell / 2)
    xs = origin[0] + cell * np.arange(nx)
    ys = origin[1] + cell * np.arange(ny)
    centres = np.stack(np.meshgrid(xs, ys), axis=-1)  # (ny, nx, 2), one vectorised call
    return (world.clearance(centres) <= 0).astype(np.uint8), origin


def peer_rows(world: World, turn: str, ours_time: float, ours_length: float) -> dict[str, Any]:
    try:
        from roboticstoolbox import Bug2
        from roboticstoolbox.mobile.OccGrid import BinaryOccupancyGrid
    except ImportError as err:
        return {"available": False, "reason": f"roboticstoolbox-python not importable: {err}"}
    rows = []
    for cell in (0.1, 0.05):
        grid, origin = occupancy(world, cell)
        occ = BinaryOccupancyGrid(grid, origin=origin, cellsize=cell)

        def run(occ: Any = occ) -> Any:
            return Bug2(occgrid=occ).run(world.start, world.goal, animate=False)

        t, path = best_time(run, repeats=1)
        path = np.asarray(path, dtype=float)
        length = float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
        rows.append(
            {
                "cell": cell,
                "grid": list(grid.shape),
                "peer_time_s": t,
                "peer_length": length,
                "peer_points": len(path),
                "peer_end": path[-1].tolist(),
                "time_ratio": t / ours_time,
                "length_ratio": length / ours_length,
            }
        )
    import roboticstoolbox

    return {"available": True, "version": roboticstoolbox.__version__, "turn": turn, "rows": rows}


def scaling_world(n: int, seed: int = 1) -> World:
    """``n`` disjoint circles of radius 0.05-0.2 strewn along the m-line y = 0."""
    rng = np.random.default_rng(seed)
    spacing = 0.5  # > 2 * max radius: disjoint by construction
    half = spacing * n / 2 + 2
    xs = -half + 2 + spacing * (np.arange(n) + 0.5)
    radii = rng.uniform(0.05, 0.2, n)
    ys = rng.uniform(-0.25, 0.25, n)
    circles = [Circle((x, y), r) for x, y, r in zip(xs, ys, radii, strict=True)]
    return World(circles, BoxBoundary((-half - 1, -3), (half + 1, 3)), (-half, 0.0), (half, 0.0))


def main() -> None:
    world = default_world()
    turn = "right"
    ours_time, ours = best_time(lambda: bug2(world, turn=turn), repeats=5)
    out: dict[str, Any] = {
        "benchmark": "bugs",
        "world": world.name,
        "motionlab": {
            "planner": "bug2",
            "turn": turn,
            "time_s": ours_time,
            "length": ours.length,
            "status": ours.status.value,
        },
    }
    out["peer"] = peer_rows(world, turn, ours_time, ours.length)
    scaling = []
    for n in (10, 100, 1000):
        w = scaling_world(n)
        t, result = best_time(lambda w=w: bug2(w, turn=turn), repeats=1 if n > 100 else 3)
        scaling.append(
            {
                "obstacles": n,
                "time_s": t,
                "hits": len(result.events_of("hit")),
                "status": result.status.value,
                "time_per_hit_s": t / max(len(result.events_of("hit")), 1),
            }
        )
    out["scaling"] = scaling
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
