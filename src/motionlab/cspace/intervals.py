"""Exact C-obstacles of the RR arm as unions of angular intervals.

For a link pivoting at ``P`` with length ``L`` (a segment, or a capsule of
half-width ``w``), the set of link angles at which it meets a closed
obstacle ``O`` is the *angular shadow* of ``(O + B_w) ∩ D(P, L)`` seen from
``P`` (``B_w`` the disk of radius ``w``, ``D(P, L)`` the disk the link
sweeps). When ``P`` is outside ``O + B_w``, every ray from ``P`` into that
set crosses its boundary first, so the shadow is the union of the shadows
of boundary pieces, and ``O + B_w`` is ``O`` together with the stadium
round each edge. Hence two primitives suffice, each with closed-form end
points (Lozano-Pérez 1983, "Spatial planning: a configuration space
approach"; Choset et al., *Principles of Robot Motion*, section 3.3):

* a **segment** (a polygon edge, or an edge offset by ``w``): clip it to
  ``D(P, L)`` by solving ``|a + s (b - a) - P| = L`` (the circle of radius
  ``L`` round the pivot against the edge), keep ``s`` in ``[0, 1]`` (the
  edge's end points, i.e. vertices within reach), and take the angles of
  the two clipped end points; the shadow is the shorter arc between them;
* a **disk** (a circular obstacle of radius ``r + w``, or a vertex disk of
  radius ``w``) at distance ``d`` seen from ``P``: the interval of half-width
  ``asin(r / d)`` round its direction when the tangent points are within
  reach (``d^2 - r^2 <= L^2``), otherwise ``acos((d^2 + L^2 - r^2) / (2 d L))``
  (where the reach circle meets the disk), empty when ``d - r > L``;

plus, for a disk-shaped world boundary, the interval where the link's tip
leaves the disk. A pivot inside ``O + B_w`` blocks every angle.

Link 1 pivots at the base with angle ``q1``, so its intervals block whole
``q1`` columns; link 2 pivots at the elbow (a function of ``q1``) with
absolute angle ``q1 + q2``. Every function is vectorised over an array of
pivots, so a whole raster's columns come from one call, and the exact
single-configuration test is the one-element case.

Intervals are closed (touching is a collision) and stored as ``start`` in
``[0, 2 pi)`` and ``length`` in ``[0, 2 pi]``; an empty slot has length
:data:`EMPTY` (negative).

References
----------
T. Lozano-Pérez, "Spatial planning: a configuration space approach", IEEE
Trans. Computers C-32(2) (1983) 108-120, doi:10.1109/TC.1983.1676196.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.cspace.arm import elbow_positions, forward_kinematics, require_arm
from motionlab.cspace.torus import TWO_PI, angle_difference, wrap_angle
from motionlab.errors import WorldError
from motionlab.geometry.distance import polygon_edges, signed_distance
from motionlab.geometry.shapes import Circle, Outside, Polygon, Region, base_shape
from motionlab.worlds import World
from motionlab.worlds.world import RRArm

__all__ = [
    "EMPTY",
    "AngleIntervals",
    "check_arm_configurations",
    "collides",
    "collides_many",
    "link1_intervals",
    "link2_intervals",
    "shadow_intervals",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

EMPTY = -1.0


@dataclass(frozen=True, slots=True)
class AngleIntervals:
    """Closed angular intervals ``[start, start + length]`` (mod ``2 pi``).

    Attributes
    ----------
    start : (..., K) ndarray
        In ``[0, 2 pi)``.
    length : (..., K) ndarray
        In ``[0, 2 pi]``; :data:`EMPTY` (< 0) marks an unused slot.
    """

    start: FloatArray
    length: FloatArray

    def contains(self, angle: ArrayLike) -> BoolArray:
        """Whether ``angle`` ``(...)`` lies in any of the ``K`` intervals; result ``(...)``."""
        a = np.asarray(angle, dtype=float)[..., None]
        offset = wrap_angle(a - self.start)
        return np.asarray(((offset <= self.length) | (self.length >= TWO_PI)).any(axis=-1))

    def shifted(self, by: ArrayLike) -> AngleIntervals:
        """The intervals moved by ``-by`` (``by`` broadcast against ``(...)``)."""
        b = np.asarray(by, dtype=float)[..., None]
        return AngleIntervals(wrap_angle(self.start - b), self.length)


def _segment_shadow(
    pivot: FloatArray, reach: float, a: FloatArray, b: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Shadows ``(N, K)`` of segments ``a -> b`` ``(K, 2)`` clipped to ``D(pivot, reach)``."""
    d = a[None, :, :] - pivot[:, None, :]
    e = b - a
    qa = np.einsum("kj,kj->k", e, e)[None, :]
    qb = np.einsum("nkj,kj->nk", d, e)
    qc = np.einsum("nkj,nkj->nk", d, d) - reach * reach
    disc = qb * qb - qa * qc
    root = np.sqrt(np.maximum(disc, 0.0))
    s0 = np.maximum((-qb - root) / qa, 0.0)
    s1 = np.minimum((-qb + root) / qa, 1.0)
    valid = (disc >= 0.0) & (s0 <= s1)
    p0 = d + s0[..., None] * e[None]
    p1 = d + s1[..., None] * e[None]
    alpha0 = np.arctan2(p0[..., 1], p0[..., 0])
    delta = angle_difference(alpha0, np.arctan2(p1[..., 1], p1[..., 0]))
    start = wrap_angle(alpha0 + np.minimum(delta, 0.0))
    return start, np.where(valid, np.abs(delta), EMPTY)


