"""Property-based star worlds: random convex polygons and a circle in a box.

For every drawn world, lambda grown by ``lambda='auto'`` certifies (det Dh > 0 with
its margin, boundaries onto model circles, the goal and one saddle per obstacle);
det Dh > 0 on random free points; phi is 1 on every wall, 0 at the goal and in
(0, 1) between; and descents from random free starts reach the goal along free
paths on which psi strictly decreases.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.fields.star.star_navigation import build_star_navigation_function
from motionlab.geometry.shapes import Circle
from motionlab.worlds import World
from motionlab.worlds.random import random_polygon_world

from ...budget import examples
from .checks import assert_descents_reach_the_goal, assert_phi_one_on_walls_zero_at_goal


@st.composite
def convex_worlds(draw: st.DrawFn) -> World:
    """The project's random box worlds of one to three convex polygons, with a circle
    added where it keeps 0.5 of clearance from every wall, the start and the goal."""
    seed = draw(st.integers(0, 2**32 - 1))
    world = random_polygon_world(seed, n_obstacles=(1, 3), nonconvex_fraction=0.0)
    if not draw(st.booleans()):
        return world
    rng = np.random.default_rng(seed)
    for _ in range(200):
        c, r = rng.uniform(-8, 8, 2), float(rng.uniform(0.5, 1.5))
        ends = np.array([world.start, world.goal])
        if world.clearance(c) > r + 0.5 and np.min(np.hypot(*(ends - c).T)) > r + 0.5:
            circle = Circle((float(c[0]), float(c[1])), r)
            return replace(world, obstacles=(*world.obstacles, circle))
    return world


@settings(max_examples=examples(2), deadline=None)
@given(convex_worlds(), st.integers(0, 2**32 - 1))
def test_random_convex_worlds_certify_and_every_start_reaches(world: World, seed: int) -> None:
    nav = build_star_navigation_function(world, resolution=40)
    cert = nav.certificate
    assert cert is not None and cert.holds, cert
    m = len(world.obstacles)
    assert (cert.minima, cert.saddles, cert.maxima) == (1, m, 0)
    assert cert.det_min > 0 and cert.det_margin > 0 and cert.boundary_error <= 1e-9
    rng = np.random.default_rng(seed)
    pts = rng.uniform([-10, -10], [10, 10], (4000, 2))
    pts = pts[world.clearance(pts) > 1e-9 * world.scale][:2000]
    assert np.all(np.linalg.det(nav.star_map.jacobian(pts)) > 0)
    phi = nav.value(pts)
    assert np.all((phi > 0) & (phi < 1))
    assert_phi_one_on_walls_zero_at_goal(nav, world)
    starts = pts[world.clearance(pts) > 1e-3 * world.scale][:10]
    assert_descents_reach_the_goal(world, nav, starts)
