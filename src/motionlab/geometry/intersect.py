"""Where segments and rays meet regions: exact entry/exit parameters and ray casts.

Tangency is a touch, not a hit (DESIGN.md section 7): a segment that grazes a
boundary at one point, or slides along an edge, does not enter the region.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.geometry.distance import (
    polygon_edges,
    scalar_segment_parameter,
    segment_parameter,
    signed_distance,
    signed_distance_within,
)
from motionlab.geometry.shapes import Circle, Outside, Polygon, Region, base_shape

__all__ = [
    "Crossing",
    "first_entry",
    "ray_cast",
    "ray_cast_edges",
    "round_segment_enters",
    "segment_crossings",
    "segment_enters",
    "segments_enter",
    "segments_enter_circles",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Crossing:
    """A point where a segment ``a + t (b - a)`` enters or leaves a region's interior.

    Parameters
    ----------
    t : float
        The segment parameter, in ``[0, 1]``.
    kind : {'enter', 'leave'}
        Whether the segment goes into the forbidden region there or out of it.
    point : (float, float)
        ``a + t (b - a)``.
    """

    t: float
    kind: Literal["enter", "leave"]
    point: tuple[float, float]


def _cuts(target: Circle | Polygon, a: FloatArray, d: FloatArray, tol: float) -> FloatArray:
    """Where each segment ``a[k] + t d[k]`` ``(S, 2)`` may change sides of ``target``'s boundary.

    Returns ``(S, K)`` parameters, sorted along each row: 0, every ``t`` in
    ``[0, 1]`` where the segment meets the boundary, 1, then ``inf`` in the
    unused slots (a segment meets a handful of a many-edged polygon's edges,
    so the real cuts come first). For a polygon, the feet of the vertices
    within ``tol`` of the segment's line are cuts too: a segment passing a
    corner a hair off (or along an edge's line a hair off it) meets no edge
    there, yet changes sides of the boundary, so the pieces on either side
    must be judged apart. Extra cuts never change a verdict
    (:func:`_deep_pieces` judges a piece by its deepest point, and a union of
    pieces is as deep as its deepest piece); a missing one could.
    """
    ones = np.ones((len(a), 1))
    # Sums of products written out (not einsum): :func:`_round_crossings`
    # repeats them in float arithmetic and must round alike.
    dd = d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]
    if isinstance(target, Circle):
        f = a - target.center_array
        qb = f[:, 0] * d[:, 0] + f[:, 1] * d[:, 1]
        qc = (f[:, 0] * f[:, 0] + f[:, 1] * f[:, 1]) - target.radius * target.radius
        disc = qb * qb - dd * qc
        real = (dd > 0) & (disc >= 0)
        root = np.sqrt(np.where(real, disc, 0.0))
        # Numerically stable quadratic roots: q / dd and qc / q.
        q = -(qb + np.copysign(root, qb))
        safe_dd = np.where(real, dd, 1.0)
        # Quotients that overflow (a subnormal |d|^2) lie far beyond [0, 1].
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            other = np.where(q != 0, qc / np.where(q != 0, q, 1.0), -qb / safe_dd)
            ts = np.stack([q / safe_dd, other], axis=1)
        ts = np.where(real[:, None], ts, np.inf)
    else:
        starts, ends = polygon_edges(target)
        e = ends - starts
        w = starts[None, :, :] - a[:, None, :]
        denom = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            t = (w[..., 0] * e[None, :, 1] - w[..., 1] * e[None, :, 0]) / denom
            u = (w[..., 0] * d[:, None, 1] - w[..., 1] * d[:, None, 0]) / denom
        # A crossing a rounding error beyond an edge's end is still a cut
        # (the neighbouring edge may report it a rounding error short).
        hit = (denom != 0) & (u >= -1e-12) & (u <= 1 + 1e-12)
        # Vertices on or within tol of the line (collinear edges' ends among
        # them), projected onto the segment.
        safe = np.where(dd > 0, dd, 1.0)[:, None]
        with np.errstate(over="ignore"):
            tv = np.einsum("sek,sk->se", w, d) / safe
        off = np.abs(w[..., 0] * d[:, None, 1] - w[..., 1] * d[:, None, 0]) / np.sqrt(safe)
        near = (off <= tol) & (dd > 0)[:, None]
        ts = np.concatenate([np.where(hit, t, np.inf), np.where(near, tv, np.inf)], axis=1)
    ts = np.where((ts >= 0.0) & (ts <= 1.0), ts, np.inf)
    cuts = np.concatenate([0 * ones, ts, ones], axis=1)
    cuts.sort(axis=1)
    return cuts


def _circle_depth(
    centre: FloatArray,
    radius: FloatArray | float,
    a: FloatArray,
    b: FloatArray,
    t0: FloatArray | float,
    t1: FloatArray | float,
) -> FloatArray:
    """How deep the pieces ``a + t (b - a)``, ``t0 <= t <= t1``, reach into circles (broadcast).

    The depth ``radius - |p - centre|`` of the piece's point ``p`` nearest the
    centre: the foot of the perpendicular
    (:func:`~motionlab.geometry.distance.segment_parameter`) clamped to the
    piece. The one formula of the circle graze rule, so that every test
    using it rounds alike.
    """
    t = np.clip(segment_parameter(centre, a, b), t0, t1)
    px = a[..., 0] + t * (b[..., 0] - a[..., 0]) - centre[..., 0]
    py = a[..., 1] + t * (b[..., 1] - a[..., 1]) - centre[..., 1]
    return np.asarray(radius - np.hypot(px, py))


def circle_chord(
    cx: float, cy: float, r: float, ax: float, ay: float, dx: float, dy: float
) -> tuple[float, float] | None:
    """Where the line ``a + t d`` meets the circle of centre ``c`` and radius ``r``, in floats.

    The two parameters, the smaller first, from the numerically stable
    quadratic roots ``q / |d|^2`` and ``qc / q`` (the circle branch of
    :func:`_cuts`, operation by operation); ``None`` when the line misses the
    circle or ``d`` is zero. Every exact circle entry (:func:`segment_crossings`,
    :func:`motionlab.geometry.collision.first_wall`) takes its ``t`` from here,
    so that they agree to the last bit.

    Examples
    --------
    >>> circle_chord(0.0, 0.0, 1.0, -2.0, 0.0, 4.0, 0.0)
    (0.25, 0.75)
    """
    dd = dx * dx + dy * dy
    fx, fy = ax - cx, ay - cy
    qb = fx * dx + fy * dy
    qc = (fx * fx + fy * fy) - r * r
    disc = qb * qb - dd * qc
    if not (dd > 0 and disc >= 0):
        return None
    root = math.sqrt(disc)
    q = -(qb + math.copysign(root, qb))
    t_a, t_b = q / dd, (qc / q if q != 0 else -qb / dd)
    return (t_a, t_b) if t_a <= t_b else (t_b, t_a)


def disk_piece_depth(
    cx: float,
    cy: float,
    r: float,
    a: tuple[float, float],
    b: tuple[float, float],
    t0: float,
    t1: float,
) -> float:
    """:func:`_circle_depth` of one piece ``t0 <= t <= t1`` of ``a -> b``, in floats.

    The same operations (the foot by
    :func:`~motionlab.geometry.distance.scalar_segment_parameter`, clamped
    to the piece), so the same rounding as the vectorised rule.
    """
    (ax, ay), (bx, by) = a, b
    t = min(max(scalar_segment_parameter(cx, cy, ax, ay, bx, by), t0), t1)
    return r - float(np.hypot(ax + t * (bx - ax) - cx, ay + t * (by - ay) - cy))


def round_segment_enters(
    region: Region, a: tuple[float, float], b: tuple[float, float], tol: float
) -> bool:
    """:func:`segments_enter` of one segment and a disk or a disk's outside, in floats.

    The whole segment's deepest point, operation by operation as
    :func:`_deep_pieces` finds it for ``t0 = 0``, ``t1 = 1``: the foot on
    the segment nearest the centre for a disk (:func:`disk_piece_depth`),
    the farther end (``a + t (b - a)`` at ``t = 0`` and ``t = 1``) for its
    outside; so the same verdict to the last bit, without NumPy's per-call
    overhead (a test holds the two together).
    """
    target = base_shape(region)
    assert isinstance(target, Circle)
    (cx, cy), r = target.center, target.radius
    if isinstance(region, Outside):
        (ax, ay), (bx, by) = a, b
        dx, dy = bx - ax, by - ay
        reach = max(float(np.hypot(ax + t * dx - cx, ay + t * dy - cy)) for t in (0.0, 1.0))
        return reach - r > tol
    return disk_piece_depth(cx, cy, r, a, b, 0.0, 1.0) > tol


def _round_crossings(
    region: Region, a: tuple[float, float], b: tuple[float, float], tol: float
) -> list[Crossing]:
    """:func:`segment_crossings` for a disk or a disk's outside, one float at a time.

    Operation by operation the circle branches of :func:`_cuts` (the
    quadratic's stable roots), :func:`_deep_pieces` (the foot clamped to
    the piece for a disk, :func:`_circle_depth`; the farther end for its
    outside) and the circle's signed distance (at the start), so that it
    rounds as they do and gives the same crossings (a test holds the two to
    it). One segment through the NumPy kernels costs tens of array calls'
    overhead; the planners ask for one segment at a time.
    """
    target = base_shape(region)
    assert isinstance(target, Circle)
    outside = isinstance(region, Outside)
    (ax, ay), (bx, by) = a, b
    (cx, cy), r = target.center, target.radius
    dx, dy = bx - ax, by - ay
    ts = [0.0, 1.0, *(circle_chord(cx, cy, r, ax, ay, dx, dy) or ())]
    ts = sorted({t for t in ts if 0.0 <= t <= 1.0})

    def depth(t0: float, t1: float) -> float:
        if outside:
            reach = max(float(np.hypot(ax + t * dx - cx, ay + t * dy - cy)) for t in (t0, t1))
            return reach - r
        return disk_piece_depth(cx, cy, r, a, b, t0, t1)

    start = float(np.hypot(ax - cx, ay - cy)) - r
    inside = [depth(t0, t1) > tol for t0, t1 in itertools.pairwise(ts)]
    return _transitions(ts, inside, (-start if outside else start) < -tol, (ax, ay), (dx, dy))


def _transitions(
    ts: list[float],
    inside: list[bool],
    start_inside: bool,
    a: tuple[float, float],
    d: tuple[float, float],
) -> list[Crossing]:
    """The crossings where the pieces ``[ts[k], ts[k + 1]]`` of ``a + t d`` change sides."""
    out: list[Crossing] = []
    previous = start_inside
    for t, now in zip(ts, inside, strict=False):
        if now != previous:
            out.append(Crossing(t, "enter" if now else "leave", (a[0] + t * d[0], a[1] + t * d[1])))
        previous = now
    return out


def _middles(a: FloatArray, d: FloatArray, t0: FloatArray, t1: FloatArray) -> FloatArray:
    """The middle points ``a + (t0 + t1) / 2 d`` of the pieces, ``(S, 2)``."""
    return np.asarray(a + (0.5 * (t0 + t1))[:, None] * d)


def _deep_pieces(
    region: Region,
    a: FloatArray,
    b: FloatArray,
    t0: FloatArray,
    t1: FloatArray,
    tol: float,
    middle_depth: FloatArray | None = None,
) -> NDArray[np.bool_]:
    """The graze rule: whether each piece ``a + t (b - a)``, ``t0 <= t <= t1``, enters.

    The one home of the decision every entry test here shares: a piece
    enters ``region`` when some point of it lies deeper than ``tol`` inside;
    one that stays within ``tol`` of the boundary (a graze at a tangent, a
    slide along an edge, a pass by a corner a hair off) is a touch
    (DESIGN.md section 7). The pieces must lie on one side of the boundary
    each (cut by :func:`_cuts`), or be whole segments of a disk or of a
    disk's outside, which are convex: then the deepest point is found in
    closed form.

    - Circle: the point of the piece nearest the centre (:func:`_circle_depth`;
      not its middle: a piece ending inside the disk is deepest at its end).
    - Outside a circle: the farther of the piece's two ends (distance from
      the centre is convex along a line).
    - Polygon (or its outside): deeper than ``tol`` at the middle decides at
      once; a piece inside but shallow at its middle may still be deep
      elsewhere (one that cuts through a wedge and then runs a hair above an
      edge), and is a touch only if the ``tol``-capsules of the edges cover
      all of it (:func:`_covered`). ``middle_depth``, the signed distance at
      the middles (:func:`_middles`) within ``tol`` of the boundary
      (:func:`~motionlab.geometry.distance.signed_distance_within`), when the
      caller has measured it.
    """
    target = base_shape(region)
    d = b - a
    if isinstance(target, Circle):
        c = target.center_array
        if isinstance(region, Outside):
            ends = [a + t[:, None] * d - c for t in (t0, t1)]
            reach = np.maximum(*(np.hypot(e[:, 0], e[:, 1]) for e in ends))
            return np.asarray(reach - target.radius > tol)
        return np.asarray(_circle_depth(c, target.radius, a, b, t0, t1) > tol)
    assert isinstance(target, Polygon)
    # Only the depth's comparisons with -tol and 0 matter: measured near the boundary.
    depth = (
        signed_distance_within(region, _middles(a, d, t0, t1), tol)
        if middle_depth is None
        else middle_depth
    )
    deep = depth < -tol
    for k in np.flatnonzero((depth < 0) & ~deep).tolist():
        deep[k] = not _covered(target, a[k], d[k], float(t0[k]), float(t1[k]), tol)
    return np.asarray(deep)


def _covered(
    target: Polygon, a: FloatArray, d: FloatArray, t0: float, t1: float, tol: float
) -> bool:
    """Whether ``a + t d`` for every ``t`` in ``[t0, t1]`` lies within ``tol`` of an edge.

    Exact: the line meets each edge's ``tol``-capsule (a convex stadium) in
    one interval of ``t``, found in closed form from its two end disks and
    its rectangle; the piece is covered when the union of those intervals
    holds ``[t0, t1]``.
    """
    starts, ends = polygon_edges(target)
    dd = float(d @ d)
    if dd == 0:
        return True
    lo = np.full(len(starts), np.inf)
    hi = np.full(len(starts), -np.inf)
    for centre in (starts, ends):
        f = a - centre
        b = f @ d
        # b^2 - dd (|f|^2 - tol^2) in Lagrange's form dd tol^2 - (f x d)^2:
        # the difference of squares cancels catastrophically when the line
        # passes a corner about tol off, and a corner just beyond the
        # tolerance would count as covering the line.
        disc = dd * tol * tol - (f[:, 0] * d[1] - f[:, 1] * d[0]) ** 2
        root = np.sqrt(np.maximum(disc, 0.0))
        ok = disc >= 0
        with np.errstate(over="ignore"):  # a subnormal |d|^2: t beyond any float is inf
            lo = np.where(ok, np.minimum(lo, (-b - root) / dd), lo)
            hi = np.where(ok, np.maximum(hi, (-b + root) / dd), hi)
    e = ends - starts
    length = np.hypot(e[:, 0], e[:, 1])
    u = e / length[:, None]
    w = a - starts
    # Along the edge: 0 <= (p - s) . u <= L; across it: |(p - s) x u| <= tol.
    rect_lo = np.full(len(starts), -np.inf)
    rect_hi = np.full(len(starts), np.inf)
    empty = np.zeros(len(starts), dtype=bool)
    for offset, rate, low, high in (
        (np.einsum("ij,ij->i", w, u), u @ d, 0.0 * length, length),
        (w[:, 0] * u[:, 1] - w[:, 1] * u[:, 0], d[0] * u[:, 1] - d[1] * u[:, 0], -tol, tol),
    ):
        # A subnormal rate overflows to an infinite t: the slab holds the
        # line that far (all of it), which is what inf says.
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            ta = (low - offset) / rate
            tb = (high - offset) / rate
        moving = rate != 0
        first = np.where(moving, np.minimum(ta, tb), -np.inf)
        last = np.where(moving, np.maximum(ta, tb), np.inf)
        empty |= ~moving & ((offset < low) | (offset > high))
        rect_lo = np.maximum(rect_lo, first)
        rect_hi = np.minimum(rect_hi, last)
    rect = ~empty & (rect_lo <= rect_hi)
    lo = np.where(rect, np.minimum(lo, rect_lo), lo)
    hi = np.where(rect, np.maximum(hi, rect_hi), hi)
    reach = t0
    for k in np.argsort(lo).tolist():
        if lo[k] > reach:
            break
        reach = max(reach, float(hi[k]))
        if reach >= t1:
            return True
    return reach >= t1


def segment_crossings(
    region: Region, a: ArrayLike, b: ArrayLike, *, tol: float = 1e-9
) -> list[Crossing]:
    """Entry and exit points of the segment ``a -> b`` through ``region``'s interior.

    Parameters
    ----------
    region : Circle, Polygon or Outside
    a, b : (2,) array_like
        Segment end points.
    tol : float
        A piece of the segment between two boundary points counts as inside
        only if some point of it is deeper than ``tol`` (a graze shallower
        than that is a touch; the rule is :func:`_deep_pieces`, shared with
        :func:`segments_enter`).

    Returns
    -------
    list of Crossing
        Sorted by ``t``, alternating ``enter``/``leave``. A segment starting
        inside begins with no ``enter``.
    """
    pa, pb = np.asarray(a, dtype=float).tolist(), np.asarray(b, dtype=float).tolist()
    if isinstance(base_shape(region), Circle):
        return _round_crossings(region, (pa[0], pa[1]), (pb[0], pb[1]), tol)
    return _array_crossings(region, np.asarray(pa), np.asarray(pb), tol)


def _array_crossings(region: Region, a: FloatArray, b: FloatArray, tol: float) -> list[Crossing]:
    """:func:`segment_crossings` through the vectorised cuts and graze rule (any region)."""
    d = b - a
    cuts = _cuts(base_shape(region), a[None], d[None], tol)[0]
    ts = np.unique(cuts[np.isfinite(cuts)])
    n = len(ts) - 1
    pa, pb = np.broadcast_to(a, (n, 2)), np.broadcast_to(b, (n, 2))
    middle_depth = None
    if isinstance(base_shape(region), Polygon):
        # The start and the middles in one distance query (each point's
        # distance is its own: the same values as two queries).
        # Both are compared with -tol only: measured near the boundary.
        points = np.vstack([a, _middles(pa, pb - pa, ts[:-1], ts[1:])])
        depth = signed_distance_within(region, points, tol)
        start, middle_depth = depth[0], depth[1:]
    else:
        start = signed_distance(region, a)
    inside = _deep_pieces(region, pa, pb, ts[:-1], ts[1:], tol, middle_depth)
    start_inside = bool(start < -tol)
    (ax, ay), (dx, dy) = a.tolist(), d.tolist()
    return _transitions(ts.tolist(), inside.tolist(), start_inside, (ax, ay), (dx, dy))


def first_entry(
    region: Region, a: ArrayLike, b: ArrayLike, *, tol: float = 1e-9
) -> Crossing | None:
    """The first point where ``a -> b`` enters ``region``, or ``None``.

    Parameters
    ----------
    region : Circle, Polygon or Outside
        The region.
    a, b : (2,) array_like
        The segment's ends.
    tol : float
        Distance below which a graze counts as a touch, not an entry.

    Returns
    -------
    Crossing or None
        The first entry along the segment, ``None`` when it never enters.
    """
    for crossing in segment_crossings(region, a, b, tol=tol):
        if crossing.kind == "enter":
            return crossing
    return None


def segment_enters(region: Region, a: ArrayLike, b: ArrayLike, *, tol: float = 1e-9) -> bool:
    """True when the segment ``a -> b`` passes through the region's interior.

    Parameters
    ----------
    region : Circle, Polygon or Outside
        The region.
    a, b : (2,) array_like
        The segment's ends.
    tol : float
        Distance below which a graze counts as a touch, not an entry.

    Returns
    -------
    bool
        Whether some part of the segment lies inside the region.
    """
    return any(c.kind == "enter" for c in segment_crossings(region, a, b, tol=tol)) or bool(
        signed_distance(region, np.asarray(a, dtype=float)) < -tol
    )


def _segment_point_distance(a: FloatArray, b: FloatArray, c: FloatArray) -> FloatArray:
    """Distance from each point ``c`` ``(..., 2)`` to each segment ``a[k] -> b[k]``, broadcast.

    ``c`` of shape ``(2,)`` gives ``(S,)``; ``(M, 2)`` with ``a``, ``b`` of
    shape ``(S, 1, 2)`` gives every segment against every point, ``(S, M)``.
    """
    # The foot a + t (b - a) of :func:`segment_projection`, one coordinate at a time.
    t = np.clip(segment_parameter(c, a, b), 0.0, 1.0)
    fx = a[..., 0] + t * (b[..., 0] - a[..., 0])
    fy = a[..., 1] + t * (b[..., 1] - a[..., 1])
    return np.asarray(np.hypot(fx - c[..., 0], fy - c[..., 1]))


# Work-array cells (segments x circles) per chunk of segments_enter_circles.
_CHUNK_CELLS = 200_000


def segments_enter_circles(
    centres: ArrayLike, radii: ArrayLike, a: ArrayLike, b: ArrayLike, *, tol: float = 1e-9
) -> NDArray[np.bool_]:
    """Whether each segment ``a[k] -> b[k]`` enters any of the circles, in one vectorised step.

    The rule of :func:`segments_enter` for one circle (the segment comes
    nearer the centre than ``radius - tol``, :func:`_circle_depth`), applied
    to every circle at once: ``segments_enter_circles(c, r, a, b)[k]`` is
    ``any(segments_enter(Circle(c[m], r[m]), a, b)[k] for m)``.

    Parameters
    ----------
    centres : (M, 2) array_like
    radii : (M,) array_like
    a, b : (S, 2) array_like
        Segment end points.
    tol : float
        Depth below which a segment counts as touching, not entering.

    Returns
    -------
    (S,) ndarray of bool

    Examples
    --------
    >>> segments_enter_circles([[0, 0], [5, 0]], [1, 1], [[-2, 0], [-2, 2]], [[2, 0], [8, 2]])
    array([ True, False])
    """
    c = np.asarray(centres, dtype=float).reshape(-1, 2)
    r = np.asarray(radii, dtype=float).reshape(-1)
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    out = np.zeros(len(a), dtype=bool)
    if len(c) == 0:
        return out
    chunk = max(1, _CHUNK_CELLS // len(c))
    for k in range(0, len(a), chunk):
        part = slice(k, k + chunk)
        deep = _circle_depth(c, r, a[part, None, :], b[part, None, :], 0.0, 1.0) > tol
        out[part] = deep.any(axis=1)
    return out


def _polygon_segments_enter(
    region: Region, a: FloatArray, b: FloatArray, tol: float
) -> NDArray[np.bool_]:
    """:func:`segments_enter` for a polygon or a polygon world boundary.

    Each segment is cut where it may change sides of the boundary
    (:func:`_cuts`); it enters when one of its pieces does (:func:`_deep_pieces`).
    """
    target = base_shape(region)
    assert isinstance(target, Polygon)
    d = b - a
    cuts = _cuts(target, a, d, tol)
    lo, hi = cuts[:, :-1], cuts[:, 1:]
    row, col = np.nonzero(np.isfinite(hi) & (hi > lo))
    deep = _deep_pieces(region, a[row], b[row], lo[row, col], hi[row, col], tol)
    return np.asarray(np.bincount(row[deep], minlength=len(a)) > 0)


def segments_enter(
    region: Region, a: ArrayLike, b: ArrayLike, *, tol: float = 1e-9
) -> NDArray[np.bool_]:
    """Vectorised :func:`segment_enters` over many segments ``a[k] -> b[k]``.

    Parameters
    ----------
    region : Circle, Polygon or Outside
    a, b : (S, 2) array_like
        Segment end points.
    tol : float
        Depth below which a piece of segment counts as touching, not entering.

    Returns
    -------
    (S,) ndarray of bool
        True where the segment passes deeper than ``tol`` into the region:
        the same verdict as :func:`segment_enters` for each segment (one
        graze rule, :func:`_deep_pieces`).

    Examples
    --------
    >>> segments_enter(Circle((0, 0), 1), [[-2, 0], [-2, 1]], [[2, 0], [2, 1]]).tolist()
    [True, False]
    """
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    if len(a) == 0:
        return np.zeros(0, dtype=bool)
    target = base_shape(region)
    if isinstance(target, Circle):
        # Convex (a disk, or outside it with the farthest point at an end):
        # the deepest point of the whole segment decides, in closed form.
        zeros, ones = np.zeros(len(a)), np.ones(len(a))
        return _deep_pieces(region, a, b, zeros, ones, tol)
    assert isinstance(target, Polygon)
    out = np.zeros(len(a), dtype=bool)
    near = np.ones(len(a), dtype=bool)
    if isinstance(region, Polygon):
        # Only segments whose bounding box meets the polygon's can enter it.
        x0, y0, x1, y1 = target.bounds()
        lo = np.minimum(a, b)
        hi = np.maximum(a, b)
        near &= (hi[:, 0] >= x0 - tol) & (lo[:, 0] <= x1 + tol)
        near &= (hi[:, 1] >= y0 - tol) & (lo[:, 1] <= y1 + tol)
    index = np.flatnonzero(near)
    # Chunks keep the (segments x edges) work arrays small.
    chunk = max(1, 200_000 // max(1, sum(len(r) for r in target.rings)))
    for k in range(0, len(index), chunk):
        part = index[k : k + chunk]
        out[part] = _polygon_segments_enter(region, a[part], b[part], tol)
    return out


def _edges_near_box(
    starts: FloatArray, ends: FloatArray, lo: FloatArray, hi: FloatArray, reach: float
) -> NDArray[np.bool_]:
    """Edges whose bounding box comes within ``reach`` of the box ``[lo, hi]``."""
    e_lo = np.minimum(starts, ends)
    e_hi = np.maximum(starts, ends)
    gap = np.maximum(np.maximum(e_lo - hi, lo - e_hi), 0.0)
    return np.asarray(np.hypot(gap[:, 0], gap[:, 1]) <= reach)


def ray_cast(
    region: Region,
    origins: ArrayLike,
    directions: ArrayLike,
    max_range: float = np.inf,
    *,
    min_t: float = 0.0,
) -> FloatArray:
    """Distance along each ray to the first point of ``region``'s boundary.

    Parameters
    ----------
    region : Circle, Polygon or Outside
    origins, directions : (..., 2) array_like
        Ray origins and directions (normalised internally).
    max_range : float
        Rays that meet nothing within this distance return ``inf``.
    min_t : float
        Ignore contacts closer than this (e.g. the boundary the robot stands on).

    Returns
    -------
    (...) ndarray
        Exact distances (closed form for circles, edge intersections for polygons).
    """
    return ray_cast_edges(region, origins, directions, max_range, min_t=min_t)[0]


def ray_cast_edges(
    region: Region,
    origins: ArrayLike,
    directions: ArrayLike,
    max_range: float = np.inf,
    *,
    min_t: float = 0.0,
) -> tuple[FloatArray, NDArray[np.int_]]:
    """Distance along each ray to ``region``'s boundary, and the polygon edge hit.

    Parameters
    ----------
    region : Circle, Polygon or Outside
    origins, directions : (..., 2) array_like
        Ray origins and directions (normalised internally).
    max_range : float
        Rays that meet nothing within this distance return ``inf``.
    min_t : float
        Ignore contacts closer than this (e.g. the boundary the robot stands on).

    Returns
    -------
    distance : (...) ndarray
        As :func:`ray_cast`.
    edge : (...) ndarray of int
        The edge hit, indexed as in
        :func:`~motionlab.geometry.distance.polygon_edges`; ``-1`` for a
        circle or a ray that meets nothing.
    """
    o = np.asarray(origins, dtype=float)
    v = np.asarray(directions, dtype=float)
    o, v = np.broadcast_arrays(o, v)
    shape = o.shape[:-1]
    o = o.reshape(-1, 2)
    v = v.reshape(-1, 2)
    v = v / np.linalg.norm(v, axis=1, keepdims=True)
    target = base_shape(region)
    if isinstance(target, Circle):
        f = o - target.center_array
        bq = np.einsum("ij,ij->i", f, v)
        cq = np.einsum("ij,ij->i", f, f) - target.radius**2
        disc = bq * bq - cq
        root = np.sqrt(np.where(disc >= 0, disc, np.nan))
        cand = np.stack([-bq - root, -bq + root], axis=1)
        index = np.full(2, -1)
    else:
        starts, ends = polygon_edges(target)
        index = np.arange(len(starts))
        if np.isfinite(max_range) and len(o):
            # Edges farther than the range from every origin cannot be hit
            # within it (exact: the distance to the origins' bounding box is
            # a lower bound); a many-edged polygon then costs its near edges.
            near = _edges_near_box(starts, ends, o.min(axis=0), o.max(axis=0), max_range)
            starts, ends = starts[near], ends[near]
            if len(starts) == 0:
                return np.full(shape, np.inf), np.full(shape, -1)
            index = np.flatnonzero(near)
        e = ends - starts
        denom = v[:, None, 0] * e[None, :, 1] - v[:, None, 1] * e[None, :, 0]
        w = starts[None, :, :] - o[:, None, :]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            t = (w[..., 0] * e[None, :, 1] - w[..., 1] * e[None, :, 0]) / denom
            u = (w[..., 0] * v[:, None, 1] - w[..., 1] * v[:, None, 0]) / denom
        cand = np.where((u >= 0) & (u <= 1), t, np.nan)
    cand = np.where(np.isfinite(cand) & (cand >= min_t), cand, np.inf)
    first = np.argmin(cand, axis=1)
    best = cand[np.arange(len(cand)), first]
    hit = np.isfinite(best) & (best <= max_range)
    best = np.where(hit, best, np.inf)
    edge = np.where(hit, index[first], -1)
    return best.reshape(shape), edge.reshape(shape)
