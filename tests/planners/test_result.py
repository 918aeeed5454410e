"""``PlanResult``, ``Event`` and ``Status`` (``motionlab.planners.result``) on their own."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from motionlab.errors import ParameterError
from motionlab.geometry.pieces import Arc, Segment
from motionlab.planners.result import Event, PlanResult, Status

QUARTER = Arc((0.0, 0.0), 2.0, -math.pi / 2, math.pi / 2)  # (0, -2) -> (2, 0), outside
PIECES = [Segment((-3.0, -2.0), (0.0, -2.0)), QUARTER, Segment((2.0, 0.0), (2.0, 4.0))]


def test_the_length_is_the_exact_sum_of_the_pieces_unless_given() -> None:
    result = PlanResult("bug2", "reached", PIECES)
    assert result.length == 3.0 + math.pi + 4.0
    assert result.pieces == tuple(PIECES) and result.status is Status.REACHED
    assert PlanResult("bug2", Status.REACHED, PIECES, length=9.5).length == 9.5


def test_a_point_array_is_a_polyline_of_segments() -> None:
    result = PlanResult("potential", "local_minimum", np.array([[0, 0], [3, 4], [3, 5]]))
    assert result.pieces == (Segment((0, 0), (3, 4)), Segment((3, 4), (3, 5)))
    assert result.length == 6.0
    np.testing.assert_array_equal(result.path, [[0, 0], [3, 4], [3, 5]])


def test_pieces_and_points_do_not_mix() -> None:
    with pytest.raises(
        ParameterError, match=r"^path: expected only Segment and Arc pieces, or a point array$"
    ):
        PlanResult("bug1", "reached", [Segment((0, 0), (1, 0)), (1.0, 1.0)])


def test_sampled_points_lie_on_the_pieces_and_on_the_arc_free_side() -> None:
    result = PlanResult("bug1", "reached", PIECES)
    points = result.sample(0.25)
    np.testing.assert_array_equal(points[0], (-3.0, -2.0))
    np.testing.assert_array_equal(points[-1], (2.0, 4.0))
    steps = np.hypot(*np.diff(points, axis=0).T)
    assert steps.max() <= 0.25 + 1e-12
    # the arc's samples: never inside the obstacle's circle of radius 2
    on_arc = points[(points[:, 0] >= 0) & (points[:, 1] <= 0)]
    assert np.hypot(on_arc[:, 0], on_arc[:, 1]).min() >= 2.0 - 1e-12
    np.testing.assert_array_equal(result.path, result.sample())


def test_only_reached_is_true_and_statuses_print_their_value() -> None:
    for status in Status:
        assert bool(PlanResult("bug1", status, PIECES)) is (status is Status.REACHED)
        assert str(status) == status.value
    with pytest.raises(ValueError, match="'lost'"):
        PlanResult("bug1", "lost", PIECES)


def test_events_keep_plain_floats_and_filter_by_kind() -> None:
    events = [
        Event("hit", np.array([0.0, -2.0]), 0, 3.0),
        Event("leave", (2.0, 0.0), 0, 3.0 + math.pi),
        Event("hit", (2.0, 3.0), 1, 6.0, note="again"),
    ]
    result = PlanResult("bug1", "reached", PIECES, events=events)
    assert type(result.events[0].point[0]) is float
    assert [e.s for e in result.events_of("hit")] == [3.0, 6.0]
    assert result.events_of("switch") == ()
    assert events[2].to_dict() == {
        "kind": "hit",
        "point": [2.0, 3.0],
        "obstacle": 1,
        "s": 6.0,
        "note": "again",
    }
    assert "note" not in events[0].to_dict()


def test_to_dict_has_the_design_keys_and_is_json() -> None:
    result = PlanResult(
        "tangent-bug",
        "max_steps",
        PIECES,
        params={"sensor_range": math.inf, "turn": "left"},
        steps=7,
        elapsed_s=0.5,
        info={"a": np.array([1.0, 2.0])},
        budget_unit="integration steps",
    )
    data = json.loads(json.dumps(result.to_dict(), allow_nan=False))
    assert set(data) >= {
        "planner",
        "status",
        "length",
        "pieces",
        "path",
        "events",
        "params",
        "elapsed_s",
    }
    assert (
        data["status"] == "max_steps"
        and data["steps"] == 7
        and data["budget_unit"] == "integration steps"
    )
    assert data["pieces"][1] == {
        "kind": "arc",
        "center": [0.0, 0.0],
        "radius": 2.0,
        "start_angle": -math.pi / 2,
        "sweep": math.pi / 2,
    }
    assert data["params"] == {"sensor_range": "inf", "turn": "left"} and data["info"]["a"] == [
        1.0,
        2.0,
    ]
    assert data["length"] == pytest.approx(7.0 + math.pi, rel=1e-15)


def test_the_notebook_picture_is_svg_with_the_path_drawn() -> None:
    svg = PlanResult("bug1", "reached", PIECES)._repr_svg_()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg and svg.rstrip().endswith("</svg>")
    assert svg.count("<path") >= 3
