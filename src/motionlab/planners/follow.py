"""The shared exact boundary follower of the Bug family (one home for it).

Every Bug planner (Bug1, Bug2, Tangent Bug) composes the pieces below; none
of them steps along a boundary with a small fixed step.

Vocabulary
----------
Contour
    One closed boundary ring of one wall of a world (an obstacle ``0..n-1``
    or the world boundary ``-1``), parametrised by arc length ``s`` exactly as
    :mod:`motionlab.geometry.boundary` does: ``s`` increases with the
    forbidden region on the LEFT (counter-clockwise round a circle or a
    polygon's shell, clockwise round a hole or the world boundary).
Walk
    A walk along a contour from arc length ``s0`` in one direction,
    parametrised by the distance walked ``u >= 0`` (which is also the exact
    path length of the walk). ``direction = +1`` walks increasing ``s``
    (the robot *turns right* at a hit and keeps the obstacle on its left);
    ``direction = -1`` walks decreasing ``s`` (*turns left*, obstacle on the
    right, clockwise round a convex obstacle). :func:`turn_direction` maps
    ``'left'``/``'right'`` to the sign. A walk may go round more than once.
Piece
    The walk between two consecutive corners: a straight segment or a
    circular arc, with its ``u`` range. All exact queries are solved piece
    by piece in closed form.

Exact queries on a :class:`Walk` (all return walk distances ``u``)
-----------------------------------------------------------------
- ``walk.distance_to(s)``: where the walk reaches arc length ``s``;
  completing the loop is ``u = contour.length``.
- ``walk.meetings(a, b, u_max=..., after=...)``: every point where the walk
  meets the segment ``a -> b`` (the m-line), sorted by ``u``, with the
  segment parameter ``t``; grazes of an arc and whole collinear edges are
  reported too (a collinear overlap as its two end points).
- ``walk.closest_to(target, u_max=...)``: the point of the walked part
  closest to ``target``; exact (projection per edge, the radial point on
  arcs); ties go to the first along the walk.
- ``walk.first_within(target, radius, after=..., u_max=...)``: the first
  ``u`` at which the robot is within ``radius`` of ``target`` (closed form
  on segments and arcs). With ``radius = d_followed`` this is Tangent Bug's
  "d_reach < d_followed" test for a contact sensor.
- ``walk.first_where(predicate, ...)`` and ``walk.minimum_of(f, ...)``:
  generic scalar conditions/functions of the robot's position (vectorised
  over ``(N, 2)`` points), for Tangent Bug's range-sensor quantities that
  have no closed form. These sample each piece (arcs every
  ``max_angle``, segments ``per_edge`` times, corners always) and then refine
  the bracket found by bisection (``first_where``) or bounded Brent
  minimisation (``minimum_of``, :func:`scipy.optimize.minimize_scalar`) to
  ``1e-12`` relative. They find the first crossing / minimum that the
  sampling resolves; features narrower than the sampling can be missed, so
  prefer the exact queries where one exists.
- ``walk.samples(u0, u1)``: the walked path as points (arcs dense, every
  corner included) for drawing and free-space checks; its exact length is
  ``u1 - u0``.

Motion to goal
--------------
:func:`first_wall_hit` moves along a segment and returns the first entry
into any wall (:func:`motionlab.geometry.collision.first_wall`), with the contour and
arc length of the hit point. Tangency and sliding along an edge are not
hits (DESIGN.md section 7). :func:`heads_into` tells whether moving from a
boundary point toward a target enters that wall at once (the Bug leave test).

Example (Tangent Bug style boundary following with a contact sensor)
--------------------------------------------------------------------
>>> from motionlab.worlds import default_world
>>> world = default_world()
>>> hit = first_wall_hit(world, world.start, world.goal)
>>> walk = Walk(hit.contour, hit.s, turn_direction("right"))
>>> best = walk.closest_to(world.goal, u_max=walk.contour.length)
>>> round(best.distance, 6)
1.09902

References
----------
V. J. Lumelsky and A. A. Stepanov, "Path-planning strategies for a point
mobile automaton moving amidst unknown obstacles of arbitrary shape",
Algorithmica 2:403-430, 1987.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.errors import ParameterError
from motionlab.geometry.angles import angle_difference, wrap_angle_float
from motionlab.geometry.bisection import first_true
from motionlab.geometry.boundary import Ring, boundary_arclength, boundary_frame, rings
from motionlab.geometry.collision import first_wall
from motionlab.geometry.distance import segment_projection
from motionlab.geometry.intersect import first_entry
from motionlab.geometry.shapes import Region
from motionlab.worlds import World

__all__ = [
    "Contour",
    "Meeting",
    "Nearest",
    "Piece",
    "Walk",
    "WallHit",
    "contour_at",
    "first_local_minimum",
    "first_wall_hit",
    "heads_into",
    "turn_direction",
]

FloatArray = NDArray[np.float64]

# Arcs are drawn with at least one sample per this many radians.
ARC_STEP = math.pi / 90.0


def turn_direction(turn: str) -> int:
    """Walking sign for a turn direction: ``'left'`` -> ``-1``, ``'right'`` -> ``+1``.

    Turning left at a hit keeps the obstacle on the robot's right, which walks
    against the arc-length direction of :mod:`motionlab.geometry.boundary`.
    """
    if turn == "left":
        return -1
    if turn == "right":
        return 1
    raise ParameterError(f"turn: expected 'left' or 'right', got {turn!r}")


@dataclass(frozen=True, slots=True)
class Contour:
    """One closed boundary ring of one wall of a world.

    Parameters
    ----------
    wall : int
        Obstacle index, ``-1`` for the world boundary.
    ring_index : int
        Ring of that wall (0 = shell or circle, ``k >= 1`` = hole ``k - 1``).
    region : Circle, Polygon or Outside
    """

    wall: int
    ring_index: int
    region: Region
    # Looked up once: walks ask for them at every step (a cached lookup hashes the region).
    ring: Ring = field(init=False, repr=False, compare=False)
    """The :class:`~motionlab.geometry.boundary.Ring` walked."""
    length: float = field(init=False, repr=False, compare=False)
    """Exact length of the ring."""

    def __post_init__(self) -> None:
        ring = rings(self.region)[self.ring_index]
        object.__setattr__(self, "ring", ring)
        object.__setattr__(self, "length", ring.length)

    def point(self, s: ArrayLike) -> FloatArray:
        """Points ``(..., 2)`` at arc lengths ``s`` ``(...)``."""
        return boundary_frame(self.region, s, self.ring_index).point

    def arclength(self, points: ArrayLike) -> FloatArray:
        """Arc length ``(...)`` of the ring point nearest each of ``points`` ``(..., 2)``."""
        return boundary_arclength(self.region, points, self.ring_index)[0]


def contour_at(world: World, wall: int, point: ArrayLike) -> tuple[Contour, float]:
    """The contour of ``wall`` through (nearest to) ``point`` and the point's arc length."""
    region = world.wall(wall)
    s, ring = boundary_arclength(region, point)
    return Contour(wall, int(ring), region), float(s)


