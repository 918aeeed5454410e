"""Immutable obstacle shapes: :class:`Circle` and :class:`Polygon` (with holes).

Shapes are frozen, hashable and validated on construction. Coordinates are
stored as tuples of floats so that equal shapes compare and hash equal; the
``*_array`` properties give read-only NumPy views for the kernels.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motionlab._arrays import readonly
from motionlab.errors import ParameterError, WorldError

__all__ = [
    "MAX_COORDINATE",
    "Circle",
    "Outside",
    "Point",
    "Polygon",
    "Region",
    "Shape",
    "as_point",
    "as_points",
    "base_shape",
    "check_length",
    "check_positive",
    "normalised_ring",
    "ring_signed_area",
]

Point = tuple[float, float]

# Largest coordinate or length a world may hold. Squared distances of larger
# numbers overflow (1e154 squared is past the float range) and a world's
# extent sets its tolerances, so worlds stay far inside that range.
MAX_COORDINATE = 1e12


def check_positive(
    value: object, field: str, *, allow_zero: bool = False, maximum: float = math.inf
) -> float:
    """Return ``value`` as a finite float in ``(0, maximum]`` or raise :class:`WorldError`.

    Parameters
    ----------
    value : float
        The candidate number (a radius, length or gain).
    field : str
        Name used in the error message.
    allow_zero : bool
        Accept 0 as well (the range becomes ``[0, maximum]``).
    maximum : float
        Largest value allowed; lengths use :data:`MAX_COORDINATE`.
    """
    # A finite float in range (the common case) needs none of the checks below.
    if (
        type(value) is float
        and (value >= 0.0 if allow_zero else value > 0.0)
        and value <= maximum
        and value != math.inf
    ):
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise WorldError(f"{field}: expected a number, got {value!r}")
    number = float(value)
    ok = number >= 0 if allow_zero else number > 0
    if not (math.isfinite(number) and ok and number <= maximum):
        rule = ">= 0" if allow_zero else "> 0"
        if math.isfinite(maximum):
            rule += f" and <= {maximum:g}"
        raise WorldError(f"{field}: must be a finite number {rule}, got {value!r}")
    return number


def check_length(value: object, field: str, *, allow_zero: bool = False) -> float:
    """A radius or length: :func:`check_positive` up to :data:`MAX_COORDINATE`."""
    return check_positive(value, field, allow_zero=allow_zero, maximum=MAX_COORDINATE)


def as_point(value: object, field: str = "point") -> Point:
    """Return ``value`` as a finite ``(x, y)`` tuple or raise :class:`WorldError`.

    Parameters
    ----------
    value : sequence of two numbers
        The candidate point.
    field : str
        Name used in the error message.
    """
    # A pair of floats in range (the common case) needs none of the checks below.
    if isinstance(value, (tuple, list)) and len(value) == 2:
        x, y = value
        if (
            type(x) is float
            and type(y) is float
            and abs(x) <= MAX_COORDINATE
            and abs(y) <= MAX_COORDINATE
        ):
            return (x, y)
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise WorldError(f"{field}: expected a point [x, y], got {value!r}")
    items = list(value)
    if len(items) != 2:
        raise WorldError(
            f"{field}: expected a point with 2 coordinates [x, y], got {len(items)}: {value!r}"
        )
    coords = []
    for item in items:
        if isinstance(item, bool) or not isinstance(item, (int, float, np.integer, np.floating)):
            raise WorldError(f"{field}: coordinates must be numbers, got {item!r}")
        number = float(item)
        if not math.isfinite(number):
            raise WorldError(f"{field}: coordinates must be finite, got {item!r}")
        if abs(number) > MAX_COORDINATE:
            raise WorldError(
                f"{field}: coordinates must lie within ±{MAX_COORDINATE:g}, got {item!r}"
            )
        coords.append(number)
    return (coords[0], coords[1])


def as_points(value: object, field: str = "points") -> NDArray[np.float64]:
    """Return ``value`` as a float array of shape ``(..., 2)`` or raise :class:`ParameterError`.

    Parameters
    ----------
    value : (..., 2) array_like
        Query points (one point ``(x, y)`` or any stack of them).
    field : str
        Name used in the error message.

    Returns
    -------
    (..., 2) ndarray of float

    Examples
    --------
    >>> as_points([[0, 1], [2, 3]]).shape
    (2, 2)
    """
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(
            f"{field}: expected numbers in an array of shape (..., 2), got {value!r}"
        ) from None
    if array.shape[-1:] != (2,):
        raise ParameterError(
            f"{field}: expected an array of shape (..., 2), got shape {array.shape}"
        )
    return array


def ring_signed_area(ring: NDArray[np.float64]) -> float:
    """Signed area of a closed ring given as an ``(N, 2)`` array (positive when CCW)."""
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


@dataclass(frozen=True, slots=True)
class Circle:
    """A closed disk obstacle.

    Parameters
    ----------
    center : (2,) array_like
        Centre of the disk.
    radius : float
        Radius, strictly positive and finite.

    Examples
    --------
    >>> Circle((0, -5), 3)
    Circle(center=(0.0, -5.0), radius=3.0)
    """

    center: Point
    radius: float

    def __init__(self, center: Sequence[float] | NDArray[np.float64], radius: float) -> None:
        object.__setattr__(self, "center", as_point(center, "circle center"))
        object.__setattr__(self, "radius", check_length(radius, "circle radius"))

    @property
    def center_array(self) -> NDArray[np.float64]:
        """Centre as a ``(2,)`` array."""
        return np.array(self.center)

    @property
    def perimeter(self) -> float:
        """Length of the boundary circle."""
        return 2.0 * math.pi * self.radius

    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the disk."""
        cx, cy = self.center
        r = self.radius
        return (cx - r, cy - r, cx + r, cy + r)

    def describe(self) -> str:
        """Short human description used in messages."""
        cx, cy = self.center
        return f"circle at ({cx:g}, {cy:g}), r={self.radius:g}"


