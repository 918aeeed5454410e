"""Descent of a star-world navigation function: the path stays free and psi decreases."""

from __future__ import annotations

import numpy as np
import pytest

from motionlab.fields.star.star_navigation import (
    StarNavigationFunction,
    star_navigation_function,
)
from motionlab.geometry.intersect import segment_enters
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.planners.navigation import ARMIJO, COS_MAX_TURN
from motionlab.planners.star_navigation import (
    ETA,
    NEWTON,
    descend_starts,
    star_navigation_descent,
)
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


def _sequential(
    nav: StarNavigationFunction, start: np.ndarray, max_steps: int, tol: float
) -> tuple[str, np.ndarray, int, int]:
    """The descent rule written out one point and one candidate at a time (the reference):
    the candidate ``t`` aims at the model point ``h(x) + t Dh d``, reached by Newton's
    method on ``h(y) = target`` from ``x + t d``."""
    world = nav.world
    scale = world.scale

    def state(y: np.ndarray) -> tuple[float, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        with np.errstate(all="ignore"):
            psi, p, jac, fm = (np.asarray(a) for a in nav.model_state(y))
            back = np.linalg.solve(jac, fm) if np.all(np.isfinite(jac)) else np.full(2, np.nan)
        return float(psi), p, jac, fm, back

    x = np.array(start, dtype=float)
    psi_q, p, _, fm, b = state(x)
    t, evaluations, path = 0.05 * scale, 1, [x.copy()]
    for step in range(max_steps):
        if np.hypot(*(x - nav.goal)) <= tol:
            return "reached", np.array(path), step, evaluations
        d = -b / np.hypot(*b)
        v = -fm / np.hypot(*b)
        rate = float(fm @ fm) / float(np.hypot(*b))
        t = min(2.0 * t, scale)
        while True:
            if t < 1e-12 * scale:
                return "local_minimum", np.array(path), len(path) - 1, evaluations
            target = p + t * v
            reach = ETA * t * float(np.hypot(*v))
            y = x + t * d
            s = state(y)
            evaluations += 1
            for _ in range(NEWTON):
                miss = s[1] - target
                if not np.all(np.isfinite(miss)) or np.hypot(*miss) <= reach:
                    break
                with np.errstate(all="ignore"):
                    y = y - np.linalg.solve(s[2], miss)
                s = state(y)
                evaluations += 1
            psi_t, p_t, _, fm_t, b_t = s
            with np.errstate(all="ignore"):
                turn = -float(b_t @ d) / float(np.hypot(*b_t))
                near = bool(np.hypot(*(p_t - target)) <= reach)
            decrease = psi_t < psi_q and psi_t <= psi_q - ARMIJO * t * rate
            crossing = any(segment_enters(r, x, y, tol=0.0) for _, r in world.walls)
            if decrease and near and (psi_t == -np.inf or turn >= COS_MAX_TURN) and not crossing:
                break
            t *= 0.5
        x, psi_q, p, fm, b = y, psi_t, p_t, fm_t, b_t
        path.append(x.copy())
        if psi_q == -np.inf:
            return "reached", np.array(path), step + 1, evaluations
    return "max_steps", np.array(path), max_steps, evaluations


def test_lockstep_descents_equal_the_sequential_rule(nav: StarNavigationFunction) -> None:
    """Many starts in lockstep, candidates batched: the same iterates, step counts and
    evaluation counts as the rule applied one start and one candidate at a time."""
    starts = np.array([[1.5, 3.0], [0.6, 0.7], [5.2, 5.4], [8.0, 4.5]])
    tol = 1e-6 * WORLD.scale
    together = descend_starts(WORLD, nav, starts, max_steps=400, tol=tol)
    for start, (status, path, steps, evaluations, _) in zip(starts, together, strict=True):
        ref = _sequential(nav, start, 400, tol)
        assert (status.value, steps, evaluations) == (ref[0], ref[2], ref[3])
        np.testing.assert_allclose(path, ref[1], rtol=0, atol=1e-12 * WORLD.scale)


def test_one_start_on_floats_equals_the_sequential_rule(nav: StarNavigationFunction) -> None:
    """One start alone takes the single-point path (candidates one at a time on Python
    floats): the same iterates, step counts and evaluation counts as the reference rule
    on the vectorised kernels, and as the same start in a lockstep batch."""
    starts = np.array([[1.5, 3.0], [0.6, 0.7], [5.2, 5.4], [8.0, 4.5]])
    tol = 1e-6 * WORLD.scale
    together = descend_starts(WORLD, nav, starts, max_steps=400, tol=tol)
    for start, batch in zip(starts, together, strict=True):
        status, path, steps, evaluations, _ = descend_starts(
            WORLD, nav, start[None], max_steps=400, tol=tol
        )[0]
        ref = _sequential(nav, start, 400, tol)
        assert (status.value, steps, evaluations) == (ref[0], ref[2], ref[3])
        assert (status, steps, evaluations) == batch[:1] + batch[2:4]
        np.testing.assert_allclose(path, ref[1], rtol=0, atol=1e-12 * WORLD.scale)
        np.testing.assert_allclose(path, batch[1], rtol=0, atol=1e-12 * WORLD.scale)