@dataclass(frozen=True, slots=True)
class Piece:
    """A segment or arc of a walk, for walk distances ``u0 <= u <= u1``.

    For an arc, the robot is at ``center + radius (cos th, sin th)`` with
    ``th = theta0 + omega (u - u0)`` (``|omega| = 1 / radius``).
    """

    u0: float
    u1: float
    start: FloatArray
    end: FloatArray
    center: FloatArray | None = None
    radius: float = 0.0
    theta0: float = 0.0
    omega: float = 0.0

    @property
    def is_arc(self) -> bool:
        """True for a circular arc."""
        return self.center is not None

    def point(self, u: ArrayLike) -> FloatArray:
        """Points ``(..., 2)`` at walk distances ``u`` ``(...)`` inside the piece."""
        u_arr = np.asarray(u, dtype=float)
        if self.center is not None and u_arr.ndim == 0:
            # One point: the same formula in floats (as boundary_frame does).
            angle = self.theta0 + self.omega * (float(u_arr) - self.u0)
            cx, cy = self.center.tolist()
            return np.array(
                [cx + self.radius * math.cos(angle), cy + self.radius * math.sin(angle)]
            )
        if self.center is not None:
            th = self.theta0 + self.omega * (u_arr - self.u0)
            return np.asarray(
                self.center + self.radius * np.stack([np.cos(th), np.sin(th)], axis=-1)
            )
        span = self.u1 - self.u0
        lam = (u_arr - self.u0) / span if span > 0 else np.zeros_like(u_arr)
        return np.asarray(self.start + lam[..., None] * (self.end - self.start))

    def sample_u(self, max_angle: float = ARC_STEP, per_edge: int = 1) -> FloatArray:
        """Walk distances sampling the piece, both ends included."""
        if self.center is not None:
            n = max(1, math.ceil((self.u1 - self.u0) * abs(self.omega) / max_angle))
        else:
            n = max(1, per_edge)
        return np.linspace(self.u0, self.u1, n + 1)


