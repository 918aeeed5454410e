"""Analytic range sensing for Tangent Bug: what a robot at ``x`` sees within range ``R``.

The range function ``rho(x, theta)`` is the distance along direction ``theta``
to the first wall; the sensor reports ``rho_R = rho`` where ``rho < R`` and
nothing (``inf``) elsewhere (Kamon, Rivlin & Rimon 1998; Choset et al.,
*Principles of Robot Motion*, 2005, section 2.3). The endpoints ``O_i`` of the
intervals on which ``rho_R`` is continuous are what Tangent Bug steers by.

How it is computed exactly, without a fan of rays as the answer
----------------------------------------------------------------
Around ``x`` the circle of directions is cut at every *critical angle* where
the first wall hit can change: the tangent directions to every circle, the
direction of every polygon vertex, the directions of the points where the
range circle ``|p - x| = R`` meets a boundary, and (for the wall the robot
stands on) the boundary's tangent directions at ``x``. Between two
consecutive critical angles the first feature hit (one circle's near or far
side, one polygon edge, or nothing within range) cannot change, because walls
are disjoint and each feature enters or leaves view only at one of those
angles. One exact ray cast (:func:`motionlab.geometry.intersect.ray_cast`) in
the middle of each sector identifies the feature; the feature's closed form
then gives ``rho`` anywhere in the sector, in particular its exact limits at
the sector's ends, which decide continuity and give the ``O_i`` points
(tangent points, occluding vertices, range-circle intersections, and the far
ends of occlusion jumps).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.geometry.angles import TWO_PI, wrap_angle
from motionlab.geometry.collision import entering
from motionlab.geometry.distance import (
    polygon_edges,
    segment_projection,
    signed_distance,
    signed_distance_within,
)
from motionlab.geometry.intersect import first_entry, ray_cast_edges
from motionlab.geometry.shapes import Circle, Polygon, Region, base_shape
from motionlab.worlds import World

__all__ = ["Endpoint", "Sector", "Sensing", "sense"]

FloatArray = NDArray[np.float64]

FeatureKind = Literal["near", "far", "edge", "range", "contact"]
_KINDS: tuple[FeatureKind, ...] = ("near", "far", "edge", "range", "contact")

# The ray cast ignores the boundary of a wall under the robot closer than
# this many tolerances (the robot's own contact).
_CONTACT_SKIP = 10


@dataclass(frozen=True, slots=True)
class Sector:
    """Directions ``[theta0, theta1)`` in which the first thing seen is one feature.

    ``kind`` is ``near``/``far`` (the near or far side of circle ``wall``),
    ``edge`` (edge ``edge`` of polygon ``wall``, indexed as in
    :func:`~motionlab.geometry.distance.polygon_edges`), ``range`` (nothing
    within range) or ``contact`` (directions entering the wall the robot
    stands on: ``rho = 0``).
    """

    theta0: float
    theta1: float
    kind: FeatureKind
    wall: int | None = None
    edge: int = -1


@dataclass(frozen=True, slots=True)
class Endpoint:
    """An endpoint ``O_i`` of a continuity interval of ``rho_R``.

    ``wall`` is the wall the point lies on, ``theta`` its direction from the
    robot, ``distance`` its distance from the robot.
    """

    point: tuple[float, float]
    wall: int
    theta: float
    distance: float


def _unit(theta: ArrayLike) -> FloatArray:
    t = np.asarray(theta, dtype=float)
    return np.stack([np.cos(t), np.sin(t)], axis=-1)


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.asarray(a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0])


def _circle_roots(circle: Circle, x: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Near and far ray parameters of ``x + t v`` (unit ``v``) on ``circle``.

    The discriminant is clamped at 0 so that the value at an exact tangent
    direction is the tangent point (the two roots meet there).
    """
    f = x - circle.center_array
    b = v @ f
    c = float(f @ f) - circle.radius**2
    root = np.sqrt(np.maximum(b * b - c, 0.0))
    return -b - root, -b + root


