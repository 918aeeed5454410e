"""Fixed-step gradient descent: the baseline that problem 4.3 (a) argues against.

The textbook update ``q_{k+1} = q_k - alpha grad f(q_k)`` (Choset et al. 2005,
ch. 4.2, algorithm 4) with a constant ``alpha``, or, with ``normalise=True``,
the constant-length step ``q_{k+1} = q_k - h grad f / |grad f|``. It exists to
be *measured* against the adaptive planners
(:func:`motionlab.planners.navigation.navigation_descent`, the potential
descent): with one constant step, either the far field crawls or the steep
field near walls and the goal overshoots. It is deliberately naive: it does
not cap the step by the clearance, so it can jump into an obstacle or out of
the world, which is what a fixed step does.

Stopping: ``reached`` within ``tol`` of the goal; ``local_minimum`` where the
gradient vanishes (or is not finite) away from the goal; ``collision`` (with
``info['stop'] = 'collision'``) when a step lands outside free space (the
baseline cannot continue from there; this says nothing about whether the goal
is reachable); ``max_steps`` when the budget is spent.

References
----------
H. Choset, K. M. Lynch, S. Hutchinson, G. Kantor, W. Burgard, L. E. Kavraki,
S. Thrun, *Principles of Robot Motion*, MIT Press 2005, ch. 4.2.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from motionlab.errors import ParameterError
from motionlab.geometry.polyline import polyline_length
from motionlab.planners._checks import check_max_steps
from motionlab.planners.result import PlanResult, Status
from motionlab.worlds import World, check_world

__all__ = ["fixed_step_descent"]

FloatArray = NDArray[np.float64]


def fixed_step_descent(
    world: World,
    gradient: Callable[[FloatArray], FloatArray],
    *,
    step: float,
    normalise: bool = False,
    max_steps: int = 5_000,
    tol: float | None = None,
    planner: str = "fixed-step",
    clearance: Callable[[float, float], float] | None = None,
) -> PlanResult:
    """Descend ``gradient`` from ``world.start`` with one constant step.

    Parameters
    ----------
    world : World
        Needs a start and a goal; its clearance decides collisions.
    gradient : callable
        ``(2,) -> (2,)``: the gradient of the field to descend.
    step : float
        ``alpha`` (``> 0``) multiplying the gradient, or with ``normalise`` the
        length of every step.
    normalise : bool
        Step along ``-grad f / |grad f|`` with length ``step``.
    max_steps : int
        Step budget.
    tol : float, optional
        Goal tolerance, default ``1e-6 * world.scale`` (the adaptive planners').
    planner : str
        Name recorded in the result (e.g. ``"navigation fixed alpha=1e3"``).
    clearance : callable, optional
        ``(x, y) -> float``, the distance to the nearest wall (default the
        world's); a single-point version spares NumPy's per-call cost.

    Returns
    -------
    PlanResult
        ``path`` the iterates ``(steps + 1, 2)`` (a colliding last iterate
        included), ``length`` their polyline sum, ``params`` the step settings.

    Raises
    ------
    ParameterError
        For a non-positive step, budget or tolerance.

    Examples
    --------
    >>> from motionlab.worlds import World
    >>> w = World(obstacles=[], start=(1.0, 0.0), goal=(0.0, 0.0))
    >>> r = fixed_step_descent(w, lambda q: 2 * q, step=0.25)  # f = |q|^2
    >>> r.status.value, r.steps
    ('reached', 20)
    """
    if not (isinstance(step, (int, float)) and math.isfinite(step) and step > 0):
        raise ParameterError(f"step: must be a finite number > 0, got {step!r}")
    max_steps = check_max_steps(max_steps)
    tol = 1e-6 * world.scale if tol is None else tol
    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise ParameterError(f"tol: must be a finite number > 0, got {tol!r}")
    start, goal = check_world(world).require_start_goal()
    # The iterate as two Python floats: the same float64 arithmetic as on a
    # (2,) array, without NumPy's per-operation cost (about 30 % of a run).
    x, y = float(start[0]), float(start[1])
    target = (float(goal[0]), float(goal[1]))
    path = [(x, y)]
    status, stop = Status.MAX_STEPS, "budget"
    for _ in range(max_steps):
        if math.dist((x, y), target) <= tol:
            status, stop = Status.REACHED, "goal"
            break
        gx, gy = np.asarray(gradient(np.array((x, y))), dtype=float).tolist()
        norm = float(np.hypot(gx, gy))
        if not (math.isfinite(norm) and norm > 0):
            status, stop = Status.LOCAL_MINIMUM, "zero gradient"
            break
        if normalise:
            gx, gy = gx / norm, gy / norm
        x, y = x - step * gx, y - step * gy
        path.append((x, y))
        free = clearance(x, y) if clearance is not None else world.clearance(np.array((x, y)))
        if not bool(free > 0):
            status, stop = Status.COLLISION, "collision"
            break
    else:
        if math.dist((x, y), target) <= tol:
            status, stop = Status.REACHED, "goal"
    pts = np.array(path)
    length = polyline_length(pts)
    return PlanResult(
        planner=planner,
        status=status,
        path=pts,
        length=length,
        params={"step": step, "normalise": normalise, "tol": tol, "max_steps": max_steps},
        steps=len(pts) - 1,
        info={"stop": stop},
    )
