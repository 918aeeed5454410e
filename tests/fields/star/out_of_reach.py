"""Shapes outside the star-world method's reach, shared by the tests that refuse them."""

from __future__ import annotations

# A comb with three teeth: no point sees into all of them, so it is not star-shaped
# (as an obstacle or as a boundary). Counter-clockwise; (0.5, 0.5) and (4.5, 2.5)
# are inside it.
COMB = (
    (0.0, 0.0),
    (5.0, 0.0),
    (5.0, 3.0),
    (4.0, 3.0),
    (4.0, 1.0),
    (3.0, 1.0),
    (3.0, 3.0),
    (2.0, 3.0),
    (2.0, 1.0),
    (1.0, 1.0),
    (1.0, 3.0),
    (0.0, 3.0),
)
