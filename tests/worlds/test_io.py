"""World files: loading, saving, the circle syntax and the default world."""

from __future__ import annotations

import json

import pytest

from motionlab import Circle, DiskBoundary, Polygon, WorldError, default_world
from motionlab.worlds import load_world, parse_circles, save_world, world_from_dict, world_to_dict


def test_default_world_is_the_problem_set_disk_world() -> None:
    world = default_world()
    assert world.boundary == DiskBoundary((0, 0), 10)
    assert world.start == (-9.0, 0.0)
    assert world.goal == (9.0, 0.0)
    assert world.obstacles == (Circle((-7, 2), 2), Circle((0, -5), 3), Circle((4, 1), 4))


def test_example_file_equals_default_world(examples_dir) -> None:
    assert load_world(examples_dir / "problem4_disk_world.yaml") == default_world()


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_round_trip_is_identity(tmp_path, suffix) -> None:
    data = {
        "name": "mixed",
        "boundary": {"box": {"min": [-10, -10], "max": [10, 10]}},
        "start": [-9, -9],
        "goal": [9, 9],
        "obstacles": [
            {"circle": {"center": [-5, 2], "radius": 1.5}},
            {"polygon": [[1, 1], [2, 1], [1.5, 2]]},
            {
                "polygon": {
                    "shell": [[2, -8], [8, -8], [8, -3], [2, -3]],
                    "holes": [[[4, -6], [6, -6], [6, -5], [4, -5]]],
                }
            },
        ],
        "potential": {"zeta": 1, "d_star": 1, "eta": [1, 2, 3], "q_star": 1},
        "navigation": {"kappa": "auto"},
        "arm": {"base": [0, 0], "links": [1, 1], "start": [0, 0]},
    }
    world = world_from_dict(data)
    path = tmp_path / f"w{suffix}"
    save_world(world, path)
    again = load_world(path)
    assert again == world
    assert world_to_dict(again) == world_to_dict(world)


def test_json_and_yaml_share_keys(tmp_path) -> None:
    data = world_to_dict(default_world())
    (tmp_path / "w.json").write_text(json.dumps(data))
    assert load_world(tmp_path / "w.json") == default_world()


def test_parse_circles_problem_set_syntax() -> None:
    circles = parse_circles("[((-7,2),2), ((0,-5),3), ((4,1),4)]")
    assert [c.radius for c in circles] == [2.0, 3.0, 4.0]
    assert circles[1].center == (0.0, -5.0)


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("__import__('os').system('true')", "cannot parse"),
        ("[((0,0),-1)]", "radius"),
        ("[((0,0,1),1)]", "2 coordinates"),
        ("[(0,1)]", "expected a point"),
        ("5", "expected a list"),
    ],
)
def test_parse_circles_rejects_bad_input(text, fragment) -> None:
    with pytest.raises(WorldError, match=fragment):
        parse_circles(text)


def test_polygon_is_normalised_counter_clockwise_and_frozen() -> None:
    clockwise = Polygon([[0, 0], [0, 1], [1, 1], [1, 0]])
    assert clockwise.vertices == ((1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.0, 0.0))
    with pytest.raises(AttributeError):
        clockwise.vertices = ()  # type: ignore[misc]
    assert hash(clockwise) == hash(Polygon([[1, 0], [1, 1], [0, 1], [0, 0]]))
