"""The ``motionlab`` command: a thin layer that parses, calls the library once, and reports.

Exit codes (DESIGN.md section 6): 0 success, 1 the planner did not reach the
goal, 2 bad input (one line on stderr, never a traceback).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from motionlab.cli.common import CommandError, OneLineParser
from motionlab.errors import MotionlabError

__all__ = ["main"]


def build_parser() -> OneLineParser:
    """The full argument parser with every subcommand registered."""
    from motionlab.cli import bench, check, cspace, demo, field, plan, planners, serve

    parser = OneLineParser(
        prog="motionlab",
        description="Exact planar motion planning: RR-arm C-space, Bug algorithms, "
        "potential and navigation functions, with pictures.",
        epilog="Run 'motionlab COMMAND --help' for a command's options. With no WORLD, "
        "commands use the problem set's disk world. Exit codes: 0 success, 1 the planner "
        "did not reach the goal, 2 bad input (one line on stderr).",
    )
    from motionlab import __version__

    parser.add_argument("--version", action="version", version=f"motionlab {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for module in (demo, plan, planners, field, cspace, bench, check, serve):
        module.register(sub)
    parser.set_defaults(commands=tuple(sub.choices))
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if getattr(args, "run", None) is None:
            # No command: show what there is (stdout), and fail as a usage error
            # does, so that a script with an empty command does not pass.
            parser.print_help()
            raise CommandError(f"no command given (choose from {', '.join(args.commands)})")
        code: int = args.run(args)
        return code
    except (CommandError, MotionlabError) as err:
        # The top-level parser's own errors already name it ("motionlab: ...").
        print(f"motionlab: error: {str(err).removeprefix('motionlab: ')}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("motionlab: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
