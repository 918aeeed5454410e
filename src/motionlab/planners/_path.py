"""Shared result assembly for path planners: path pieces -> :class:`PlanResult`.

A :class:`PathBuilder` collects the path as points (for drawing) and its
exact length as the sum of exact piece lengths (segments and walked arcs),
and stamps each event with the distance travelled when it happened.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.planners.follow import Walk
from motionlab.planners.result import Event, EventKind, PlanResult, Status

__all__ = ["PathBuilder"]


class PathBuilder:
    """Accumulate a path from ``start``: straight segments and boundary walks.

    The builder is the one mutable helper of a planner run; it produces a
    frozen :class:`PlanResult` at the end.
    """

    def __init__(self, start: ArrayLike) -> None:
        self._parts: list[NDArray[np.float64]] = [np.asarray(start, dtype=float).reshape(1, 2)]
        self._events: list[Event] = []
        self.length = 0.0
        self._clock = time.perf_counter()

    @property
    def position(self) -> NDArray[np.float64]:
        """The current end of the path, ``(2,)``."""
        return self._parts[-1][-1]

    def segment(self, end: ArrayLike) -> None:
        """Move straight from the current position to ``end``."""
        b = np.asarray(end, dtype=float).reshape(2)
        self.length += math.dist(self.position, b)
        self._parts.append(b.reshape(1, 2))

    def walk(self, walk: Walk, u0: float, u1: float) -> None:
        """Follow ``walk`` from distance ``u0`` to ``u1``; adds exactly ``u1 - u0``."""
        pts = walk.samples(u0, u1)
        self.length += u1 - u0
        self._parts.append(pts[1:] if len(pts) > 1 else pts)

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
        p = np.asarray(point, dtype=float).reshape(2)
        s = self.length if at is None else at
        self._events.append(Event(kind, (float(p[0]), float(p[1])), obstacle, float(s), note))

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
        path = np.concatenate(self._parts)
        events = sorted(self._events, key=lambda e: e.s)
        return PlanResult(
            planner,
            status,
            path,
            self.length,
            events,
            params,
            elapsed_s=time.perf_counter() - self._clock,
            steps=steps,
            info=info,
        )
