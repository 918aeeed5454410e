"""Arc-length parametrisation of region boundaries, for exact boundary following.

Each region has one or more rings (a circle has one; a polygon its shell and
each hole). Arc length ``s`` on a ring increases in the direction that keeps
the forbidden region on the left: counter-clockwise round a circle or a
polygon's shell, clockwise round a hole, and clockwise round a world boundary
(:class:`Outside`). The outward normal points into free space, to the right
of the tangent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.geometry.angles import wrap_angle, wrap_angle_float
from motionlab.geometry.distance import segment_projection
from motionlab.geometry.shapes import Circle, Outside, Polygon, Region, base_shape

__all__ = ["BoundaryFrame", "Ring", "boundary_arclength", "boundary_frame", "rings"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Ring:
    """One closed boundary curve: a circle (``radius > 0``) or a polyline of vertices.

    Parameters
    ----------
    vertices : (N, 2) ndarray or None
        The closed polyline's vertices; ``None`` for a circle.
    center : (float, float)
        The circle's centre (unused for a polyline).
    radius : float
        The circle's radius; 0 for a polyline.
    reverse : bool
        Flips the stored orientation (used for world boundaries).
    """

    vertices: FloatArray | None
    center: tuple[float, float] = (0.0, 0.0)
    radius: float = 0.0
    reverse: bool = False
    # Edge lengths in walking order (None for a circle), computed once: rings are frozen.
    _edges: FloatArray | None = field(default=None, init=False, repr=False, compare=False)
    _starts: FloatArray | None = field(default=None, init=False, repr=False, compare=False)
    length: float = field(default=0.0, init=False, compare=False)
    """Total arc length of the ring."""

    def __post_init__(self) -> None:
        if self.vertices is None:
            object.__setattr__(self, "length", 2.0 * math.pi * self.radius)
            return
        v = self._oriented_vertices()
        edges = np.linalg.norm(np.roll(v, -1, axis=0) - v, axis=1)
        edges.setflags(write=False)
        object.__setattr__(self, "_edges", edges)
        starts = np.concatenate([[0.0], np.cumsum(edges)[:-1]])
        starts.setflags(write=False)
        object.__setattr__(self, "_starts", starts)
        object.__setattr__(self, "length", float(edges.sum()))

    def _oriented_vertices(self) -> FloatArray:
        assert self.vertices is not None
        return self.vertices[::-1] if self.reverse else self.vertices

    def _edge_lengths(self) -> FloatArray:
        assert self._edges is not None
        return self._edges

    def vertex_arclengths(self) -> FloatArray:
        """Arc length of each vertex in walking order (empty for a circle)."""
        if self.vertices is None:
            return np.empty(0)
        assert self._starts is not None
        return self._starts

    def walk_vertices(self) -> FloatArray:
        """Vertices in walking order (empty ``(0, 2)`` for a circle)."""
        if self.vertices is None:
            return np.empty((0, 2))
        return self._oriented_vertices()

    def circle_point(self, s: float) -> tuple[float, float, float]:
        """A circle's point at arc length ``s`` (taken modulo the length) and its polar angle.

        Scalar arithmetic, the formulas of :func:`boundary_frame` (Python's
        ``%`` on floats is NumPy's ``mod``): ``(x, y, theta)``.
        """
        sign = -1.0 if self.reverse else 1.0
        theta = sign * (s % self.length) / self.radius
        return (
            self.center[0] + self.radius * math.cos(theta),
            self.center[1] + self.radius * math.sin(theta),
            theta,
        )


@lru_cache(maxsize=4096)
def rings(region: Region) -> tuple[Ring, ...]:
    """The boundary rings of ``region`` in order (shell first, then holes).

    Parameters
    ----------
    region : Circle, Polygon or Outside
        The region.

    Returns
    -------
    tuple of Ring
        One per ring, walked with the region's material on the left (the
        same objects for equal regions: they are frozen).
    """
    reverse = isinstance(region, Outside)
    target = base_shape(region)
    if isinstance(target, Circle):
        return (Ring(None, target.center, target.radius, reverse),)
    assert isinstance(target, Polygon)
    return tuple(Ring(r, reverse=reverse) for r in target.rings)


@dataclass(frozen=True, slots=True)
class BoundaryFrame:
    """Point, unit tangent (walking direction) and outward unit normal, each ``(..., 2)``.

    Parameters
    ----------
    point : (..., 2) ndarray
        Points on the boundary.
    tangent : (..., 2) ndarray
        Unit tangents in the walking direction (forbidden region on the left).
    normal : (..., 2) ndarray
        Unit normals pointing out of the forbidden region, into free space.
    """

    point: FloatArray
    tangent: FloatArray
    normal: FloatArray


def boundary_frame(region: Region, s: ArrayLike, ring: int = 0) -> BoundaryFrame:
    """Point, tangent and outward normal at arc length ``s`` on one ring of ``region``.

    Parameters
    ----------
    region : Circle, Polygon or Outside
    s : (...) array_like
        Arc lengths; taken modulo the ring's length.
    ring : int
        Ring index (0 = shell).

    Returns
    -------
    BoundaryFrame
        ``point``, ``tangent`` and ``normal``, each ``(..., 2)``.

    Examples
    --------
    >>> f = boundary_frame(Circle((0, 0), 1), np.pi / 2)
    >>> np.round(f.point, 12).tolist(), np.round(f.tangent, 12).tolist()
    ([0.0, 1.0], [-1.0, 0.0])
    """
    r = rings(region)[ring]
    scalar = isinstance(s, (int, float, np.number)) or (isinstance(s, np.ndarray) and s.ndim == 0)
    if r.vertices is None and scalar:
        # One point on a circle: scalar arithmetic, the same formulas as below.
        sign = -1.0 if r.reverse else 1.0
        x, y, theta = r.circle_point(float(s))  # type: ignore[arg-type]
        c, si = math.cos(theta), math.sin(theta)
        tx, ty = -sign * si, sign * c
        return BoundaryFrame(np.array([x, y]), np.array([tx, ty]), np.array([ty, -tx]))
    s_arr = np.mod(np.asarray(s, dtype=float), r.length)
    if r.vertices is None:
        sign = -1.0 if r.reverse else 1.0
        theta = sign * s_arr / r.radius
        radial = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
        point = np.asarray(r.center) + r.radius * radial
        tangent = sign * np.stack([-np.sin(theta), np.cos(theta)], axis=-1)
    else:
        v = r.walk_vertices()
        starts = r.vertex_arclengths()
        lengths = r._edge_lengths()
        k = np.clip(np.searchsorted(starts, s_arr, side="right") - 1, 0, len(v) - 1)
        # The edge of each point only (the same quotient as for all edges at once).
        tangent = (v[(k + 1) % len(v)] - v[k]) / lengths[k][..., None]
        point = v[k] + (s_arr - starts[k])[..., None] * tangent
    normal = np.stack([tangent[..., 1], -tangent[..., 0]], axis=-1)
    return BoundaryFrame(np.asarray(point), np.asarray(tangent), np.asarray(normal))


def boundary_arclength(
    region: Region, points: ArrayLike, ring: int | None = None
) -> tuple[FloatArray, NDArray[np.int_]]:
    """Arc length of the boundary point nearest each of ``points`` ``(..., 2)``.

    Parameters
    ----------
    region : Circle, Polygon or Outside
    points : (..., 2) array_like
    ring : int, optional
        Restrict to one ring; by default the nearest ring is chosen per point.

    Returns
    -------
    s : (...) ndarray
        Arc length in ``[0, ring length)``.
    ring : (...) ndarray of int
        The ring each ``s`` refers to.
    """
    all_rings = rings(region)
    if len(all_rings) == 1 and all_rings[0].vertices is None and ring in (None, 0):
        one = _circle_arclength(all_rings[0], points)
        if one is not None:
            return one
    pts = np.asarray(points, dtype=float)
    shape = pts.shape[:-1]
    flat = pts.reshape(-1, 2)
    indices = range(len(all_rings)) if ring is None else [ring]
    best_d = np.full(len(flat), np.inf)
    best_s = np.zeros(len(flat))
    best_ring = np.zeros(len(flat), dtype=int)
    for index in indices:
        r = all_rings[index]
        if r.vertices is None:
            rel = flat - np.asarray(r.center)
            theta = wrap_angle(np.arctan2(rel[:, 1], rel[:, 0]))
            if r.reverse:
                theta = wrap_angle(-theta)
            s = theta * r.radius
            d = np.abs(np.hypot(rel[:, 0], rel[:, 1]) - r.radius)
        else:
            v = r.walk_vertices()
            e = np.roll(v, -1, axis=0) - v
            lengths = r._edge_lengths()
            t, closest = segment_projection(flat[:, None, :], v[None], (v + e)[None])
            dist = np.linalg.norm(flat[:, None, :] - closest, axis=-1)
            k = np.argmin(dist, axis=1)
            rows = np.arange(len(flat))
            d = dist[rows, k]
            s = np.mod(r.vertex_arclengths()[k] + t[rows, k] * lengths[k], r.length)
        closer = d < best_d
        best_d = np.where(closer, d, best_d)
        best_s = np.where(closer, s, best_s)
        best_ring = np.where(closer, index, best_ring)
    return best_s.reshape(shape), best_ring.reshape(shape)


def _circle_arclength(r: Ring, point: ArrayLike) -> tuple[FloatArray, NDArray[np.int_]] | None:
    """:func:`boundary_arclength` of one point ``(2,)`` on a circle's one ring; else None.

    The same operations on floats (NumPy's ``arctan2`` of two floats is its
    array loop on one element), without the arrays a batch of points needs.
    """
    if isinstance(point, np.ndarray):
        if point.shape != (2,):
            return None
        x, y = point.tolist()
    elif isinstance(point, tuple) and len(point) == 2:
        x, y = float(point[0]), float(point[1])
    else:
        return None
    theta = wrap_angle_float(float(np.arctan2(y - r.center[1], x - r.center[0])))
    if r.reverse:
        theta = wrap_angle_float(-theta)
    return np.asarray(theta * r.radius), np.asarray(0)
