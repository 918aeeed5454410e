"""Gradient descent on the attractive/repulsive potential, with adaptive steps.

Choset et al. (2005) ch. 4.2 (Algorithm 4: gradient descent) with the step
control problem 4.3 (a) of the problem set asks for: large steps where the
field is flat, small ones where it bends, no overshoot near the goal. Each
iteration

1. takes the descent direction ``p = -grad U``;
2. proposes the one-dimensional Newton step along ``p``,
   ``alpha = |g|^2 / (g^T H g)`` when the curvature is positive (exact on the
   quadratic bowl round the goal, so it lands on the goal instead of
   overshooting), else twice the last accepted step;
3. caps it so that the step is at most half the clearance to the nearest wall
   (obstacles and the world boundary): the disk of radius ``clearance`` round
   the point is free, so the whole segment stays in free space and can never
   jump across a thin obstacle;
4. backtracks (halving) until the Armijo condition
   ``U(x + alpha p) <= U(x) - c1 alpha |g|^2`` holds on the exact potential.
   When the predicted decrease is below the floating-point resolution of
   ``U`` the step is accepted if ``U`` does not increase, so the potential is
   monotone non-increasing along the whole path.

It stops ``REACHED`` within ``tol`` of the goal, ``LOCAL_MINIMUM`` at any other
critical point (``|grad U|`` below ``grad_tol``, saddles included: a start on
a symmetry axis slides into the axis's saddle and stays), and ``MAX_STEPS``
when the budget is spent.

References
----------
H. Choset et al., *Principles of Robot Motion*, MIT Press 2005, ch. 4.
O. Khatib, "Real-time obstacle avoidance for manipulators and mobile robots",
IJRR 5(1), 1986, doi:10.1177/027836498600500106. J. Nocedal and S. Wright,
*Numerical Optimization*, 2nd ed., 2006, ch. 3 (backtracking line search, Armijo condition).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from motionlab.errors import ParameterError
from motionlab.fields.potential import PotentialField
from motionlab.fields.result import classify_hessian
from motionlab.geometry.polyline import polyline_length
from motionlab.planners._checks import check_max_steps
from motionlab.planners.result import PlanResult, Status
from motionlab.worlds import World, check_world

__all__ = ["potential_descent"]

ARMIJO_C1 = 1e-4
MAX_BACKTRACKS = 60


def potential_descent(
    world: World,
    *,
    zeta: float | None = None,
    d_star: float | None = None,
    eta: float | Sequence[float] | None = None,
    q_star: float | Sequence[float] | None = None,
    max_steps: int = 5000,
    tol: float | None = None,
    grad_tol: float | None = None,
) -> PlanResult:
    """Descend the world's potential from start; stop at the goal or another critical point.

    Parameters
    ----------
    world : World
        Needs start and goal.
    zeta, d_star, eta, q_star : optional
        Override ``world.potential`` (see :class:`PotentialField`).
    max_steps : int
        Iteration budget.
    tol : float, optional
        Distance to the goal that counts as reached (default ``1e-6 * world.scale``).
    grad_tol : float, optional
        Gradient norm that counts as a critical point (default
        ``1e-9 * zeta * d_star``, the conic attraction's gradient norm scaled).

    Returns
    -------
    PlanResult
        ``path`` holds every iterate (straight steps, so ``length`` is exact);
        ``info`` has the final value and gradient norm and, at a critical point,
        its kind from the Hessian's eigenvalues.
    """
    start, goal = check_world(world).require_start_goal()
    max_steps = check_max_steps(max_steps)
    field = PotentialField.from_world(world, zeta=zeta, d_star=d_star, eta=eta, q_star=q_star)
    tol = 1e-6 * world.scale if tol is None else float(tol)
    grad_tol = 1e-9 * field.zeta * field.d_star if grad_tol is None else float(grad_tol)
    for name, v in (("tol", tol), ("grad_tol", grad_tol)):
        if not (np.isfinite(v) and v > 0):
            raise ParameterError(f"{name}: must be a finite number > 0, got {v!r}")

    goal_arr = np.asarray(goal, dtype=float)
    x = np.asarray(start, dtype=float)
    # One evaluation per trial point gives value, gradient and Hessian together, so
    # an accepted trial's Hessian serves the next step's proposal.
    here = field.evaluate(x)
    u, g, hess = here.value, here.gradient, here.hessian
    path = [x.copy()]
    status = Status.MAX_STEPS
    last_alpha = float("nan")
    steps = 0
    for steps in range(max_steps + 1):
        if np.linalg.norm(x - goal_arr) <= tol:
            status = Status.REACHED
            break
        gnorm2 = float(g @ g)
        if np.sqrt(gnorm2) <= grad_tol or steps == max_steps:
            status = Status.LOCAL_MINIMUM if steps < max_steps else Status.MAX_STEPS
            break
        # Step 2: 1-D Newton step along -g where the field curves upward.
        curvature = float(g @ hess @ g) if np.all(np.isfinite(hess)) else float("nan")
        if curvature > 0:
            alpha = gnorm2 / curvature
        elif np.isfinite(last_alpha):
            alpha = 2.0 * last_alpha
        else:
            alpha = 1.0 / field.zeta
        # Step 3: never farther than half the clearance: the segment stays free.
        clearance = float(world.clearance(x))
        alpha = min(alpha, 0.5 * clearance / np.sqrt(gnorm2))
        # Step 4: Armijo backtracking on the exact potential.
        accepted = False
        for _ in range(MAX_BACKTRACKS):
            trial = x - alpha * g
            there = field.evaluate(trial)
            u_new = there.value
            decrease = ARMIJO_C1 * alpha * gnorm2
            resolution = 4 * np.finfo(float).eps * max(abs(float(u)), 1.0)
            if u_new <= u - decrease or (decrease < resolution and u_new <= u):
                accepted = True
                break
            alpha *= 0.5
        if not accepted:
            # No step lowers U at floating-point resolution: a numerical critical point.
            status = Status.LOCAL_MINIMUM
            break
        x, u, g, hess, last_alpha = trial, u_new, there.gradient, there.hessian, alpha
        path.append(x.copy())

    points = np.asarray(path)
    length = polyline_length(points)
    info: dict[str, object] = {
        "final_value": float(u),
        "final_gradient_norm": float(np.linalg.norm(g)),
    }
    if status is Status.LOCAL_MINIMUM:
        info["critical_kind"] = _kind(hess)
    params = {
        **field.parameters(),
        "max_steps": max_steps,
        "tol": tol,
        "grad_tol": grad_tol,
    }
    return PlanResult(
        "potential",
        status,
        points,
        length,
        params=params,
        steps=len(points) - 1,
        info=info,
    )


def _kind(hess: np.ndarray) -> str:
    """``minimum``, ``saddle``, ``maximum`` from the Hessian's eigenvalues (or ``unknown``)."""
    return classify_hessian(hess, rtol=0.0)[0]