@dataclass(frozen=True, slots=True)
class Sensing:
    """What the sensor sees from ``origin``: sectors, continuity endpoints, the visible set.

    Use :func:`sense` to build one.
    """

    origin: tuple[float, float]
    sensor_range: float
    sectors: tuple[Sector, ...]
    endpoints: tuple[Endpoint, ...]
    world: World
    contact: tuple[int, ...] = ()
    # Per sector, as arrays (what the sectors say, for vectorised closed
    # forms): the kind's code in ``_KINDS``, the wall (-2: none), the edge.
    codes: NDArray[np.int_] = field(
        default_factory=lambda: np.zeros(0, int), repr=False, compare=False
    )
    walls: NDArray[np.int_] = field(
        default_factory=lambda: np.zeros(0, int), repr=False, compare=False
    )
    edges: NDArray[np.int_] = field(
        default_factory=lambda: np.zeros(0, int), repr=False, compare=False
    )

    # -- the range function -------------------------------------------------

    def _feature_distance(self, sector: Sector, theta: ArrayLike) -> FloatArray:
        """Exact ``rho`` of ``sector``'s feature in directions ``theta`` (inf for ``range``)."""
        t = np.asarray(theta, dtype=float)
        x = np.asarray(self.origin)
        if sector.kind == "range":
            return np.full(t.shape, math.inf)
        if sector.kind == "contact":
            return np.zeros(t.shape)
        assert sector.wall is not None
        shape = base_shape(self.world.wall(sector.wall))
        v = _unit(t)
        if isinstance(shape, Circle):
            near, far = _circle_roots(shape, x, v)
            return near if sector.kind == "near" else far
        starts, ends = polygon_edges(shape)
        a, e = starts[sector.edge], ends[sector.edge] - starts[sector.edge]
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.asarray(_cross(a - x, e) / _cross(v, e))

    def _feature_distances(self, index: NDArray[np.int_], theta: FloatArray) -> FloatArray:
        """:meth:`_feature_distance` of sectors ``index[k]`` at ``theta[k]``, vectorised.

        One closed form per wall over all its sectors, so that a polygon of
        many edges (many sectors) costs array work, not a Python loop.
        """
        x = np.asarray(self.origin)
        out = np.full(len(index), math.inf)
        codes, walls, edge = self.codes[index], self.walls[index], self.edges[index]
        out[codes == _KINDS.index("contact")] = 0.0
        felt = (codes != _KINDS.index("contact")) & (codes != _KINDS.index("range"))
        for wall in np.unique(walls[felt]).tolist():
            rows = np.flatnonzero(felt & (walls == wall))
            shape = base_shape(self.world.wall(wall))
            v = _unit(theta[rows])
            if isinstance(shape, Circle):
                near, far = _circle_roots(shape, x, v)
                out[rows] = np.where(codes[rows] == _KINDS.index("near"), near, far)
                continue
            starts, ends = polygon_edges(shape)
            a, e = starts[edge[rows]], ends[edge[rows]] - starts[edge[rows]]
            with np.errstate(divide="ignore", invalid="ignore"):
                out[rows] = _cross(a - x, e) / _cross(v, e)
        return out

    def _sector_index(self, theta: FloatArray) -> NDArray[np.int_]:
        starts = np.array([s.theta0 for s in self.sectors])
        rel = wrap_angle(theta - starts[0])
        k = np.searchsorted(wrap_angle(starts - starts[0]), rel, side="right") - 1
        return np.asarray(np.clip(k, 0, len(self.sectors) - 1))

    def rho(self, theta: ArrayLike) -> FloatArray:
        """``rho_R(x, theta)``: distance to the first wall if below the range, else ``inf``.

        Directions into the wall the robot stands on give 0, for any range.

        Parameters
        ----------
        theta : (...) array_like
            Directions in radians.

        Returns
        -------
        (...) ndarray
        """
        t = np.asarray(theta, dtype=float)
        flat = t.reshape(-1)
        k = self._sector_index(flat)
        out = np.empty(flat.shape)
        for index in np.unique(k).tolist():
            mask = k == index
            out[mask] = self._feature_distance(self.sectors[index], flat[mask])
        # Contact (rho = 0) is sensed at any range, R = 0 included.
        out = np.where((out < self.sensor_range) | (out == 0), out, math.inf)
        return out.reshape(t.shape)

    # -- the visible set ----------------------------------------------------

    def closest_visible(self, target: ArrayLike) -> tuple[float, tuple[float, float]]:
        """The point of the visible set nearest ``target``, and its distance.

        The visible set is ``{x + t u(theta) : 0 <= t <= min(rho(theta), R)}``
        (star-shaped about ``x``). Its nearest point to ``target`` lies on its
        boundary: an obstacle piece, a range-circle arc, or a radial segment
        at a critical angle (the occlusion edges). Each is handled in closed
        form. This gives Tangent Bug's ``d_reach``.

        Parameters
        ----------
        target : (2,) array_like

        Returns
        -------
        distance : float
        point : (x, y)
        """
        g = np.asarray(target, dtype=float)
        x = np.asarray(self.origin)
        best_d = float(np.linalg.norm(g - x))
        if best_d == 0:
            return 0.0, self.origin
        theta_g = math.atan2(g[1] - x[1], g[0] - x[0])
        rho_g = float(self.rho(theta_g))
        reach_g = min(rho_g, self.sensor_range)
        if reach_g >= best_d:
            return 0.0, (float(g[0]), float(g[1]))
        points = self._boundary_candidates(g)
        gaps = np.hypot(points[:, 0] - g[0], points[:, 1] - g[1])
        # The first of the nearest, in the order the sectors go round (the
        # robot's own position first): ties are settled as a scan would.
        k = int(np.argmin(gaps))
        return float(gaps[k]), (float(points[k, 0]), float(points[k, 1]))

    def _radii(self, index: NDArray[np.int_], theta: FloatArray) -> FloatArray:
        """:meth:`_radius` of sectors ``index[k]`` at ``theta[k]``, vectorised."""
        rho = self._feature_distances(index, theta)
        clamped = np.where(np.isnan(rho), 0.0, np.clip(rho, 0.0, self.sensor_range))
        return np.where(self.codes[index] == _KINDS.index("range"), self.sensor_range, clamped)

    def _boundary_candidates(self, g: FloatArray) -> FloatArray:
        """Candidate nearest points to ``g`` on the visible set's boundary, ``(1 + 4 K, 2)``.

        The robot's position, then per sector: the outer piece's two ends,
        the piece's own nearest point (the clamped foot on an edge, the
        radial point of a circle or of the range circle when the sector
        holds it) and the nearest point of the radial segment at the
        sector's start (an occlusion or range edge, as long as the farther
        of the two sides' limits). Missing candidates are ``inf``.
        """
        x = np.asarray(self.origin)
        count = len(self.sectors)
        here = np.arange(count)
        theta0 = np.array([sec.theta0 for sec in self.sectors])
        theta1 = np.array([sec.theta1 for sec in self.sectors])
        codes = self.codes
        u0, u1 = _unit(theta0), _unit(theta1)
        r0, r1 = self._radii(here, theta0), self._radii(here, theta1)
        with np.errstate(invalid="ignore"):
            p0 = np.where(np.isfinite(r0)[:, None], x + r0[:, None] * u0, np.inf)
            p1 = np.where(np.isfinite(r1)[:, None], x + r1[:, None] * u1, np.inf)
        extra = np.full((count, 2), np.inf)
        # An edge's piece is straight: clamp the projection of the target.
        edge = (codes == _KINDS.index("edge")) & np.isfinite(r0) & np.isfinite(r1)
        ab = p1[edge] - p0[edge]
        denom = np.einsum("ij,ij->i", ab, ab)
        along = np.einsum("ij,ij->i", g - p0[edge], ab) / np.where(denom > 0, denom, 1.0)
        along = np.where(denom > 0, np.clip(along, 0.0, 1.0), 0.0)
        extra[edge] = p0[edge] + along[:, None] * ab
        # An arc's piece: the circle's point nearest the target, if the sector holds it.
        centres = np.tile(x, (count, 1))
        radii = np.full(count, self.sensor_range)
        for k in np.flatnonzero(
            (codes == _KINDS.index("near")) | (codes == _KINDS.index("far"))
        ).tolist():
            circle = base_shape(self.world.wall(int(self.walls[k])))
            assert isinstance(circle, Circle)
            centres[k], radii[k] = circle.center_array, circle.radius
        arc = (
            (codes == _KINDS.index("near"))
            | (codes == _KINDS.index("far"))
            | (codes == _KINDS.index("range"))
        ) & np.isfinite(radii)
        w = g - centres
        n = np.hypot(w[:, 0], w[:, 1])
        arc &= n > 0
        rows = np.flatnonzero(arc)
        q = centres[rows] + radii[rows, None] * w[rows] / n[rows, None]
        theta_q = np.arctan2(q[:, 1] - x[1], q[:, 0] - x[0])
        width = wrap_angle(theta1[rows] - theta0[rows])
        width = np.where(width == 0, TWO_PI, width)
        inside = wrap_angle(theta_q - theta0[rows]) <= width
        rq = self._radii(rows, theta_q)
        on = np.abs(rq - np.hypot(q[:, 0] - x[0], q[:, 1] - x[1])) <= 1e-9 * self.world.scale
        held = inside & on
        extra[rows[held]] = q[held]
        # A contact sector's piece is the robot's position.
        contact = codes == _KINDS.index("contact")
        p0[contact] = p1[contact] = extra[contact] = x
        # The radial segment at each sector's start.
        before = np.roll(here, 1)
        reach = np.maximum(r0, self._radii(before, theta0))
        t = np.minimum(np.maximum(u0 @ (g - x), 0.0), reach)
        radial = x + t[:, None] * u0
        per_sector = np.stack([p0, p1, extra, radial], axis=1).reshape(-1, 2)
        return np.concatenate([x[None, :], per_sector])

    def closest_on_wall(self, target: ArrayLike, wall: int) -> float:
        """Smallest distance to ``target`` over the visible boundary of ``wall`` (inf if unseen).

        On the wall the robot stands on, the edge under it is seen edge-on
        (no sector holds it): its stretch within range counts as well.
        """
        g = np.asarray(target, dtype=float)
        best = math.inf
        # The wall's sectors' outer pieces: their ends and own nearest points
        # (the first three candidates of each sector, the radial one aside).
        mine = np.flatnonzero((self.walls == wall) & (self.codes != _KINDS.index("range")))
        if len(mine):
            pieces = self._boundary_candidates(g)[1:].reshape(-1, 4, 2)[mine, :3].reshape(-1, 2)
            best = float(np.min(np.hypot(pieces[:, 0] - g[0], pieces[:, 1] - g[1])))
        shape = base_shape(self.world.wall(wall))
        if wall in self.contact and isinstance(shape, Polygon):
            x = np.asarray(self.origin)
            tol = 1e-9 * self.world.scale
            starts, ends = polygon_edges(shape)
            # The edges under the robot (found at twice the tolerance, then
            # decided exactly below).
            _, foot = segment_projection(x, starts, ends)
            under = np.flatnonzero(np.hypot(*(foot - x).T) <= 2 * tol)
            for a, b in zip(starts[under], ends[under], strict=True):
                e = b - a
                u = float((x - a) @ e) / float(e @ e)
                if not (-1e-12 <= u <= 1 + 1e-12) or np.hypot(*(a + u * e - x)) > tol:
                    continue
                for end in (a, b):
                    span = float(np.linalg.norm(end - x))
                    reach = min(span, self.sensor_range)
                    if span == 0:
                        continue
                    w = (end - x) / span
                    t = min(max(float((g - x) @ w), 0.0), reach)
                    best = min(best, float(np.linalg.norm(g - (x + t * w))))
        return best


