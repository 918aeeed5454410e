"""Exact planar geometry: shapes, distances, intersections, boundary parametrisation.

Modules are imported when a name is first used.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from motionlab._lazy import lazy_exports

_NAMES = {
    "BoundaryFrame": "boundary",
    "Ring": "boundary",
    "boundary_arclength": "boundary",
    "boundary_frame": "boundary",
    "rings": "boundary",
    "PathCheck": "collision",
    "PieceClearance": "collision",
    "WallEntry": "collision",
    "check_path": "collision",
    "closest_point": "distance",
    "distance_gradient": "distance",
    "signed_distance": "distance",
    "signed_distance_and_closest": "distance",
    "Crossing": "intersect",
    "first_entry": "intersect",
    "ray_cast": "intersect",
    "ray_cast_edges": "intersect",
    "segment_crossings": "intersect",
    "segment_enters": "intersect",
    "segments_enter": "intersect",
    "segments_enter_circles": "intersect",
    "Arc": "pieces",
    "Piece": "pieces",
    "Segment": "pieces",
    "Circle": "shapes",
    "Outside": "shapes",
    "Point": "shapes",
    "Polygon": "shapes",
    "Region": "shapes",
    "Shape": "shapes",
}

__getattr__, __dir__ = lazy_exports(__name__, _NAMES)
__all__ = [
    "Arc",
    "BoundaryFrame",
    "Circle",
    "Crossing",
    "Outside",
    "PathCheck",
    "Piece",
    "PieceClearance",
    "Point",
    "Polygon",
    "Region",
    "Ring",
    "Segment",
    "Shape",
    "WallEntry",
    "boundary_arclength",
    "boundary_frame",
    "check_path",
    "closest_point",
    "distance_gradient",
    "first_entry",
    "ray_cast",
    "ray_cast_edges",
    "rings",
    "segment_crossings",
    "segment_enters",
    "segments_enter",
    "segments_enter_circles",
    "signed_distance",
    "signed_distance_and_closest",
]

if TYPE_CHECKING:
    from motionlab.geometry.boundary import (
        BoundaryFrame,
        Ring,
        boundary_arclength,
        boundary_frame,
        rings,
    )
    from motionlab.geometry.collision import PathCheck, PieceClearance, WallEntry, check_path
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
        ray_cast_edges,
        segment_crossings,
        segment_enters,
        segments_enter,
        segments_enter_circles,
    )
    from motionlab.geometry.pieces import Arc, Piece, Segment
    from motionlab.geometry.shapes import Circle, Outside, Point, Polygon, Region, Shape
