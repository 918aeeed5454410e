"""Obstacle functions ``beta_i`` for circles, star-shaped polygons and the outer boundary.

A navigation function on a star world needs, for each obstacle ``O_i``, a
function that is negative inside, zero exactly on the boundary, positive in
free space and smooth there (Rimon & Koditschek 1992, sec. III); for the outer
boundary the sign is flipped (positive inside the workspace).

Why R-functions of *segments*, not of half-planes
-------------------------------------------------
A product of the edges' half-plane functions vanishes on the edges' whole
extended lines, which cross free space. Rvachev's conjunction of the
half-planes themselves, ``x ^ y = x + y - sqrt(x^2 + y^2)`` folded over the
edges, is zero exactly on the boundary but keeps a kink wherever an
intermediate zero set (an extended edge of the partial intersection) meets the
next edge's line -- for a convex quadrilateral with non-parallel opposite edges
that point lies in free space. So this module folds the conjunction over the
edges' *segment* functions instead (Rvachev's trimmed segments, as in
Biswas & Shapiro's approximate distance fields): for the segment of length
``2 r``, midpoint ``c``, with ``f`` the signed distance to its line and
``t = (r^2 - |q - c|^2) / (2 r)``,

.. math::

    \\phi = \\sqrt{f^2 + \\left(\\tfrac{1}{2}(\\sqrt{t^2 + f^4} - t)\\right)^2},

which is ``>= 0`` and zero exactly on the segment. The conjunction
``w = phi_1 ^ phi_2 ^ ...`` of non-negative terms is zero exactly on the union
of the segments (the polygon's boundary), and it is non-smooth only where two
of its arguments vanish together: at the vertices, which lie on the boundary.
Away from the boundary ``w`` is analytic; next to an edge's interior it equals
the distance to the edge to first order (its gradient on the edge is the unit
normal), so it is analytic up to the boundary from either side. The sign comes
from the exact inside test: ``beta = +w`` outside an obstacle, ``-w`` inside
(flipped for the outer boundary); ``beta`` is continuous, and ``w``'s
smoothness is what the navigation function uses (it only ever evaluates the
closure of free space). The conjunction is evaluated as ``2 x y / (x + y +
sqrt(x^2 + y^2))`` and the segment term's ``sqrt(t^2 + f^4) - t`` as
``f^4 / (sqrt(t^2 + f^4) + t)`` when ``t > 0``: the same functions, without
cancellation next to the boundary.

Cost of exactness: the vertices are kinks of ``beta`` (no Hessian there), and
``beta`` is only a first-order distance. Squircles or smoothed polygons would
be smooth at the corners but move the zero set off the true boundary.

Circles and disk boundaries use ``beta = +-(|q - c|^2 - r^2) / (2 r)``, analytic,
with unit gradient on the circle. Every ``beta`` is in units of length.

References
----------
.. [1] E. Rimon and D. E. Koditschek, "Exact robot navigation using artificial
   potential functions", IEEE Trans. Robotics and Automation 8(5) (1992) 501-518,
   doi:10.1109/70.163777.
.. [2] V. L. Rvachev, T. I. Sheiko, "R-functions in boundary value problems in
   mechanics", Applied Mechanics Reviews 48(4) (1995) 151-188, doi:10.1115/1.3005099.
.. [3] A. Biswas and V. Shapiro, "Approximate distance fields with non-vanishing
   gradients", Graphical Models 66(3) (2004) 133-159, doi:10.1016/j.gmod.2004.01.003.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.errors import ParameterError
from motionlab.fields.star.jet import (
    AnyJet,
    Jet,
    PointJet,
    coordinates,
    point_coordinates,
    stack_chunks,
)
from motionlab.geometry.distance import segment_projection

__all__ = [
    "ALPHAS",
    "CircleFunction",
    "ObstacleFunction",
    "PolygonFunction",
    "conjoin_at",
    "drop_collinear",
    "edge_constants",
    "free_rosettes",
    "inside_ring",
    "monotone_polygon",
    "r_conjunction",
    "radial_slope",
    "rosettes",
    "segment_at",
    "segment_functions",
    "wall_jets",
]

FloatArray = NDArray[np.float64]

# Points per pass of :func:`wall_jets`: its arrays are points by edges, and in
# chunks of this many points they stay in the processor's cache.
WALL_CHUNK = 2048
# Elements (edges times points) per block of :func:`segment_functions`: its few dozen
# temporaries are edges by points, and in blocks of about this many they fit in the cache.
SEGMENT_BLOCK = 6144


def segment_functions(points: FloatArray, a: FloatArray, b: FloatArray, second: bool) -> Jet:
    """Rvachev's trimmed-segment functions of the segments ``a[k] b[k]`` at ``points (..., 2)``.

    Returns a jet of shape ``(E, ...)``, segment first: ``>= 0``, zero exactly on
    segment ``k`` (row ``k`` is a contiguous array over the points).
    The derivatives are written in the segment's own variables ``(f, t)``
    (``grad f = n`` constant, ``grad t = -(q - c) / r``, ``Hess t = -I / r``),
    all segments at once: with ``R = sqrt(t^2 + f^4)`` and ``tau = R - t``,
    ``tau_f = 2 f^3 / R``, ``tau_t = -tau / R``, ``tau_ff = 6 f^2 / R - 4 f^6 / R^3``,
    ``tau_ft = -2 f^3 t / R^3``, ``tau_tt = f^4 / R^3``, and
    ``phi^2 = f^2 + tau^2 / 4``.

    The points are evaluated a block at a time into the rows of the result, about
    ``SEGMENT_BLOCK`` edges by points (256 points of 24 edges): each block's few
    dozen temporaries then stay in the processor's cache, the same numbers about
    1.5 times as fast.
    """
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])

    def per_edge(v: FloatArray) -> FloatArray:
        return np.ascontiguousarray(v).reshape(-1, 1)

    edges = _SegmentEdges(
        per_edge(d[:, 0] / length),
        per_edge(d[:, 1] / length),
        per_edge(0.5 * length),
        per_edge(0.5 * (a[:, 0] + b[:, 0])),
        per_edge(0.5 * (a[:, 1] + b[:, 1])),
        per_edge(a[:, 0]),
        per_edge(a[:, 1]),
    )
    shape = points.shape[:-1]
    flat = points.reshape(-1, 2)
    size = max(16, SEGMENT_BLOCK // max(len(a), 1))
    if len(flat) <= size:
        arrays = _segment_block(flat, edges, second)
    else:
        arrays = tuple(np.empty((len(a), len(flat))) for _ in range(6 if second else 3))
        for lo in range(0, len(flat), size):
            part = _segment_block(flat[lo : lo + size], edges, second)
            for target, value in zip(arrays, part, strict=True):
                target[:, lo : lo + size] = value
    return Jet(*(v.reshape((len(a), *shape)) for v in arrays))


@dataclass(frozen=True, slots=True)
class _SegmentEdges:
    """The per-edge constants of :func:`segment_functions`, columns ``(E, 1)``: the unit
    direction ``u``, the half-length ``r``, the midpoint ``c`` and the start ``a``."""

    ux: FloatArray
    uy: FloatArray
    r: FloatArray
    cx: FloatArray
    cy: FloatArray
    ax: FloatArray
    ay: FloatArray


def _segment_block(
    points: FloatArray, edges: _SegmentEdges, second: bool
) -> tuple[FloatArray, ...]:
    """:func:`segment_functions` at flat ``points (K, 2)``: ``(phi, gx, gy)`` and, with
    ``second``, ``(hxx, hxy, hyy)``, each ``(E, K)``."""
    ux, uy, r, cx, cy = edges.ux, edges.uy, edges.r, edges.cx, edges.cy
    px, py = points[:, 0], points[:, 1]
    # f: signed distance to the line (n = (-uy, ux)); t: the trimming disk.
    f = (py - edges.ay) * ux - (px - edges.ax) * uy
    ex, ey = px - cx, py - cy
    t = (r * r - ex * ex - ey * ey) / (2.0 * r)
    f2 = f * f
    f4 = f2 * f2
    big_r = np.sqrt(t * t + f4)
    tau = np.where(t > 0, f4 / (big_r + t), big_r - t)
    phi = np.sqrt(f2 + 0.25 * tau * tau)
    tau_f = 2.0 * f * f2 / big_r
    tau_t = -tau / big_r
    phi_f = (f + 0.25 * tau * tau_f) / phi
    phi_t = 0.25 * tau * tau_t / phi
    nx, ny = -uy, ux
    tx, ty = -ex / r, -ey / r
    gx = phi_f * nx + phi_t * tx
    gy = phi_f * ny + phi_t * ty
    if not second:
        return phi, gx, gy
    r3 = big_r * big_r * big_r
    tau_ff = 6.0 * f2 / big_r - 4.0 * f4 * f2 / r3
    tau_ft = -2.0 * f * f2 * t / r3
    tau_tt = f4 / r3
    two_phi = 2.0 * phi
    p_ff = (2.0 + 0.5 * (tau_f * tau_f + tau * tau_ff) - 2.0 * phi_f * phi_f) / two_phi
    p_ft = (0.5 * (tau_f * tau_t + tau * tau_ft) - 2.0 * phi_f * phi_t) / two_phi
    p_tt = (0.5 * (tau_t * tau_t + tau * tau_tt) - 2.0 * phi_t * phi_t) / two_phi
    ht = -phi_t / r
    hxx = p_ff * nx * nx + 2.0 * p_ft * nx * tx + p_tt * tx * tx + ht
    hxy = p_ff * nx * ny + p_ft * (nx * ty + tx * ny) + p_tt * tx * ty
    hyy = p_ff * ny * ny + 2.0 * p_ft * ny * ty + p_tt * ty * ty + ht
    return phi, gx, gy, hxx, hxy, hyy


def r_conjunction(a: Jet, b: Jet, alpha: float = 0.0) -> Jet:
    """Rvachev's ``R_alpha`` conjunction ``(a + b - sqrt(a^2 + b^2 - 2 alpha a b)) / (1 + alpha)``,
    as ``2 a b / (a + b + sqrt(a^2 + b^2 - 2 alpha a b))``.

    ``0`` where either is ``0`` (with undefined derivatives where both are);
    ``alpha = 0`` is ``R_0``, and ``alpha -> 1`` tends to ``min(a, b)``.
    """
    root = a.square() + b.square()
    if alpha != 0.0:
        root = root - a * b * (2.0 * alpha)
    c = (a * b * 2.0) / (a + b + root.sqrt())
    value = np.where((a.v == 0) | (b.v == 0), 0.0, c.v)
    return Jet(value, c.gx, c.gy, c.hxx, c.hxy, c.hyy)


def _conjoin(a: Jet, b: Jet, alpha: FloatArray, second: bool) -> Jet:
    """:func:`r_conjunction` with a per-column ``alpha``, its derivatives in closed form.

    The value is computed in the same floating-point order as
    :func:`r_conjunction` (so it is the same number); the derivatives come from
    the conjunction's partials, ``c = N / S`` with ``N = 2 a b``,
    ``S = a + b + R`` and ``R = sqrt(a^2 + b^2 - 2 alpha a b)``: differentiating
    ``c S = N`` once and twice gives ``c_a = (N_a - c S_a) / S``,
    ``c_aa = -(2 c_a S_a + c R_aa) / S``,
    ``c_ab = (2 - c_a S_b - c_b S_a - c R_ab) / S``, with ``R_a = (a - alpha b) / R``,
    ``R_aa = (1 - R_a^2) / R`` and ``R_ab = -(alpha + R_a R_b) / R``. The chain rule
    then needs a handful of array operations instead of the dozens a generic
    jet expression costs.
    """
    av, bv = a.v, b.v
    ab = av * bv
    big_r = np.sqrt(av * av + bv * bv - ab * (2.0 * alpha))
    inv = 1.0 / ((av + bv) + big_r)
    c = (ab * 2.0) * inv
    value = np.where((av == 0) | (bv == 0), 0.0, c)
    r_a, r_b = (av - alpha * bv) / big_r, (bv - alpha * av) / big_r
    s_a, s_b = 1.0 + r_a, 1.0 + r_b
    c_a, c_b = (2.0 * bv - c * s_a) * inv, (2.0 * av - c * s_b) * inv
    gx = c_a * a.gx + c_b * b.gx
    gy = c_a * a.gy + c_b * b.gy
    if not second:
        return Jet(value, gx, gy)
    assert a.hxx is not None and a.hxy is not None and a.hyy is not None
    assert b.hxx is not None and b.hxy is not None and b.hyy is not None
    c_aa = -(2.0 * c_a * s_a + c * (1.0 - r_a * r_a) / big_r) * inv
    c_bb = -(2.0 * c_b * s_b + c * (1.0 - r_b * r_b) / big_r) * inv
    c_ab = (2.0 - c_a * s_b - c_b * s_a + c * (alpha + r_a * r_b) / big_r) * inv
    return Jet(
        value,
        gx,
        gy,
        c_a * a.hxx
        + c_b * b.hxx
        + c_aa * a.gx * a.gx
        + 2.0 * c_ab * a.gx * b.gx
        + c_bb * b.gx * b.gx,
        c_a * a.hxy
        + c_b * b.hxy
        + c_aa * a.gx * a.gy
        + c_ab * (a.gx * b.gy + a.gy * b.gx)
        + c_bb * b.gx * b.gy,
        c_a * a.hyy
        + c_b * b.hyy
        + c_aa * a.gy * a.gy
        + 2.0 * c_ab * a.gy * b.gy
        + c_bb * b.gy * b.gy,
    )


# A bound on the rounding error of a 2 x 2 orientation determinant, relative to the sum
# of its two products' magnitudes: Shewchuk's (3 + 16 eps) eps, with a margin.
ORIENT_BOUND = 1e-15
# One edge's constants as segment_functions computes them: (a_x, a_y, u_x, u_y, r, c_x, c_y).
Edge = tuple[float, float, float, float, float, float, float]


def inside_ring(ring: tuple[tuple[float, float], ...], x: float, y: float) -> bool | None:
    """Whether ``(x, y)`` is strictly inside the closed ring ``((x, y), ...)``, by the
    winding number, each orientation's sign certified by a floating-point error bound
    (Shewchuk's ``orient2d`` filter, ``ORIENT_BOUND``); None when a sign is too close
    to call (a point on or within rounding of the ring, or level with a vertex): then
    only an exact predicate (GEOS's) decides, and otherwise this one gives its answer.
    """
    winding = 0
    ax, ay = ring[-1]
    for bx, by in ring:
        if ay == y or by == y:
            return None
        if (ay < y) != (by < y):
            left = (bx - ax) * (y - ay)
            right = (by - ay) * (x - ax)
            cross = left - right
            if abs(cross) <= ORIENT_BOUND * (abs(left) + abs(right)):
                return None
            if ay < y and cross > 0:
                winding += 1
            elif ay > y and cross < 0:
                winding -= 1
        ax, ay = bx, by
    return winding != 0


def edge_constants(a: FloatArray, b: FloatArray) -> tuple[Edge, ...]:
    """The per-edge constants of :func:`segment_functions` for the segments ``a[k] b[k]``,
    by the same array operations (so :func:`segment_at` uses the same numbers)."""
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])
    columns = (
        a[:, 0],
        a[:, 1],
        d[:, 0] / length,
        d[:, 1] / length,
        0.5 * length,
        0.5 * (a[:, 0] + b[:, 0]),
        0.5 * (a[:, 1] + b[:, 1]),
    )
    return tuple(zip(*(c.tolist() for c in columns), strict=True))


def segment_at(px: float, py: float, edge: Edge) -> tuple[float, float, float]:
    """:func:`segment_functions` (first order) at one point ``(px, py)`` for one edge:
    ``(phi, d phi/dx, d phi/dy)``, the same floating-point operations on Python floats.

    Raises ZeroDivisionError on the segment itself (where NumPy gives NaN).
    """
    ax, ay, ux, uy, r, cx, cy = edge
    f = (py - ay) * ux - (px - ax) * uy
    ex, ey = px - cx, py - cy
    t = (r * r - ex * ex - ey * ey) / (2.0 * r)
    f2 = f * f
    f4 = f2 * f2
    big_r = math.sqrt(t * t + f4)
    tau = f4 / (big_r + t) if t > 0 else big_r - t
    phi = math.sqrt(f2 + 0.25 * tau * tau)
    tau_f = 2.0 * f * f2 / big_r
    tau_t = -tau / big_r
    phi_f = (f + 0.25 * tau * tau_f) / phi
    phi_t = 0.25 * tau * tau_t / phi
    tx, ty = -ex / r, -ey / r
    return phi, phi_f * -uy + phi_t * tx, phi_f * ux + phi_t * ty


def conjoin_at(
    a: tuple[float, float, float], b: tuple[float, float, float], alpha: float
) -> tuple[float, float, float]:
    """:func:`_conjoin` (first order) at one point, on ``(value, d/dx, d/dy)`` triples:
    the same floating-point operations on Python floats.

    Raises ZeroDivisionError where both arguments are 0 (a vertex).
    """
    av, agx, agy = a
    bv, bgx, bgy = b
    ab = av * bv
    big_r = math.sqrt(av * av + bv * bv - ab * (2.0 * alpha))
    inv = 1.0 / ((av + bv) + big_r)
    c = (ab * 2.0) * inv
    value = 0.0 if av == 0 or bv == 0 else c
    r_a, r_b = (av - alpha * bv) / big_r, (bv - alpha * av) / big_r
    s_a, s_b = 1.0 + r_a, 1.0 + r_b
    c_a, c_b = (2.0 * bv - c * s_a) * inv, (2.0 * av - c * s_b) * inv
    return value, c_a * agx + c_b * bgx, c_a * agy + c_b * bgy


def _rows(jet: Jet, lo: int, hi: int, drop: bool = False) -> Jet:
    """Rows ``lo:hi`` of a jet laid out segment (or polygon) first, as views;
    ``drop``: the one row ``lo`` without its leading axis."""

    def pick(a: FloatArray | None) -> FloatArray | None:
        return None if a is None else (a[lo] if drop else a[lo:hi])

    v, gx, gy = pick(jet.v), pick(jet.gx), pick(jet.gy)
    assert v is not None and gx is not None and gy is not None
    return Jet(v, gx, gy, pick(jet.hxx), pick(jet.hxy), pick(jet.hyy))


@dataclass(frozen=True, slots=True)
class _EdgeLayout:
    """Every edge of several polygons, slot by slot: row ``offsets[k] + j`` is edge ``k``
    of the ``j``-th polygon in ``order`` (polygons sorted by edge count, most first),
    so that each fold step of :func:`_polygon_jets` reads contiguous rows."""

    a: FloatArray
    b: FloatArray
    order: NDArray[np.intp]
    live: tuple[int, ...]
    offsets: tuple[int, ...]
    alphas: FloatArray


@functools.lru_cache(maxsize=256)
def _edge_layout(polygons: tuple[PolygonFunction, ...]) -> _EdgeLayout:
    """The :class:`_EdgeLayout` of a tuple of polygons (they are immutable: one per tuple)."""
    counts = np.array([len(p.vertices) for p in polygons])
    order = np.argsort(-counts, kind="stable").astype(np.intp)
    rings = [polygons[j].vertices for j in order]
    live = tuple(int(np.sum(counts > k)) for k in range(int(counts.max())))
    offsets = tuple(int(x) for x in np.concatenate([[0], np.cumsum(live)[:-1]]))
    a = np.array([ring[k] for k in range(len(live)) for ring in rings[: live[k]]], dtype=float)
    b = np.array(
        [ring[(k + 1) % len(ring)] for k in range(len(live)) for ring in rings[: live[k]]],
        dtype=float,
    )
    alphas = np.array([polygons[j].alpha for j in order], dtype=float)
    return _EdgeLayout(a, b, order, live, offsets, alphas)


def _polygon_jets(polygons: list[PolygonFunction], points: FloatArray, second: bool) -> list[Jet]:
    """``beta`` of several polygons at ``points (K, 2)``: one :func:`segment_functions`
    call over all their edges, then the conjunctions folded edge by edge across every
    polygon at once (each polygon's own fold order, as in
    :meth:`PolygonFunction.unsigned`), on contiguous rows of the edges
    (:class:`_EdgeLayout`)."""
    layout = _edge_layout(tuple(polygons))
    segs = segment_functions(points, layout.a, layout.b, second)
    live = layout.live
    w = _rows(segs, 0, live[0])
    done: dict[int, Jet] = {}
    for k in range(1, len(live)):
        n = live[k]
        for j in range(n, live[k - 1]):
            done[j] = _rows(w, j, j + 1, drop=True)
        if n < live[k - 1]:
            w = _rows(w, 0, n)
        lo = layout.offsets[k]
        w = _conjoin(w, _rows(segs, lo, lo + n), layout.alphas[:n, None], second)
    for j in range(live[-1]):
        done[j] = _rows(w, j, j + 1, drop=True)
    out: list[Jet | None] = [None] * len(polygons)
    for j, index in enumerate(layout.order):
        poly = polygons[index]
        sign = np.where(poly.inside(points) != poly.outer, -1.0, 1.0)
        out[index] = done[j] * sign
    return [jet for jet in out if jet is not None]


def wall_jets(
    walls: tuple[ObstacleFunction, ...], points: FloatArray, second: bool = True
) -> list[Jet]:
    """``beta`` of every wall at ``points (..., 2)``, as :meth:`ObstacleFunction.jet` gives
    it, with all polygons evaluated together (:func:`_polygon_jets`): the same values,
    and derivatives equal to rounding, in a fraction of the array operations.
    Many points are evaluated ``WALL_CHUNK`` at a time (the same numbers)."""
    pts = np.asarray(points, dtype=float)
    shape = pts.shape[:-1]
    flat = pts.reshape(-1, 2)
    if len(flat) > WALL_CHUNK:
        parts = [
            wall_jets(walls, flat[lo : lo + WALL_CHUNK], second)
            for lo in range(0, len(flat), WALL_CHUNK)
        ]
        return [stack_chunks([p[k] for p in parts], shape) for k in range(len(walls))]
    out: list[Jet | None] = [None] * len(walls)
    polygons = [k for k, w in enumerate(walls) if isinstance(w, PolygonFunction)]
    with np.errstate(divide="ignore", invalid="ignore"):
        if polygons:
            jets = _polygon_jets([walls[k] for k in polygons], flat, second)  # type: ignore[misc]
            for k, jet in zip(polygons, jets, strict=True):
                out[k] = jet
    for k, wall in enumerate(walls):
        if out[k] is None:
            out[k] = wall.jet(flat, second)
    return [_reshape(j, shape) for j in out if j is not None]


def _reshape(jet: Jet, shape: tuple[int, ...]) -> Jet:
    def r(a: FloatArray | None) -> FloatArray | None:
        return None if a is None else a.reshape(shape)

    return Jet(
        jet.v.reshape(shape),
        jet.gx.reshape(shape),
        jet.gy.reshape(shape),
        r(jet.hxx),
        r(jet.hxy),
        r(jet.hyy),
    )


@dataclass(frozen=True, slots=True, eq=False)
class ObstacleFunction:
    """``beta`` of one wall: ``< 0`` in its forbidden side, ``0`` on it, ``> 0`` in free space.

    Attributes
    ----------
    center : (2,) ndarray
        The star centre ``q_i`` (a point of the kernel's interior).
    outer : bool
        True for the workspace boundary (free space inside).
    """

    center: FloatArray
    outer: bool

    def jet(self, points: FloatArray, second: bool = True) -> Jet:
        """``beta`` with its gradient (and Hessian if ``second``) at ``points (..., 2)``."""
        raise NotImplementedError

    def jet_at(self, x: float, y: float) -> PointJet:
        """:meth:`jet` (first order) at the one point ``(x, y)``, on Python floats."""
        raise NotImplementedError

    def value(self, points: ArrayLike) -> FloatArray:
        """``beta`` at ``points (..., 2)``."""
        with np.errstate(all="ignore"):
            return self.jet(np.asarray(points, dtype=float), second=False).v

    def center_clearance(self) -> float:
        """Distance from the centre to the wall."""
        raise NotImplementedError

    def sample_boundary(self, n: int) -> FloatArray:
        """``n``-ish points exactly on the wall ``(k, 2)`` (to rounding)."""
        raise NotImplementedError

    def reach(self) -> float:
        """Largest distance from the centre to a point of the wall."""
        raise NotImplementedError

    def sample_boundary_normals(self, n: int) -> tuple[FloatArray, FloatArray]:
        """Points on the wall ``(k, 2)`` and unit normals into free space ``(k, 2)``."""
        raise NotImplementedError

    def boundary_geometry(self) -> Any:
        """The wall's boundary curve as a shapely geometry."""
        raise NotImplementedError


@dataclass(frozen=True, slots=True, eq=False)
class CircleFunction(ObstacleFunction):
    """``beta = s (|q - c|^2 - r^2) / (2 r)`` with ``s = +1`` (obstacle) or ``-1`` (boundary)."""

    radius: float

    def jet(self, points: FloatArray, second: bool = True) -> Jet:
        return self._of(*coordinates(points, second))

    def jet_at(self, x: float, y: float) -> PointJet:
        return self._of(*point_coordinates(x, y))

    def _of(self, x: AnyJet, y: AnyJet) -> AnyJet:
        s = -1.0 if self.outer else 1.0
        r = self.radius
        d2 = (x - float(self.center[0])).square() + (y - float(self.center[1])).square()
        return (d2 - r * r) * (s / (2.0 * r))

    def center_clearance(self) -> float:
        return self.radius

    def reach(self) -> float:
        return self.radius

    def boundary_geometry(self) -> Any:
        import shapely

        return shapely.Point(self.center).buffer(self.radius, 256).exterior

    def sample_boundary_normals(self, n: int) -> tuple[FloatArray, FloatArray]:
        pts = self.sample_boundary(n)
        out = (pts - self.center) / self.radius
        return pts, -out if self.outer else out

    def sample_boundary(self, n: int) -> FloatArray:
        angles = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
        return self.center + self.radius * np.stack([np.cos(angles), np.sin(angles)], axis=-1)


@dataclass(frozen=True, slots=True, eq=False)
class PolygonFunction(ObstacleFunction):
    """``beta = +-w``, ``w`` the R-conjunction of the edges' segment functions (module notes)."""

    vertices: FloatArray
    alpha: float = 0.0
    _shape: Any = dataclass_field(init=False, repr=False, compare=False)
    _edges: tuple[Edge, ...] = dataclass_field(init=False, repr=False, compare=False)
    _ring: tuple[tuple[float, float], ...] = dataclass_field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # A vertex between collinear edges is no corner, but the conjunction of
        # its two segment terms dips there (to about 0.59 of the distance at the
        # vertex's side) and is not increasing along rays from the centre: the
        # radial map would fold (det Dh < 0 next to it). The edges are merged.
        object.__setattr__(self, "vertices", drop_collinear(self.vertices))
        import shapely

        shape = shapely.Polygon(self.vertices)
        shapely.prepare(shape)
        object.__setattr__(self, "_shape", shape)
        ends = np.roll(self.vertices, -1, axis=0)
        object.__setattr__(self, "_edges", edge_constants(self.vertices, ends))
        object.__setattr__(self, "_ring", tuple((float(vx), float(vy)) for vx, vy in self.vertices))

    def unsigned(self, points: FloatArray, second: bool = True) -> Jet:
        """``w >= 0``, zero exactly on the polygon's boundary."""
        ends = np.roll(self.vertices, -1, axis=0)
        with np.errstate(divide="ignore", invalid="ignore"):
            segs = segment_functions(points, self.vertices, ends, second)
            w = _rows(segs, 0, 1, drop=True)
            for k in range(1, len(ends)):
                w = r_conjunction(w, _rows(segs, k, k + 1, drop=True), self.alpha)
        return w

    def inside(self, points: FloatArray) -> NDArray[np.bool_]:
        """True strictly inside the polygon (GEOS's point-in-polygon, prepared once)."""
        import shapely

        flat = points.reshape(-1, 2)
        return np.asarray(shapely.contains_xy(self._shape, flat[:, 0], flat[:, 1])).reshape(
            points.shape[:-1]
        )

    def jet_at(self, x: float, y: float) -> PointJet:
        """:meth:`jet` at one point: the edges' :func:`segment_at` folded by
        :func:`conjoin_at` in edge order, as :func:`wall_jets` folds them.

        Raises ZeroDivisionError on the polygon's boundary (where NumPy gives NaN).
        """
        import shapely

        edges = self._edges
        w = segment_at(x, y, edges[0])
        for edge in edges[1:]:
            w = conjoin_at(w, segment_at(x, y, edge), self.alpha)
        inside = self._inside_at(x, y)
        if inside is None:
            inside = bool(shapely.contains_xy(self._shape, x, y))
        sign = -1.0 if inside != self.outer else 1.0
        return PointJet(w[0] * sign, w[1] * sign, w[2] * sign)

    def _inside_at(self, x: float, y: float) -> bool | None:
        """:func:`inside_ring` of the polygon's ring."""
        return inside_ring(self._ring, x, y)

    def jet(self, points: FloatArray, second: bool = True) -> Jet:
        w = self.unsigned(points, second)
        inside = self.inside(points)
        sign = np.where(inside != self.outer, -1.0, 1.0)
        return w * np.asarray(sign)

    def center_clearance(self) -> float:
        import shapely

        poly = shapely.Polygon(self.vertices)
        return float(poly.exterior.distance(shapely.Point(self.center)))

    def reach(self) -> float:
        return float(np.max(np.hypot(*(self.vertices - self.center).T)))

    def boundary_geometry(self) -> Any:
        import shapely

        return shapely.Polygon(self.vertices).exterior

    def sample_boundary_normals(self, n: int) -> tuple[FloatArray, FloatArray]:
        ends = np.roll(self.vertices, -1, axis=0)
        d = ends - self.vertices
        lengths = np.hypot(d[:, 0], d[:, 1])
        per = np.maximum(2, np.ceil(n * lengths / lengths.sum()).astype(int))
        pts, normals = [], []
        for a, e, k, ln in zip(self.vertices, d, per, lengths, strict=True):
            # 0.5 / k offset: no sample on a vertex (a kink of beta)
            s = ((np.arange(k) + 0.5) / k)[:, None]
            pts.append(a + s * e)
            # counter-clockwise vertices: the outside is on the right of each edge
            normal = np.array([e[1], -e[0]]) / ln
            normals.append(np.broadcast_to(-normal if self.outer else normal, (k, 2)))
        return np.concatenate(pts), np.concatenate(normals)

    def sample_boundary(self, n: int) -> FloatArray:
        ends = np.roll(self.vertices, -1, axis=0)
        lengths = np.hypot(*(ends - self.vertices).T)
        per = np.maximum(2, np.ceil(n * lengths / lengths.sum()).astype(int))
        out = []
        for a, b, k in zip(self.vertices, ends, per, strict=True):
            s = np.linspace(0.0, 1.0, k, endpoint=False)[:, None]
            out.append(a + s * (b - a))
        return np.concatenate(out)


# The conjunction's alpha ladder tried by :func:`monotone_polygon`, smallest first.
ALPHAS = (0.0, 0.9, 0.99, 0.999, 0.9999)


def radial_slope(wall: PolygonFunction, points: FloatArray) -> FloatArray:
    """``+-grad beta . (q - c) / |q - c|`` at free ``points (K, 2)``: the slope of
    ``beta`` along the rays from the centre, signed so that ``> 0`` is what the
    radial map needs (``beta`` increasing outward for an obstacle, decreasing
    outward for the boundary)."""
    with np.errstate(all="ignore"):
        jet = wall_jets((wall,), points, second=False)[0]
    d = points - wall.center
    slope = (jet.gx * d[:, 0] + jet.gy * d[:, 1]) / np.hypot(d[:, 0], d[:, 1])
    return np.asarray(-slope if wall.outer else slope)


def rosettes(
    vertices: FloatArray,
) -> tuple[FloatArray, FloatArray, float, FloatArray, FloatArray, FloatArray]:
    """The rosettes :func:`free_rosettes` keeps its points from, before any is measured.

    Returns the ring without collinear vertices ``(V, 2)``, each vertex's next one
    ``(V, 2)``, the shortest edge, the radii ``(12,)`` (``1e-6`` to ``0.25`` of it),
    the 720 unit directions ``(720, 2)`` and the points ``(V, 12, 720, 2)``.
    """
    ring = drop_collinear(vertices)
    ends = np.roll(ring, -1, axis=0)
    shortest = float(np.min(np.hypot(*(ends - ring).T)))
    radii = np.geomspace(1e-6, 0.25, 12) * shortest
    angles = np.linspace(0.0, 2.0 * np.pi, 720, endpoint=False)
    dirs = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    roses = ring[:, None, None, :] + radii[None, :, None, None] * dirs[None, None]
    return ring, ends, shortest, radii, dirs, roses


def free_rosettes(
    vertices: FloatArray, center: FloatArray, outer: bool
) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    """The points :func:`monotone_polygon` tests: rosettes round each vertex of the ring.

    Radii from ``1e-6`` to ``0.25`` of the shortest edge, 720 directions, kept
    on the free side of the polygon beyond a hair from its walls (the rays
    along an edge lie on it). Returns the ring without collinear vertices,
    the free points ``(K, 2)`` and whether each lies inside the ring.
    """
    ring, ends, shortest, radii, dirs, roses = rosettes(vertices)
    rose = roses.reshape(-1, 2)
    wall = PolygonFunction(center=center, outer=outer, vertices=ring)
    # Only the edges within twice the rosette's reach of its vertex can come a
    # hair close to a rosette point: each rosette is measured against those alone.
    hair = 1e-9 * shortest
    reach = 2.0 * radii[-1] + hair
    slack = ROUNDING_SLACK * (float(np.max(np.abs(ring))) + reach)
    off = np.concatenate(
        [
            _rosette_offsets(ring, ends, v, r.reshape(-1, 2), radii, dirs, reach, hair + slack)
            for v, r in zip(ring, roses, strict=True)
        ]
    )
    inside = wall.inside(rose)
    free = (inside == outer) & (off > hair)
    return ring, rose[free], inside[free]


# Beyond the rounding of a rosette point and of its distance to a line, relative to
# the coordinates' size (a few units in the 16th digit each).
ROUNDING_SLACK = 1e-12


def _rosette_offsets(
    ring: FloatArray,
    ends: FloatArray,
    vertex: FloatArray,
    points: FloatArray,
    radii: FloatArray,
    dirs: FloatArray,
    reach: float,
    beyond: float,
) -> FloatArray:
    """:func:`_ring_distance` of the rosette ``points = vertex + radii[k] dirs[j]``
    (``(k, j)`` flattened), where it may be at most ``beyond``; ``inf`` elsewhere.

    A point's distance to a segment is at least its distance to the segment's line,
    and along the line through edge ``a b`` with unit normal ``n`` that distance is
    ``|n . (vertex - a) + radii[k] (n . dirs[j])|``: one product per radius and
    direction. Only the points with that bound at most ``beyond`` (a margin of
    ``ROUNDING_SLACK`` over the caller's threshold) for some near edge are measured
    (the rays along an edge, a few dozen of a rosette's thousands): every point the
    caller drops (a distance at most its threshold) is among them, with the same
    number, and every other one lies farther than the threshold.
    """
    near = _near_edges(ring, ends, vertex, reach)
    d = ends[near] - ring[near]
    normal = np.stack([-d[:, 1], d[:, 0]], axis=-1) / np.hypot(d[:, 0], d[:, 1])[:, None]
    lift = np.sum(normal * (vertex - ring[near]), axis=1)
    lines = np.abs(lift[:, None, None] + radii[None, :, None] * (normal @ dirs.T)[:, None, :])
    close = np.any(lines <= beyond, axis=0).reshape(-1)
    off = np.full(len(points), np.inf)
    if np.any(close):
        off[close] = _ring_distance(points[close], ring, ends, vertex, reach)
    return off


def _near_edges(
    ring: FloatArray, ends: FloatArray, vertex: FloatArray, reach: float
) -> NDArray[np.bool_]:
    """The edges ``ring[k] -> ends[k]`` that pass within ``reach`` of ``vertex``."""
    _, at_vertex = segment_projection(vertex, ring, ends)
    return np.asarray(np.hypot(*(at_vertex - vertex).T) <= reach)


def monotone_polygon(vertices: FloatArray, center: FloatArray, outer: bool) -> PolygonFunction:
    """The polygon's ``beta`` with the smallest ``alpha`` of ``ALPHAS`` that is monotone
    along the rays from ``center`` next to every vertex.

    The radial map ``T_i`` moves each point along its ray from the centre by
    ``beta``, so it is one-to-one only where ``beta`` is monotone along those
    rays. Next to a convex corner seen from the centre at a grazing angle,
    ``R_0``'s conjunction is not: it dips below the distance where both
    segment terms are comparable, and in a wedge at the corner (scale-free,
    so no lambda keeps the switch out of it) ``beta`` decreases along the ray,
    and ``det Dh < 0`` there. A larger ``alpha`` follows ``min`` more closely
    (the exact distance to a star is monotone along rays from its kernel) and
    removes the wedge. Tested on rosettes round each vertex (radii from
    ``1e-6`` to ``0.25`` of the shortest edge, 720 directions) in free space;
    if no ``alpha`` passes, the last is returned and the certificate's
    ``det Dh`` check decides.
    """
    ring, rose, inside = free_rosettes(vertices, center, outer)
    ends = np.roll(ring, -1, axis=0)
    sign = np.where(inside != outer, -1.0, 1.0)
    d = rose - center
    reach = np.hypot(d[:, 0], d[:, 1])
    # The segment terms do not depend on alpha: each chunk's (WALL_CHUNK points, as
    # wall_jets evaluates them, so its arrays stay in cache) computed once, when an
    # alpha first reaches it, and folded per alpha as wall_jets folds them (the same
    # numbers as radial_slope of each alpha's wall). An alpha stops at its first
    # chunk with a slope that is not positive.
    starts = range(0, len(rose), WALL_CHUNK)
    segs: dict[int, Jet] = {}
    for alpha in ALPHAS:
        for lo in starts:
            cut = slice(lo, lo + WALL_CHUNK)
            with np.errstate(divide="ignore", invalid="ignore"):
                if lo not in segs:
                    segs[lo] = segment_functions(rose[cut], ring, ends, second=False)
                part = segs[lo]
                w = _rows(part, 0, 1, drop=True)
                for k in range(1, len(ring)):
                    w = _conjoin(w, _rows(part, k, k + 1, drop=True), np.array(alpha), False)
                jet = w * sign[cut]
                slope = (jet.gx * d[cut, 0] + jet.gy * d[cut, 1]) / reach[cut]
            if not bool(np.all((-slope if outer else slope) > 0)):
                break
        else:
            return PolygonFunction(center=center, outer=outer, vertices=ring, alpha=alpha)
    return PolygonFunction(center=center, outer=outer, vertices=ring, alpha=ALPHAS[-1])


def _ring_distance(
    points: FloatArray, ring: FloatArray, ends: FloatArray, vertex: FloatArray, reach: float
) -> FloatArray:
    """Distance from ``points (K, 2)`` to the edges ``ring[k] -> ends[k]`` that pass within
    ``reach`` of ``vertex`` (the others are farther than ``reach - |p - vertex|``)."""
    near = _near_edges(ring, ends, vertex, reach)
    _, feet = segment_projection(points[:, None, :], ring[near][None], ends[near][None])
    return np.asarray(np.min(np.hypot(*np.moveaxis(feet - points[:, None, :], -1, 0)), axis=1))


def drop_collinear(vertices: ArrayLike, rtol: float = 1e-12) -> FloatArray:
    """The ring ``(K, 2)`` without the vertices whose two edges lie on one line
    (same direction), to ``rtol`` of the squared edge lengths."""
    ring = np.asarray(vertices, dtype=float)
    while len(ring) > 3:
        before, after = ring - np.roll(ring, 1, axis=0), np.roll(ring, -1, axis=0) - ring
        cross = before[:, 0] * after[:, 1] - before[:, 1] * after[:, 0]
        dot = np.sum(before * after, axis=1)
        size = np.hypot(*before.T) * np.hypot(*after.T)
        straight = (np.abs(cross) <= rtol * size) & (dot > 0)
        if not np.any(straight):
            break
        ring = ring[~straight] if not np.all(straight) else ring
        if np.all(straight):
            break
    return ring


def _clip(convex: FloatArray, a: FloatArray, n: FloatArray) -> FloatArray:
    """The part of a convex polygon ``(K, 2)`` where ``(q - a) . n >= 0`` (one
    Sutherland-Hodgman pass)."""
    if len(convex) == 0:
        return convex
    side = (convex - a) @ n
    out = []
    for k in range(len(convex)):
        p, q = convex[k], convex[(k + 1) % len(convex)]
        sp, sq = side[k], side[(k + 1) % len(convex)]
        if sp >= 0:
            out.append(p)
        if (sp >= 0) != (sq >= 0):
            out.append(p + (sp / (sp - sq)) * (q - p))
    return np.array(out).reshape(-1, 2)


def star_kernel(vertices: FloatArray) -> FloatArray:
    """The kernel of a simple counter-clockwise polygon, as a convex polygon ``(K, 2)``.

    The kernel (the points that see the whole polygon) is the intersection of
    the inner half-planes of every edge (Lee & Preparata 1979); each is clipped
    from a box round the polygon in turn.
    """
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    convex = np.array([lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]], dtype=float)
    ends = np.roll(vertices, -1, axis=0)
    for a, b in zip(vertices, ends, strict=True):
        d = b - a
        convex = _clip(convex, a, np.array([-d[1], d[0]]))
    return convex


def kernel_center(vertices: FloatArray, field: str) -> FloatArray:
    """The pole of inaccessibility of the kernel: the kernel point farthest from its edges.

    Raises
    ------
    ParameterError
        When the kernel has no interior (the polygon is not star-shaped about
        any point strictly inside it).
    """
    import shapely
    from shapely.ops import polylabel

    ring = star_kernel(vertices)
    scale = float(np.max(np.ptp(vertices, axis=0)))
    kernel = shapely.Polygon(ring) if len(ring) >= 3 else shapely.Polygon()
    if kernel.is_empty or kernel.area <= 1e-9 * scale * scale:
        raise ParameterError(
            f"{field}: not star-shaped (its kernel has no interior); it must be "
            "decomposed into a tree of stars"
        )
    point = polylabel(kernel, tolerance=1e-6 * scale)
    # The pole is not unique where the kernel has a ridge (a box: any point of its
    # midline); the kernel's centroid, when nearly as clear of the polygon's
    # walls, is the symmetric choice, and the radial maps then stretch least.
    ring_shape = shapely.Polygon(vertices).exterior
    mid = kernel.centroid
    if ring_shape.distance(mid) >= (1.0 - 1e-9) * ring_shape.distance(point):
        point = mid
    return np.array([point.x, point.y], dtype=float)
