"""Random worlds of circles and convex polygons for the Tangent Bug and sensing tests."""

from __future__ import annotations

import math

from hypothesis import assume
from hypothesis import strategies as st

from motionlab.errors import WorldError
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.worlds import BoxBoundary, DiskBoundary, World

# The star of the deep profile's star-and-rings world (test_tangent_bug.py,
# test_sensing.py): its convex corner 8 (-1.049, -1.818) is followed by an
# edge into the reflex corner 9, where a sensor 2e-8 before corner 8 once saw
# a sliver of open range through the star.
DEEP_STAR_VERTICES = (
    (0.845597127752783, 0.0),
    (1.9052558883257653, 1.0999999999999999),
    (0.25000000000000006, 0.4330127018922193),
    (9.79936066035289e-17, 1.6003570445250968),
    (-1.082300789862976, 1.8745999571146021),
    (-1.3229379512933521, 0.7637985823003887),
    (-0.5, 6.123233995736766e-17),
    (-1.2045620203247076, -0.695454206690069),
    (-1.0494406090970974, -1.8176844544821997),
    (-2.299592534506017e-16, -1.2518398698612982),
    (0.7296414596418889, -1.2637760794084678),
    (1.1988290906458043, -0.6921442981967103),
)

# Obstacles sit in the cells of a 3 x 3 grid (spacing 6, jitter 0.5, size <= 2.4),
# so they are disjoint by construction and hypothesis rarely has to reject.
CELLS = [(x, y) for x in (-6.0, 0.0, 6.0) for y in (-6.0, 0.0, 6.0)]
jitter = st.floats(-0.5, 0.5, allow_nan=False)


@st.composite
def convex_polygon(draw: st.DrawFn, cx: float, cy: float) -> Polygon:
    """A convex polygon: 3 to 6 points on a circle, at sorted random angles."""
    radius = draw(st.floats(0.6, 2.4))
    n = draw(st.integers(3, 6))
    gaps = draw(st.lists(st.floats(0.3, 1.0), min_size=n, max_size=n))
    phase = draw(st.floats(0, 2 * math.pi))
    total = sum(gaps)
    angles, acc = [], phase
    for g in gaps:
        angles.append(acc)
        acc += 2 * math.pi * g / total
    return Polygon([(cx + radius * math.cos(a), cy + radius * math.sin(a)) for a in angles])


@st.composite
def u_polygon(draw: st.DrawFn, cx: float, cy: float) -> Polygon:
    """A non-convex U (a square with a rectangular notch), turned by a random angle."""
    half = draw(st.floats(0.8, 1.6))
    wall = draw(st.floats(0.2, 0.45)) * half
    depth = draw(st.floats(0.4, 1.6)) * half
    u = [
        (-half, -half),
        (half, -half),
        (half, half),
        (half - wall, half),
        (half - wall, half - depth),
        (-half + wall, half - depth),
        (-half + wall, half),
        (-half, half),
    ]
    phi = draw(st.floats(0, 2 * math.pi))
    c, s = math.cos(phi), math.sin(phi)
    return Polygon([(cx + c * x - s * y, cy + s * x + c * y) for x, y in u])


@st.composite
def obstacle(
    draw: st.DrawFn, cell: tuple[float, float], nonconvex: bool = False
) -> Circle | Polygon:
    cx, cy = cell[0] + draw(jitter), cell[1] + draw(jitter)
    kind = draw(st.sampled_from(["circle", "convex", "u"] if nonconvex else ["circle", "convex"]))
    if kind == "circle":
        return Circle((cx, cy), draw(st.floats(0.4, 2.4)))
    if kind == "u":
        return draw(u_polygon(cx, cy))
    return draw(convex_polygon(cx, cy))


@st.composite
def worlds(draw: st.DrawFn, max_obstacles: int = 4, nonconvex: bool = False) -> World:
    """A box or disk world of disjoint circles and convex polygons (and U shapes when
    ``nonconvex``), start and goal free."""
    cells = draw(st.lists(st.sampled_from(CELLS), max_size=max_obstacles, unique=True))
    obstacles = [draw(obstacle(c, nonconvex)) for c in cells]
    boundary = draw(
        st.sampled_from([BoxBoundary((-10, -10), (10, 10)), DiskBoundary((0, 0), 12.5)])
    )
    # Rounded: subnormal coordinates only exercise float underflow, not geometry.
    place = st.floats(-9, 9).map(lambda v: round(v, 6))
    start = (draw(place), draw(place))
    goal = (draw(place), draw(place))
    try:
        world = World(obstacles, boundary, start, goal)
    except WorldError:
        assume(False)
        raise
    assume(float(world.clearance(start)) > 0.05 and float(world.clearance(goal)) > 0.05)
    assume(math.dist(start, goal) > 0.5)
    return world
