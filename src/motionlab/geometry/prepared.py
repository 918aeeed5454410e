"""Cached shapely (GEOS) twins of motionlab shapes, prepared for fast predicates."""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from motionlab.geometry.shapes import Polygon

__all__ = ["shapely_polygon"]


@lru_cache(maxsize=1024)
def shapely_polygon(polygon: Polygon) -> Any:
    """The prepared :class:`shapely.Polygon` equal to ``polygon`` (cached per shape)."""
    import shapely

    geometry = shapely.Polygon(polygon.vertices, polygon.holes)
    shapely.prepare(geometry)
    return geometry
