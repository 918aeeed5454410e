"""Result assembly from exact pieces (``motionlab.planners._path``)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from motionlab.geometry.pieces import Arc, Segment
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.planners._path import PathBuilder, walk_pieces
from motionlab.planners.follow import Walk, contour_at
from motionlab.planners.result import Status
from motionlab.worlds import BoxBoundary, DiskBoundary, World

CIRCLE_WORLD = World([Circle((0, 0), 2)], DiskBoundary((0, 0), 10), (-9, 0), (9, 0))


def test_a_walk_round_a_circle_is_one_arc_on_its_free_side() -> None:
    contour, s = contour_at(CIRCLE_WORLD, 0, (-2.0, 0.0))
    middles = []
    for direction in (1, -1):
        walk = Walk(contour, s, direction)
        (arc,) = walk_pieces(walk, 0.0, math.pi * 2)  # half way round
        assert isinstance(arc, Arc) and arc.free_side == "outside"
        assert arc.center == (0.0, 0.0) and arc.radius == 2.0
        assert arc.length == pytest.approx(2 * math.pi, rel=1e-15)
        np.testing.assert_allclose(arc.start, (-2.0, 0.0), atol=1e-15)
        np.testing.assert_allclose(arc.end, (2.0, 0.0), atol=1e-15)
        middles.append(arc.point_at(arc.length / 2))
    # the two directions go round opposite sides, over the top and the bottom
    np.testing.assert_allclose(sorted(m[1] for m in middles), [-2.0, 2.0], atol=1e-15)


def test_the_disk_boundary_is_walked_from_inside() -> None:
    contour, s = contour_at(CIRCLE_WORLD, -1, (0.0, -10.0))
    (arc,) = walk_pieces(Walk(contour, s, 1), 0.0, 1.0)
    assert arc.free_side == "inside" and arc.radius == 10.0


def test_a_walk_along_a_square_is_its_edges_and_nothing_of_zero_length() -> None:
    world = World(
        [Polygon([[-1, -1], [1, -1], [1, 1], [-1, 1]])],
        BoxBoundary((-5, -5), (5, 5)),
        (-4, 0),
        (4, 0),
    )
    contour, s = contour_at(world, 0, (-1.0, 0.0))
    walk = Walk(contour, s, 1)
    pieces = walk_pieces(walk, 0.0, 4.0)  # half a side, a side, half a side... 4 in all
    assert all(isinstance(p, Segment) for p in pieces)
    assert sum(p.length for p in pieces) == pytest.approx(4.0, rel=1e-15)
    assert len(pieces) == 3 and all(p.length > 0 for p in pieces)
    for before, after in itertools.pairwise(pieces):
        assert before.end == after.start
    assert walk_pieces(walk, 1.0, 1.0) == []


def test_the_builder_sums_its_pieces_exactly_and_sorts_events_by_distance() -> None:
    builder = PathBuilder((-9.0, 0.0))
    builder.segment((-9.0, 0.0))  # no move, no piece
    builder.segment((-2.0, 0.0))
    builder.event("hit", (-2.0, 0.0), 0)
    contour, s = contour_at(CIRCLE_WORLD, 0, (-2.0, 0.0))
    builder.walk(Walk(contour, s, 1), 0.0, 2 * math.pi)
    np.testing.assert_allclose(builder.position, (2.0, 0.0), atol=1e-15)
    builder.event("leave", builder.position, 0)
    builder.event("m_line", (0.0, 2.0), 0, at=7.0 + math.pi)
    builder.segment((9.0, 0.0))
    result = builder.result("bug2", Status.REACHED, {"turn": "right"}, steps=1, info={"hits": 1})
    assert result.length == sum(p.length for p in result.pieces)
    assert result.length == pytest.approx(14.0 + 2 * math.pi, rel=1e-15)
    assert [e.kind for e in result.events] == ["hit", "m_line", "leave"]
    assert [e.s for e in result.events] == pytest.approx([7.0, 7.0 + math.pi, 7.0 + 2 * math.pi])
    assert result.params == {"turn": "right"} and result.steps == 1 and result.info == {"hits": 1}


def test_a_builder_that_never_moves_gives_one_point() -> None:
    result = PathBuilder((1.0, 2.0)).result("bug1", Status.UNREACHABLE, {})
    assert result.pieces == (Segment((1.0, 2.0), (1.0, 2.0)),)
    assert result.length == 0.0 and result.path.tolist() == [[1.0, 2.0]] * len(result.path)