@dataclass(frozen=True, slots=True)
class Meeting:
    """A point where a walk meets a segment ``a + t (b - a)``."""

    u: float
    point: tuple[float, float]
    t: float


@dataclass(frozen=True, slots=True)
class Nearest:
    """The walk's point closest to a target, at walk distance ``u``."""

    u: float
    point: tuple[float, float]
    distance: float


@dataclass(frozen=True, slots=True)
class Walk:
    """A walk along ``contour`` from arc length ``s0`` in ``direction`` (+1 or -1).

    See the module docstring for the queries. ``u`` is the distance walked.
    """

    contour: Contour
    s0: float
    direction: int

    def __post_init__(self) -> None:
        if self.direction not in (-1, 1):
            raise ParameterError(f"direction: expected +1 or -1, got {self.direction!r}")

    @property
    def length(self) -> float:
        """Length of one full loop."""
        return self.contour.length

    def s_at(self, u: ArrayLike) -> FloatArray:
        """Arc length ``(...)`` reached after walking ``u`` ``(...)``."""
        return np.asarray(
            np.mod(self.s0 + self.direction * np.asarray(u, dtype=float), self.length)
        )

    def _s_at_float(self, u: float) -> float:
        """:meth:`s_at` of one distance, in floats (Python's ``%`` is NumPy's ``mod``)."""
        return (self.s0 + self.direction * u) % self.length

    def _circle_point(self, u: float) -> FloatArray:
        """:meth:`point` of one distance on a circle's ring, in scalar arithmetic."""
        x, y, _ = self.contour.ring.circle_point(self._s_at_float(u))
        return np.array([x, y])

    def point(self, u: ArrayLike) -> FloatArray:
        """Robot positions ``(..., 2)`` after walking ``u`` ``(...)``."""
        return self.contour.point(self.s_at(u))

    def tangent(self, u: ArrayLike) -> FloatArray:
        """Unit walking directions ``(..., 2)`` after walking ``u``."""
        frame = boundary_frame(self.contour.region, self.s_at(u), self.contour.ring_index)
        return np.asarray(self.direction * frame.tangent)

    def distance_to(self, s: float) -> float:
        """Walk distance in ``[0, length)`` at which arc length ``s`` is reached."""
        return float(np.mod(self.direction * (s - self.s0), self.length))

    # ----------------------------------------------------------------- pieces
    def pieces(self, u0: float, u1: float) -> list[Piece]:
        """The segments and arcs covering ``u0 <= u <= u1``, in walking order."""
        return list(self.iter_pieces(u0, u1))

    def iter_pieces(self, u0: float, u1: float) -> Iterator[Piece]:
        """:meth:`pieces`, made one by one as they are asked for.

        The forward searches stop at the first piece that answers: on a ring
        of many corners a search that ends near its start makes a few pieces,
        not the whole ring's.
        """
        if u1 < u0:
            raise ParameterError(f"walk: end distance {u1!r} is before the start {u0!r}")
        ring = self.contour.ring
        length = self.length
        if ring.vertices is None:
            yield from self._arc_pieces(ring, u0, u1)
            return
        corners_s = ring.vertex_arclengths()
        corners = ring.walk_vertices()
        # Walk distance of each corner in the first lap, in (0, length].
        first = np.mod(self.direction * (corners_s - self.s0), length)
        first = np.where(first <= 1e-12 * length, first + length, first)
        # Every corner of every lap met, in walking order (ties by corner index).
        laps = np.arange(math.floor(u0 / length), math.floor(u1 / length) + 1)
        at = (first[None, :] + laps[:, None] * length).ravel()
        index = np.tile(np.arange(len(first)), len(laps))
        met = (u0 < at) & (at < u1)
        order = np.lexsort((index[met], at[met]))
        points_u = [u0, *at[met][order].tolist(), u1]
        inner = corners[index[met][order]]
        ends = (self.point(u0), self.point(u1))
        last = len(points_u) - 1
        for k in range(last):
            if points_u[k + 1] - points_u[k] > 0 or last == 1:
                a = ends[0] if k == 0 else inner[k - 1]
                b = ends[1] if k + 1 == last else inner[k]
                yield Piece(points_u[k], points_u[k + 1], a, b)

    def _chunks(self, u0: float, u1: float, size: int = 32) -> Iterator[list[Piece]]:
        """:meth:`iter_pieces` in lists of ``size`` pieces, then twice as many, and so on."""
        pieces = self.iter_pieces(u0, u1)
        while chunk := list(itertools.islice(pieces, size)):
            yield chunk
            size *= 2

    def _arc_pieces(self, ring: Ring, u0: float, u1: float) -> list[Piece]:
        sign = -1.0 if ring.reverse else 1.0
        omega = sign * self.direction / ring.radius
        theta0 = sign * self._s_at_float(u0) / ring.radius
        center = np.asarray(ring.center, dtype=float)
        # One piece per lap, so that every angle occurs once in a piece.
        length = self.length
        cuts = [u0]
        k = math.floor(u0 / length) + 1
        while k * length < u1:
            cuts.append(k * length)
            k += 1
        cuts.append(u1)
        return [
            Piece(
                lo,
                hi,
                self._circle_point(lo),
                self._circle_point(hi),
                center=center,
                radius=ring.radius,
                theta0=theta0 + omega * (lo - u0),
                omega=omega,
            )
            for lo, hi in itertools.pairwise(cuts)
        ]

    def samples(self, u0: float, u1: float, *, max_angle: float = ARC_STEP) -> FloatArray:
        """Points ``(N, 2)`` along ``u0 <= u <= u1``: arcs dense, all corners, both ends."""
        parts = [p.point(p.sample_u(max_angle)) for p in self.pieces(u0, u1)]
        out = np.concatenate([parts[0], *(p[1:] for p in parts[1:])])
        return np.asarray(out)

    def _sample(
        self, pieces: list[Piece], max_angle: float, per_edge: int
    ) -> tuple[FloatArray, FloatArray]:
        """Walk distances sampling ``pieces`` (see :meth:`Piece.sample_u`) and their points."""
        if self.contour.ring.vertices is None:
            u = np.unique(np.concatenate([p.sample_u(max_angle, per_edge) for p in pieces]))
        else:
            # Every piece is a segment: Piece.sample_u's linspace for all at once.
            n = max(1, per_edge)
            lo = np.array([p.u0 for p in pieces])
            hi = np.array([p.u1 for p in pieces])
            grid = np.arange(n + 1)[None, :] * ((hi - lo) / n)[:, None] + lo[:, None]
            grid[:, -1] = hi
            u = np.unique(grid)
        return u, self.point(u)

    # --------------------------------------------------------------- queries
    def meetings(
        self,
        a: ArrayLike,
        b: ArrayLike,
        *,
        u_max: float | None = None,
        after: float = 0.0,
        tol: float | None = None,
    ) -> list[Meeting]:
        """Every point with ``after < u <= u_max`` where the walk meets segment ``a -> b``.

        Parameters
        ----------
        a, b : (2,) array_like
            The segment (the m-line from start to goal).
        u_max : float, optional
            Walk distance to look up to; one loop by default.
        after : float
            Meetings at ``u <= after + tol`` are left out (e.g. the hit point).
        tol : float, optional
            Length tolerance; ``1e-9`` times the loop length by default.

        Returns
        -------
        list of Meeting
            Sorted by ``u``, duplicates at corners merged.
        """
        a = np.asarray(a, dtype=float)
        b = np.asarray(b, dtype=float)
        u_max = self.length if u_max is None else u_max
        tol = 1e-9 * max(self.length, 1.0) if tol is None else tol
        found: list[Meeting] = []
        for piece in self.pieces(after, u_max):
            for u, t in _piece_segment_meetings(piece, a, b, tol):
                if after + tol < u <= u_max + tol:
                    p = piece.point(np.array(u))
                    found.append(Meeting(float(u), (float(p[0]), float(p[1])), float(t)))
        found.sort(key=lambda m: m.u)
        merged: list[Meeting] = []
        for m in found:
            if not merged or m.u - merged[-1].u > tol:
                merged.append(m)
        return merged

    def closest_to(
        self, target: ArrayLike, *, u_max: float | None = None, u_min: float = 0.0
    ) -> Nearest:
        """The point of the walk on ``[u_min, u_max]`` closest to ``target``.

        Exact: the projection on each edge, the radial point (or an end) on
        each arc. Ties (within ``1e-10`` of the loop length) go to the first
        point along the walk.
        """
        g = np.asarray(target, dtype=float)
        u_max = self.length if u_max is None else u_max
        candidates: list[tuple[float, float]] = []
        for piece in self.pieces(u_min, u_max):
            candidates.extend(_piece_nearest(piece, g))
        u_arr = np.array([c[0] for c in candidates])
        if self.contour.ring.vertices is not None:
            # A polygon's points come from one formula, vectorised or not.
            pts = self.point(u_arr).reshape(-1, 2)
        else:
            pts = (
                np.stack([self._piece_point(u) for u in u_arr]) if len(u_arr) else np.empty((0, 2))
            )
        d = np.linalg.norm(pts - g, axis=1)
        tie = 1e-10 * max(self.length, 1.0)
        ok = d <= d.min() + tie
        k = int(np.flatnonzero(ok)[np.argmin(u_arr[ok])])
        return Nearest(float(u_arr[k]), (float(pts[k, 0]), float(pts[k, 1])), float(d[k]))

    def _piece_point(self, u: float) -> FloatArray:
        return self.point(np.array(u))

    def first_within(
        self,
        target: ArrayLike,
        radius: float,
        *,
        after: float = 0.0,
        u_max: float | None = None,
    ) -> float | None:
        """First walk distance ``u`` in ``[after, u_max]`` with ``|x(u) - target| <= radius``.

        Closed form: a quadratic on segments, a circle-circle intersection on
        arcs. ``None`` when the walk stays farther away.
        """
        g = np.asarray(target, dtype=float)
        u_max = self.length if u_max is None else u_max
        for pieces in self._chunks(after, u_max):
            if self.contour.ring.vertices is not None and radius >= 0:
                # Segments only: the closed form runs on the pieces that come within
                # the radius (their distance to the target, with a rounding margin).
                a = np.array([p.start for p in pieces])
                b = np.array([p.end for p in pieces])
                _, foot = segment_projection(g, a, b)
                gap = np.hypot(foot[:, 0] - g[0], foot[:, 1] - g[1])
                near = np.flatnonzero(gap <= radius * (1 + 1e-9) + 1e-12 * self.length)
                pieces = [pieces[k] for k in near.tolist()]
            for piece in pieces:
                u = _piece_first_within(piece, g, radius)
                if u is not None:
                    return u
        return None

    def first_where(
        self,
        predicate: Callable[[FloatArray], NDArray[np.bool_]],
        *,
        after: float = 0.0,
        u_max: float | None = None,
        max_angle: float = ARC_STEP,
        per_edge: int = 16,
        rtol: float = 1e-12,
    ) -> float | None:
        """First ``u`` in ``[after, u_max]`` where ``predicate(points (N, 2)) -> (N,) bool`` holds.

        Samples each piece (see the module docstring), then bisects the first
        bracket where the predicate turns true to ``rtol`` times the loop length.
        """
        u_max = self.length if u_max is None else u_max
        for pieces in self._chunks(after, u_max):
            u, pts = self._sample(pieces, max_angle, per_edge)
            ok = np.asarray(predicate(pts), dtype=bool)
            if ok.any():
                break
        else:
            return None
        k = int(np.argmax(ok))
        if k == 0:
            # (a later chunk's first sample is the one before's last, where it failed)
            return float(u[0])
        return first_true(
            lambda mid: bool(np.asarray(predicate(self.point(np.array([mid]))))[0]),
            float(u[k - 1]),
            float(u[k]),
            rtol * max(self.length, 1.0),
        )

    def minimum_of(
        self,
        f: Callable[[FloatArray], FloatArray],
        *,
        after: float = 0.0,
        u_max: float | None = None,
        max_angle: float = ARC_STEP,
        per_edge: int = 16,
        refine: int = 8,
    ) -> tuple[float, float]:
        """``(u, f(x(u)))`` minimising ``f(points (N, 2)) -> (N,)`` over ``[after, u_max]``.

        Samples each piece, then refines the ``refine`` lowest sampled local
        minima with bounded Brent minimisation; ties go to the first sample
        along the walk.
        """
        from scipy.optimize import minimize_scalar

        u_max = self.length if u_max is None else u_max
        u, pts = self._sample(self.pieces(after, u_max), max_angle, per_edge)
        values = np.asarray(f(pts), dtype=float)
        k = int(np.argmin(values))
        best_u, best_v = float(u[k]), float(values[k])
        # Refine every sampled local minimum (the lowest few): near-ties on
        # different pieces are common (e.g. equal distances to two edges).
        padded = np.concatenate([[np.inf], values, [np.inf]])
        local = np.flatnonzero((values <= padded[:-2]) & (values <= padded[2:]))
        for j in local[np.argsort(values[local])][:refine]:
            lo, hi = float(u[max(j - 1, 0)]), float(u[min(j + 1, len(u) - 1)])
            if hi <= lo:
                continue
            # In the bracket's own coordinate t = u - lo: SciPy's bounded
            # Brent also stops within sqrt(eps) |x| of the minimum, which at
            # a kink of f (a target on the walk, a corner) is an error in the
            # value of sqrt(eps) |u| -- 1e-7 at u = 10 -- but only
            # sqrt(eps) (hi - lo) in this coordinate.
            res = minimize_scalar(
                lambda t, lo=lo: float(np.asarray(f(self.point(np.array([lo + t]))))[0]),
                bounds=(0.0, hi - lo),
                method="bounded",
                options={"xatol": 1e-12 * max(self.length, 1.0)},
            )
            if float(res.fun) < best_v:
                best_u, best_v = lo + float(res.x), float(res.fun)
        return best_u, best_v


