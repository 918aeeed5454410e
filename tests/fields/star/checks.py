"""Checks the star-world tests share: phi on the walls and descents held to shapely."""

from __future__ import annotations

import numpy as np
import shapely

from motionlab.fields.star.star_navigation import StarNavigationFunction
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.planners.result import Status
from motionlab.planners.star_navigation import descend_starts
from motionlab.worlds import World


def free_region(world: World) -> shapely.Geometry:
    """The free space by shapely (a circle as an inscribed 1024-gon, so its side of a
    circle is stricter than the world's own clearance)."""
    assert world.boundary is not None
    free = shapely.Polygon(world.boundary.shape.vertices)
    for shape in world.obstacles:
        if isinstance(shape, Circle):
            free = free.difference(shapely.Point(shape.center).buffer(shape.radius, 256))
        else:
            assert isinstance(shape, Polygon)
            free = free.difference(shapely.Polygon(shape.vertices))
    return free


def random_free_starts(world: World, n: int, seed: int, margin: float = 1e-3) -> np.ndarray:
    """``n`` seeded uniform points of the world's bounds with clearance above ``margin``
    times its scale and at least that far from the goal."""
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = world.bounds()
    out: list[np.ndarray] = []
    for _ in range(100):
        pts = rng.uniform([x0, y0], [x1, y1], (4 * n, 2))
        far = np.hypot(*(pts - np.array(world.goal)).T) > margin * world.scale
        out.extend(pts[(world.clearance(pts) > margin * world.scale) & far])
        if len(out) >= n:
            break
    assert len(out) >= n
    return np.array(out[:n])


def assert_descents_reach_the_goal(
    world: World, nav: StarNavigationFunction, starts: np.ndarray, max_steps: int = 3000
) -> None:
    """Every descent from ``starts`` reaches the goal to ``1e-6 scale``, psi strictly
    decreases along it, and every straight step is free, by the world's clearance and
    by shapely (independent of the planner's own segment test)."""
    tol = 1e-6 * world.scale
    free = free_region(world)
    runs = descend_starts(world, nav, starts, max_steps=max_steps, tol=tol)
    assert len(runs) == len(starts)
    for status, path, _, _, _ in runs:
        assert status is Status.REACHED
        assert np.hypot(*(path[-1] - np.array(world.goal))) <= tol
        assert np.all(np.diff(nav.psi(path)) < 0)
        assert np.all(world.clearance(path) > 0)
        assert free.contains(shapely.LineString(path))


def assert_phi_one_on_walls_zero_at_goal(nav: StarNavigationFunction, world: World) -> None:
    """phi = 1 on sampled points of every wall of the world (the outer boundary and every
    obstacle as the world gives it, a tree's whole polygon), 0 at the goal, and in (0, 1)
    just off each wall into free space.

    On a wall, ``h`` lands on the model circle to the certificate's ``1e-9 scale``, so
    ``1 - phi`` is at most that times the model function's slope there (``|grad phi_model|``
    just off the circle): tiny far from the goal, large next to it (``phi_model - 1``
    scales like ``beta / gamma^kappa``)."""
    from motionlab.fields.star.star_navigation import star_walls

    model = nav.model
    for i, wall in enumerate(star_walls(world).original):
        on, normal = wall.sample_boundary_normals(400)
        phi = nav.value(on)
        p = nav.star_map(on)
        u = (p - model.centers[i]) / np.hypot(*(p - model.centers[i]).T)[:, None]
        side = -1e-7 if i == 0 else 1e-7
        slope = np.hypot(*model.gradient(model.centers[i] + u * (model.radii[i] + side)).T)
        assert np.all(phi <= 1.0)
        assert np.all(1.0 - phi <= np.maximum(1e-9 * world.scale * slope, 1e-15))
        off = on + 1e-4 * world.scale * normal
        off = off[world.clearance(off) > 0.5e-4 * world.scale]
        phi = nav.value(off)
        assert len(off) and np.all((phi > 0) & (phi < 1))
    assert float(nav.value(np.array(world.goal))) == 0.0
