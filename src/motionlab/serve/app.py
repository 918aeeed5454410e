"""The playground's ASGI application: its page, its script, and the JSON API.

Routes (DESIGN.md section 6): ``GET /`` the page, ``GET /static/NAME`` its
script and style sheet, ``GET /api/planners``, ``GET /api/examples``,
``GET /api/examples/NAME``, ``GET /api/world`` (the world the server was
started with), ``POST /api/check``, ``POST /api/plan``, ``POST /api/field``,
``POST /api/cspace``.

No path from a request reaches the file system: the page's files and the
shipped examples are read once, when the app is made, into mappings that
requests look names up in; any other name is a 404. Bad input is a 400 with
``{"error": "<one line>"}``; so is a request past one of its
:class:`~motionlab.serve.limits.Limits`, the message naming the limit.
"""

from __future__ import annotations

import contextlib
import json
import math
from collections.abc import AsyncIterator, Awaitable, Callable
from dataclasses import dataclass
from importlib import resources
from typing import Any

from starlette.applications import Starlette
from starlette.datastructures import MutableHeaders
from starlette.middleware import Middleware
from starlette.requests import Request
from starlette.responses import JSONResponse, Response
from starlette.routing import Route
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from motionlab.errors import MotionlabError, ParameterError
from motionlab.jsonable import to_jsonable
from motionlab.serve import compute
from motionlab.serve.limits import Limits, over
from motionlab.serve.worker import WorkerPool
from motionlab.worlds import World, world_to_dict

__all__ = ["CONTENT_SECURITY_POLICY", "create_app"]

# Everything from this server only; no inline script or style, no frames, no forms.
CONTENT_SECURITY_POLICY = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
    "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)

_STATIC_TYPES = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
}


def _static_files() -> dict[str, tuple[bytes, str]]:
    """The page's files by name, read once from the package data."""
    folder = resources.files("motionlab.serve").joinpath("static")
    out: dict[str, tuple[bytes, str]] = {}
    for entry in folder.iterdir():
        suffix = "." + entry.name.rpartition(".")[2]
        if entry.is_file() and suffix in _STATIC_TYPES:
            out[entry.name] = (entry.read_bytes(), _STATIC_TYPES[suffix])
    return out


@dataclass(frozen=True, slots=True)
class _Example:
    name: str
    text: str
    world: World


def _examples() -> dict[str, _Example]:
    """The shipped example worlds by file stem, read once from the package data."""
    folder = resources.files("motionlab").joinpath("data")
    out: dict[str, _Example] = {}
    for entry in sorted(folder.iterdir(), key=lambda e: e.name):
        if entry.name.endswith(".yaml"):
            text = entry.read_text(encoding="utf-8")
            name = entry.name.removesuffix(".yaml")
            out[name] = _Example(name, text, compute.parse_world(text))
    return out


def _error(message: str, status: int = 400) -> JSONResponse:
    return JSONResponse({"error": " ".join(message.split())}, status_code=status)


_HEADERS = {
    "Content-Security-Policy": CONTENT_SECURITY_POLICY,
    "X-Content-Type-Options": "nosniff",
    "Referrer-Policy": "no-referrer",
    "Cache-Control": "no-store",
}


class _Headers:
    """A restrictive Content-Security-Policy and friends on every response.

    A plain ASGI middleware (Starlette's ``BaseHTTPMiddleware`` costs a task
    and a stream per request).
    """

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = MutableHeaders(scope=message)
                for key, value in _HEADERS.items():
                    headers[key] = value
            await send(message)

        await self.app(scope, receive, send_with_headers)


def _integer(body: dict[str, Any], key: str, default: int, low: int, high: int) -> int:
    """``body[key]`` as a whole number from ``low``; past ``high`` a budget error."""
    value = body.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ParameterError(f"{key}: expected a whole number, got {value!r}")
    if not float(value).is_integer():
        raise ParameterError(f"{key}: expected a whole number, got {value!r}")
    if value < low:
        raise ParameterError(f"{key}: must be >= {low}, got {value!r}")
    if value > high:
        raise over(key, value, high)
    return int(value)


def _flag(body: dict[str, Any], key: str) -> bool:
    """``body[key]`` as true or false (default true)."""
    value = body.get(key, True)
    if not isinstance(value, bool):
        raise ParameterError(f"{key}: expected true or false, got {value!r}")
    return value


