"""Declared specs: what each planner and field accepts, in one place.

A :class:`PlannerSpec` or :class:`FieldSpec` names the function that
implements a capability, a one-line summary, the paper it follows and its
options. Each :class:`OptionSpec` carries a type, a default, the allowed
choices or range and a help line. Every front end reads these: the command
line generates its flags and refuses a flag that does not apply, bench stores
every resolved option, ``motionlab planners --json`` and the browser
playground list them, and :func:`motionlab.plan` resolves a result's
``params`` through them.

This module is the one parameter validator too (:func:`check_number`,
:func:`check_whole`, :func:`check_choice`, :func:`check_box`): NumPy integers and floats are
accepted wherever Python ones are, bools and strings are refused, and every
message is one line naming the parameter, the value and what is allowed.

It imports nothing but the standard library and NumPy, so that listing the
specs never imports a planner.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from importlib import import_module
from typing import Any, Literal

import numpy as np

from motionlab.errors import MotionlabError, ParameterError

__all__ = [
    "FieldSpec",
    "OptionSpec",
    "OptionType",
    "PlannerSpec",
    "check_box",
    "check_choice",
    "check_number",
    "check_whole",
    "describe_range",
]

OptionType = Literal["int", "float", "choice"]

ErrorClass = type[MotionlabError]

_REAL = (int, float, np.integer, np.floating)
_WHOLE = (int, np.integer)


def describe_range(
    minimum: float | None, maximum: float | None, *, min_exclusive: bool = False
) -> str:
    """The range as a message says it: ``'from 1 to 1e+06'``, ``'> 0'``, ``'>= 0'``.

    Integer bounds are written in full (``'from 1 to 1000000'``), float bounds
    with ``%g``.
    """

    def shown(bound: float) -> str:
        return str(bound) if isinstance(bound, int) else f"{bound:g}"

    high = None if maximum is None or math.isinf(maximum) else shown(maximum)
    if minimum is None:
        rule = "" if high is None else f"<= {high}"
    elif high is not None:
        low = shown(minimum)
        rule = f"> {low} and <= {high}" if min_exclusive else f"from {low} to {high}"
    else:
        rule = f"> {shown(minimum)}" if min_exclusive else f">= {shown(minimum)}"
    return rule


def check_number(
    value: object,
    name: str,
    *,
    minimum: float | None = None,
    maximum: float | None = None,
    min_exclusive: bool = False,
    error: ErrorClass = ParameterError,
    shown: object = None,
) -> float:
    """``value`` as a float in the range, else ``error`` naming ``name``.

    Python and NumPy numbers are accepted; bools, strings and NaN are not.
    Infinity is accepted only when ``maximum`` is ``inf``; with no
    ``maximum`` the number must be finite. ``shown`` is what the message
    quotes instead of ``value`` (the text a user typed).

    Examples
    --------
    >>> check_number(np.float32(0.5), "zeta", minimum=0, min_exclusive=True)
    0.5
    """
    got = value if shown is None else shown
    rule = describe_range(minimum, maximum, min_exclusive=min_exclusive)
    if maximum is not None and math.isinf(maximum):
        what = "a finite number or 'inf'" + (f", {rule}" if rule else "")
    elif maximum is None:
        what = f"a finite number {rule}"
    else:
        what = f"a number {rule}"
    if isinstance(value, bool) or not isinstance(value, _REAL):
        raise error(f"{name}: expected {what.strip()}, got {got!r}")
    number = float(value)
    high = math.inf if maximum is None else maximum
    finite_ok = math.isfinite(number) or (number == math.inf and maximum == math.inf)
    low_ok = minimum is None or (number > minimum if min_exclusive else number >= minimum)
    if not (finite_ok and low_ok and number <= high):
        raise error(f"{name}: must be {what.strip()}, got {got!r}")
    return number


def check_whole(
    value: object,
    name: str,
    *,
    minimum: int | None = None,
    maximum: int | None = None,
    error: ErrorClass = ParameterError,
    shown: object = None,
) -> int:
    """``value`` as an int in ``[minimum, maximum]``, else ``error`` naming ``name``.

    Python and NumPy integers are accepted; bools, floats and strings are
    not. ``shown`` is what the message quotes instead of ``value``.

    Examples
    --------
    >>> check_whole(np.int64(10), "max_steps", minimum=1)
    10
    """
    got = value if shown is None else shown
    what = f"a whole number {describe_range(minimum, maximum)}".rstrip()
    if isinstance(value, float) and not math.isfinite(value):
        raise error(f"{name}: expected a finite {what[2:]}, got {got!r}")
    if isinstance(value, bool) or not isinstance(value, _WHOLE):
        raise error(f"{name}: expected {what}, got {got!r}")
    number = int(value)
    if (minimum is not None and number < minimum) or (maximum is not None and number > maximum):
        raise error(f"{name}: must be {what}, got {got!r}")
    return number


def check_choice(
    value: object,
    name: str,
    allowed: Sequence[str],
    *,
    error: ErrorClass = ParameterError,
) -> str:
    """``value`` if it is one of ``allowed``, else ``error`` listing them."""
    if not isinstance(value, str) or value not in allowed:
        choices = ", ".join(repr(a) for a in allowed)
        raise error(f"{name}: expected one of {choices}, got {value!r}")
    return value


def check_box(
    value: object,
    name: str = "region",
    *,
    error: ErrorClass = ParameterError,
    shown: object = None,
) -> tuple[float, float, float, float]:
    """``value`` as a box ``(xmin, ymin, xmax, ymax)``, else ``error`` naming ``name``.

    motionlab has one box order, shapely's ``bounds``: the lower-left corner,
    then the upper-right one, as :meth:`motionlab.World.bounds` returns it.
    The box must be finite and not empty (``xmin < xmax``, ``ymin < ymax``).

    Parameters
    ----------
    value : sequence of 4 numbers
        The box; Python and NumPy numbers are accepted, bools and strings are not.
    name : str
        What the message calls the box.
    error : type of MotionlabError
        The error to raise (the command line passes its own).
    shown : object, optional
        What the message quotes instead of ``value`` (the text a user typed).

    Returns
    -------
    (xmin, ymin, xmax, ymax) : tuple of float

    Raises
    ------
    ParameterError
        For anything else (or ``error``).

    Examples
    --------
    >>> check_box([0, -1, np.float64(2), 1])
    (0.0, -1.0, 2.0, 1.0)
    """
    got = value if shown is None else shown
    if isinstance(value, (str, bytes)) or not isinstance(value, (Sequence, np.ndarray)):
        raise error(f"{name}: expected 4 numbers (xmin, ymin, xmax, ymax), got {got!r}")
    if len(value) != 4:
        raise error(f"{name}: expected 4 numbers (xmin, ymin, xmax, ymax), got {got!r}")
    x0, y0, x1, y1 = (check_number(v, name, error=error, shown=got) for v in value)
    if not (x0 < x1 and y0 < y1):
        raise error(
            f"{name}: need xmin < xmax and ymin < ymax in (xmin, ymin, xmax, ymax), got {got!r}"
        )
    return (x0, y0, x1, y1)


@dataclass(frozen=True, slots=True)
class OptionSpec:
    """One keyword option of a planner or field.

    Parameters
    ----------
    name : str
        The keyword (``sensor_range``).
    type : {'int', 'float', 'choice'}
    default : object
        The value used when the option is not given; ``None`` means the
        function resolves it (from the world, or from its size), and the
        resolved value is what a result's ``params`` shows.
    help : str
        One line.
    choices : tuple of str
        For ``'choice'``: the allowed values. For numbers: words accepted
        besides numbers (``'auto'`` for kappa).
    minimum, maximum : float, optional
        Inclusive range of a number (``maximum = inf`` admits infinity).
    min_exclusive : bool
        The minimum itself is not allowed.
    per_obstacle : bool
        A sequence with one number per obstacle is accepted too.
    world_key : str, optional
        The world-file field that gives the default when the world has it
        (``'potential.zeta'``).
    flag : str, optional
        The command-line flag; default ``--`` and the name with dashes.
    """

    name: str
    type: OptionType
    default: Any
    help: str
    choices: tuple[str, ...] = ()
    minimum: float | None = None
    maximum: float | None = None
    min_exclusive: bool = False
    per_obstacle: bool = False
    world_key: str | None = None
    flag: str | None = None

    @property
    def cli_flag(self) -> str:
        """The command-line flag, e.g. ``--sensor-range``."""
        return self.flag or "--" + self.name.replace("_", "-")

    def check(
        self,
        value: object,
        label: str | None = None,
        *,
        error: ErrorClass = ParameterError,
        required: bool = False,
        shown: object = None,
    ) -> Any:
        """``value`` checked and normalised (Python int/float/str or a tuple per obstacle).

        ``label`` replaces the name in the message (a flag, or a world-file
        field such as ``navigation.kappa``). ``None`` stands for the default
        of an option whose default is ``None``, unless ``required``.
        """
        name = label or self.name
        if value is None and self.default is None and not required:
            return None
        if self.type == "choice":
            return check_choice(value, name, self.choices, error=error)
        if isinstance(value, str) and value in self.choices:
            return value
        if self.per_obstacle and isinstance(value, (list, tuple, np.ndarray)):
            return tuple(self._number(v, f"{name}[{i}]", error, None) for i, v in enumerate(value))
        if self.choices and isinstance(value, (str, bool)):
            words = " or ".join(repr(c) for c in self.choices)
            rule = describe_range(self.minimum, self.maximum, min_exclusive=self.min_exclusive)
            got = value if shown is None else shown
            raise error(f"{name}: expected a number {rule} or {words}, got {got!r}")
        return self._number(value, name, error, shown)

    def _number(self, value: object, name: str, error: ErrorClass, shown: object) -> Any:
        if self.type == "int":
            return check_whole(
                value,
                name,
                minimum=None if self.minimum is None else int(self.minimum),
                maximum=None if self.maximum is None else int(self.maximum),
                error=error,
                shown=shown,
            )
        return check_number(
            value,
            name,
            minimum=self.minimum,
            maximum=self.maximum,
            min_exclusive=self.min_exclusive,
            error=error,
            shown=shown,
        )

    def parse(self, text: str, label: str | None = None) -> Any:
        """Command-line text as a checked value (``'inf'``, words, numbers)."""
        name = label or self.cli_flag
        word = text.strip()
        if self.type == "choice" or word.lower() in self.choices:
            return self.check(word.lower() if self.type != "choice" else word, name)
        try:
            number = float(word)
        except ValueError:
            return self.check(word, name, required=True)
        if self.type == "int" and math.isfinite(number) and number.is_integer():
            return self.check(int(number), name, required=True, shown=text)
        return self.check(number, name, required=True, shown=text)

    def to_dict(self) -> dict[str, Any]:
        """``{name, flag, type, default, choices | min | max, help}`` (JSON-ready).

        ``default`` is None where the planner resolves it (from the world or
        its size); non-finite numbers are the strings ``"inf"``/``"-inf"``.
        """
        from motionlab.jsonable import to_jsonable

        out: dict[str, Any] = {
            "name": self.name,
            "flag": self.cli_flag,
            "type": self.type,
            "default": self.default,
        }
        if self.choices:
            out["choices"] = list(self.choices)
        if self.minimum is not None:
            out["min"] = self.minimum
            if self.min_exclusive:
                out["min_exclusive"] = True
        if self.maximum is not None:
            out["max"] = self.maximum
        if self.per_obstacle:
            out["per_obstacle"] = True
        if self.world_key is not None:
            out["world_key"] = self.world_key
        out["help"] = self.help
        result: dict[str, Any] = to_jsonable(out)
        return result


def _options_by_name(options: tuple[OptionSpec, ...]) -> dict[str, OptionSpec]:
    return {o.name: o for o in options}


def _resolve(
    what: str, options: tuple[OptionSpec, ...], given: Mapping[str, Any]
) -> dict[str, Any]:
    known = _options_by_name(options)
    unknown = [k for k in given if k not in known]
    if unknown:
        allowed = ", ".join(known) or "none"
        raise ParameterError(f"{unknown[0]}: not an option of {what} (allowed: {allowed})")
    return {o.name: o.check(given[o.name]) if o.name in given else o.default for o in options}


@dataclass(frozen=True, slots=True)
class PlannerSpec:
    """A planner, declared once.

    Parameters
    ----------
    name : str
        Registry name (``'tangent-bug'``).
    module, function : str
        Where the function lives; imported only when the planner runs.
    summary : str
        One line.
    options : tuple of OptionSpec
        Every keyword option, ``max_steps`` included.
    budget_unit : str
        What one step of ``max_steps`` (and of ``result.steps``) is.
    reference : str
        The paper it implements, with its DOI.
    plot, animation : str
        The ``--plot`` and ``--animate`` pictures that apply (names the
        command line maps to drawing functions).
    extra_pictures : tuple of str
        Further pictures only this planner draws (``'vector-field'``).
    space : {'workspace', 'cspace'}
        Where it plans: the point robot's plane from ``world.start`` to
        ``world.goal``, or the arm's torus from ``arm.start`` to ``arm.goal``.
    """

    name: str
    module: str
    function: str
    summary: str
    options: tuple[OptionSpec, ...]
    budget_unit: str
    reference: str
    plot: str = "path"
    animation: str = "path"
    extra_pictures: tuple[str, ...] = ()
    space: Literal["workspace", "cspace"] = "workspace"

    def load(self) -> Callable[..., Any]:
        """The planner function (imports its module)."""
        function: Callable[..., Any] = getattr(import_module(self.module), self.function)
        return function

    def option(self, name: str) -> OptionSpec | None:
        """The option called ``name``, or None."""
        return _options_by_name(self.options).get(name)

    def resolve(self, given: Mapping[str, Any]) -> dict[str, Any]:
        """Every option: the given ones checked, the others at their defaults.

        Raises
        ------
        ParameterError
            For an unknown keyword (listing the allowed ones) or a bad value.
        """
        return _resolve(f"planner {self.name!r}", self.options, given)

    def to_dict(self) -> dict[str, Any]:
        """``{name, summary, budget_unit, reference, space, pictures, options}`` (JSON-ready)."""
        return {
            "name": self.name,
            "summary": self.summary,
            "budget_unit": self.budget_unit,
            "reference": self.reference,
            "space": self.space,
            "pictures": [self.plot, self.animation, *self.extra_pictures],
            "options": [o.to_dict() for o in self.options],
        }


@dataclass(frozen=True, slots=True)
class FieldSpec:
    """A scalar field over the plane, declared once.

    Parameters
    ----------
    name : str
        Its kind (``'potential'``).
    module, function : str
        Where its builder ``f(world, **params) -> Field`` lives.
    summary : str
    options : tuple of OptionSpec
    reference : str
    """

    name: str
    module: str
    function: str
    summary: str
    options: tuple[OptionSpec, ...]
    reference: str

    def load(self) -> Callable[..., Any]:
        """The field's builder (imports its module)."""
        function: Callable[..., Any] = getattr(import_module(self.module), self.function)
        return function

    def option(self, name: str) -> OptionSpec | None:
        """The option called ``name``, or None."""
        return _options_by_name(self.options).get(name)

    def resolve(self, given: Mapping[str, Any]) -> dict[str, Any]:
        """Every option: the given ones checked, the others at their defaults."""
        return _resolve(f"field {self.name!r}", self.options, given)

    def to_dict(self) -> dict[str, Any]:
        """``{name, summary, reference, options}`` (JSON-ready)."""
        return {
            "name": self.name,
            "summary": self.summary,
            "reference": self.reference,
            "options": [o.to_dict() for o in self.options],
        }
