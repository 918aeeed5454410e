"""``shapely_polygon``: the prepared shapely twin of a motionlab polygon, cached per shape."""

from __future__ import annotations

import shapely

from motionlab.geometry.prepared import shapely_polygon
from motionlab.geometry.shapes import Polygon

SQUARE_WITH_HOLE = Polygon(
    [[0, 0], [4, 0], [4, 4], [0, 4]], holes=[[[1, 1], [3, 1], [3, 3], [1, 3]]]
)


def test_the_twin_has_the_same_rings_and_is_prepared() -> None:
    twin = shapely_polygon(SQUARE_WITH_HOLE)
    assert shapely.is_prepared(twin)
    assert twin.equals(shapely.Polygon(SQUARE_WITH_HOLE.vertices, SQUARE_WITH_HOLE.holes))
    assert twin.area == 16 - 4
    assert twin.contains(shapely.Point(0.5, 0.5)) and not twin.contains(shapely.Point(2, 2))


def test_equal_shapes_share_one_twin() -> None:
    again = Polygon([[0, 0], [4, 0], [4, 4], [0, 4]], holes=[[[1, 1], [3, 1], [3, 3], [1, 3]]])
    assert shapely_polygon(again) is shapely_polygon(SQUARE_WITH_HOLE)
    assert shapely_polygon(Polygon([[0, 0], [1, 0], [0, 1]])) is not shapely_polygon(
        SQUARE_WITH_HOLE
    )
