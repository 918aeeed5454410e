"""Exact planar geometry: shapes, distances, intersections, boundary parametrisation."""

from __future__ import annotations

from motionlab.geometry.boundary import (
    BoundaryFrame,
    Ring,
    boundary_arclength,
    boundary_frame,
    rings,
)
from motionlab.geometry.distance import (
    closest_point,
    distance_gradient,
    signed_distance,
    signed_distance_and_closest,
)
from motionlab.geometry.intersect import (
    Crossing,
    first_entry,
    ray_cast,
    segment_crossings,
    segment_enters,
    segments_enter,
)
from motionlab.geometry.shapes import Circle, Outside, Point, Polygon, Region, Shape

__all__ = [
    "BoundaryFrame",
    "Circle",
    "Crossing",
    "Outside",
    "Point",
    "Polygon",
    "Region",
    "Ring",
    "Shape",
    "boundary_arclength",
    "boundary_frame",
    "closest_point",
    "distance_gradient",
    "first_entry",
    "ray_cast",
    "rings",
    "segment_crossings",
    "segment_enters",
    "segments_enter",
    "signed_distance",
    "signed_distance_and_closest",
]