# Relative tolerance of geometry (DESIGN.md section 7): vertices closer than
# this times a ring's extent are one vertex, and a vertex this close to the
# segment between its neighbours is no corner.
RING_RTOL = 1e-9


def _ring_tolerance(points: Sequence[Point]) -> float:
    """``RING_RTOL`` times the ring's extent (at least 1, as ``World.scale``)."""
    array = np.asarray(points, dtype=float)
    extent = float(np.max(array.max(axis=0) - array.min(axis=0)))
    return RING_RTOL * max(extent, 1.0)


def _redundant(a: Point, b: Point, c: Point, tol: float) -> bool:
    """True when ``b`` adds nothing between ``a`` and ``c``: a repeat, or a straight corner.

    A straight corner lies within ``tol`` of the segment ``a -> c`` and strictly
    between its ends; a vertex where the ring turns back on itself (a spike)
    is kept, so that the simplicity check refuses it.
    """
    if math.dist(a, b) <= tol or math.dist(b, c) <= tol:
        return True
    ex, ey = c[0] - a[0], c[1] - a[1]
    span = math.hypot(ex, ey)
    if span <= tol:
        return False
    wx, wy = b[0] - a[0], b[1] - a[1]
    off = abs(ex * wy - ey * wx) / span
    along = (ex * wx + ey * wy) / span
    return off <= tol and 0.0 < along < span


def normalised_ring(points: Sequence[Point], tol: float) -> tuple[Point, ...]:
    """``points`` without repeated consecutive vertices and straight corners.

    Parameters
    ----------
    points : sequence of (x, y)
        A closed ring, without the repeated closing vertex.
    tol : float
        Vertices within ``tol`` of each other are one vertex; a vertex within
        ``tol`` of the segment joining its neighbours (and between them) is
        dropped. Dropping can make the next vertex redundant, so the ring is
        kept on a stack: each vertex is checked once as it arrives, and again
        when its successor goes (linear time).

    Returns
    -------
    tuple of (x, y)
        The remaining vertices in their original order (fewer than 3 when
        the ring degenerates).

    Examples
    --------
    >>> normalised_ring([(-1, -1), (1, -1), (1, -1), (0, 1), (-1, 1), (-1, 0)], 1e-9)
    ((-1, -1), (1, -1), (0, 1), (-1, 1))
    """
    ring: list[Point] = []
    for p in points:
        ring.append(p)
        while len(ring) >= 3 and _redundant(ring[-3], ring[-2], ring[-1], tol):
            del ring[-2]
    # The sweep checked every corner but the two where the ring closes.
    changed = True
    while changed and len(ring) >= 3:
        changed = False
        if _redundant(ring[-2], ring[-1], ring[0], tol):
            del ring[-1]
            changed = True
        elif _redundant(ring[-1], ring[0], ring[1], tol):
            del ring[0]
            changed = True
    return tuple(ring)


