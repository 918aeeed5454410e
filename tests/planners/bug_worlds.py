"""Random worlds for the Bug planners' property tests."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st

from motionlab.errors import WorldError
from motionlab.geometry.intersect import segment_crossings
from motionlab.geometry.shapes import Circle, Polygon, Shape
from motionlab.worlds import BoxBoundary, DiskBoundary, World

CELL = 5.0  # obstacle i sits within radius SLOT of a 3 x 3 grid centre
SLOT = 2.2


@st.composite
def obstacle_at(draw: st.DrawFn, centre: tuple[float, float]) -> Shape:
    """A circle, convex polygon, star-shaped non-convex polygon or square ring near ``centre``."""
    kind = draw(st.sampled_from(["circle", "convex", "star", "ring"]))
    cx, cy = centre
    rot = draw(st.floats(0, 2 * math.pi))
    if kind == "circle":
        r = draw(st.floats(0.4, SLOT))
        jx, jy = draw(st.floats(-1, 1)), draw(st.floats(-1, 1))
        return Circle((cx + jx * (SLOT - r) / 1.5, cy + jy * (SLOT - r) / 1.5), r)
    if kind == "convex":
        n = draw(st.integers(3, 7))
        th = np.sort(np.array(draw(st.lists(st.floats(0, 2 * math.pi), min_size=n, max_size=n))))
        assume(np.min(np.diff(np.concatenate([th, [th[0] + 2 * math.pi]]))) > 0.2)
        r = draw(st.floats(0.8, SLOT))
        return Polygon(np.stack([cx + r * np.cos(th), cy + r * np.sin(th)], axis=1))
    if kind == "star":
        n = draw(st.integers(3, 6))
        radii = draw(st.lists(st.floats(0.5, SLOT), min_size=2 * n, max_size=2 * n))
        th = rot + np.arange(2 * n) * math.pi / n
        r = np.array(radii)
        return Polygon(np.stack([cx + r * np.cos(th), cy + r * np.sin(th)], axis=1))
    outer = draw(st.floats(1.4, SLOT / math.sqrt(2)))
    inner = draw(st.floats(0.3, outer - 0.5))
    sq = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)], dtype=float)
    rotm = np.array([[math.cos(rot), -math.sin(rot)], [math.sin(rot), math.cos(rot)]])
    turned = sq @ rotm.T
    return Polygon(centre + outer * turned, holes=[centre + inner * turned])


@st.composite
def bug_worlds(draw: st.DrawFn) -> World:
    """A box or disk world with up to 9 disjoint obstacles and free start and goal."""
    boundary = draw(
        st.sampled_from([BoxBoundary((-10, -10), (10, 10)), DiskBoundary((0, 0), 10.0)])
    )
    cells = [(CELL * i, CELL * j) for i in (-1, 0, 1) for j in (-1, 0, 1)]
    used = draw(st.lists(st.sampled_from(cells), min_size=1, max_size=9, unique=True))
    obstacles = [draw(obstacle_at(c)) for c in used]
    lim = 9.0 if isinstance(boundary, BoxBoundary) else 6.3
    # centimetre grid: subnormal coordinates overflow the foundation's edge kernels
    coord = st.integers(int(-100 * lim), int(100 * lim)).map(lambda k: k / 100)
    point = st.tuples(coord, coord)
    start, goal = draw(point), draw(point)
    assume(math.dist(start, goal) > 1.0)
    try:
        world = World(obstacles, boundary, start, goal)
    except WorldError:
        assume(False)
        raise
    assume(float(world.clearance(np.array([start, goal])).min()) > 0.05)
    return world


def m_line_crossings(world: World, shape: Shape) -> int:
    """Number of points where the m-line crosses the boundary of ``shape``."""
    start, goal = world.require_start_goal()
    return len(segment_crossings(shape, start, goal, tol=1e-9 * world.scale))


# -- adversarial worlds at the edge of the tolerance (issue 11, "the class") --
#
# Every world below lives in the box [-10, 10]^2 (scale 20, geometric
# tolerance 1e-9 * 20 = 2e-8) and is built to sit on a degenerate case:
# an obstacle tangent to or lying on the m-line, a start or goal within the
# tolerance of a wall, two obstacles a hair apart, polygons written with
# repeated vertices and straight corners, polygons of up to 1000 vertices.

EDGE_BOX = BoxBoundary((-10, -10), (10, 10))
EDGE_SCALE = 20.0


def _turn(points: np.ndarray, phi: float) -> np.ndarray:
    rot = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    return np.asarray(points @ rot.T)


def _world_or_reject(
    obstacles: list[Shape], start: tuple[float, float], goal: tuple[float, float]
) -> World:
    try:
        return World(obstacles, EDGE_BOX, start, goal)
    except WorldError:
        assume(False)
        raise


def _dirty(draw: st.DrawFn, ring: np.ndarray) -> list[tuple[float, float]]:
    """``ring`` written badly: repeated vertices and straight corners inserted at random."""
    out: list[tuple[float, float]] = []
    k = len(ring)
    for i in range(k):
        p, q = ring[i], ring[(i + 1) % k]
        out.append((float(p[0]), float(p[1])))
        for t in sorted(draw(st.lists(st.floats(0.1, 0.9), max_size=2))):
            out.append((float(p[0] + t * (q[0] - p[0])), float(p[1] + t * (q[1] - p[1]))))
        if draw(st.booleans()):
            out.append(out[-1])
    return out


@st.composite
def m_line_contact(draw: st.DrawFn) -> World:
    """An obstacle touching the m-line: a tangent circle, an edge on it, a corner on it.

    The m-line is the x axis from (-9, 0) to (9, 0) before a random turn
    (start and goal on a circle of radius 9, so the box holds them).
    """
    kind = draw(st.sampled_from(["circle", "edge", "corner", "notch"]))
    side = draw(st.sampled_from([-1.0, 1.0]))
    x0 = draw(st.floats(-5.0, 5.0))
    size = draw(st.floats(0.5, 2.5))
    shape_pts: np.ndarray | None = None
    if kind == "circle":
        centre = np.array([x0, side * size])
    elif kind == "edge":
        # a triangle with its base on the m-line
        shape_pts = np.array([(x0 - size, 0.0), (x0 + size, 0.0), (x0, side * size)])
    elif kind == "corner":
        shape_pts = np.array([(x0, 0.0), (x0 + size, side * size), (x0 - size, side * size)])
    else:
        # issue 11 point 2: an edge on the m-line that the m-line also crosses into
        shape_pts = np.array(
            [(x0 + 1, 0.0), (x0, 0.0), (x0 - 2, side * 1.0), (x0 + 1, -side * 1.0)]
        )
    phi = draw(st.floats(0, 2 * math.pi))
    ends = _turn(np.array([(-9.0, 0.0), (9.0, 0.0)]), phi)
    obstacles: list[Shape]
    if shape_pts is None:
        obstacles = [Circle(tuple(_turn(centre[None, :], phi)[0]), size)]
    else:
        obstacles = [Polygon(_turn(shape_pts, phi))]
    return _world_or_reject(obstacles, tuple(ends[0]), tuple(ends[1]))


@st.composite
def hair_from_walls(draw: st.DrawFn) -> World:
    """A start or goal within the tolerance (a fraction of 1e-9 * scale) of a wall, at it, past it.

    Exactly at the tolerance (1e-9 * scale, within rounding either side) is
    where the wall stops counting as touched.
    """
    eps = EDGE_SCALE * draw(st.sampled_from([1e-10, 5e-10, 1e-9, 1e-9 * (1 + 1e-8), 3e-9]))
    theta = draw(st.floats(0, 2 * math.pi))
    shape: Shape
    if draw(st.booleans()):
        radius = draw(st.floats(1.0, 3.0))
        shape = Circle((0.0, 0.0), radius)
        start = ((radius + eps) * math.cos(theta), (radius + eps) * math.sin(theta))
    else:
        square = _turn(2.0 * np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)], dtype=float), theta)
        shape = Polygon(square)
        a, b = square[0], square[1]
        t = draw(st.floats(0.1, 0.9))
        normal = _turn(np.array([[0.0, -1.0]]), theta)[0]
        start = tuple(a + t * (b - a) + eps * normal)
    goal: tuple[float, float]
    if draw(st.booleans()):
        # the goal a hair from the box wall
        goal = (10.0 - eps, draw(st.floats(-9.0, 9.0)))
    else:
        psi = theta + draw(st.floats(1.0, 5.3))
        goal = (8.0 * math.cos(psi), 8.0 * math.sin(psi))
    if draw(st.booleans()):
        start, goal = goal, start
    return _world_or_reject([shape], (float(start[0]), float(start[1])), goal)


@st.composite
def near_touching(draw: st.DrawFn) -> World:
    """Two obstacles a gap of 1e-10 ... 1e-6 times the scale apart, across the m-line."""
    gap = EDGE_SCALE * draw(st.sampled_from([1e-10, 1e-9, 1e-8, 1e-7, 1e-6]))
    phi = draw(st.floats(0, 2 * math.pi))
    r1, r2 = draw(st.floats(0.8, 2.5)), draw(st.floats(0.8, 2.5))
    offset = draw(st.floats(-1.5, 1.5))
    first: Shape
    second: Shape
    if draw(st.booleans()):
        c1 = np.array([0.0, offset - r1])
        c2 = np.array([0.0, offset + r2 + gap])
        first = Circle(tuple(_turn(c1[None, :], phi)[0]), r1)
        second = Circle(tuple(_turn(c2[None, :], phi)[0]), r2)
    else:
        # a square under a triangle whose corner points at the square's top edge
        square = np.array(
            [(-r1, offset - 2 * r1), (r1, offset - 2 * r1), (r1, offset), (-r1, offset)]
        )
        tri = np.array([(0.0, offset + gap), (r2, offset + gap + r2), (-r2, offset + gap + r2)])
        first, second = Polygon(_turn(square, phi)), Polygon(_turn(tri, phi))
    ends = _turn(np.array([(-9.0, draw(st.floats(-3, 3))), (9.0, draw(st.floats(-3, 3)))]), phi)
    return _world_or_reject([first, second], tuple(ends[0]), tuple(ends[1]))


@st.composite
def badly_written_polygons(draw: st.DrawFn) -> World:
    """A bug world whose polygons come with repeated vertices and straight corners."""
    world = draw(bug_worlds())
    dirty: list[Shape] = []
    for shape in world.obstacles:
        if isinstance(shape, Polygon):
            holes = [_dirty(draw, np.array(h)) for h in shape.holes]
            dirty.append(Polygon(_dirty(draw, np.array(shape.vertices)), holes))
        else:
            dirty.append(shape)
    rewritten = World(dirty, world.boundary, world.start, world.goal)
    # normalisation gives back the very polygons the world was drawn with
    assert rewritten == world
    return rewritten


@st.composite
def many_vertices(draw: st.DrawFn) -> World:
    """A regular polygon of 100 ... 1000 vertices (radius 2), maybe convex, maybe a star."""
    n = draw(st.sampled_from([100, 400, 1000]))
    th = draw(st.floats(0, 1)) + 2 * math.pi * np.arange(n) / n
    radius = 2.0 + (0.3 * (np.arange(n) % 2) if draw(st.booleans()) else 0.0)
    shape = Polygon(np.c_[radius * np.cos(th), radius * np.sin(th)])
    theta = draw(st.floats(0, 2 * math.pi))
    start = (8 * math.cos(theta), 8 * math.sin(theta))
    psi = theta + draw(st.floats(2.0, 4.3))
    goal = (8 * math.cos(psi), 8 * math.sin(psi))
    return _world_or_reject([shape], start, goal)


edge_worlds = st.one_of(
    m_line_contact(), hair_from_walls(), near_touching(), badly_written_polygons()
)
