"""Playground API latency: a real ``motionlab serve`` on localhost against the same work in-process.

Prints one JSON object. For each case, ``server`` is the latency of
sequential requests on one keep-alive connection to a real server started
with ``motionlab serve --port 0``, from sending the request until its
response's last byte is read (median and 95th percentile, milliseconds);
``in_process`` is the same computation called here directly
(``motionlab.serve.compute``, which the server runs in its worker process);
``overhead_ratio`` is server median / in-process median (HTTP, JSON, the
worker round trip). The goal for ``plan_bug2_*`` is a server median of at
most 16 ms, one frame at 60 Hz (``within_frame``).

Cases: ``/api/plan`` with Bug2 on the default world and on a 20-obstacle
random disk world; ``/api/field`` on a 200 x 200 grid of the default world's
potential, without and with the critical-point search; ``/api/cspace`` at
N = 256 on problem 1's arm, without and with the torus path.

Run: ``.venv/bin/python benchmarks/serve.py`` (sends requests to 127.0.0.1 only).
"""

from __future__ import annotations

import http.client
import json
import os
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from importlib import resources
from typing import Any

from motionlab.serve import compute
from motionlab.worlds import default_world, random_disk_world, world_to_dict

FRAME_MS = 16.0


def summary(samples: list[float]) -> dict[str, float]:
    """Median and 95th percentile of latencies in seconds, as milliseconds."""
    ordered = sorted(samples)
    p95 = ordered[min(len(ordered) - 1, round(0.95 * (len(ordered) - 1)))]
    return {"median_ms": 1000 * statistics.median(ordered), "p95_ms": 1000 * p95, "n": len(ordered)}


def timed(fn: Callable[[], Any], repeats: int, warmup: int) -> list[float]:
    for _ in range(warmup):
        fn()
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def main() -> None:
    load_began = os.getloadavg()[0]
    proc = subprocess.Popen(
        [sys.executable, "-m", "motionlab", "serve", "--port", "0"],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()
        port = int(line.split()[3].rstrip("/").rsplit(":", 1)[1])
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=120)

        def post(path: str, body: str) -> bytes:
            """One request on the kept-alive connection: the response's bytes, all read."""
            conn.request("POST", path, body, {"Content-Type": "application/json"})
            response = conn.getresponse()
            data = response.read()
            if response.status != 200:
                raise RuntimeError(f"{path}: {response.status} {data!r}")
            return data

        disk = world_to_dict(default_world())
        crowded = world_to_dict(random_disk_world(7, n_obstacles=20, radius_range=(0.4, 1.0)))
        arm = resources.files("motionlab").joinpath("data/problem1_rr_arm.yaml").read_text()
        field = {"kind": "potential", "resolution": 200, "arrows": 20}
        cases: list[tuple[str, str, dict[str, Any], Callable[[], Any], int]] = [
            (
                "plan_bug2_default_world",
                "/api/plan",
                {"world": disk, "planner": "bug2"},
                lambda: compute.plan(disk, "bug2"),
                200,
            ),
            (
                "plan_bug2_random_20_obstacles",
                "/api/plan",
                {"world": crowded, "planner": "bug2"},
                lambda: compute.plan(crowded, "bug2"),
                200,
            ),
            (
                "field_200x200_grid",
                "/api/field",
                {"world": disk, **field, "critical": False},
                lambda: compute.field(disk, **field, critical=False),  # type: ignore[arg-type]
                10,
            ),
            (
                "field_200x200_with_critical_points",
                "/api/field",
                {"world": disk, **field},
                lambda: compute.field(disk, **field),  # type: ignore[arg-type]
                3,
            ),
            (
                "cspace_256",
                "/api/cspace",
                {"world": arm, "resolution": 256, "path": False},
                lambda: compute.cspace(arm, 256, path=False),
                5,
            ),
            (
                "cspace_256_with_torus_path",
                "/api/cspace",
                {"world": arm, "resolution": 256},
                lambda: compute.cspace(arm, 256),
                3,
            ),
        ]
        out: dict[str, Any] = {}
        for name, path, body, local, repeats in cases:
            # A fresh connection per case: the in-process runs outlast uvicorn's keep-alive.
            conn.close()
            conn.connect()
            # Encoded once, as a page sends the body it built; a request's latency
            # ends with its response's last byte (what the client makes of the
            # JSON is its own work, as the in-process figure leaves it out too).
            text = json.dumps(body)
            server = summary(timed(lambda p=path, b=text: post(p, b), repeats, warmup=2))
            result = json.loads(post(path, text))
            here = summary(timed(local, repeats, warmup=1))
            row: dict[str, Any] = {
                "server": server,
                "in_process": here,
                "overhead_ratio": server["median_ms"] / here["median_ms"],
            }
            if name.startswith("plan_"):
                row["status"] = result["status"]
                row["within_frame"] = server["median_ms"] <= FRAME_MS
            out[name] = row
        conn.close()
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    # Other processes on the machine raise every figure: the load says how much.
    load = {"load_average_1min": load_began, "load_average_1min_end": os.getloadavg()[0]}
    print(json.dumps({"benchmark": "serve", "frame_ms": FRAME_MS, **load, "cases": out}, indent=2))


if __name__ == "__main__":
    main()
