"""Shared pieces of the command line: one-line errors, world arguments, outputs."""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, NoReturn

from motionlab.errors import MotionlabError
from motionlab.jsonable import to_jsonable
from motionlab.worlds import World, default_world, load_world, parse_circles

__all__ = [
    "CommandError",
    "OneLineParser",
    "add_world_arguments",
    "check_output",
    "check_output_folder",
    "emit_json",
    "flag_errors",
    "parse_number",
    "parse_point",
    "world_from_args",
]


# A value, not a flag: "-5,0", "-.5", "-(1,2)", "-[..]", "-inf", "-nan".
_NEGATIVE = re.compile(r"^-(?:[\d.(\[]|inf|nan)", re.IGNORECASE)


class CommandError(MotionlabError):
    """A bad flag or flag value."""


@contextmanager
def flag_errors(*names: str) -> Iterator[None]:
    """Reword a library error about one of the parameters ``names`` to name its flag.

    Library messages name the parameter (``worlds: must be ...``), never a
    flag; the command line names the flag that set it (``--worlds: must be
    ...``, ``--circles[1]: ...``): ``name`` becomes ``--name`` with ``_`` as
    ``-``. Any other error passes through unchanged.

    Parameters
    ----------
    *names : str
        The library parameters this command sets from flags of the same name.

    Yields
    ------
    None
    """
    try:
        yield
    except MotionlabError as err:
        message = str(err)
        for name in names:
            if re.match(rf"{re.escape(name)}(?![\w-])", message):
                flag = "--" + name.replace("_", "-")
                raise type(err)(flag + message[len(name) :]) from None
        raise


class OneLineParser(argparse.ArgumentParser):
    """An :class:`argparse.ArgumentParser` whose errors are one line and exit code 2."""

    def error(self, message: str) -> NoReturn:
        raise CommandError(f"{self.prog}: {message} (see '{self.prog} --help')")

    def parse_known_args(  # type: ignore[override]
        self, args: Sequence[str] | None = None, namespace: argparse.Namespace | None = None
    ) -> tuple[argparse.Namespace, list[str]]:
        """Parse, reading ``--start -5,0`` as ``--start=-5,0``.

        argparse takes a value starting with ``-`` that is not a plain number
        (``-5,0``, ``-inf``) for an option; points, lists and ``-inf`` often
        start that way.
        """
        tokens = list(sys.argv[1:] if args is None else args)
        joined: list[str] = []
        k = 0
        while k < len(tokens):
            token = tokens[k]
            action = self._option_string_actions.get(token)
            takes_value = action is not None and action.nargs is None and action.option_strings
            if takes_value and k + 1 < len(tokens) and _NEGATIVE.match(tokens[k + 1]):
                joined.append(f"{token}={tokens[k + 1]}")
                k += 2
                continue
            joined.append(token)
            k += 1
        return super().parse_known_args(joined, namespace)


def parse_point(text: str, flag: str) -> tuple[float, float]:
    """Parse ``"X,Y"`` for ``flag``; raise :class:`CommandError` naming it."""
    parts = text.replace("(", "").replace(")", "").split(",")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise CommandError(f"{flag}: expected two numbers X,Y, got {text!r}") from None
    if len(values) != 2:
        raise CommandError(f"{flag}: expected two numbers X,Y, got {text!r}")
    if not all(math.isfinite(v) for v in values):
        raise CommandError(f"{flag}: coordinates must be finite, got {text!r}")
    return (values[0], values[1])


def format_point(point: Sequence[float], digits: int) -> str:
    """``"(x, y)"`` with ``digits`` decimals; a coordinate that rounds to zero prints as 0.

    ``f"{-5e-15:.4f}"`` is ``"-0.0000"``: a minus sign on a zero the reader
    cannot tell from a negative number (Python >= 3.11's ``z`` format option
    does this, the project supports 3.10).
    """
    x, y = (round(float(v), digits) + 0.0 for v in point)
    return f"({x:.{digits}f}, {y:.{digits}f})"


