"""What every planner returns: :class:`PlanResult`, with :class:`Status` and :class:`Event`."""

from __future__ import annotations

import enum
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab._arrays import freeze, frozen_array
from motionlab.errors import ParameterError
from motionlab.geometry.pieces import (
    ARC_SAMPLE_ANGLE,
    Arc,
    Piece,
    Segment,
    pieces_length,
    polyline_pieces,
    sample_pieces,
)
from motionlab.jsonable import to_jsonable

__all__ = ["Event", "EventKind", "PlanResult", "Status"]


class Status(str, enum.Enum):
    """How a planner ended. Only ``REACHED`` is a success (``bool(result)`` is True).

    Attributes
    ----------
    REACHED
        The path ends at the goal.
    UNREACHABLE
        A proof that no path exists (e.g. Bug1 circled the obstacle back to
        its hit point).
    LOCAL_MINIMUM
        The descent stopped at a critical point of a field other than the goal.
    MAX_STEPS
        The budget (``max_steps``, in the planner's budget unit) was spent.
    COLLISION
        The planner's motion would leave free space -- the failure of a naive
        fixed-step baseline, which proves nothing about reachability.
    """

    REACHED = "reached"
    UNREACHABLE = "unreachable"
    LOCAL_MINIMUM = "local_minimum"
    MAX_STEPS = "max_steps"
    COLLISION = "collision"

    def __str__(self) -> str:
        return self.value


EventKind = Literal["hit", "leave", "m_line", "switch", "closest"]


