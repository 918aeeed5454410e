"""Exact path pieces: straight :class:`Segment` and circular :class:`Arc`.

A planner's path is a chain of pieces (``PlanResult.pieces``); its length is
the sum of the pieces' exact lengths, and every polyline (``PlanResult.path``,
``PlanResult.sample``) is drawn from them.

Sampling an arc, and its chord error
------------------------------------
A polyline through points *on* a circle cuts into the disk between them (by
the sagitta ``r (1 - cos(dtheta / 2))``). :meth:`Arc.sample` instead keeps
every chord on the free side of the circle:

* ``free_side='outside'`` (an obstacle's rim, the usual case): the polyline
  is the circumscribed one. It starts and ends at the arc's exact end points
  and its corners lie at radius ``r / cos(dtheta / 2)`` midway between the
  angles ``theta0 + k dtheta``; each of its edges is tangent to the circle at
  one point, so no chord enters the disk. A corner is at most
  ``r (1 / cos(dtheta / 2) - 1)`` off the circle (``3.8e-5 r`` at the default
  one degree) and the polyline is longer than the arc by the factor
  ``tan(dtheta / 2) / (dtheta / 2)`` at most (``1 + 2.6e-5``).
* ``free_side='inside'`` (a disk world boundary walked from inside): the
  points lie on the circle, so the chords cut inward, into free space, by
  the sagitta ``r (1 - cos(dtheta / 2))`` at most, and the polyline is
  shorter than the arc.

The exact path is the pieces; a polyline is a drawing aid. Verify paths with
:func:`motionlab.geometry.collision.check_path`, which works on the pieces.

Examples
--------
>>> arc = Arc((0, 0), 2.0, 0.0, math.pi / 2)
>>> round(arc.length, 12), [round(v, 12) for v in arc.end]
(3.14159265359, [0.0, 2.0])
>>> Segment((0, 0), (3, 4)).to_dict()
{'kind': 'segment', 'start': [0.0, 0.0], 'end': [3.0, 4.0]}
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.errors import ParameterError

__all__ = [
    "ARC_SAMPLE_ANGLE",
    "Arc",
    "Piece",
    "Segment",
    "pieces_length",
    "polyline_pieces",
    "sample_pieces",
]

FloatArray = NDArray[np.float64]
Point = tuple[float, float]

# Default angular step of sampled arcs (one degree).
ARC_SAMPLE_ANGLE = math.pi / 180.0


def _number(value: object, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ParameterError(f"{field}: expected a number, got {value!r}")
    number = float(value)
    if not math.isfinite(number):
        raise ParameterError(f"{field}: must be finite, got {value!r}")
    return number


def _point(value: object, field: str) -> Point:
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise ParameterError(f"{field}: expected a point [x, y], got {value!r}")
    items = list(value)
    if len(items) != 2:
        raise ParameterError(f"{field}: expected a point [x, y], got {value!r}")
    return (_number(items[0], field), _number(items[1], field))


def _check_spacing(spacing: float | None) -> float:
    if spacing is None:
        return math.inf
    value = _number(spacing, "spacing")
    if not value > 0:
        raise ParameterError(f"spacing: must be > 0, got {spacing!r}")
    return value


@dataclass(frozen=True, slots=True)
class Segment:
    """The straight piece from ``start`` to ``end``.

    Parameters
    ----------
    start, end : (2,) sequence of float
    """

    kind: ClassVar[str] = "segment"
    start: Point
    end: Point

    def __init__(
        self, start: Sequence[float] | ArrayLike, end: Sequence[float] | ArrayLike
    ) -> None:
        object.__setattr__(self, "start", _point(start, "segment start"))
        object.__setattr__(self, "end", _point(end, "segment end"))

    @classmethod
    def _checked(cls, start: Point, end: Point) -> Segment:
        """A segment from points already known to be finite float pairs (no re-validation)."""
        seg = object.__new__(cls)
        object.__setattr__(seg, "start", start)
        object.__setattr__(seg, "end", end)
        return seg

    @property
    def length(self) -> float:
        """Exact length."""
        return math.dist(self.start, self.end)

    def point_at(self, s: ArrayLike) -> FloatArray:
        """Points ``(..., 2)`` at distances ``s`` ``(...)`` from ``start`` along the piece."""
        s_arr = np.asarray(s, dtype=float)
        a, b = np.asarray(self.start), np.asarray(self.end)
        length = self.length
        lam = s_arr / length if length > 0 else np.zeros_like(s_arr)
        return np.asarray(a + lam[..., None] * (b - a))

    def tangent_at(self, s: ArrayLike) -> FloatArray:
        """Unit directions of motion ``(..., 2)`` at distances ``s`` ``(...)`` (constant)."""
        s_arr = np.asarray(s, dtype=float)
        length = self.length
        d = np.subtract(self.end, self.start) / length if length > 0 else np.zeros(2)
        return np.asarray(np.broadcast_to(d, (*s_arr.shape, 2)).copy())

    def sample(
        self, spacing: float | None = None, *, max_angle: float = ARC_SAMPLE_ANGLE
    ) -> FloatArray:
        """Points ``(K, 2)``, both ends included, at most ``spacing`` apart (default: the ends).

        ``max_angle`` is ignored (it is the arcs' parameter), so that every
        piece samples with the same call.
        """
        step = _check_spacing(spacing)
        n = max(1, math.ceil(self.length / step)) if math.isfinite(step) else 1
        return self.point_at(np.linspace(0.0, self.length, n + 1))

    def to_dict(self) -> dict[str, Any]:
        """``{"kind": "segment", "start": [x, y], "end": [x, y]}``."""
        return {"kind": "segment", "start": list(self.start), "end": list(self.end)}


@dataclass(frozen=True, slots=True)
class Arc:
    """The circular piece ``center + radius (cos a, sin a)``, ``a`` from ``start_angle``
    through ``start_angle + sweep``.

    Parameters
    ----------
    center : (2,) sequence of float
    radius : float
        ``> 0``.
    start_angle : float
        Polar angle of the start point (radians).
    sweep : float
        Signed turn (radians): positive counter-clockwise, negative clockwise.
        ``|sweep|`` may exceed ``2 pi`` (a walk round a circle more than once).
    free_side : {'outside', 'inside'}
        The side of the circle that is free space, where sampled polylines
        keep their chords (see the module notes): ``'outside'`` for an
        obstacle's rim, ``'inside'`` for a disk world boundary.
    """

    kind: ClassVar[str] = "arc"
    center: Point
    radius: float
    start_angle: float
    sweep: float
    free_side: Literal["outside", "inside"] = "outside"

    def __init__(
        self,
        center: Sequence[float] | ArrayLike,
        radius: float,
        start_angle: float,
        sweep: float,
        free_side: Literal["outside", "inside"] = "outside",
    ) -> None:
        r = _number(radius, "arc radius")
        if not r > 0:
            raise ParameterError(f"arc radius: must be > 0, got {radius!r}")
        if free_side not in ("outside", "inside"):
            raise ParameterError(
                f"arc free_side: expected 'outside' or 'inside', got {free_side!r}"
            )
        object.__setattr__(self, "center", _point(center, "arc center"))
        object.__setattr__(self, "radius", r)
        object.__setattr__(self, "start_angle", _number(start_angle, "arc start_angle"))
        object.__setattr__(self, "sweep", _number(sweep, "arc sweep"))
        object.__setattr__(self, "free_side", free_side)

    @classmethod
    def _checked(
        cls,
        center: Point,
        radius: float,
        start_angle: float,
        sweep: float,
        free_side: Literal["outside", "inside"] = "outside",
    ) -> Arc:
        """An arc from values already known to be valid (finite floats, ``radius > 0``)."""
        arc = object.__new__(cls)
        object.__setattr__(arc, "center", center)
        object.__setattr__(arc, "radius", radius)
        object.__setattr__(arc, "start_angle", start_angle)
        object.__setattr__(arc, "sweep", sweep)
        object.__setattr__(arc, "free_side", free_side)
        return arc

    @property
    def length(self) -> float:
        """Exact length ``radius * |sweep|``."""
        return self.radius * abs(self.sweep)

    @property
    def end_angle(self) -> float:
        """``start_angle + sweep``."""
        return self.start_angle + self.sweep

    def _at_angle(self, angle: ArrayLike) -> FloatArray:
        a = np.asarray(angle, dtype=float)
        return np.asarray(
            np.asarray(self.center) + self.radius * np.stack([np.cos(a), np.sin(a)], axis=-1)
        )

    def _point_at_angle(self, angle: float) -> Point:
        (cx, cy), r = self.center, self.radius
        return (cx + r * math.cos(angle), cy + r * math.sin(angle))

    @property
    def start(self) -> Point:
        """The start point."""
        return self._point_at_angle(self.start_angle)

    @property
    def end(self) -> Point:
        """The end point."""
        return self._point_at_angle(self.end_angle)

    def point_at(self, s: ArrayLike) -> FloatArray:
        """Points ``(..., 2)`` at arc lengths ``s`` ``(...)`` from ``start`` along the piece."""
        s_arr = np.asarray(s, dtype=float)
        return self._at_angle(
            self.start_angle + math.copysign(1.0, self.sweep) * s_arr / self.radius
        )

    def tangent_at(self, s: ArrayLike) -> FloatArray:
        """Unit directions of motion ``(..., 2)`` at arc lengths ``s`` ``(...)``."""
        sign = math.copysign(1.0, self.sweep)
        a = self.start_angle + sign * np.asarray(s, dtype=float) / self.radius
        return np.asarray(sign * np.stack([-np.sin(a), np.cos(a)], axis=-1))

    def sample(
        self, spacing: float | None = None, *, max_angle: float = ARC_SAMPLE_ANGLE
    ) -> FloatArray:
        """Points ``(K, 2)`` from ``start`` to ``end`` whose chords keep to the free side.

        Consecutive points are at most ``spacing`` apart and at most
        ``max_angle`` radians round the centre; both ends are exact. See the
        module notes for the chord error.
        """
        step = _check_spacing(spacing)
        dtheta = _number(max_angle, "max_angle")
        if not 0 < dtheta <= math.pi / 4:
            raise ParameterError(f"max_angle: must be in (0, pi/4], got {max_angle!r}")
        if math.isfinite(step):
            # An edge of the circumscribed polyline is 2 r tan(dtheta / 2) long.
            dtheta = min(dtheta, 2.0 * math.atan(step / (2.0 * self.radius)))
        if self.sweep == 0:
            return np.array([self.start, self.end], dtype=float)
        n = max(1, math.ceil(abs(self.sweep) / dtheta))
        part = self.sweep / n
        if self.free_side == "inside":
            return self._at_angle(self.start_angle + part * np.arange(n + 1))
        corners = np.asarray(self.center) + (self.radius / math.cos(part / 2)) * np.stack(
            [
                np.cos(self.start_angle + part * (np.arange(n) + 0.5)),
                np.sin(self.start_angle + part * (np.arange(n) + 0.5)),
            ],
            axis=-1,
        )
        return np.concatenate([[self.start], corners, [self.end]])

    def to_dict(self) -> dict[str, Any]:
        """``{"kind": "arc", "center", "radius", "start_angle", "sweep"}``."""
        return {
            "kind": "arc",
            "center": list(self.center),
            "radius": self.radius,
            "start_angle": self.start_angle,
            "sweep": self.sweep,
        }


Piece = Segment | Arc


def pieces_length(pieces: Iterable[Piece]) -> float:
    """The exact length of a chain of pieces (their lengths summed, compensated)."""
    return math.fsum(p.length for p in pieces)


def polyline_pieces(points: ArrayLike) -> tuple[Segment, ...]:
    """The segments joining consecutive ``points`` ``(N, 2)`` (repeated points kept).

    One point gives one zero-length segment, so that the chain still says
    where it starts; no point gives no piece.
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if not np.isfinite(pts).all():
        raise ParameterError("path: point coordinates must be finite")
    rows: list[Point] = [(x, y) for x, y in pts.tolist()]
    if len(rows) == 1:
        return (Segment._checked(rows[0], rows[0]),)
    return tuple(Segment._checked(a, b) for a, b in itertools.pairwise(rows))


def sample_pieces(
    pieces: Sequence[Piece], spacing: float | None = None, *, max_angle: float = ARC_SAMPLE_ANGLE
) -> FloatArray:
    """One polyline ``(K, 2)`` through a chain of pieces (see :meth:`Arc.sample`).

    The first piece's start, then each piece's samples after its start (a
    zero-length piece adds its end once). An empty chain gives an empty
    ``(0, 2)`` array.
    """
    if not pieces:
        return np.zeros((0, 2))
    # Runs of single points (segment ends) and each piece's sample array are
    # joined once: no array goes through Python lists and back.
    blocks: list[FloatArray] = []
    points: list[Sequence[float]] = [pieces[0].start]
    for piece in pieces:
        if spacing is None and isinstance(piece, Segment):
            points.append(piece.end)  # a segment's default samples are its two ends
            continue
        if points:
            blocks.append(np.array(points, dtype=float).reshape(-1, 2))
            points = []
        blocks.append(piece.sample(spacing, max_angle=max_angle)[1:])
    if points:
        blocks.append(np.array(points, dtype=float).reshape(-1, 2))
    return np.concatenate(blocks) if len(blocks) > 1 else blocks[0]
