"""Hypothesis strategies for random shapes shared by the geometry tests."""

from __future__ import annotations

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st

from motionlab.errors import WorldError
from motionlab.geometry.shapes import Circle, Outside, Polygon, Region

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