@dataclass(frozen=True, slots=True)
class Event:
    """Something that happened along a path.

    Parameters
    ----------
    kind : {'hit', 'leave', 'm_line', 'switch', 'closest'}
    point : (x, y)
    obstacle : int or None
        Index of the obstacle concerned (``-1`` is the world boundary).
    s : float
        Distance travelled along the path when it happened.
    note : str
        Free text, e.g. the Tangent Bug mode entered at a ``switch``.
    """

    kind: EventKind
    point: tuple[float, float]
    obstacle: int | None = None
    s: float = 0.0
    note: str = ""

    def __post_init__(self) -> None:
        # A point given as an array is kept as plain floats (frozen, JSON-ready).
        object.__setattr__(self, "point", (float(self.point[0]), float(self.point[1])))
        # Plain Python numbers (a NumPy index or distance would not be JSON-ready).
        if self.obstacle is not None:
            object.__setattr__(self, "obstacle", int(self.obstacle))
        object.__setattr__(self, "s", float(self.s))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping."""
        out: dict[str, Any] = {
            "kind": self.kind,
            "point": list(self.point),
            "obstacle": self.obstacle,
            "s": self.s,
        }
        if self.note:
            out["note"] = self.note
        return out


@dataclass(frozen=True, slots=True, eq=False)
class PlanResult:
    """The outcome of one planner run (DESIGN.md section 4).

    Parameters
    ----------
    planner : str
    status : Status
    path : sequence of Segment and Arc, or (N, 2) array_like
        The exact path as pieces (:mod:`motionlab.geometry.pieces`); a point
        array is taken as a polyline (its consecutive points joined by
        segments). Stored as :attr:`pieces`.
    length : float, optional
        Exact length; by default the sum of the pieces' lengths.
    events : tuple of Event
    params : mapping
        The parameters the planner ran with (read-only, lists as tuples).
    elapsed_s : float
        Wall time of the run in seconds, measured by the one timer of
        :func:`motionlab.plan` (the registry's ``run_planner``) round the
        planner call, the same way for every planner; 0 when a planner
        function is called directly (planners do not time themselves).
    steps : int
        Iterations, integration steps or graph expansions used.
    info : mapping
        Planner-specific extra data (JSON-ready; read-only all the way down).
    budget_unit : str
        What one of ``steps`` (and of the ``max_steps`` budget) is, from the
        planner's spec; empty when the planner was called directly.

    Attributes
    ----------
    pieces : tuple of Segment and Arc
        The exact path, piece after piece (each starts where the previous
        one ends); empty only when a planner has no path at all.
    path : (N, 2) ndarray
        The pieces sampled for drawing (:meth:`sample` with its defaults:
        segment ends, arcs every degree with chords kept on the free side);
        read-only, and cannot be made writeable again. Kept for compatibility;
        the pieces are the path. Sampled on first use (a planner run that
        only needs the length, such as a benchmark's, never samples).
    """

    planner: str
    status: Status
    pieces: tuple[Piece, ...]
    length: float
    events: tuple[Event, ...] = ()
    params: Mapping[str, Any] = field(default_factory=dict)
    elapsed_s: float = 0.0
    steps: int = 0
    info: Mapping[str, Any] = field(default_factory=dict)
    budget_unit: str = ""
    _path: NDArray[np.float64] | None = field(default=None, init=False, repr=False)

    def __init__(
        self,
        planner: str,
        status: Status | str,
        path: Sequence[Piece] | ArrayLike,
        length: float | None = None,
        events: Sequence[Event] = (),
        params: Mapping[str, Any] | None = None,
        elapsed_s: float = 0.0,
        steps: int = 0,
        info: Mapping[str, Any] | None = None,
        budget_unit: str = "",
    ) -> None:
        pieces: tuple[Piece, ...]
        items = list(path) if isinstance(path, (list, tuple)) else []
        if any(isinstance(p, (Segment, Arc)) for p in items):
            if not all(isinstance(p, (Segment, Arc)) for p in items):
                raise ParameterError("path: expected only Segment and Arc pieces, or a point array")
            pieces = tuple(items)
        else:
            pieces = polyline_pieces(cast(ArrayLike, path))
        object.__setattr__(self, "planner", planner)
        object.__setattr__(self, "status", Status(status))
        object.__setattr__(self, "pieces", pieces)
        object.__setattr__(self, "_path", None)
        exact = pieces_length(pieces) if length is None else float(length)
        object.__setattr__(self, "length", exact)
        object.__setattr__(self, "events", tuple(events))
        object.__setattr__(self, "params", freeze(dict(params or {})))
        object.__setattr__(self, "elapsed_s", float(elapsed_s))
        object.__setattr__(self, "steps", int(steps))
        object.__setattr__(self, "info", freeze(dict(info or {})))
        object.__setattr__(self, "budget_unit", str(budget_unit))

    def __bool__(self) -> bool:
        return self.status is Status.REACHED

    @property
    def path(self) -> NDArray[np.float64]:
        """The pieces sampled for drawing, ``(N, 2)``, read-only (see the class notes)."""
        if self._path is None:
            object.__setattr__(self, "_path", frozen_array(sample_pieces(self.pieces)))
        assert self._path is not None
        return self._path

    def stamped(self, params: Mapping[str, Any], elapsed_s: float, budget_unit: str) -> PlanResult:
        """This result with ``params``, ``elapsed_s`` and ``budget_unit`` replaced.

        The registry's one timer and its resolved options go on the planner's
        result this way: the pieces, events and info are already checked and
        frozen, so they are shared, not validated, sampled or frozen again.
        """
        out = object.__new__(PlanResult)
        for name in ("planner", "status", "pieces", "length", "events", "steps", "info", "_path"):
            object.__setattr__(out, name, getattr(self, name))
        object.__setattr__(out, "params", freeze(dict(params)))
        object.__setattr__(out, "elapsed_s", float(elapsed_s))
        object.__setattr__(out, "budget_unit", str(budget_unit))
        return out

    def sample(
        self, spacing: float | None = None, *, max_angle: float = ARC_SAMPLE_ANGLE
    ) -> NDArray[np.float64]:
        """The path as a polyline ``(K, 2)`` with points at most ``spacing`` apart.

        Arcs are sampled at most ``max_angle`` radians apart with their chords
        on the free side of the circle (the module notes of
        :mod:`motionlab.geometry.pieces` bound the error); segments are cut
        into equal parts no longer than ``spacing`` (only their ends by
        default).
        """
        return sample_pieces(self.pieces, spacing, max_angle=max_angle)

    def _repr_svg_(self) -> str:
        """The exact path (arcs as arcs) drawn as SVG, for Jupyter."""
        from motionlab.plotting.notebook import plan_svg

        return plan_svg(self)

    def events_of(self, kind: EventKind) -> tuple[Event, ...]:
        """The events of one kind, in order."""
        return tuple(e for e in self.events if e.kind == kind)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping with the keys of DESIGN.md section 6."""
        return {
            "planner": self.planner,
            "status": self.status.value,
            "length": to_jsonable(self.length),
            "pieces": [p.to_dict() for p in self.pieces],
            "path": self.path.tolist(),
            "events": [e.to_dict() for e in self.events],
            "params": to_jsonable(self.params),
            "elapsed_s": self.elapsed_s,
            "steps": self.steps,
            "budget_unit": self.budget_unit,
            "info": to_jsonable(self.info),
        }
