"""Hypothesis strategies for random sphere worlds (disk boundary, disjoint disk obstacles)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st

from motionlab.geometry.shapes import Circle
from motionlab.worlds import DiskBoundary, World

__all__ = ["free_points", "sphere_worlds"]


@st.composite
def sphere_worlds(draw: st.DrawFn, *, with_start: bool = False) -> World:
    """A disk of random centre and radius with 0-3 disjoint disk obstacles and a free goal
    (and, with ``with_start``, a start at least 1% of the radius from every wall and 5%
    from the goal)."""
    cx, cy = draw(st.floats(-5, 5)), draw(st.floats(-5, 5))
    big_r = draw(st.floats(2.0, 20.0))
    obstacles: list[Circle] = []
    for _ in range(draw(st.integers(0, 3))):
        rho, ang = draw(st.floats(0, 0.8)), draw(st.floats(0, 2 * math.pi))
        c = (cx + rho * big_r * math.cos(ang), cy + rho * big_r * math.sin(ang))
        room = big_r - math.dist(c, (cx, cy))
        for o in obstacles:
            room = min(room, math.dist(c, o.center) - o.radius)
        if room > 0.05 * big_r:
            obstacles.append(Circle(c, draw(st.floats(0.1, 0.9)) * room))
    for _ in range(50):
        rho, ang = draw(st.floats(0, 0.95)), draw(st.floats(0, 2 * math.pi))
        goal = (cx + rho * big_r * math.cos(ang), cy + rho * big_r * math.sin(ang))
        if all(math.dist(goal, o.center) > 1.01 * o.radius for o in obstacles):
            break
    else:  # pragma: no cover - practically never
        goal = (cx, cy) if not obstacles else (cx + 0.99 * big_r, cy)
    world = World(obstacles=tuple(obstacles), boundary=DiskBoundary((cx, cy), big_r), goal=goal)
    if not with_start:
        return world
    rho, ang = draw(st.floats(0, 0.99)), draw(st.floats(0, 2 * math.pi))
    start = (cx + rho * big_r * math.cos(ang), cy + rho * big_r * math.sin(ang))
    assume(float(world.clearance(start)) > 0.01 * big_r)
    assume(math.dist(start, goal) > 0.05 * big_r)
    return World(obstacles=world.obstacles, boundary=world.boundary, start=start, goal=world.goal)


@st.composite
def free_points(draw: st.DrawFn, world: World, *, min_clearance: float = 0.0) -> np.ndarray:
    """A free point, often very close to a wall (clearance down to 1e-12 of the size)."""
    assert isinstance(world.boundary, DiskBoundary)
    walls = [(world.boundary.center, world.boundary.radius, -1.0)]
    walls += [(o.center, o.radius, 1.0) for o in world.circles]
    if draw(st.booleans()):
        (cx, cy), r, s = walls[draw(st.integers(0, len(walls) - 1))]
        gap = max(10.0 ** draw(st.floats(-12, -0.5)) * r, min_clearance * world.scale)
        ang = draw(st.floats(0, 2 * math.pi))
        p = np.array([cx + (r + s * gap) * math.cos(ang), cy + (r + s * gap) * math.sin(ang)])
    else:
        x0, y0, x1, y1 = world.bounds()
        p = np.array([draw(st.floats(x0, x1)), draw(st.floats(y0, y1))])
    clearance = float(world.clearance(p))
    assume(clearance > max(min_clearance * world.scale, 0.0) and np.any(p != world.goal))
    return p
