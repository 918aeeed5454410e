"""Slow, independent references for the C-space tests: shapely per configuration.

Nothing here uses motionlab's interval kernels: the arm's links are built as
shapely segments from plain trigonometry, and a link collides with an obstacle
when GEOS's exact segment-to-geometry distance is at most the link's
half-width (GEOS distances between segments and polygons are exact, unlike a
buffered capsule, whose arcs are polygonised).
"""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import assume
from hypothesis import strategies as st

from motionlab.errors import WorldError
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.worlds import World
from motionlab.worlds.world import BoxBoundary, RRArm


def _links(arm: RRArm, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    bx, by = arm.base
    l1, l2 = arm.links
    ex = bx + l1 * np.cos(q[:, 0])
    ey = by + l1 * np.sin(q[:, 0])
    tx = ex + l2 * np.cos(q[:, 0] + q[:, 1])
    ty = ey + l2 * np.sin(q[:, 0] + q[:, 1])
    base = np.broadcast_to(np.array([bx, by]), (len(q), 2))
    link1 = shapely.linestrings(np.stack([base, np.stack([ex, ey], 1)], 1))
    link2 = shapely.linestrings(np.stack([np.stack([ex, ey], 1), np.stack([tx, ty], 1)], 1))
    return link1, link2


def brute_collides(world: World, q: np.ndarray) -> np.ndarray:
    """``(M, W)`` bool: configuration ``m`` hits wall ``world.walls[j]``."""
    arm = world.arm
    assert arm is not None
    q = np.asarray(q, dtype=float).reshape(-1, 2)
    link1, link2 = _links(arm, q)
    out = np.zeros((len(q), len(world.walls)), dtype=bool)
    for j, (index, _) in enumerate(world.walls):
        for link in (link1, link2):
            if index == -1:
                assert world.boundary is not None
                inside = world.boundary.shape.to_shapely()
                ring = inside.exterior
                hit = ~shapely.contains(inside, link) | (shapely.distance(link, ring) <= arm.width)
            else:
                shape = world.obstacles[index]
                if isinstance(shape, Circle):
                    geom = shapely.Point(shape.center)
                    hit = shapely.distance(link, geom) <= shape.radius + arm.width
                else:
                    hit = shapely.distance(link, shape.to_shapely()) <= arm.width
            out[:, j] |= hit
    return out


def unambiguous(world: World, q: np.ndarray, eps: float = 1e-9) -> np.ndarray:
    """``(M,)`` bool: the reference answer is the same at ``q`` and ``q ± eps`` on both axes."""
    q = np.asarray(q, dtype=float).reshape(-1, 2)
    here = brute_collides(world, q)
    same = np.ones(len(q), dtype=bool)
    for axis in (0, 1):
        for sign in (-1.0, 1.0):
            shifted = q.copy()
            shifted[:, axis] += sign * eps
            same &= (brute_collides(world, shifted) == here).all(axis=1)
    return same


def _regular(cx: float, cy: float, r: float, k: int, rot: float) -> Polygon:
    a = rot + np.arange(k) * 2 * np.pi / k
    return Polygon(np.stack([cx + r * np.cos(a), cy + r * np.sin(a)], 1))


def _notch(cx: float, cy: float, s: float, rot: float) -> Polygon:
    """A non-convex (L-shaped) polygon."""
    pts = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], dtype=float) * s / 2
    c, si = np.cos(rot), np.sin(rot)
    pts = pts @ np.array([[c, si], [-si, c]])
    return Polygon(pts + np.array([cx, cy]))


@st.composite
def arm_worlds(draw: st.DrawFn, *, boundary: bool = False) -> World:
    """Random arms among 1-4 disjoint circles, regular polygons and L-shapes."""
    l1 = draw(st.floats(0.4, 1.5))
    l2 = draw(st.floats(0.4, 1.5))
    width = draw(st.sampled_from([0.0, 0.0, 0.03, 0.12]))
    obstacles = []
    for _ in range(draw(st.integers(1, 4))):
        dist = draw(st.floats(0.3, 2.6))
        ang = draw(st.floats(0, 2 * np.pi))
        cx, cy = dist * np.cos(ang), dist * np.sin(ang)
        size = draw(st.floats(0.08, 0.6))
        kind = draw(st.sampled_from(["circle", "polygon", "notch"]))
        rot = draw(st.floats(0, 2 * np.pi))
        if kind == "circle":
            obstacles.append(Circle((cx, cy), size))
        elif kind == "polygon":
            obstacles.append(_regular(cx, cy, size, draw(st.integers(3, 7)), rot))
        else:
            obstacles.append(_notch(cx, cy, size, rot))
    box = BoxBoundary((-2.5, -2.4), (2.7, 2.5)) if boundary else None
    try:
        return World(obstacles=obstacles, boundary=box, arm=RRArm((0.0, 0.0), (l1, l2), width))
    except WorldError:
        assume(False)
        raise
