"""``motionlab serve``: the browser playground on a local port."""

from __future__ import annotations

import argparse
import contextlib
import ipaddress
import socket
import sys
from typing import Any

from motionlab.cli.common import CommandError, add_world_arguments, parse_number, world_from_args

__all__ = ["register"]

LOCAL_HOST = "127.0.0.1"


def register(sub: Any) -> None:
    """Add the ``serve`` subcommand."""
    parser = sub.add_parser(
        "serve",
        help="the interactive planning playground in the browser",
        description="Serve the playground on http://HOST:PORT/ (127.0.0.1 by default: only "
        "this machine can reach it). Ctrl-C stops it. Exit 2 on bad input.",
    )
    add_world_arguments(parser)
    parser.add_argument("--port", metavar="P", default="8765", help="TCP port (default 8765)")
    parser.add_argument(
        "--host",
        metavar="HOST",
        default=LOCAL_HOST,
        help="address to bind (default 127.0.0.1; anything else is reachable from other "
        "machines and is warned about)",
    )
    parser.add_argument("--open", action="store_true", help="open the page in a web browser")
    parser.set_defaults(run=run)


def _is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def run(args: argparse.Namespace) -> int:
    """Check the flags and the world, then serve until Ctrl-C."""
    port = int(parse_number(args.port, "--port", minimum=0, strict=False, integer=True))
    if port > 65535:
        raise CommandError(f"--port: must be from 0 to 65535, got {args.port!r}")
    world = world_from_args(args)
    # Imported here, not with the module: every other command (the parser
    # registers them all) would pay asyncio's 45 ms import.
    import asyncio

    try:
        import uvicorn

        from motionlab.serve import create_app
    except ImportError as err:
        raise CommandError(
            f"serve needs Starlette and uvicorn ({err.name} is missing): "
            "pip install starlette uvicorn"
        ) from None
    if not _is_loopback(args.host):
        print(
            f"motionlab: warning: --host {args.host} makes the playground reachable from other "
            "machines; it has no authentication",
            file=sys.stderr,
        )
    family = socket.AF_INET6 if ":" in args.host else socket.AF_INET
    # IPPROTO_TCP explicitly: asyncio sets TCP_NODELAY only on sockets whose proto says TCP,
    # and without it every response waits ~40 ms for the client's delayed ACK.
    sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((args.host, port))
    except OSError as err:
        sock.close()
        raise CommandError(
            f"--host/--port: cannot listen on {args.host}:{port}: {err.strerror}"
        ) from None
    bound = sock.getsockname()[1]
    shown = f"[{args.host}]" if ":" in args.host else args.host
    url = f"http://{shown}:{bound}/"
    app = create_app(world)
    config = uvicorn.Config(app, log_level="warning", lifespan="on")
    server = uvicorn.Server(config)

    async def main() -> None:
        async def announce() -> None:
            while not server.started:
                await asyncio.sleep(0.02)
            print(f"motionlab playground on {url} (Ctrl-C to stop)", flush=True)
            if args.open:
                import webbrowser

                webbrowser.open(url)

        task = asyncio.create_task(announce())
        await server.serve(sockets=[sock])
        task.cancel()

    with contextlib.suppress(KeyboardInterrupt):
        asyncio.run(main())
    sock.close()
    print("motionlab: playground stopped", file=sys.stderr)
    return 0
