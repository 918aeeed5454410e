"""Descent of a star-world navigation function: the path stays free and psi decreases."""

from __future__ import annotations

from dataclasses import replace
from typing import Any, cast

import numpy as np
import pytest

from motionlab.fields.star.star_navigation import (
    StarNavigationFunction,
    star_navigation_function,
)
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.planners.navigation import _descend
from motionlab.planners.star_navigation import descend_starts, star_navigation_descent
from motionlab.worlds import BoxBoundary, World

WORLD = World(
    obstacles=(Polygon([[3, 1], [5, 2.5], [3, 4]]), Circle((6.5, 3.5), 0.8)),
    boundary=BoxBoundary([0, 0], [10, 6]),
    start=(1.5, 3),
    goal=(9, 2),
)


@pytest.fixture(scope="module")
def nav() -> StarNavigationFunction:
    return star_navigation_function(WORLD, resolution=40)


def test_descent_stays_free_and_decreases(nav: StarNavigationFunction) -> None:
    result = star_navigation_descent(WORLD, nav=nav, max_steps=60)
    assert result.info["certified"] is True
    assert result.params["lam"] == nav.lam
    path = result.path
    assert np.all(WORLD.clearance(path) > 0)
    psi = nav.psi(path)
    assert np.all(np.diff(psi) < 0)
    assert result.status.value in ("reached", "max_steps")


def test_lockstep_descents_equal_the_sequential_rule(nav: StarNavigationFunction) -> None:
    """Many starts in lockstep, candidates batched: the same iterates, step counts and
    evaluation counts as the sequential line search of the sphere-world planner."""
    starts = np.array([[1.5, 3.0], [0.6, 0.7], [5.2, 5.4], [8.0, 4.5]])
    tol = 1e-6 * WORLD.scale

    def psi(x: float, y: float) -> float:
        return float(nav.psi(np.array([x, y])))

    def gradient(x: float, y: float) -> tuple[float, float]:
        g = nav.psi_gradient(np.array([x, y]))
        return float(g[0]), float(g[1])

    def clearance(x: float, y: float) -> float:
        return float(WORLD.clearance(np.array([x, y])))

    together = descend_starts(WORLD, nav, starts, max_steps=400, tol=tol)
    for start, (status, path, steps, evaluations, _) in zip(starts, together, strict=True):
        world = replace(WORLD, start=(float(start[0]), float(start[1])))
        ref = _descend(
            world,
            cast(Any, nav),
            max_steps=400,
            tol=tol,
            psi=psi,
            gradient=gradient,
            clearance=clearance,
        )
        assert (status, steps, evaluations) == (ref[0], ref[2], ref[3])
        np.testing.assert_allclose(path, ref[1], rtol=0, atol=1e-12 * WORLD.scale)