def create_app(
    world: World | None = None, *, limits: Limits | None = None, workers: int = 2
) -> Starlette:
    """The playground app.

    Parameters
    ----------
    world : World, optional
        The world the page opens with (``GET /api/world``); default the
        problem set's disk world.
    limits : Limits, optional
        Per-request budgets.
    workers : int
        Worker processes running computations (see :mod:`motionlab.serve.worker`).
    """
    from motionlab.worlds import default_world

    limits = limits or Limits()
    static = _static_files()
    examples = _examples()
    start_world = to_jsonable(world_to_dict(world or default_world()))
    pool = WorkerPool(workers)

    async def body_of(request: Request) -> dict[str, Any]:
        declared = request.headers.get("content-length")
        if declared is not None and declared.isdigit() and int(declared) > limits.max_body_bytes:
            raise over("body bytes", int(declared), limits.max_body_bytes)
        chunks: list[bytes] = []
        size = 0
        async for chunk in request.stream():
            size += len(chunk)
            if size > limits.max_body_bytes:
                raise over("body bytes", size, limits.max_body_bytes)
            chunks.append(chunk)
        try:
            data = json.loads(b"".join(chunks) or b"null")
        except (ValueError, RecursionError):
            raise ParameterError("body: not valid JSON") from None
        if not isinstance(data, dict):
            raise ParameterError("body: expected a JSON object")
        return data

    async def run(name: str, kwargs: dict[str, Any]) -> Any:
        kwargs = {**kwargs, "limits": limits}
        return await pool.run(name, kwargs, limits.time_limit_s)

    def endpoint(
        handler: Callable[[dict[str, Any]], Awaitable[Any]],
    ) -> Callable[[Request], Awaitable[Response]]:
        async def respond(request: Request) -> Response:
            try:
                data = await handler(await body_of(request))
            except MotionlabError as err:
                return _error(str(err))
            except RuntimeError as err:
                return _error(f"internal error: {err}", 500)
            return Response(data, media_type="application/json")  # rendered by the worker

        return respond

    async def check(body: dict[str, Any]) -> Any:
        return await run("check", {"world": body.get("world")})

    async def plan(body: dict[str, Any]) -> Any:
        planner = body.get("planner")
        if not isinstance(planner, str):
            raise ParameterError(f"planner: expected a planner name, got {planner!r}")
        return await run(
            "plan", {"world": body.get("world"), "planner": planner, "options": body.get("options")}
        )

    async def field(body: dict[str, Any]) -> Any:
        kwargs = {
            "world": body.get("world"),
            "kind": body.get("kind", "potential"),
            "params": body.get("params"),
            "region": body.get("region"),
            "resolution": _integer(body, "resolution", 100, 2, limits.max_field_resolution),
            "arrows": _integer(body, "arrows", 20, 1, limits.max_arrows),
            "critical": _flag(body, "critical"),
        }
        return await run("field", kwargs)

    async def cspace(body: dict[str, Any]) -> Any:
        kwargs = {
            "world": body.get("world"),
            "resolution": _integer(body, "resolution", 128, 4, limits.max_cspace_resolution),
            "path": _flag(body, "path"),
        }
        return await run("cspace", kwargs)

    async def page(request: Request) -> Response:
        content, media = static["index.html"]
        return Response(content, media_type=media)

    async def static_file(request: Request) -> Response:
        found = static.get(request.path_params["name"])
        if found is None or found[1].startswith("text/html"):
            return Response("not found", status_code=404, media_type="text/plain")
        return Response(found[0], media_type=found[1])

    async def planners(request: Request) -> Response:
        return JSONResponse(compute.planner_specs())

    async def example_list(request: Request) -> Response:
        return JSONResponse(
            [
                {
                    "name": e.name,
                    "title": e.world.name or e.name,
                    "arm": e.world.arm is not None,
                    "sphere_world": e.world.is_sphere_world,
                    "obstacles": len(e.world.obstacles),
                }
                for e in examples.values()
            ]
        )

    async def example(request: Request) -> Response:
        found = examples.get(request.path_params["name"])
        if found is None:
            return _error(f"example: no shipped example {request.path_params['name']!r}", 404)
        return JSONResponse(
            {
                "name": found.name,
                "world": to_jsonable(world_to_dict(found.world)),
                "yaml": found.text,
            }
        )

    async def initial(request: Request) -> Response:
        return JSONResponse(start_world)

    async def not_found(request: Request, exc: Exception) -> Response:
        return Response("not found", status_code=404, media_type="text/plain")

    @contextlib.asynccontextmanager
    async def lifespan(app: Starlette) -> AsyncIterator[None]:
        await pool.start()
        try:
            yield
        finally:
            pool.close()

    routes = [
        Route("/", page),
        Route("/static/{name:path}", static_file),
        Route("/api/planners", planners),
        Route("/api/examples", example_list),
        Route("/api/examples/{name:path}", example),
        Route("/api/world", initial),
        Route("/api/check", endpoint(check), methods=["POST"]),
        Route("/api/plan", endpoint(plan), methods=["POST"]),
        Route("/api/field", endpoint(field), methods=["POST"]),
        Route("/api/cspace", endpoint(cspace), methods=["POST"]),
    ]
    app = Starlette(
        routes=routes,
        middleware=[Middleware(_Headers)],
        exception_handlers={404: not_found},
        lifespan=lifespan,
    )
    app.state.pool = pool
    app.state.limits = limits
    return app
