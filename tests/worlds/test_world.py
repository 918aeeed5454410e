"""World validation in the library: each rule of DESIGN.md section 4, edge cases first."""

from __future__ import annotations

from pathlib import Path

import pytest

from motionlab import Circle, Polygon, WorldError
from motionlab.worlds import (
    BoxBoundary,
    DiskBoundary,
    PolygonBoundary,
    RRArm,
    World,
    default_world,
    load_world,
    save_world,
)

SQUARE_RING = Polygon([(-4, -4), (4, -4), (4, 4), (-4, 4)], [[(-2, -2), (2, -2), (2, 2), (-2, 2)]])
DISK = DiskBoundary((0, 0), 10)


def test_obstacles_inside_a_hole_are_disjoint_from_the_ring() -> None:
    # A circle and a polygon in the ring's hole, clear of it: a valid world.
    inner = (Circle((0, 0.5), 1), Polygon([(-1.5, -1.5), (-0.5, -1.5), (-1, -1)]))
    world = World((SQUARE_RING, *inner), DISK, (-9, 0), (0, -1.8))
    assert len(world.obstacles) == 3


@pytest.mark.parametrize(
    "other",
    [
        Circle((0, 0), 2.0),  # touches the hole's ring from inside
        Circle((0, 0), 2.5),  # crosses the ring
        Circle((5, 0), 1.0),  # touches the shell from outside
        Polygon([(-1, -1), (2, -1), (0, 1)]),  # touches the hole at (2, -1)
        Polygon([(-5, -5), (5, -5), (5, 5), (-5, 5)]),  # contains the ring
    ],
)
def test_touching_or_overlapping_obstacles_are_rejected(other: Circle | Polygon) -> None:
    with pytest.raises(WorldError, match=r"obstacles\[1\].*obstacles\[0\].*disjoint"):
        World((SQUARE_RING, other), DISK)


@pytest.mark.parametrize(
    ("boundary", "shape"),
    [
        (DISK, Circle((7, 0), 3)),  # touches the rim
        (DISK, Polygon([(0, 0), (10, 0), (0, 1)])),  # a vertex on the rim
        (BoxBoundary((-5, -5), (5, 5)), Circle((4, 0), 1)),
        (BoxBoundary((-5, -5), (5, 5)), Polygon([(0, 0), (6, 0), (0, 1)])),
        (
            PolygonBoundary([(0, 0), (6, 0), (6, 5), (4, 5), (4, 1), (2, 1), (2, 5), (0, 5)]),
            Circle((3, 3), 0.5),
        ),  # in the U's notch, outside the world
    ],
)
def test_obstacles_must_lie_strictly_inside_the_boundary(boundary, shape) -> None:
    with pytest.raises(WorldError, match=r"obstacles\[0\].*strictly inside the boundary"):
        World((shape,), boundary)


def test_start_and_goal_must_be_free() -> None:
    with pytest.raises(WorldError, match=r"start \[1\.0, 0\.0\] lies inside obstacle 0"):
        World((Circle((0, 0), 1),), DISK, (1, 0), (9, 0))  # on the rim counts as inside
    with pytest.raises(WorldError, match=r"goal .* outside the boundary"):
        World((), DISK, (0, 0), (10, 0))
    # Inside a hole is free space (reachable or not is the planner's answer).
    assert World((SQUARE_RING,), DISK, (0, 0), (9, 0)).start == (0.0, 0.0)


@pytest.mark.parametrize(
    ("build", "fragment"),
    [
        (lambda: Circle((0, 0), 1e13), r"circle radius.*<= 1e\+12"),
        (lambda: Circle((2e12, 0), 1), r"circle center.*within ±1e\+12"),
        (lambda: DiskBoundary((0, 0), 1e308), r"boundary.circle.radius.*<= 1e\+12"),
        (lambda: RRArm(links=(1.0, 1e300)), r"arm.links\[1\].*<= 1e\+12"),
        (lambda: World((), None, (-1e300, 0), (0, 0)), r"start.*within ±1e\+12"),
    ],
)
def test_numbers_too_large_for_exact_geometry_are_rejected(build, fragment) -> None:
    # Squared distances of numbers past 1e154 overflow; worlds stay far below.
    with pytest.raises(WorldError, match=fragment):
        build()