def _critical_angles(
    world: World, x: FloatArray, sensor_range: float, contact: tuple[int, ...], tol: float
) -> FloatArray:
    """Every direction from ``x`` where the first feature hit may change."""
    angles: list[float] = []

    def towards(points: FloatArray) -> None:
        rel = points.reshape(-1, 2) - x
        keep = np.hypot(rel[:, 0], rel[:, 1]) > tol
        angles.extend(np.arctan2(rel[keep, 1], rel[keep, 0]).tolist())

    finite_range = 0 < sensor_range < math.inf
    for index, region in world.walls:
        shape = base_shape(region)
        if isinstance(shape, Circle):
            c = shape.center_array
            d = float(np.linalg.norm(c - x))
            if d > shape.radius and index not in contact:
                # Tangent directions: angle to the centre +- asin(r / d). Off
                # contact they are needed however close the circle is: a robot
                # just past the tolerance sees the circle's near side only
                # between them (the wall under the robot has its own below).
                alpha = math.atan2(c[1] - x[1], c[0] - x[0])
                beta = math.asin(shape.radius / d)
                angles.extend([alpha - beta, alpha + beta])
            if finite_range:
                towards(_circle_circle(x, sensor_range, c, shape.radius, tol))
        else:
            starts, ends = polygon_edges(shape)
            if finite_range:
                # A corner beyond the range cannot change what is seen within
                # it: there its edges meet the range circle first, and those
                # crossings are critical angles of their own.
                gap = np.hypot(starts[:, 0] - x[0], starts[:, 1] - x[1])
                towards(starts[gap <= sensor_range + tol])
            else:
                towards(starts)
            if finite_range:
                towards(_circle_segments(x, sensor_range, starts, ends, tol))
        if index in contact:
            # The wall under the robot: its tangent directions bound the blocked cone.
            if isinstance(shape, Circle):
                radial = x - shape.center_array
                angles.extend(
                    [math.atan2(radial[0], -radial[1]), math.atan2(-radial[0], radial[1])]
                )
            else:
                starts, ends = polygon_edges(shape)
                e = ends - starts
                _, foot = segment_projection(x, starts, ends)
                on = np.hypot(*(foot - x).T) <= tol
                for k in np.flatnonzero(on).tolist():
                    angles.extend([math.atan2(e[k, 1], e[k, 0]), math.atan2(-e[k, 1], -e[k, 0])])
    a = np.sort(wrap_angle(np.asarray(angles, dtype=float)))
    if len(a) == 0:
        return np.array([0.0])
    keep = np.concatenate([[True], np.diff(a) > 1e-12])
    a = a[keep]
    if len(a) > 1 and a[-1] - a[0] > TWO_PI - 1e-12:
        a = a[:-1]
    return a


