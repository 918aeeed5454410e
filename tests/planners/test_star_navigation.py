"""Descent of a star-world navigation function: the path stays free and psi decreases."""

from __future__ import annotations

import numpy as np
import pytest

from motionlab.fields.star.star_navigation import (
    StarNavigationFunction,
    star_navigation_function,
)
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.planners.star_navigation import star_navigation_descent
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