# ------------------------------------------------------------ piece kernels
def _cross(p: FloatArray, q: FloatArray) -> float:
    return float(p[0] * q[1] - p[1] * q[0])


def _arc_u(piece: Piece, theta: float) -> list[float]:
    """Every walk distance in an arc piece at which the robot is at angle ``theta``.

    A full-lap piece meets its start angle twice (at both ends).
    """
    turn = wrap_angle_float((theta - piece.theta0) * math.copysign(1.0, piece.omega))
    lap = 2.0 * math.pi / abs(piece.omega)
    tol = 1e-12 * max(lap, 1.0)
    out = []
    for k in (-1, 0, 1):
        u = piece.u0 + turn / abs(piece.omega) + k * lap
        if piece.u0 - tol <= u <= piece.u1 + tol:
            out.append(min(max(u, piece.u0), piece.u1))
    return out


def _piece_segment_meetings(
    piece: Piece, a: FloatArray, b: FloatArray, tol: float
) -> list[tuple[float, float]]:
    """``(u, t)`` of every meeting of ``piece`` with segment ``a + t (b - a)``, t in [0, 1]."""
    d = b - a
    dd = float(d @ d)
    out: list[tuple[float, float]] = []
    if dd == 0:
        return out
    if piece.center is not None:
        f = a - piece.center
        qb = float(f @ d)
        qc = float(f @ f) - piece.radius**2
        disc = qb * qb - dd * qc
        if disc < -tol * tol * dd:
            return out
        root = math.sqrt(max(disc, 0.0))
        for t in {(-qb - root) / dd, (-qb + root) / dd}:
            if -tol <= t * math.sqrt(dd) and (t - 1) * math.sqrt(dd) <= tol:
                q = a + t * d - piece.center
                for u in _arc_u(piece, math.atan2(q[1], q[0])):
                    out.append((u, min(max(t, 0.0), 1.0)))
        return out
    e = piece.end - piece.start
    span = piece.u1 - piece.u0
    denom = _cross(e, d)
    w = a - piece.start
    if abs(denom) > 1e-14 * math.sqrt(dd) * max(span, 1e-300):
        lam = _cross(w, d) / denom
        t = _cross(w, e) / denom
        if -1e-12 <= lam <= 1 + 1e-12 and -1e-12 <= t <= 1 + 1e-12:
            out.append((piece.u0 + min(max(lam, 0.0), 1.0) * span, min(max(t, 0.0), 1.0)))
        return out
    if abs(_cross(w, d)) > tol * math.sqrt(dd):
        return out
    # Collinear: the overlap's two ends.
    t_start = float((piece.start - a) @ d) / dd
    t_end = float((piece.end - a) @ d) / dd
    lo, hi = max(min(t_start, t_end), 0.0), min(max(t_start, t_end), 1.0)
    if lo > hi:
        return out
    for t in (lo, hi):
        q = a + t * d
        lam = float((q - piece.start) @ e) / float(e @ e) if span > 0 else 0.0
        out.append((piece.u0 + min(max(lam, 0.0), 1.0) * span, t))
    return out