def _circle_circle(x: FloatArray, r0: float, c: FloatArray, r1: float, tol: float) -> FloatArray:
    """Intersection points ``(K, 2)`` of circles ``(x, r0)`` and ``(c, r1)``.

    Circles that overlap by less than ``tol`` (measured as a depth, like every
    graze, DESIGN.md section 7) touch: the single point of contact is
    returned, so that rounding cannot open a visible sliver of the range
    circle.
    """
    d = float(np.linalg.norm(c - x))
    if d == 0 or d > r0 + r1 + tol or d < abs(r0 - r1) - tol:
        return np.empty((0, 2))
    u = (c - x) / d
    a = (r0 * r0 - r1 * r1 + d * d) / (2 * d)
    m = x + a * u
    if min(r0 + r1 - d, d - abs(r0 - r1)) < tol:
        return m[None, :]
    h = math.sqrt(max(r0 * r0 - a * a, 0.0))
    perp = np.array([-u[1], u[0]])
    return np.array([m + h * perp, m - h * perp])


def _circle_segments(
    x: FloatArray, r: float, starts: FloatArray, ends: FloatArray, tol: float
) -> FloatArray:
    """Points ``(K, 2)`` where the circle ``(x, r)`` crosses the segments.

    The chord is found from the exact perpendicular distance ``h`` of ``x``
    to each edge's line (a cross product, free of the cancellation in the
    quadratic's discriminant); an edge within ``tol`` of tangency touches the
    circle at the foot of the perpendicular only (see :func:`_circle_circle`).
    """
    e = ends - starts
    length = np.hypot(e[:, 0], e[:, 1])
    unit = e / length[:, None]
    f = x - starts
    along = np.einsum("ij,ij->i", f, unit)
    h = np.abs(unit[:, 0] * f[:, 1] - unit[:, 1] * f[:, 0])
    depth = r - h
    touch = np.abs(depth) < tol
    half = np.sqrt(np.clip(depth, 0.0, None) * (r + h))
    out = []
    for sign, keep in ((-1.0, depth >= tol), (1.0, depth >= tol), (0.0, touch)):
        t = along + sign * half
        good = keep & (t >= 0) & (t <= length)
        out.append(starts[good] + t[good, None] * unit[good])
    return np.concatenate(out)