def _as_ring(value: object, field: str) -> tuple[Point, ...]:
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise WorldError(f"{field}: expected a list of [x, y] vertices, got {value!r}")
    points = tuple(as_point(v, f"{field}[{i}]") for i, v in enumerate(value))
    if len(points) >= 2 and points[0] == points[-1]:
        points = points[:-1]
    if len(points) < 3:
        raise WorldError(
            f"{field}: a polygon needs at least 3 distinct vertices, got {len(points)}"
        )
    tol = _ring_tolerance(points)
    ring = normalised_ring(points, tol)
    if len(ring) < 3:
        raise WorldError(
            f"{field} {[list(v) for v in points]}: degenerate, fewer than 3 corners remain "
            f"once vertices within the geometric tolerance {tol:g} (1e-9 x its extent) of "
            "each other or of a straight line through their neighbours are merged; "
            "a polygon needs an area"
        )
    return ring


def _oriented(ring: tuple[Point, ...], ccw: bool, field: str) -> tuple[Point, ...]:
    from shapely.geometry import LinearRing

    if not LinearRing(ring).is_simple:
        raise WorldError(
            f"{field} {[list(v) for v in ring]}: edges intersect each other; "
            "a polygon must be simple (no self-intersection)"
        )
    array = np.array(ring)
    area = ring_signed_area(array)
    if area == 0.0:
        raise WorldError(f"{field}: polygon has zero area")
    if (area > 0) != ccw:
        return tuple(reversed(ring))
    return ring


