"""Hypothesis strategies for random shapes shared by the geometry tests."""

from __future__ import annotations

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st

from motionlab.errors import WorldError
from motionlab.geometry.shapes import Circle, Outside, Polygon, Region, base_shape

# No subnormal coordinates: GEOS, the reference, loses its way there (a ray
# along y = 5e-324 meets a circle at y = -3e-4 in shapely), while motionlab's
# kernels are checked on subnormals directly in test_intersect.py.
coordinate = st.floats(-6.0, 6.0, allow_nan=False, allow_subnormal=False)
point = st.tuples(coordinate, coordinate)


@st.composite
def star_polygons(draw: st.DrawFn, holes: bool = True) -> Polygon:
    """A star-shaped polygon (often non-convex) round a random centre, maybe with a hole."""
    k = draw(st.integers(3, 8))
    angles = np.sort(
        np.array(draw(st.lists(st.floats(0, 2 * np.pi), min_size=k, max_size=k, unique=True)))
    )
    assume(np.min(np.diff(np.append(angles, angles[0] + 2 * np.pi))) > 0.15)
    radii = np.array(draw(st.lists(st.floats(1.0, 3.0), min_size=k, max_size=k)))
    cx, cy = draw(st.floats(-2, 2)), draw(st.floats(-2, 2))
    shell = np.c_[cx + radii * np.cos(angles), cy + radii * np.sin(angles)]
    hole_rings = []
    if holes and draw(st.booleans()):
        s = draw(st.floats(0.1, 0.4))
        hole_rings.append([(cx - s, cy - s), (cx + s, cy - s), (cx + s, cy + s), (cx - s, cy + s)])
    try:
        return Polygon(shell, hole_rings)
    except WorldError:
        assume(False)
        raise


circles = st.builds(Circle, point, st.floats(0.2, 4.0))
regions: st.SearchStrategy[Region] = st.one_of(
    circles,
    star_polygons(),
    circles.map(Outside),
    star_polygons(holes=False).map(Outside),
)


Point = tuple[float, float]

# Offsets from a boundary, in units of the tolerance: on it, within it, at
# it, just beyond it and clearly off, on either side (positive: outside the
# forbidden set's base shape).
GRAZE_OFFSETS = (0.0, 0.5, 0.999, 1.0, 1.001, 1.5, 2.0, 10.0, 1e3)
graze_offset = st.sampled_from(GRAZE_OFFSETS).flatmap(
    lambda x: st.sampled_from((x, -x)) if x else st.just(0.0)
)
# Where a segment's end lies along its line: at the touching point, a hair
# from it, or anywhere up to a few units away.
along = st.one_of(
    st.sampled_from((0.0, 1e-9, -1e-9, 1e-6, -1e-6)),
    st.floats(-4.0, 4.0, allow_nan=False, allow_subnormal=False),
)


@st.composite
def graze_segments(draw: st.DrawFn, region: Region, tol: float) -> tuple[Point, Point]:
    """A segment built to graze ``region``'s boundary.

    Tangent to a circle (or a hair off the tangent), ending at or near the
    tangent point or radially just inside; through or a hair past a polygon
    vertex; along an edge, each end a hair off it on either side; from a
    vertex to another vertex; ending a hair inside or outside an edge.
    """
    target = base_shape(region)
    if isinstance(target, Circle):
        c, r = np.asarray(target.center), target.radius
        theta = draw(st.floats(0, 2 * np.pi))
        u = np.array([np.cos(theta), np.sin(theta)])
        v = np.array([-u[1], u[0]])
        if draw(st.booleans()):
            q = c + (r + draw(graze_offset) * tol) * u
            a, b = q + draw(along) * v, q + draw(along) * v
        else:
            b = c + (r + draw(graze_offset) * tol) * u
            a = b + draw(st.floats(0.1, 6.0)) * u + draw(along) * v
        return _pair(a, b)
    assert isinstance(target, Polygon)
    ring = np.asarray(draw(st.sampled_from(target.rings)), dtype=float)
    i = draw(st.integers(0, len(ring) - 1))
    s, e = ring[i], ring[(i + 1) % len(ring)]
    edge = e - s
    n = np.array([edge[1], -edge[0]]) / np.hypot(*edge)
    mode = draw(st.sampled_from(("vertex", "edge", "chord", "end")))
    if mode == "vertex":
        phi = draw(st.floats(0, np.pi))
        w = np.array([np.cos(phi), np.sin(phi)])
        q = s + draw(graze_offset) * tol * np.array([-w[1], w[0]])
        a, b = q + draw(along) * w, q + draw(along) * w
    elif mode == "edge":
        lam = st.one_of(st.sampled_from((0.0, 1.0)), st.floats(-0.5, 1.5))
        a = s + draw(lam) * edge + draw(graze_offset) * tol * n
        b = s + draw(lam) * edge + draw(graze_offset) * tol * n
    elif mode == "chord":
        other = ring[draw(st.integers(0, len(ring) - 1))]
        a = s + draw(graze_offset) * tol * n
        b = other + draw(graze_offset) * tol * n
    else:
        b = s + draw(st.floats(0.0, 1.0)) * edge + draw(graze_offset) * tol * n
        phi = draw(st.floats(0, 2 * np.pi))
        a = b + draw(st.floats(0.1, 6.0)) * np.array([np.cos(phi), np.sin(phi)])
    return _pair(a, b)


def _pair(a: np.ndarray, b: np.ndarray) -> tuple[Point, Point]:
    return (float(a[0]), float(a[1])), (float(b[0]), float(b[1]))
