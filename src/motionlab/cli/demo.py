"""``motionlab demo [--out DIR] [--only KEYS] [--workers W]``: regenerate the whole problem set."""

from __future__ import annotations

import argparse
import os
import sys
from typing import Any

from motionlab.cli.common import CommandError, check_output_folder, flag_errors, parse_number

__all__ = ["register"]

# Parts run side by side in at most this many processes by default: the
# demo's thirteen parts are uneven, so more rarely finish sooner.
DEFAULT_WORKERS = 2
# A bound that keeps a typo from forking thousands of processes.
MAX_WORKERS = 64


def register(sub: Any) -> None:
    """Add the ``demo`` subcommand."""
    parser = sub.add_parser(
        "demo",
        help="recompute and redraw every answer of the problem set",
        description="Recompute every number and redraw every figure of the problem set into "
        "DIR/index.html, DIR/results.json and the figures. Exit 1 if any number disagrees "
        "with the problem set's own answer or fails one of motionlab's own checks.",
    )
    parser.add_argument(
        "--out", metavar="DIR", default="motionlab-demo", help="output folder (motionlab-demo)"
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="write into a non-empty DIR that is not an earlier demo report",
    )
    parser.add_argument(
        "--only", metavar="KEYS", help="comma-separated parts to compute, e.g. 3b,4.2"
    )
    parser.add_argument(
        "--workers",
        metavar="W",
        default=None,
        help=f"processes computing parts side by side (default: the CPU count, at most "
        f"{DEFAULT_WORKERS}; 1 computes them one after the other)",
    )
    parser.set_defaults(run=run)


def _progress(done: int, total: int, key: str) -> None:
    width = 24
    filled = width * done // max(total, 1)
    bar = "#" * filled + "-" * (width - filled)
    label = "finished" if key == "done" else f"computing {key}"
    end = "\n" if key == "done" else ""
    sys.stderr.write(f"\r[{bar}] {done}/{total} {label:<20}{end}")
    sys.stderr.flush()


def _tally(checks: list[Any]) -> str:
    return f"{sum(c.ok for c in checks)}/{len(checks)}" if checks else "-"


def _workers(text: str | None) -> int:
    if text is None:
        return max(1, min(DEFAULT_WORKERS, os.cpu_count() or 1))
    value = int(parse_number(text, "--workers", minimum=1, strict=False, integer=True))
    if value > MAX_WORKERS:
        raise CommandError(f"--workers: must be at most {MAX_WORKERS}, got {text!r}")
    return value


def run(args: argparse.Namespace) -> int:
    """Run the chosen sections, print the summary table, map agreement to the exit code."""
    from motionlab.demo.report import is_demo_output, run_demo, select_sections
    from motionlab.demo.sections import SECTIONS, prepare_drawing

    workers = _workers(args.workers)
    out = check_output_folder(args.out, "--out")
    if not args.force and out.is_dir() and any(out.iterdir()) and not is_demo_output(out):
        # An earlier report is replaced without asking; any other folder's
        # files could be overwritten (index.html, results.json), so it needs --force.
        raise CommandError(
            f"--out: {args.out!r} is not empty and holds no earlier demo report; "
            "choose an empty or new folder, or add --force to write into it"
        )
    with flag_errors("only"):
        select_sections(SECTIONS, args.only)
    result = run_demo(
        out, SECTIONS, only=args.only, progress=_progress, workers=workers, prepare=prepare_drawing
    )
    # "sheet": checks against answers the problem set states; "own": motionlab's
    # own expectations (closed forms, exact re-checks) the sheet does not state.
    print(f"{'part':<6}{'sheet':<7}{'own':<7}{'time':>7}  title")
    for section in result.sections:
        sheet = _tally([c for c in section.checks if c.sheet is not None])
        own = _tally([c for c in section.checks if c.sheet is None])
        print(f"{section.key:<6}{sheet:<7}{own:<7}{section.elapsed_s:>6.2f}s  {section.title}")
    verdict = (
        "every number agrees with the problem set and every own check holds"
        if result.ok
        else "SOME CHECKS FAIL"
    )
    print(f"report: {out / 'index.html'}  ({verdict})")
    return 0 if result.ok else 1