def _piece_nearest(piece: Piece, g: FloatArray) -> list[tuple[float, float]]:
    """Candidate ``(u, 0)`` minimisers of the distance to ``g`` on ``piece``."""
    cands = [piece.u0, piece.u1]
    if piece.center is not None:
        w = g - piece.center
        if float(np.hypot(*w)) > 0:
            cands.extend(_arc_u(piece, math.atan2(w[1], w[0])))
    else:
        e = piece.end - piece.start
        ee = float(e @ e)
        if ee > 0:
            lam = min(max(float((g - piece.start) @ e) / ee, 0.0), 1.0)
            cands.append(piece.u0 + lam * (piece.u1 - piece.u0))
    return [(u, 0.0) for u in sorted(cands)]


def _piece_first_within(piece: Piece, g: FloatArray, radius: float) -> float | None:
    """First ``u`` of ``piece`` with ``|x(u) - g| <= radius``, closed form."""
    if radius < 0:
        return None
    p0 = piece.point(np.array(piece.u0))
    if float(np.hypot(*(p0 - g))) <= radius:
        return piece.u0
    if piece.center is not None:
        w = g - piece.center
        dist_c = float(np.hypot(*w))
        r = piece.radius
        if dist_c == 0:
            return None  # every point is at distance r > radius
        # The half-angle of the circle's chord inside the disk (g, radius):
        # sin^2(alpha / 2) = (radius^2 - (dist_c - r)^2) / (4 r dist_c), with the
        # difference of squares factored. The law of cosines' form
        # (r^2 + dist_c^2 - radius^2) / (2 r dist_c) loses a radius near the
        # tolerance (radius^2 ~ 4e-16) to the rounding of r^2 (~1e-16 r^2).
        off = abs(dist_c - r)
        if off > radius:
            return None
        half = (radius - off) * (radius + off) / (4 * r * dist_c)
        alpha = 2 * math.asin(min(math.sqrt(half), 1.0))
        phi = math.atan2(w[1], w[0])
        # Angle from the direction of g, in [-pi, pi), at the piece's start.
        delta = float(angle_difference(phi, piece.theta0))
        if piece.omega > 0:
            target = -alpha if delta < -alpha else 2 * math.pi - alpha
            du = (target - delta) / piece.omega
        else:
            target = alpha if delta > alpha else alpha - 2 * math.pi
            du = (target - delta) / piece.omega
        u = piece.u0 + du
        return u if u <= piece.u1 else None
    e = piece.end - piece.start
    ee = float(e @ e)
    if ee == 0:
        return None
    f = piece.start - g
    qb = float(f @ e)
    # qb^2 - ee (|f|^2 - radius^2) in Lagrange's form ee radius^2 - (f x e)^2:
    # the difference of squares cancels catastrophically for a radius near
    # the tolerance (a goal 1e-9 off an edge 4 long: qb^2 ~ 64 rounds by
    # 1e-14, more than the 6e-15 the disc is), and no crossing was found.
    disc = ee * radius * radius - (f[0] * e[1] - f[1] * e[0]) ** 2
    if disc < 0:
        return None
    lam = (-qb - math.sqrt(disc)) / ee
    if 0 <= lam <= 1:
        return piece.u0 + lam * (piece.u1 - piece.u0)
    return None


