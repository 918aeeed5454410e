"""The worker pool: replies are the computation's JSON bytes, the library's errors come back as
one line, a computation past its time limit is killed and its worker replaced."""

from __future__ import annotations

import asyncio
import json
from typing import Any

import pytest
from starlette.responses import JSONResponse

from motionlab.serve.compute import check, plan
from motionlab.serve.worker import ComputeError, TimeLimitError, WorkerPool, render_json
from motionlab.worlds import default_world, world_to_dict

WORLD = world_to_dict(default_world())


@pytest.mark.parametrize(
    "value", [{"a": [1, 2.5, None], "b": "é ∇"}, [], {"nested": {"x": -0.0, "y": 1e300}}]
)
def test_json_is_rendered_as_starlette_renders_it(value: Any) -> None:
    assert render_json(value) == JSONResponse(value).body


def test_non_finite_numbers_are_not_json() -> None:
    with pytest.raises(ValueError):
        render_json({"x": float("nan")})


def test_a_pool_answers_errs_and_survives_its_time_limit() -> None:
    async def scenario() -> None:
        pool = WorkerPool(size=1)
        try:
            await pool.start()
            reply = await pool.run("check", {"world": WORLD}, time_limit=60.0)
            assert json.loads(reply) == check(WORLD)

            with pytest.raises(ComputeError, match=r"^options\.warp: not an option"):
                await pool.run(
                    "plan",
                    {"world": WORLD, "planner": "bug2", "options": {"warp": 1}},
                    time_limit=60.0,
                )

            # Tangent Bug with a tiny integration step runs for about a minute:
            # at 0.2 s it is killed.
            slow = {
                "world": WORLD,
                "planner": "tangent-bug",
                "options": {"sensor_range": 2, "step": 1e-4},
            }
            (before,) = pool._all
            with pytest.raises(
                TimeLimitError, match=r"^budget: time limit: the computation ran past 0\.2 s$"
            ):
                await pool.run("plan", slow, time_limit=0.2)
            assert not before.process.is_alive()
            (after,) = pool._all
            assert after is not before and after.process.is_alive()

            got = json.loads(await pool.run("plan", {"world": WORLD, "planner": "bug2"}, 60.0))
            expected = plan(WORLD, "bug2")
            got.pop("elapsed_s")
            expected.pop("elapsed_s")
            assert got == expected
        finally:
            pool.close()
        assert pool._all == []

    asyncio.run(scenario())