def parse_number(
    text: str | float,
    flag: str,
    *,
    minimum: float | None = None,
    strict: bool = True,
    allow_inf: bool = False,
    integer: bool = False,
) -> float:
    """Parse a number for ``flag`` and check its range; the message says what is allowed."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise CommandError(f"{flag}: expected a number, got {text!r}") from None
    if math.isnan(value) or (math.isinf(value) and not allow_inf):
        allowed = "a finite number or 'inf'" if allow_inf else "a finite number"
        raise CommandError(f"{flag}: expected {allowed}, got {text!r}")
    if integer and (not value.is_integer()):
        raise CommandError(f"{flag}: expected a whole number, got {text!r}")
    if minimum is not None and (value <= minimum if strict else value < minimum):
        rule = ">" if strict else ">="
        raise CommandError(f"{flag}: must be {rule} {minimum:g}, got {text!r}")
    return value


def add_world_arguments(parser: argparse.ArgumentParser, *, points: bool = True) -> None:
    """``WORLD``, ``--circles`` and (optionally) ``--start``/``--goal``."""
    parser.add_argument(
        "world",
        nargs="?",
        metavar="WORLD",
        help="world file (.yaml or .json); default: the problem set's disk world",
    )
    parser.add_argument(
        "--circles",
        metavar="LIST",
        help='obstacles as the problem set writes them: "[((x, y), r), ...]" '
        "(replaces the world's obstacles)",
    )
    if points:
        parser.add_argument("--start", metavar="X,Y", help="override the start point")
        parser.add_argument("--goal", metavar="X,Y", help="override the goal point")


def world_from_args(args: argparse.Namespace, *, need_start_goal: bool = False) -> World:
    """The world named by ``WORLD``/``--circles``/``--start``/``--goal``, validated.

    With ``need_start_goal`` a world without a start or goal is an error
    naming the world file.
    """
    from dataclasses import replace

    world = load_world(args.world) if args.world is not None else default_world()
    changes: dict[str, Any] = {}
    if getattr(args, "circles", None) is not None:
        with flag_errors("circles"):
            changes["obstacles"] = parse_circles(args.circles)
    for name in ("start", "goal"):
        text = getattr(args, name, None)
        if text is not None:
            changes[name] = parse_point(text, f"--{name}")
    source = args.world or "default world"
    try:
        if changes:
            world = replace(world, **changes)
        if need_start_goal:
            world.require_start_goal()
    except MotionlabError as err:
        raise type(err)(f"{source}: {err}") from None
    return world


def check_output(path: str | None, flag: str, suffixes: tuple[str, ...]) -> Path | None:
    """Check an output file before any work is done: its suffix and that it can be written.

    Every command calls this for every file it will write, before it loads
    or computes anything, so that a bad path costs nothing and prints nothing
    but the one-line error.

    Parameters
    ----------
    path : str or None
        The file name given to ``flag``; ``None`` when the flag is absent.
    flag : str
        The flag's name, for the message (``"--plot"``).
    suffixes : tuple of str
        The allowed suffixes, lower case with the dot (``(".png", ".svg")``).

    Returns
    -------
    pathlib.Path or None
        ``path`` as a :class:`~pathlib.Path`, or ``None`` when ``path`` is.

    Raises
    ------
    CommandError
        Naming the flag, the path and why it cannot be written: a wrong
        suffix, a missing folder, a parent that is a file, a folder or file
        without write permission, or a name that is a folder.
    """
    if path is None:
        return None
    out = Path(path)
    if out.suffix.lower() not in suffixes:
        raise CommandError(f"{flag}: {path!r} must end in {' or '.join(suffixes)}")
    if out.is_dir():
        raise CommandError(f"{flag}: {path!r} is a folder, expected a file name")
    _check_folder(out.parent, flag, path, create=False)
    if out.exists() and not os.access(out, os.W_OK):
        raise CommandError(f"{flag}: cannot write {path!r}: the file is not writable")
    return out


def check_output_folder(path: str, flag: str) -> Path:
    """Check an output folder before any work is done; it is created later if missing.

    Parameters
    ----------
    path : str
        The folder given to ``flag``.
    flag : str
        The flag's name, for the message (``"--out"``).

    Returns
    -------
    pathlib.Path
        ``path`` as a :class:`~pathlib.Path`.

    Raises
    ------
    CommandError
        When ``path`` is empty, is a file, or lies under a file or a folder
        that cannot be written.
    """
    if not path.strip():
        raise CommandError(f"{flag}: expected a folder name, got {path!r}")
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise CommandError(f"{flag}: {path!r} exists and is not a folder")
    _check_folder(out, flag, path, create=True)
    return out


def _check_folder(folder: Path, flag: str, path: str, *, create: bool) -> None:
    """Raise unless files can be written in ``folder`` (with ``create``: once it is made)."""
    # os.path rather than Path: it answers False, not an exception, under a
    # folder that cannot be searched.
    existing = next((p for p in (folder, *folder.parents) if os.path.exists(p)), Path("."))
    if os.path.isfile(existing):
        raise CommandError(
            f"{flag}: cannot write {path!r}: {str(existing)!r} is a file, not a folder"
        )
    if existing != folder and not create:
        raise CommandError(f"{flag}: cannot write {path!r}: folder {str(folder)!r} does not exist")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise CommandError(
            f"{flag}: cannot write {path!r}: folder {str(existing)!r} is not writable"
        )


def emit_json(data: Any) -> None:
    """Print one JSON object on stdout (non-finite numbers as ``"inf"``/``"nan"``)."""
    json.dump(to_jsonable(data), sys.stdout, allow_nan=False)
    sys.stdout.write("\n")