# ------------------------------------------------------------ motion to goal
@dataclass(frozen=True, slots=True)
class WallHit:
    """The first entry of a segment ``a + t (b - a)`` into a wall."""

    t: float
    point: tuple[float, float]
    wall: int
    contour: Contour
    s: float


def first_wall_hit(world: World, a: ArrayLike, b: ArrayLike) -> WallHit | None:
    """The first point where the segment ``a -> b`` enters any wall of ``world``.

    :func:`motionlab.geometry.collision.first_wall` with the contour and arc
    length of the hit point. Tangency (a graze) and sliding along an edge are
    not hits; the depth tolerance is ``1e-9 * world.scale``. Returns ``None``
    for a free segment.
    """
    entry = first_wall(world, a, b)
    if entry is None:
        return None
    region = world.wall(entry.wall)
    s, ring = boundary_arclength(region, entry.point)
    return WallHit(
        entry.t, entry.point, entry.wall, Contour(entry.wall, int(ring), region), float(s)
    )


def heads_into(world: World, wall: int, point: ArrayLike, target: ArrayLike) -> bool:
    """True when moving from ``point`` (on ``wall``) toward ``target`` enters ``wall`` at once.

    "At once" means within ``1e-8 * world.scale`` of ``point``; a later entry
    into the same wall is a new hit, not a blocked direction.
    """
    p = np.asarray(point, dtype=float)
    g = np.asarray(target, dtype=float)
    span = float(np.hypot(*(g - p)))
    if span == 0:
        return False
    crossing = first_entry(world.wall(wall), p, g, tol=1e-9 * world.scale)
    return crossing is not None and crossing.t * span <= 1e-8 * world.scale


