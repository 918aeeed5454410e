"""Tangent Bug (Kamon, Rivlin & Rimon 1998) with an analytic range sensor.

The robot senses the walls within range ``R`` (:mod:`motionlab.planners.sensing`)
and alternates two behaviours (Choset et al., *Principles of Robot Motion*,
2005, section 2.3):

Motion to goal
    Head for the goal while the segment toward it is free within ``R``.
    Otherwise head for the endpoint ``O_i`` of the sensed boundary intervals
    that minimises the heuristic ``d(x, O_i) + d(O_i, goal)``, among those
    with ``d(O_i, goal) < d(x, goal)``. On a wall whose boundary blocks the
    goal direction at once, the best endpoint is the robot's own contact
    point, so the robot slides along that boundary (the follower walks it
    exactly) while the distance to the goal decreases.
Boundary following
    Entered when the heuristic stops decreasing (a local minimum: no
    eligible endpoint, the heuristic grows, or the slide reaches a local
    minimum of the distance to the goal). The robot follows the blocking
    wall in the same direction keeping ``d_followed`` (the least distance to
    the goal seen on that wall) and ``d_reach`` (the distance to the goal of
    the visible point closest to it), and goes back to motion to goal as
    soon as ``d_reach < d_followed``, moving first to that visible point. A
    complete loop round the wall proves the goal unreachable.

Sensor ranges
-------------
``R = 0`` is a contact sensor, and so is any ``R`` up to the geometric
tolerance ``1e-9 * world.scale`` (within it every wall seen is touched
already, and a leave test ``d_reach < d_followed`` could never pass the
tolerance): the robot moves toward the goal until it
touches a wall, slides while the distance to the goal drops, and when
following it leaves at the first point that is closer to the goal than any
point followed so far and from which the goal direction is free (Bug2
without the m-line). ``R = inf`` sees every wall in line of sight; among
convex polygons the path runs corner to corner in straight segments.

Exactness
---------
Every straight move and boundary walk is exact (segments and arcs, lengths
summed in closed form). Events along a walk are exact (closed form) or
found by bisection to ``1e-12`` of the loop length
(:meth:`~motionlab.planners.follow.Walk.first_where`). Straight moves toward
a fixed endpoint (a tangent point or a vertex inside the range) are one
segment, cut short where the goal first comes into view (bisection). The
only integrated motion is toward an endpoint on the range circle (finite
``R``), which moves with the robot: there the robot advances in steps of
``step`` (default ``min(R, world.scale) / 128``) toward the current endpoint,
lengthened to ``step * R / d`` at a distance ``d`` from the endpoint's wall
(heading for a point of the range circle on a wall, the path turns at a rate
of about ``d / R^2``, so it is nearly straight there); within one step of the
wall the robot moves onto it and slides along it exactly. The approach to a
wall therefore takes about ``R / step`` steps whatever ``R`` is, not
``(R / step) ln(R / tol)``.
``tests/planners/test_tangent_bug.py`` runs such worlds with the default
step and with half of it and checks the lengths agree within ``1e-3``
relative (on the problem set's disk world with R = 2 and R = 5 they agree
to about ``4e-5``; the error is first order in the step).

Budget
------
One ``max_steps`` step is one decision: a straight move, a slide, a
boundary-following episode, an integration step, and each further round of
the contact-sensor leave search. A run that spends its budget inside a
search ends in ``max_steps``, never in ``unreachable`` (a proof); the
range-sensor leave search and the bisections are bounded by their sample
count and the floating-point precision.

Known limitations
-----------------
Two decisions are sampled rather than solved in closed form, so a window
narrower than the samples can be missed:

* Leaving during boundary following with ``R > 0``: ``d_reach`` and
  ``d_followed`` are evaluated with the analytic sensor at every corner of
  the followed wall, every 2 degrees of arc and 16 times per edge (on a
  ring of more than 64 edges, 1024 samples in all, down to the corners
  alone on a ring of 1024 edges or more); the
  first sample with ``d_reach < d_followed`` is bisected to ``1e-12`` of
  the loop. A stretch where ``d_reach < d_followed`` holds only between two
  samples (shorter than 1/16 of an edge or 2 degrees of arc) is not seen,
  and the robot leaves later or (after a full loop) reports the goal
  unreachable. ``R = 0`` has no such gap: its leave test is exact.
* Motion toward a fixed endpoint ``O_i`` is one straight segment, cut only
  where the goal comes into view. The paper re-chooses the best endpoint
  continuously; an endpoint that becomes better mid-segment (say a pocket
  corner of a U that starts to occlude as the robot passes over it) is not
  taken, so the robot keeps to its first choice. With ``R = inf`` among
  convex obstacles this is what keeps the path corner to corner (the
  problem set's answer to problem 2 c); in rare finite-``R`` worlds it
  gives a different (there: shorter) path than the paper's rule.

References
----------
I. Kamon, E. Rivlin and E. Rimon, "TangentBug: A range-sensor-based
navigation algorithm", International Journal of Robotics Research 17(9),
934-953, 1998, doi:10.1177/027836499801700903. H. Choset et al., *Principles
of Robot Motion*, MIT Press, 2005, section 2.3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motionlab.errors import ParameterError
from motionlab.geometry.bisection import first_true
from motionlab.geometry.collision import entering, entering_from, segments_free, wall_at
from motionlab.geometry.distance import signed_distance
from motionlab.planners._checks import check_choice, check_max_steps
from motionlab.planners._path import PathBuilder
from motionlab.planners.follow import (
    ARC_STEP,
    Walk,
    contour_at,
    first_local_minimum,
    first_wall_hit,
    turn_direction,
)
from motionlab.planners.result import PlanResult, Status
from motionlab.planners.sensing import sense
from motionlab.worlds import World, check_world

__all__ = ["tangent_bug"]

FloatArray = NDArray[np.float64]

# Samples per edge when boundary following scans d_reach (then bisected),
# and the most samples a ring's edges get in all: a ring of many edges
# (a 1000-gon drawn for a circle) is sampled at its corners only, which is
# finer than the 2 degrees an arc gets.
_PER_EDGE = 16
_RING_SAMPLES = 1024


def _per_edge(walk: Walk) -> int:
    """Samples per edge of ``walk``'s ring: 16, fewer on rings of more than 64 edges."""
    corners = len(walk.contour.ring.walk_vertices())
    return max(1, min(_PER_EDGE, _RING_SAMPLES // max(corners, 1)))


# Samples along a straight move when looking for the goal coming into view.
_VIEW_SAMPLES = 16


def _check_range(sensor_range: object) -> float:
    if isinstance(sensor_range, bool) or not isinstance(
        sensor_range, (int, float, np.integer, np.floating)
    ):
        raise ParameterError(f"sensor_range: expected a number >= 0 or inf, got {sensor_range!r}")
    r = float(sensor_range)
    if math.isnan(r) or r < 0:
        raise ParameterError(f"sensor_range: must be >= 0 (or inf), got {sensor_range!r}")
    return r


class _Spent(Exception):
    """The run's ``max_steps`` budget ran out inside a search (never a proof of anything)."""


@dataclass
class _Run:
    """The mutable state of one run (position, wall contact, the path so far)."""

    world: World
    goal: FloatArray
    sensor_range: float
    direction: int
    step: float
    path: PathBuilder
    x: FloatArray
    tol: float
    max_steps: int = 10_000
    steps: int = 0  # decisions taken so far, inner searches included
    on: int | None = None  # wall under the robot
    contact: bool = False  # a hit event is open (a leave will close it)
    heading: FloatArray | None = None
    hits: int = 0
    switches: int = 0

    # ------------------------------------------------------------ budget
    def charge(self) -> None:
        """Take one decision from the budget; :class:`_Spent` when none is left."""
        if self.steps >= self.max_steps:
            raise _Spent
        self.steps += 1

    # ------------------------------------------------------------ events
    def touch(self, wall: int) -> None:
        """The robot stays on ``wall``: open a hit (once)."""
        self.on = wall
        if not self.contact:
            self.path.event("hit", self.x, wall)
            self.contact = True
            self.hits += 1

    def strike(self, point: FloatArray, wall: int) -> None:
        """Move head-on into ``wall`` at ``point`` and open a hit; the heading is
        forgotten, so the turn direction decides the way round."""
        self.move_to(point, wall)
        self.heading = None
        self.touch(wall)

    def depart(self) -> None:
        """The robot moves off its wall: close the hit with a leave."""
        if self.contact:
            self.path.event("leave", self.x, self.on)
            self.contact = False
        self.on = None

    def switch(self, mode: str, wall: int | None) -> None:
        self.path.event("switch", self.x, wall, note=mode)
        self.switches += 1

    # ------------------------------------------------------------ moves
    def move_to(self, point: FloatArray, wall: int | None) -> None:
        """Straight to ``point`` (free by construction); ``wall``: the wall it lies on."""
        point = np.asarray(point, dtype=float)
        span = float(np.linalg.norm(point - self.x))
        if span > 0:
            self.depart()
            self.heading = (point - self.x) / span
            self.path.segment(point)
            self.x = point
        self.on = wall

    def walk_to(self, walk: Walk, u: float) -> None:
        if u > 0:
            on_wall = np.asarray(walk.point(np.array(0.0)), dtype=float)
            if np.any(on_wall != self.x):
                # The robot stands within the tolerance of the wall (a start
                # a hair off it): the path steps onto the wall exactly.
                self.path.segment(on_wall)
            self.path.walk(walk, 0.0, u)
            self.x = np.asarray(walk.point(np.array(u)), dtype=float)
            self.heading = np.asarray(walk.tangent(np.array(u)), dtype=float)

    # ------------------------------------------------------------ sensing
    def goal_clear(self, p: FloatArray) -> bool:
        """The segment toward the goal is free within range (a graze is free)."""
        hit = first_wall_hit(self.world, p, self.goal)
        if hit is None:
            return True
        return hit.t * float(np.linalg.norm(self.goal - p)) > self.sensor_range

    def view_samples(self, pts: FloatArray) -> list[bool | None]:
        """:meth:`goal_clear` at each of ``pts`` ``(N, 2)`` where one vectorised test decides it.

        ``None`` where only the scalar test can tell. The goal segment's stretch
        within range entering a wall puts its first entry within range (the
        entry comes no later than that stretch's deep point): not clear. A
        goal segment that enters no wall at all is clear. Both are the graze
        rule of :func:`goal_clear`'s segment test, for all points at once.
        """
        v = self.goal - pts
        d = np.hypot(v[:, 0], v[:, 1])
        near = np.ones(len(pts), dtype=bool)
        if math.isfinite(self.sensor_range):
            fraction = np.minimum(1.0, self.sensor_range / np.where(d > 0, d, 1.0))
            near = segments_free(self.world, pts, pts + fraction[:, None] * v, self.tol)
        out: list[bool | None] = [False] * len(pts)
        rows = np.flatnonzero(near)
        goals = np.broadcast_to(self.goal, (len(rows), 2))
        whole = segments_free(self.world, pts[rows], goals, self.tol)
        for k, free in zip(rows.tolist(), whole.tolist(), strict=True):
            out[k] = True if free else None
        return out

    def blocked(self, wall: int, p: FloatArray) -> bool:
        """The goal direction from ``p`` (on ``wall``) enters ``wall`` at once.

        Decided from the boundary's tangent cone at ``p`` (exact: a circle's
        tangent point or a polygon's corner is where it changes), not from
        the depth of a short chord.
        """
        v = self.goal - p
        if not np.any(v):
            return False
        return bool(entering(self.world.wall(wall), p, v[None, :], self.tol)[0])

    def free_along(self, wall: int, pts: FloatArray) -> NDArray[np.bool_]:
        """Not :meth:`blocked` at each of the points ``pts`` ``(N, 2)`` on ``wall``, at once."""
        pts = np.asarray(pts, dtype=float).reshape(-1, 2)
        return ~entering_from(self.world.wall(wall), pts, self.goal - pts, self.tol)

    def wall_at(self, p: FloatArray) -> int | None:
        """The wall ``p`` lies on (within the tolerance), if any."""
        return wall_at(self.world, p, self.tol)

    def walk_from_here(self, wall: int, direction: int) -> Walk:
        contour, s = contour_at(self.world, wall, self.x)
        return Walk(contour, s, direction)

    def arrival_direction(self, wall: int) -> int:
        """The walking direction that continues the current heading round ``wall``."""
        if self.heading is None:
            return self.direction
        best, best_dot = self.direction, -math.inf
        for d in (self.direction, -self.direction):
            walk = self.walk_from_here(wall, d)
            delta = 1e-6 * walk.length
            dot = float((walk.point(np.array(delta)) - self.x) @ self.heading)
            if dot > best_dot + 1e-12 * walk.length:
                best, best_dot = d, dot
        return best


def tangent_bug(
    world: World,
    *,
    sensor_range: float = math.inf,
    turn: str = "left",
    max_steps: int = 10_000,
    step: float | None = None,
) -> PlanResult:
    """Plan with Tangent Bug from ``world.start`` to ``world.goal``.

    Parameters
    ----------
    world : World
        Needs a start and a goal.
    sensor_range : float
        ``R >= 0``: ``0`` is contact only, ``math.inf`` unlimited.
    turn : {'left', 'right'}
        Direction round a wall touched head-on (``'left'`` keeps it on the
        robot's right); after a tangent approach the robot keeps going the
        way it came.
    max_steps : int
        Budget of decisions (each straight move, slide, boundary-following
        episode, integration step and each further round of the contact
        leave search counts one); ``Status.MAX_STEPS`` when spent, also when
        it runs out inside a boundary-following episode (never
        ``unreachable``, which is a proof).
    step : float, optional
        Integration step toward a moving range-circle endpoint (finite ``R``
        only); default ``min(R, world.scale) / 128``. At a distance ``d`` from
        the endpoint's wall the step grows to ``step * R / d`` (the motion is
        nearly straight there), and within one step of the wall the robot
        moves onto it.

    Returns
    -------
    PlanResult
        ``reached``, ``unreachable`` (a complete loop round a wall without
        a leave point) or ``max_steps``. Events: ``hit`` and ``leave`` (the
        robot starts and stops moving along a wall), ``switch`` (mode
        changes; ``note`` is ``'boundary-following'`` or ``'motion-to-goal'``),
        each with the wall index and travelled distance ``s``.

    Examples
    --------
    >>> from motionlab.worlds import default_world
    >>> result = tangent_bug(default_world(), sensor_range=math.inf)
    >>> result.status.value
    'reached'
    """
    start, goal = check_world(world).require_start_goal()
    r = _check_range(sensor_range)
    direction = turn_direction(check_choice("turn", turn, ("left", "right")))
    max_steps = check_max_steps(max_steps)
    if step is None:
        h = min(r, world.scale) / 128 if 0 < r < math.inf else world.scale / 128
    else:
        if isinstance(step, bool) or not isinstance(step, (int, float)) or not step > 0:
            raise ParameterError(f"step: expected a number > 0, got {step!r}")
        h = float(step)
    params = {"sensor_range": r, "turn": turn, "max_steps": max_steps, "step": h}
    tol = 1e-9 * world.scale
    g = np.asarray(goal, dtype=float)
    if r <= tol:
        # A range not above the geometric tolerance sees nothing that is not
        # a touch already (DESIGN.md section 7): it is the contact sensor.
        r = 0.0
    x0 = np.asarray(start, dtype=float)
    run = _Run(world, g, r, direction, h, PathBuilder(start), x0, tol, max_steps)
    run.on = run.wall_at(run.x)

    def finish(status: Status) -> PlanResult:
        info = {"hits": run.hits, "switches": run.switches}
        return run.path.result("tangent-bug", status, params, steps=run.steps, info=info)

    try:
        return finish(_loop(run))
    except _Spent:
        # Spent inside a search (the contact-leave rounds): the budget's answer.
        return finish(Status.MAX_STEPS)


def _loop(run: _Run) -> Status:
    """Motion to goal and boundary following until the goal, a proof, or the budget."""
    world, g, r, tol = run.world, run.goal, run.sensor_range, run.tol
    h_prev = math.inf  # heuristic at the previous integration step
    while run.steps < run.max_steps:
        run.charge()
        x = run.x
        if run.on is None:
            # Arrived within the tolerance of a wall (an integration step, an
            # advance into range): the robot touches it, so that the goal
            # direction is judged from the wall's tangent cone and not by a
            # segment test that takes a start on a wall for a graze.
            run.on = run.wall_at(x)
        d_goal = float(np.linalg.norm(g - x))
        if d_goal <= tol:
            # Within the tolerance of the goal (a goal a hair from a wall is
            # met on the wall): the last hair is a straight step.
            run.move_to(g, None)
            return Status.REACHED
        # Motion to goal, step 1: on a wall that blocks the goal direction at
        # once, slide along it (the contact point is the best O_i).
        if run.on is not None and run.blocked(run.on, x):
            wall = run.on
            # Keep going the way the robot came; a head-on contact turns as told.
            walk_dir = run.arrival_direction(wall) if run.heading is not None else run.direction
            run.touch(wall)
            walk = run.walk_from_here(wall, walk_dir)
            loop = walk.length

            def free(pts: FloatArray, wall: int = wall) -> NDArray[np.bool_]:
                return run.free_along(wall, pts)

            u_free = walk.first_where(free, u_max=loop, per_edge=_per_edge(walk))
            u_min = first_local_minimum(walk, g, u_max=loop)
            if u_free is not None and (u_min is None or u_free <= u_min):
                run.walk_to(walk, _snap_to_corner(walk, u_free, 10 * tol))
                continue
            # The slide ends at a local minimum of d(x, goal): follow the boundary
            # (unless that minimum is the goal, a hair from the wall).
            run.walk_to(walk, u_min if u_min is not None else 0.0)
            if float(np.linalg.norm(g - run.x)) <= tol or not run.blocked(wall, run.x):
                # The goal itself, a hair from the wall; or the goal direction
                # opens at the minimum itself (it is the wall's normal there),
                # on a free stretch narrower than the slide's samples (a goal
                # a few tolerances off a circle): motion to goal goes on.
                continue
            outcome = _follow(run, wall, walk_dir)
            if outcome is not None:
                return outcome
            h_prev = math.inf
            continue
        # Step 2: the goal direction is free within range: head for the goal.
        hit = first_wall_hit(world, x, g)
        if hit is None:
            run.move_to(g, None)
            return Status.REACHED
        d_hit = hit.t * d_goal
        if d_hit > r:
            # The blocking wall is beyond the range: advance until it enters
            # the range (R = 0: until contact).
            if r == 0:
                run.strike(np.asarray(hit.point), hit.wall)
            else:
                # Stop a margin inside the range that rounding cannot undo (a
                # relative 1e-9 of a tiny R is below the coordinates' ulp, and
                # the robot would creep forward by rounding errors for ever).
                advance = d_hit - r + max(1e-9 * r, 0.5 * tol)
                point = x + advance * (g - x) / d_goal
                # A wall met obliquely can come within the tolerance first:
                # the robot then touches it.
                run.move_to(point, run.wall_at(point))
            h_prev = math.inf
            continue
        # Step 3: blocked within range: the endpoints O_i of the sensed intervals.
        # With no wall under the robot (wall_at found none above) the sensor
        # needs no contact search of its own.
        sensing = sense(world, x, r, contact=() if run.on is None else None)
        best = None
        best_h = math.inf
        for e in sensing.endpoints:
            o = np.asarray(e.point)
            if float(np.linalg.norm(o - g)) < d_goal - tol:
                value = e.distance + float(np.linalg.norm(o - g))
                if value < best_h:
                    best, best_h = e, value
        if best is None or best_h > h_prev + tol:
            # A local minimum of the heuristic: go to the blocking point and follow.
            run.strike(np.asarray(hit.point), hit.wall)
            run.switch("boundary-following", hit.wall)
            outcome = _follow(run, hit.wall, run.direction, switched=True)
            if outcome is not None:
                return outcome
            h_prev = math.inf
            continue
        target = np.asarray(best.point)
        moving = math.isfinite(r) and best.distance >= r * (1 - 1e-6)
        if moving:
            # The endpoint lies on the range circle and moves with the robot:
            # integrate. Heading for a point of the range circle on a wall
            # at distance d from it, the robot turns at a rate of about
            # d / R^2 (the wall's own bend aside), so the step h may grow as
            # R / d: the approach then takes about R / h steps, not
            # (R / h) ln(R / tol), and within one step of the wall the robot
            # steps straight onto it (then it slides along it exactly).
            gap = abs(float(signed_distance(world.wall(best.wall), x)))
            length = run.step * max(1.0, r / max(gap, run.step))
            if best.distance <= length:
                run.move_to(target, best.wall)
            else:
                run.move_to(x + length * (target - x) / best.distance, None)
            h_prev = best_h
            continue
        # A fixed endpoint (tangent point, vertex): one straight segment, cut
        # where the goal comes into view.
        stop = _first_view(run, x, target)
        # The goal "appearing" a hair before the corner it hides behind is the
        # graze tolerance at work: the corner itself is the exact answer.
        if stop is None or float(np.linalg.norm(stop - target)) <= 1e-6 * world.scale:
            run.move_to(target, best.wall)
        else:
            run.move_to(stop, None)
        h_prev = math.inf
    return Status.MAX_STEPS


def _snap_to_corner(walk: Walk, u: float, tol: float) -> float:
    """``u``, moved onto a corner of the walk lying within ``tol`` of it.

    The free-direction test treats entries shallower than the tolerance as
    touches, so bisection stops a hair before the corner where the goal
    direction opens; the corner is the exact answer. Only true corners
    (polygon vertices) ahead of the robot count: a circle has none, and
    snapping back onto the robot's own position would stop it for good.
    """
    ring = walk.contour.ring
    if ring.vertices is None:
        return u
    lap = walk.length
    first = np.mod(walk.direction * (ring.vertex_arclengths() - walk.s0), lap)
    base = math.floor(u / lap) * lap
    corners = np.concatenate([first + base - lap, first + base, first + base + lap])
    near = corners[(corners > 0) & (np.abs(corners - u) <= tol)]
    if len(near) == 0:
        return u
    return float(near[np.argmin(np.abs(near - u))])


def _first_view(run: _Run, a: FloatArray, b: FloatArray) -> FloatArray | None:
    """The first point of segment ``a -> b`` (after ``a``) from which the goal is clear."""
    ts = np.linspace(0.0, 1.0, _VIEW_SAMPLES + 1)[1:]
    prev = 0.0
    known = run.view_samples(a + ts[:, None] * (b - a))
    for t, clear in zip(ts.tolist(), known, strict=True):
        if clear is None:
            clear = run.goal_clear(a + t * (b - a))
        if clear:
            # to run.tol along the segment (a segment shorter than that needs none)
            length = max(float(np.linalg.norm(b - a)), run.tol)
            hi = first_true(
                lambda mid: run.goal_clear(a + mid * (b - a)), prev, t, run.tol / length
            )
            return a + hi * (b - a)
        prev = t
    return None


def _follow(run: _Run, wall: int, direction: int, *, switched: bool = False) -> Status | None:
    """Boundary following on ``wall`` from the robot's position (Choset et al. 2.3.2).

    Returns ``Status.UNREACHABLE`` after a complete loop without a leave
    point, else ``None`` with the robot at its leave target, in motion to
    goal, or at the goal itself when the wall passes within the tolerance of it.
    """
    if not switched:
        run.switch("boundary-following", wall)
    walk = run.walk_from_here(wall, direction)
    g = run.goal
    d_here = float(np.linalg.norm(g - run.x))
    # A goal within the tolerance of this wall is reached on it: no leave
    # point can be closer to the goal than the tolerance.
    u_goal = walk.first_within(g, run.tol, u_max=walk.length)
    if run.sensor_range == 0:
        leave_u = _contact_leave(run, walk, wall, d_here)
        if u_goal is not None and (leave_u is None or u_goal <= leave_u):
            run.walk_to(walk, u_goal)
            return None
        if leave_u is None:
            run.walk_to(walk, walk.length)
            return Status.UNREACHABLE
        run.walk_to(walk, leave_u)
        run.switch("motion-to-goal", wall)
        run.depart()
        return None
    found = _range_leave(run, walk, wall, d_here)
    if u_goal is not None and (found is None or u_goal <= found[0]):
        run.walk_to(walk, u_goal)
        return None
    if found is None:
        run.walk_to(walk, walk.length)
        return Status.UNREACHABLE
    leave_u, reach = found
    run.walk_to(walk, leave_u)
    run.switch("motion-to-goal", wall)
    run.depart()
    # Leave toward the visible point closest to the goal (it realises d_reach).
    run.move_to(reach, run.wall_at(reach))
    return None


def _contact_leave(run: _Run, walk: Walk, wall: int, d_followed: float) -> float | None:
    """R = 0: first point closer to the goal than all followed so far, goal direction free.

    Exact: the disk ``|x - goal| < d_followed`` is entered in closed form
    (:meth:`Walk.first_within`), the free goal direction found by bisection,
    and the running minimum in between by :meth:`Walk.closest_to`.
    """
    g = run.goal
    loop = walk.length

    def free(pts: FloatArray) -> NDArray[np.bool_]:
        return run.free_along(wall, pts)

    after = 0.0
    first = True
    while True:
        # Every round after the first (a lower point passed with the goal
        # direction blocked) is a decision of its own, drawn from the budget.
        if not first:
            run.charge()
        first = False
        u_in = walk.first_within(g, d_followed - run.tol, after=after, u_max=loop)
        if u_in is None:
            return None
        u_free = walk.first_where(free, after=u_in, u_max=loop, per_edge=_per_edge(walk))
        # The goal direction may open only on a stretch narrower than the
        # samples round a local minimum of the distance (a goal a few
        # tolerances off the wall): there it is the wall's normal, exactly.
        u_low = first_local_minimum(walk, g, after=u_in, u_max=loop)
        earlier = u_low is not None and (u_free is None or u_low < u_free)
        if earlier and free(np.asarray(walk.point(np.array(u_low)), dtype=float)[None, :])[0]:
            u_free = u_low
        if u_free is None:
            return None
        low = walk.closest_to(g, u_min=u_in, u_max=u_free)
        d_free = float(np.linalg.norm(walk.point(np.array(u_free)) - g))
        if d_free <= low.distance + run.tol:
            return _snap_to_corner(walk, u_free, 10 * run.tol)
        # A lower point was passed with the goal direction blocked: it is the new record.
        d_followed, after = low.distance, low.u
    return None


def _range_leave(
    run: _Run, walk: Walk, wall: int, d_followed: float
) -> tuple[float, FloatArray] | None:
    """R > 0: first ``u`` with ``d_reach < d_followed`` and the point realising ``d_reach``.

    ``d_followed`` is the least distance to the goal over the followed wall's
    sensed boundary so far; ``d_reach`` that of the whole visible set. Both
    come from the analytic sensor at the walk's sample points (every corner,
    arcs every 2 degrees, edges 16 times); the first leave bracket is then
    bisected with the record before it.
    """
    g = run.goal
    loop = walk.length
    per_edge = _per_edge(walk)
    us = np.unique(np.concatenate([p.sample_u(ARC_STEP, per_edge) for p in walk.pieces(0.0, loop)]))

    def probe(u: float) -> tuple[float, float, FloatArray]:
        p = np.asarray(walk.point(np.array(u)), dtype=float)
        sensing = sense(run.world, p, run.sensor_range, contact=(wall,))
        d_reach, q = sensing.closest_visible(g)
        seen = min(sensing.closest_on_wall(g, wall), float(np.linalg.norm(p - g)))
        return d_reach, seen, np.asarray(q)

    record = d_followed
    prev_u = 0.0
    for u in us.tolist():
        if u >= loop - run.tol:
            break
        d_reach, seen, q = probe(u)
        if d_reach < min(record, seen) - run.tol:
            # The closest visible point at the bracket's true end: first_true
            # moves that end to each mid where the test holds, the last such
            # probe's point is the answer's.
            best_q = [q]

            def closer(mid: float, record: float = record, best: list[FloatArray] = best_q) -> bool:
                d_mid, seen_mid, q_mid = probe(mid)
                if d_mid < min(record, seen_mid) - run.tol:
                    best[0] = q_mid
                    return True
                return False

            return first_true(closer, prev_u, u, 1e-12 * loop), best_q[0]
        record = min(record, seen)
        prev_u = u
    return None