def _disk_shadow(
    pivot: FloatArray, reach: float, centers: FloatArray, radii: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Shadows ``(N, K)`` of disks ``(K, 2)``, ``(K,)`` within ``D(pivot, reach)``."""
    v = centers[None, :, :] - pivot[:, None, :]
    dist = np.hypot(v[..., 0], v[..., 1])
    r = radii[None, :]
    safe = np.maximum(dist, 1e-300)
    tangent_in_reach = dist * dist - r * r <= reach * reach
    half = np.where(
        tangent_in_reach,
        np.arcsin(np.clip(r / safe, -1.0, 1.0)),
        np.arccos(np.clip((dist * dist + reach * reach - r * r) / (2.0 * safe * reach), -1, 1)),
    )
    beta = np.arctan2(v[..., 1], v[..., 0])
    length = np.where(dist - r <= reach, 2.0 * half, EMPTY)
    return wrap_angle(beta - half), np.where(dist <= r, TWO_PI, length)


def _outside_disk_shadow(
    pivot: FloatArray, reach: float, center: FloatArray, radius: float
) -> tuple[FloatArray, FloatArray]:
    """Angles ``(N, 1)`` at which the link's tip reaches ``|x - center| >= radius``."""
    v = pivot - center
    rho = np.hypot(v[:, 0], v[:, 1])
    gamma = np.arctan2(v[:, 1], v[:, 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        k = (radius * radius - rho * rho - reach * reach) / (2.0 * reach * rho)
    # At rho == 0 every direction reaches the same distance ``reach``.
    k = np.where(rho > 0, k, np.where(reach >= radius, -np.inf, np.inf))
    half = np.arccos(np.clip(k, -1.0, 1.0))
    length = np.where(k > 1.0, EMPTY, np.where(k <= -1.0, TWO_PI, 2.0 * half))
    return wrap_angle(gamma - half)[:, None], length[:, None]


def _capsule_parts(
    a: FloatArray, b: FloatArray, width: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Edges offset by ``±width`` (the stadiums' long sides) and vertex disk centres."""
    e = b - a
    n = np.stack([-e[:, 1], e[:, 0]], axis=1) / np.hypot(e[:, 0], e[:, 1])[:, None]
    starts = np.concatenate([a + width * n, a - width * n])
    ends = np.concatenate([b + width * n, b - width * n])
    return starts, ends, a


def shadow_intervals(
    region: Region, pivot: ArrayLike, reach: float, width: float = 0.0
) -> AngleIntervals:
    """Link angles at which a link from ``pivot`` meets ``region``.

    Parameters
    ----------
    region : Circle, Polygon or Outside
        A closed forbidden region (``Outside`` is a world boundary).
    pivot : (N, 2) array_like
        The link's pivot for each of ``N`` queries.
    reach : float
        Link length ``L > 0``.
    width : float
        Capsule half-width ``w >= 0``.

    Returns
    -------
    AngleIntervals
        Shape ``(N, K)``, absolute link angles; the union over ``K`` is the
        exact blocked set.
    """
    p = np.asarray(pivot, dtype=float).reshape(-1, 2)
    parts: list[tuple[FloatArray, FloatArray]] = []
    shape = base_shape(region)
    if isinstance(region, Outside) and isinstance(shape, Circle):
        inner = shape.radius - width
        if inner <= 0:
            parts.append((np.zeros((len(p), 1)), np.full((len(p), 1), TWO_PI)))
        else:
            parts.append(_outside_disk_shadow(p, reach, np.array(shape.center), inner))
    elif isinstance(shape, Circle):
        parts.append(
            _disk_shadow(p, reach, np.array([shape.center]), np.array([shape.radius + width]))
        )
    else:
        assert isinstance(shape, Polygon)
        a, b = polygon_edges(shape)
        parts.append(_segment_shadow(p, reach, a, b))
        if width > 0:
            oa, ob, centres = _capsule_parts(a, b, width)
            parts.append(_segment_shadow(p, reach, oa, ob))
            parts.append(_disk_shadow(p, reach, centres, np.full(len(centres), width)))
    # A pivot inside the (widened) region blocks every angle.
    inside = signed_distance(region, p) <= width
    parts.append((np.zeros((len(p), 1)), np.where(inside, TWO_PI, EMPTY)[:, None]))
    return AngleIntervals(
        np.concatenate([s for s, _ in parts], axis=1),
        np.concatenate([n for _, n in parts], axis=1),
    )


def link1_intervals(arm: RRArm, region: Region, width: float | None = None) -> AngleIntervals:
    """The ``q1`` intervals ``(1, K)`` where link 1 meets ``region`` (whole columns)."""
    w = arm.width if width is None else width
    return shadow_intervals(region, np.array([arm.base]), arm.links[0], w)


def link2_intervals(
    arm: RRArm, region: Region, q1: ArrayLike, width: float | None = None
) -> AngleIntervals:
    """The ``q2`` intervals ``(N, K)`` where link 2 meets ``region``, for ``q1`` ``(N,)``.

    Link 2 pivots at the elbow; its absolute angle is ``q1 + q2``, so the
    absolute shadow is shifted by ``-q1``.
    """
    w = arm.width if width is None else width
    angles = np.asarray(q1, dtype=float).reshape(-1)
    absolute = shadow_intervals(region, elbow_positions(arm, angles), arm.links[1], w)
    return absolute.shifted(angles)


def collides_many(
    world: World, q: ArrayLike, *, widths: tuple[float, float] | None = None
) -> BoolArray:
    """Exact collision of configurations ``q`` ``(M, 2)`` with each wall.

    Parameters
    ----------
    world : World
        A world with an arm.
    q : (M, 2) array_like
        Configurations ``(q1, q2)`` in radians.
    widths : (float, float), optional
        Half-widths of links 1 and 2 instead of the arm's.

    Returns
    -------
    (M, W) bool ndarray
        Column ``j`` is wall ``world.walls[j]`` (obstacles in order, then the
        boundary if there is one).
    """
    arm = require_arm(world)
    qa = np.asarray(q, dtype=float).reshape(-1, 2)
    out = np.zeros((len(qa), len(world.walls)), dtype=bool)
    for j, (_, region) in enumerate(world.walls):
        w1, w2 = widths if widths is not None else (arm.width, arm.width)
        hit1 = link1_intervals(arm, region, w1).contains(qa[:, 0])
        hit2 = link2_intervals(arm, region, qa[:, 0], w2).contains(qa[:, 1])
        out[:, j] = hit1 | hit2
    return out


def collides(world: World, q: Sequence[float] | ArrayLike) -> tuple[bool, tuple[int, ...]]:
    """Exact test of one configuration ``(q1, q2)``: whether it collides, and with which walls.

    Parameters
    ----------
    world : World
        A world with an arm.
    q : (2,) array_like
        The configuration ``(q1, q2)`` in radians.

    Returns
    -------
    collides : bool
    walls : tuple of int
        Indices of the obstacles hit (``-1``: the world boundary).

    Examples
    --------
    >>> from motionlab.geometry.shapes import Circle
    >>> from motionlab.worlds.world import RRArm
    >>> w = World(obstacles=[Circle((1.5, 0), 0.2)], arm=RRArm((0, 0), (1, 1)))
    >>> collides(w, (0.0, 0.0))
    (True, (0,))
    """
    hits = collides_many(world, np.asarray(q, dtype=float).reshape(1, 2))[0]
    indices = tuple(int(world.walls[j][0]) for j in np.flatnonzero(hits))
    return bool(hits.any()), indices


def check_arm_configurations(world: World) -> None:
    """Raise :class:`WorldError` if ``arm.start`` or ``arm.goal`` is in collision.

    Parameters
    ----------
    world : World
        A world with an arm; configurations it does not give are not checked.

    Raises
    ------
    WorldError
        Naming the configuration and the walls it hits.
    """
    arm = require_arm(world)
    for name in ("start", "goal"):
        q = getattr(arm, name)
        if q is None:
            continue
        hit, walls = collides(world, q)
        if hit:
            tip = forward_kinematics(arm, q)[2]
            what = ", ".join("the boundary" if i == -1 else f"obstacle {i}" for i in walls)
            raise WorldError(
                f"arm.{name} {list(q)}: the arm (tip at ({tip[0]:.4g}, {tip[1]:.4g})) "
                f"collides with {what}; it must be a collision-free configuration"
            )