def first_local_minimum(
    walk: Walk, target: ArrayLike, *, after: float = 0.0, u_max: float | None = None
) -> float | None:
    """First ``u`` in ``[after, u_max]`` where the distance to ``target`` stops decreasing.

    Closed form per piece: on a segment the foot of the perpendicular (or the
    piece's start when the distance already grows there); on an arc the
    radial point toward ``target``. Tangent Bug's sliding motion-to-goal ends
    here (Kamon, Rivlin & Rimon 1998: the local minimum of the heuristic).
    ``None`` when the distance decreases all the way to ``u_max``.
    """
    g = np.asarray(target, dtype=float)
    u_max = walk.length if u_max is None else u_max
    tol = 1e-12 * max(walk.length, 1.0)
    for piece in walk.iter_pieces(after, u_max):
        if piece.center is not None:
            w = g - piece.center
            phi = math.atan2(w[1], w[0])
            # d/du |x - g|^2 has the sign of omega * sin(theta - phi).
            if piece.omega * math.sin(piece.theta0 - phi) > tol:
                return piece.u0
            found = _arc_u(piece, phi)
            if found:
                return found[0]
            continue
        e = piece.end - piece.start
        ee = float(e @ e)
        if ee == 0:
            continue
        if float((piece.start - g) @ e) > tol * math.sqrt(ee):
            return piece.u0
        lam = float((g - piece.start) @ e) / ee
        if lam < 1:
            return piece.u0 + max(lam, 0.0) * (piece.u1 - piece.u0)
    return None
