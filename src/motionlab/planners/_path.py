"""Shared result assembly for path planners: exact path pieces -> :class:`PlanResult`.

A :class:`PathBuilder` collects the path as exact pieces
(:mod:`motionlab.geometry.pieces`: straight segments and the segments and
arcs of boundary walks) and stamps each event with the distance travelled
when it happened. The result's length is the exact sum of the pieces.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.geometry.pieces import Arc, Piece, Segment, pieces_length
from motionlab.planners.follow import Walk
from motionlab.planners.result import Event, EventKind, PlanResult, Status

__all__ = ["PathBuilder", "walk_pieces"]


def walk_pieces(walk: Walk, u0: float, u1: float) -> list[Piece]:
    """The exact pieces of ``walk`` from distance ``u0`` to ``u1`` (zero-length ones left out).

    Arcs keep the walked circle's free side: outside an obstacle, inside a
    disk world boundary (whose ring is walked reversed).
    """
    side: Literal["outside", "inside"] = "inside" if walk.contour.ring.reverse else "outside"
    out: list[Piece] = []
    for p in walk.pieces(u0, u1):
        if p.u1 <= p.u0:
            continue
        if p.center is not None:
            out.append(Arc(p.center, p.radius, p.theta0, p.omega * (p.u1 - p.u0), side))
        else:
            out.append(Segment(p.start, p.end))
    return out


def _pair(point: ArrayLike) -> tuple[float, float]:
    """``point`` ``(2,)`` as a pair of floats (a planner's points mostly are one already)."""
    if type(point) is tuple and len(point) == 2:
        x, y = point
        if type(x) is float and type(y) is float:
            return (x, y)
    x, y = np.asarray(point, dtype=float).reshape(2).tolist()
    return (x, y)


class PathBuilder:
    """Accumulate a path from ``start``: straight segments and boundary walks.

    The builder is the one mutable helper of a planner run; it produces a
    frozen :class:`PlanResult` at the end. Points are kept as float pairs:
    a run adds a few dozen, where NumPy's per-call cost would outweigh the
    arithmetic.
    """

    def __init__(self, start: ArrayLike) -> None:
        self._start = _pair(start)
        self._position = self._start
        self._pieces: list[Piece] = []
        self._events: list[Event] = []
        self.length = 0.0

    @property
    def position(self) -> NDArray[np.float64]:
        """The current end of the path, ``(2,)``."""
        return np.array(self._position, dtype=float)

    def segment(self, end: ArrayLike) -> None:
        """Move straight from the current position to ``end``."""
        b = _pair(end)
        if b == self._position:
            return
        # Segment() checks its points; finite pairs need no second look.
        finite = all(math.isfinite(v) for v in (*self._position, *b))
        piece = Segment._checked(self._position, b) if finite else Segment(self._position, b)
        self.length += piece.length
        self._pieces.append(piece)
        self._position = b

    def walk(self, walk: Walk, u0: float, u1: float) -> None:
        """Follow ``walk`` from distance ``u0`` to ``u1``; adds exactly ``u1 - u0``."""
        pieces = walk_pieces(walk, u0, u1)
        if not pieces:
            return
        self._pieces.extend(pieces)
        self.length += u1 - u0
        self._position = _pair(pieces[-1].end)

    def event(
        self,
        kind: EventKind,
        point: ArrayLike,
        obstacle: int | None = None,
        *,
        at: float | None = None,
        note: str = "",
    ) -> None:
        """Record an event at travelled distance ``at`` (default: now)."""
        s = self.length if at is None else at
        self._events.append(Event(kind, _pair(point), obstacle, float(s), note))

    def result(
        self,
        planner: str,
        status: Status,
        params: Mapping[str, Any],
        *,
        steps: int = 0,
        info: Mapping[str, Any] | None = None,
    ) -> PlanResult:
        """The frozen result; events sorted by travelled distance (stable)."""
        pieces = self._pieces or [Segment(self._start, self._start)]
        events = sorted(self._events, key=lambda e: e.s)
        return PlanResult(
            planner,
            status,
            pieces,
            pieces_length(pieces),
            events,
            params,
            steps=steps,
            info=info,
        )