def _circle_sides(circle: Circle, x: FloatArray, v: FloatArray, t: FloatArray) -> list[FeatureKind]:
    """Which side of ``circle`` each ray ``x + t[k] v[k]`` hits at distance ``t[k]``.

    Vectorised over the rays (``v`` is ``(K, 2)``, ``t`` is ``(K,)``); a
    polygon's feature, its edge, comes from the ray cast itself.
    """
    near, far = _circle_roots(circle, x, v)
    return ["near" if n_ else "far" for n_ in (np.abs(near - t) <= np.abs(far - t)).tolist()]


def _inside_past_contact(
    region: Region, x: FloatArray, v: FloatArray, reach: FloatArray, tol: float
) -> NDArray[np.bool_]:
    """Which rays ``x + t v[k]``, ``t`` up to ``reach[k]``, run inside the wall ``x`` stands on.

    The ray cast skips the contact wall's boundary within ``_CONTACT_SKIP *
    tol`` of ``x``, and :func:`~motionlab.geometry.collision.entering` takes
    a robot within ``tol`` of a corner for the corner itself. A robot a hair
    before a convex corner, on the edge leading to it, thus has a sliver of
    directions just outside the corner's wedge that enter the wall from
    where it really stands: they run a hair inside the next edge, where no
    boundary is crossed, and past a reflex corner at that edge's far end on
    into the wall. Beyond the skipped stretch no boundary of the wall is
    crossed before ``reach`` (the first hit), so one depth in the middle
    tells on which side each ray runs; a ray inside is blocked when it
    enters the wall by more than ``tol`` (:func:`first_entry`, which takes a
    run along an edge within the tolerance for the touch it is).
    """
    out = np.zeros(len(v), dtype=bool)
    skip = _CONTACT_SKIP * tol
    ahead = np.isfinite(reach) & (reach > skip)
    if not ahead.any():
        return out
    rows = np.flatnonzero(ahead)
    t_mid = 0.5 * (skip + reach[rows])
    depth = signed_distance_within(region, x + t_mid[:, None] * v[rows], tol)
    for k in rows[depth < 0].tolist():
        out[k] = first_entry(region, x, x + float(reach[k]) * v[k], tol=tol) is not None
    return out