@dataclass(frozen=True, slots=True)
class Polygon:
    """A simple polygon obstacle, optionally with holes.

    The shell is normalised to counter-clockwise order and each hole to
    clockwise order, so that walking any ring in its stored order keeps the
    obstacle's material on the left. Every ring is normalised first
    (:func:`normalised_ring`): repeated consecutive vertices and straight
    corners (a vertex on the segment between its neighbours), each within
    the geometric tolerance ``1e-9`` times the ring's extent, are dropped, so
    that every planner sees the same polygon whichever way it was written.
    A ring left with fewer than 3 corners is refused.

    Parameters
    ----------
    shell : (N, 2) array_like
        Outer ring, N >= 3, without a repeated closing vertex.
    holes : sequence of (M, 2) array_like, optional
        Inner rings, each strictly inside the shell and disjoint from the others.

    Raises
    ------
    WorldError
        On fewer than 3 corners (after normalisation), non-finite
        coordinates, self-intersection, or a hole that is not strictly
        inside the shell.

    Examples
    --------
    >>> Polygon([[1, 1], [2, 1], [1.5, 2]]).vertices
    ((1.0, 1.0), (2.0, 1.0), (1.5, 2.0))
    """

    vertices: tuple[Point, ...]
    holes: tuple[tuple[Point, ...], ...]
    _hash: int = field(default=0, init=False, repr=False, compare=False)

    def __init__(
        self,
        shell: Sequence[Sequence[float]] | NDArray[np.float64],
        holes: Iterable[Sequence[Sequence[float]] | NDArray[np.float64]] = (),
    ) -> None:
        outer = _oriented(_as_ring(shell, "polygon"), True, "polygon")
        if isinstance(holes, (str, bytes, Mapping)) or not isinstance(holes, Iterable):
            raise WorldError(
                f"polygon holes: expected a list of rings (each a list of [x, y] vertices), "
                f"got {holes!r}"
            )
        inner = tuple(
            _oriented(_as_ring(h, f"polygon hole {k}"), False, f"polygon hole {k}")
            for k, h in enumerate(holes)
        )
        object.__setattr__(self, "vertices", outer)
        object.__setattr__(self, "holes", inner)
        # Kernels cache per shape, so a many-vertex polygon is hashed often: once here.
        object.__setattr__(self, "_hash", hash((outer, inner)))
        self._check_holes()

    def __hash__(self) -> int:
        return self._hash

    def _check_holes(self) -> None:
        # shapely (GEOS) is the well-kept implementation of these predicates.
        import shapely
        from shapely.geometry import Polygon as ShapelyPolygon

        shell = ShapelyPolygon(self.vertices)
        for k, hole in enumerate(self.holes):
            if not shapely.contains_properly(shell, ShapelyPolygon(hole)):
                raise WorldError(
                    f"polygon hole {k} {list(hole)}: must lie strictly inside the polygon's shell"
                )
            for j in range(k):
                if ShapelyPolygon(hole).intersects(ShapelyPolygon(self.holes[j])):
                    raise WorldError(f"polygon hole {k}: intersects hole {j}")

    @property
    def rings(self) -> tuple[NDArray[np.float64], ...]:
        """Shell followed by holes, each a read-only ``(N, 2)`` array in stored order."""
        return tuple(readonly(r.view()) for r in _ring_arrays(self))

    @property
    def vertices_array(self) -> NDArray[np.float64]:
        """Shell vertices as a read-only ``(N, 2)`` array (counter-clockwise)."""
        return readonly(np.array(self.vertices, dtype=float))

    @property
    def perimeter(self) -> float:
        """Total length of all rings."""
        return float(sum(_ring_length(r) for r in self.rings))

    @property
    def is_convex(self) -> bool:
        """True for a convex polygon without holes."""
        if self.holes:
            return False
        v = self.vertices_array
        e = np.roll(v, -1, axis=0) - v
        cross = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
        return bool(np.all(cross >= 0))

    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the shell."""
        v = self.vertices_array
        return (
            float(v[:, 0].min()),
            float(v[:, 1].min()),
            float(v[:, 0].max()),
            float(v[:, 1].max()),
        )

    def describe(self) -> str:
        """Short human description used in messages."""
        first = ", ".join(f"({x:g}, {y:g})" for x, y in self.vertices[:3])
        more = ", ..." if len(self.vertices) > 3 else ""
        holes = f" with {len(self.holes)} hole(s)" if self.holes else ""
        return f"polygon [{first}{more}]{holes}"

    def to_shapely(self) -> Any:
        """The equivalent :class:`shapely.geometry.Polygon` (for reference checks)."""
        from shapely.geometry import Polygon as ShapelyPolygon

        return ShapelyPolygon(self.vertices, self.holes)


@lru_cache(maxsize=4096)
def _ring_arrays(polygon: Polygon) -> tuple[NDArray[np.float64], ...]:
    """The rings of ``polygon`` as arrays, built once per shape (kernels ask often).

    Callers get read-only views of these: a view of a read-only array cannot
    be made writeable again, so the cache cannot be changed through them.
    """
    return tuple(readonly(np.array(r, dtype=float)) for r in (polygon.vertices, *polygon.holes))


def _ring_length(ring: NDArray[np.float64]) -> float:
    return float(np.linalg.norm(np.roll(ring, -1, axis=0) - ring, axis=1).sum())


Shape = Circle | Polygon


@dataclass(frozen=True, slots=True)
class Outside:
    """The complement of a shape: the forbidden region of a world boundary.

    Geometry kernels treat ``Outside(shape)`` like an obstacle whose interior
    is everything outside ``shape``; signed distances and normals flip, and
    arc length runs the other way round (clockwise for a disk).

    Parameters
    ----------
    shape : Circle or Polygon
        The boundary's shape (see :func:`base_shape`).
    """

    shape: Circle | Polygon

    def describe(self) -> str:
        """Short human description used in messages."""
        return f"the boundary ({self.shape.describe()})"

    @property
    def perimeter(self) -> float:
        """Length of the boundary."""
        return self.shape.perimeter


Region = Circle | Polygon | Outside


def base_shape(region: Region) -> Circle | Polygon:
    """The circle or polygon whose boundary ``region``'s is: the shape itself, or
    the shape an :class:`Outside` is the complement of.

    Parameters
    ----------
    region : Circle, Polygon or Outside

    Returns
    -------
    Circle or Polygon

    Examples
    --------
    >>> base_shape(Outside(Circle((0, 0), 10)))
    Circle(center=(0.0, 0.0), radius=10.0)
    """
    return region.shape if isinstance(region, Outside) else region
