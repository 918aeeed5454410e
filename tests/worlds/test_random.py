"""Random world generators: valid, deterministic, gaps respected, bounded."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point as ShapelyPoint

from motionlab import Circle, ParameterError, Polygon, World
from motionlab.worlds import world_from_dict, world_to_dict
from motionlab.worlds.random import random_disk_world, random_polygon_world, random_world

from ..budget import examples

seeds = st.integers(min_value=0, max_value=2**32 - 1)


def _geom(shape: Circle | Polygon) -> shapely.Geometry:
    """An independent shapely picture of an obstacle (circles buffered finely)."""
    if isinstance(shape, Circle):
        return ShapelyPoint(shape.center).buffer(shape.radius, quad_segs=256)
    return shape.to_shapely()


def _gaps(world: World) -> list[float]:
    """Every clearance the generator promises: pairwise, to the boundary, to start/goal."""
    assert world.boundary is not None
    geoms = [_geom(o) for o in world.obstacles]
    ring = _geom(world.boundary.shape).exterior
    out = [float(shapely.distance(g, ring)) for g in geoms]
    out += [
        float(shapely.distance(g, ShapelyPoint(p)))
        for g in geoms
        for p in (world.start, world.goal)
    ]
    out += [float(shapely.distance(a, b)) for i, a in enumerate(geoms) for b in geoms[:i]]
    return out


@settings(max_examples=examples(15))
@given(seed=seeds, gap=st.sampled_from([0.1, 0.3, 0.8]))
def test_disk_world_is_valid_and_respects_gap(seed: int, gap: float) -> None:
    world = random_disk_world(seed, n_obstacles=(1, 6), radius_range=(0.5, 2.0), min_gap=gap)
    assert world.is_sphere_world
    assert world.start == (-9.0, 0.0) and world.goal == (9.0, 0.0)
    assert world.boundary is not None and world.boundary.radius == 10.0
    assert 1 <= len(world.obstacles) <= 6
    assert all(0.5 <= c.radius <= 2.0 for c in world.circles)
    # The polygonised circle lies inside the true one, so its distances are upper
    # bounds; 256 segments per quarter keep them within 1e-4 of the truth.
    assert min(_gaps(world)) > gap - 1e-4
    world.validate()


@settings(max_examples=examples(10))
@given(seed=seeds, gap=st.sampled_from([0.2, 0.5]))
def test_polygon_world_is_valid_and_respects_gap(seed: int, gap: float) -> None:
    world = random_polygon_world(seed, n_obstacles=(1, 5), size_range=(1.0, 2.5), min_gap=gap)
    assert all(isinstance(o, Polygon) for o in world.obstacles)
    assert min(_gaps(world)) > gap
    world.validate()


def test_polygon_worlds_hold_convex_and_nonconvex_shapes() -> None:
    shapes = [o for s in range(10) for o in random_polygon_world(s, n_obstacles=4).obstacles]
    assert any(o.is_convex for o in shapes) and any(not o.is_convex for o in shapes)
    only_convex = random_polygon_world(3, n_obstacles=4, nonconvex_fraction=0.0)
    assert all(o.is_convex for o in only_convex.obstacles)
    only_star = random_polygon_world(3, n_obstacles=4, nonconvex_fraction=1.0)
    assert not any(o.is_convex for o in only_star.obstacles)


@pytest.mark.parametrize("kind", ["disk", "polygons"])
def test_same_seed_same_world_and_json_round_trip(kind: str) -> None:
    a = random_world(kind, 1234, n_obstacles=(2, 5))
    b = random_world(kind, 1234, n_obstacles=(2, 5))
    assert a == b
    assert world_to_dict(a) == world_to_dict(b)
    assert world_from_dict(world_to_dict(a)) == a
    others = {world_to_dict(random_world(kind, s, n_obstacles=(2, 5))).__repr__() for s in range(8)}
    assert len(others) == 8


def test_generator_argument_is_consumed_and_global_rng_untouched() -> None:
    # The legacy global state is read only to show that it is never advanced.
    before = np.random.get_state()[1].copy()  # noqa: NPY002
    rng = np.random.default_rng(7)
    first, second = random_disk_world(rng, n_obstacles=3), random_disk_world(rng, n_obstacles=3)
    assert first != second
    replay = np.random.default_rng(7)
    assert random_disk_world(replay, n_obstacles=3) == first
    assert random_disk_world(replay, n_obstacles=3) == second
    assert np.array_equal(np.random.get_state()[1], before)  # noqa: NPY002


def test_exact_obstacle_count() -> None:
    assert len(random_disk_world(5, n_obstacles=4).obstacles) == 4
    assert len(random_polygon_world(5, n_obstacles=3).obstacles) == 3
    assert random_disk_world(5, n_obstacles=0).obstacles == ()


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: random_disk_world(0, n_obstacles=40, radius_range=(2.0, 3.0)), "cannot fit"),
        (lambda: random_disk_world(0, n_obstacles=18, radius_range=(1.8, 2.0)), "could place"),
        (lambda: random_polygon_world(0, n_obstacles=30, size_range=(2.0, 3.0)), "could place"),
        (lambda: random_disk_world(0, n_obstacles=(5, 2)), "exceeds max"),
        (lambda: random_disk_world(0, n_obstacles=-1), "n_obstacles"),
        (lambda: random_disk_world(0, radius_range=(2.0, 1.0)), "radius_range"),
        (lambda: random_disk_world(0, radius_range=(9.5, 9.9)), "does not fit"),
        (lambda: random_disk_world(0, min_gap=0.0), "min_gap"),
        (lambda: random_disk_world(-3), "seed"),
        (lambda: random_polygon_world(0, nonconvex_fraction=1.5), "nonconvex_fraction"),
        (lambda: random_world("torus", 0), "allowed: disk, polygons"),
    ],
)
def test_bad_parameters_and_impossible_density_raise(call, match: str) -> None:
    with pytest.raises(ParameterError, match=match):
        call()


@settings(max_examples=examples(30))
@given(seeds)
def test_disk_worlds_are_the_draws_of_numpy_uniform(seed: int) -> None:
    # The generator draws three doubles per proposal at once; the circles
    # must be those that separate rng.uniform / rng.random calls give (so a
    # seed keeps naming the same world): a reference rejection sampler.
    rng = np.random.default_rng(seed)
    count = int(rng.integers(2, 7))
    circles: list[tuple[tuple[float, float], float]] = []
    while len(circles) < count:
        r = float(rng.uniform(0.8, 2.5))
        rho = (10.0 - r - 0.3) * math.sqrt(float(rng.random()))
        theta = float(rng.uniform(0.0, 2 * math.pi))
        c = (rho * math.cos(theta), rho * math.sin(theta))
        if any(math.dist(c, p) <= r + 0.3 for p in ((-9.0, 0.0), (9.0, 0.0))):
            continue
        if any(math.dist(c, o) <= q + r + 0.3 for o, q in circles):
            continue
        circles.append((c, r))
    world = random_disk_world(seed)
    assert [(o.center, o.radius) for o in world.obstacles] == circles