def sense(
    world: World,
    x: ArrayLike,
    sensor_range: float = math.inf,
    *,
    contact: tuple[int, ...] | None = None,
) -> Sensing:
    """Sense the world from ``x`` with range ``sensor_range`` (``0``, finite or ``inf``).

    Parameters
    ----------
    world : World
    x : (2,) array_like
        Robot position, in free space or on a wall.
    sensor_range : float
        ``R >= 0``; ``0`` senses only contact, ``inf`` is unlimited.
    contact : tuple of int, optional
        Indices of the walls the robot stands on; found from the clearance
        (``|signed distance| <= 1e-9 * scale``) when omitted.

    Returns
    -------
    Sensing
        Sectors of constant first feature, the continuity endpoints ``O_i``,
        and methods for ``rho_R`` and the visible set.

    References
    ----------
    I. Kamon, E. Rivlin, E. Rimon, "A new range-sensor based globally
    convergent navigation algorithm for mobile robots", ICRA 1996 / IJRR
    17(9), 1998. H. Choset et al., *Principles of Robot Motion*, MIT Press,
    2005, section 2.3.
    """
    p = np.asarray(x, dtype=float)
    scale = world.scale
    tol = 1e-9 * scale
    if contact is None:
        contact = tuple(
            index for index, region in world.walls if abs(float(signed_distance(region, p))) <= tol
        )
    angles = _critical_angles(world, p, sensor_range, contact, tol)
    n = len(angles)
    ends = np.append(angles[1:], angles[0] + TWO_PI)
    mids = 0.5 * (angles + ends)
    v = _unit(mids)
    # One exact ray cast per wall over all sector midpoints; the smallest wins.
    best = np.full(n, math.inf)
    owner = np.full(n, -2)
    hit_edge = np.full(n, -1)  # the polygon edge each ray meets first
    for index, region in world.walls:
        if sensor_range == 0:
            break
        origins = np.broadcast_to(p, v.shape)
        min_t = _CONTACT_SKIP * tol if index in contact else 0.0
        hit, edge_hit = ray_cast_edges(region, origins, v, sensor_range, min_t=min_t)
        closer = hit < best
        best = np.where(closer, hit, best)
        owner = np.where(closer, index, owner)
        hit_edge = np.where(closer, edge_hit, hit_edge)
    contact_of = np.full(n, -2)
    for index in contact:
        region = world.wall(index)
        reach = np.minimum(best, sensor_range)
        into = entering(region, p, v, tol)
        # Only the rays not entering at once can run inside past the contact.
        rest = np.flatnonzero(~into)
        into[rest] = _inside_past_contact(region, p, v[rest], reach[rest], tol)
        contact_of = np.where(into & (contact_of == -2), index, contact_of)
    blocked = contact_of != -2
    seen = ~blocked & np.isfinite(best)
    kinds: list[FeatureKind] = ["range"] * n
    edges = np.full(n, -1)
    for wall in np.unique(owner[seen]).tolist():
        rows = np.flatnonzero(seen & (owner == wall))
        shape = base_shape(world.wall(wall))
        if isinstance(shape, Circle):
            found = _circle_sides(shape, p, v[rows], best[rows])
        else:
            found = ["edge"] * len(rows)
        for row, kind in zip(rows.tolist(), found, strict=True):
            kinds[row] = kind
        # The ray cast names the polygon edge each ray meets (-1 on a circle).
        edges[rows] = hit_edge[rows]
    kinds = ["contact" if blocked[k] else kinds[k] for k in range(n)]
    walls = np.where(blocked, contact_of, np.where(seen, owner, -2))
    edges = np.where(seen & ~blocked, edges, -1)
    sectors = [
        Sector(theta0, theta1, kind, None if wall == -2 else wall, edge)
        for theta0, theta1, kind, wall, edge in zip(
            angles.tolist(), ends.tolist(), kinds, walls.tolist(), edges.tolist(), strict=True
        )
    ]
    sensing = Sensing(
        (float(p[0]), float(p[1])),
        float(sensor_range),
        tuple(sectors),
        (),
        world,
        tuple(contact),
        np.array([_KINDS.index(kind) for kind in kinds], dtype=int),
        walls,
        edges,
    )
    return replace(sensing, endpoints=_endpoints(sensing, tol))