def test_world_is_frozen() -> None:
    world = World((), DISK, (0, 0), (1, 1))
    with pytest.raises(AttributeError):
        world.start = (2.0, 2.0)  # type: ignore[misc]


def test_yaml_exponent_numbers_are_floats(tmp_path) -> None:
    # PyYAML alone reads 1e-1 as a string (YAML 1.1); world files follow YAML 1.2 and JSON.
    (tmp_path / "w.yaml").write_text(
        "boundary: {circle: {radius: 1e1}}\nstart: [-9E0, 0]\ngoal: [9, +0.0]\n"
        "obstacles: [{circle: {center: [1.5e0, -2e0], radius: 5e-1}}]\n",
        encoding="utf-8",
    )
    world = load_world(tmp_path / "w.yaml")
    assert world.obstacles == (Circle((1.5, -2.0), 0.5),)
    assert world.boundary == DISK and world.start == (-9.0, 0.0)


@pytest.mark.parametrize("name", ["world.txt", "world", "shortest.png"])
def test_unknown_suffix_is_rejected_before_reading(tmp_path, name: str) -> None:
    (tmp_path / name).write_bytes(b"\x89PNG\r\n")
    with pytest.raises(WorldError, match=r"unknown file type.*\.yaml, \.yml, \.json"):
        load_world(tmp_path / name)
    with pytest.raises(WorldError, match=r"a world file ends in \.yaml, \.yml, \.json"):
        save_world(World(), tmp_path / f"out{Path(name).suffix}")
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]


@pytest.mark.parametrize(
    ("shape", "fragment"),
    [
        (Circle((0, 0), 5e-324), r"size \(radius\) 4.94066e-324"),
        (Circle((0, 0), 2e-8), r"size \(radius\) 2e-08"),
        (Polygon([(0, 0), (1e-8, 0), (0, 1e-8)]), r"size \(2 area / perimeter\) 2.9"),
        # a ring whose wall is thinner than the tolerance
        (
            Polygon(
                [(-1, -1), (1, -1), (1, 1), (-1, 1)],
                [
                    [
                        (-1 + 1e-9, -1 + 1e-9),
                        (1 - 1e-9, -1 + 1e-9),
                        (1 - 1e-9, 1 - 1e-9),
                        (-1 + 1e-9, 1 - 1e-9),
                    ]
                ],
            ),
            r"size \(2 area / perimeter\) 1e-09",
        ),
    ],
)
def test_obstacles_below_the_geometric_tolerance_are_refused(shape, fragment) -> None:
    # box [-10, 10]^2: scale 20, tolerance 2e-8 (DESIGN.md section 7)
    with pytest.raises(WorldError, match=fragment) as err:
        World([shape], BoxBoundary((-10, -10), (10, 10)), (-9, 0), (9, 0))
    message = str(err.value)
    assert "obstacles[0]" in message and "tolerance 1e-9 x world scale = 2e-08" in message
    # just above the tolerance the same kind of obstacle is accepted
    World([Circle((0, 0), 2.0001e-8)], BoxBoundary((-10, -10), (10, 10)), (-9, 0), (9, 0))


def test_a_derived_value_is_computed_once_per_world_and_not_compared() -> None:
    world = default_world()
    calls: list[int] = []

    def compute() -> list[int]:
        calls.append(1)
        return [len(world.obstacles)]

    first = world.derived("test.value", compute)
    assert world.derived("test.value", compute) is first and calls == [1]
    assert first == [len(world.obstacles)]
    # An equal world has its own (none yet), and the cache never decides equality.
    other = default_world()
    assert other == world and hash(other) == hash(world)
    assert other.derived("test.value", lambda: [-1]) == [-1]