def _endpoints(sensing: Sensing, tol: float) -> tuple[Endpoint, ...]:
    """The ``O_i``: ends of sectors where ``rho_R`` jumps (occlusion) or leaves the range."""
    sectors = sensing.sectors
    if len(sectors) == 1:
        return ()
    x = np.asarray(sensing.origin)
    out: list[Endpoint] = []
    seen: set[tuple[float, float]] = set()

    def add(sector: Sector, theta: float, r: float) -> None:
        if sector.wall is None or not math.isfinite(r):
            return
        q = x + r * _unit(theta)
        shape = base_shape(sensing.world.wall(sector.wall))
        if isinstance(shape, Polygon):
            # An occluding corner is the polygon's vertex itself, bit for bit.
            corners = polygon_edges(shape)[0]
            gap = np.hypot(*(corners - q).T)
            k = int(np.argmin(gap))
            if gap[k] <= 10 * tol:
                q = corners[k].copy()
                r = float(np.linalg.norm(q - x))
        key = (round(float(q[0]) / tol), round(float(q[1]) / tol))
        if key in seen:
            return
        seen.add(key)
        out.append(Endpoint((float(q[0]), float(q[1])), sector.wall, float(theta), float(r)))

    count = len(sectors)
    thetas = wrap_angle(np.array([sec.theta1 for sec in sectors]))
    here = np.arange(count)
    r_befores = sensing._feature_distances(here, thetas).tolist()
    r_afters = sensing._feature_distances((here + 1) % count, thetas).tolist()
    for k, before in enumerate(sectors):
        after = sectors[(k + 1) % count]
        theta = float(thetas[k])
        r_before, r_after = r_befores[k], r_afters[k]
        vis_before = before.kind != "range" and r_before < sensing.sensor_range + tol
        vis_after = after.kind != "range" and r_after < sensing.sensor_range + tol
        if vis_before and vis_after and abs(r_before - r_after) <= tol * 10:
            continue
        if vis_before:
            add(before, theta, r_before)
        if vis_after:
            add(after, theta, r_after)
    return tuple(out)
