"""Descent of a sphere-world navigation function, with automatic choice of kappa.

Rimon & Koditschek (1992) prove that ``phi = gamma / (gamma^kappa + beta)^(1/kappa)``
has the goal as its only minimum once ``kappa`` is large enough; below that,
gradient descent can stop in a spurious local minimum (problem 4.2-2 of the
problem set) and a larger kappa removes it (4.2-3).

Step control (problem 4.3 a)
----------------------------
``|grad phi|`` spans hundreds of orders of magnitude over one world (``1e-120``
far from the goal at kappa = 50, ``1e7`` next to a wall), so a fixed step
``q -= alpha grad phi`` either crawls or overshoots. This planner follows the
*normalised* gradient ``d = -grad psi / |grad psi|`` (the same direction as
``-grad phi``, see :mod:`motionlab.fields.navigation`) with a **backtracking
line search** on ``psi = log(gamma^kappa / beta)``, a strictly increasing
function of ``phi``:

* the trial step starts at twice the last accepted one (large steps in the
  open, small ones where the landscape bends), capped at half the distance to
  the nearest wall;
* it is halved until the Armijo condition ``psi(q + t d) <= psi(q) - c t |grad psi|``
  holds and the descent direction at the new point is within ``MAX_TURN``
  (0.05 rad) of ``d`` -- the second test keeps the polyline on the flow's
  trajectory, so that near a separatrix it ends where the flow ends rather
  than jumping across (problem 4.3 a's "decrease the step in between").

A line search was chosen over a normalised-gradient flow integrated by
``scipy.integrate.solve_ivp`` because (1) the Armijo condition makes ``phi``
decrease at every step *by construction*, where an ODE integrator only keeps
its local error small and can step uphill; (2) the cap at half the clearance
keeps each straight step inside a disk of free space, so the path provably
never leaves free space, where an integrator's stages may sample inside an
obstacle; (3) the normalised field is discontinuous at every critical point, so
an integrator chatters and shrinks its step forever at a local minimum, while
the line search simply fails to find any decrease there, which *is* the
stopping test. Comparing ``psi`` rather than ``phi`` keeps the test meaningful
where ``phi`` has rounded to 1 (large kappa far from the goal).

Stopping: ``reached`` within ``tol`` of the goal; ``local_minimum`` when no step
longer than ``1e-12 * scale`` decreases ``psi`` (a critical point other than
the goal, refined by Newton's method and classified in ``info``);
``max_steps`` when the budget is spent.

References
----------
E. Rimon and D. E. Koditschek, "Exact robot navigation using artificial
potential functions", IEEE Trans. Robotics and Automation 8(5) (1992) 501-518,
doi:10.1109/70.163777.
D. E. Koditschek and E. Rimon, "Robot navigation functions on manifolds with
boundary", Advances in Applied Mathematics 11 (1990) 412-442,
doi:10.1016/0196-8858(90)90017-S.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from motionlab.errors import ParameterError
from motionlab.fields.critical import root_near
from motionlab.fields.navigation import (
    NavigationFunction,
    navigation_critical_points,
    navigation_function,
    resolve_kappa,
)
from motionlab.fields.result import classify_hessian
from motionlab.geometry.polyline import polyline_length
from motionlab.planners._checks import check_max_steps
from motionlab.planners.result import PlanResult, Status
from motionlab.worlds import World, check_world

__all__ = [
    "AUTO_KAPPA_MAX",
    "AUTO_KAPPA_RESOLUTION",
    "DescentField",
    "auto_kappa",
    "is_automatic",
    "is_sphere_world",
    "navigation_descent",
    "resolve_kappa_choice",
]

FloatArray = NDArray[np.float64]

# Armijo's sufficient-decrease constant (small: accept any honest decrease).
ARMIJO = 1e-4
# Largest turn of the descent direction over one step (radians): keeps the
# polyline on the gradient flow's trajectory, so that where it ends (goal or
# which local minimum) is where the flow ends, even beside a separatrix.
MAX_TURN = 0.05
COS_MAX_TURN = math.cos(MAX_TURN)
# `kappa='auto'` searches 1, 2, ..., AUTO_KAPPA_MAX, then refines to this step.
AUTO_KAPPA_MAX = 50
AUTO_KAPPA_RESOLUTION = 0.1


PointFn = Callable[[float, float], float]
GradientFn = Callable[[float, float], tuple[float, float]]


class DescentField(Protocol):
    """What the line-search descent and :func:`auto_kappa` need of a field.

    :class:`~motionlab.fields.navigation.NavigationFunction` is one; a field
    of another kind of world (a star world's) passes :func:`auto_kappa` a
    builder of such objects, one per kappa. The ``*_at`` methods take one
    point on Python floats (the descent's line search calls them thousands of
    times); the others take ``(..., 2)`` arrays, as in
    :mod:`motionlab.fields.navigation`. ``psi`` is any strictly increasing
    function of the navigation function ``phi`` (its log-ratio form).
    """

    def psi_at(self, x: float, y: float) -> float:
        """``psi`` at one point."""
        ...

    def psi_gradient_at(self, x: float, y: float) -> tuple[float, float]:
        """``grad psi`` at one point."""
        ...

    def psi_hessian_at(self, x: float, y: float) -> tuple[tuple[float, float], tuple[float, float]]:
        """The Hessian of ``psi`` at one point."""
        ...

    def clearance_at(self, x: float, y: float) -> float:
        """Distance to the nearest wall (negative inside one)."""
        ...

    def psi(self, q: FloatArray) -> FloatArray:
        """``psi``, vectorised."""
        ...

    def value(self, q: FloatArray) -> FloatArray:
        """``phi``, vectorised."""
        ...

    def psi_gradient(self, q: FloatArray) -> FloatArray:
        """``grad psi``, vectorised."""
        ...

    def psi_hessian(self, q: FloatArray) -> FloatArray:
        """The Hessian of ``psi``, vectorised."""
        ...


FieldBuilder = Callable[[float], DescentField]


PointTerms = Callable[[float, float], tuple[float, float, float, float]]


def _point_terms(
    nav: DescentField,
    psi: PointFn | None,
    gradient: GradientFn | None,
    clearance: PointFn | None,
) -> PointTerms:
    """``(x, y) -> (psi, d psi/dx, d psi/dy, clearance)``: what one trial point needs.

    A sphere world's function gives all four in one pass over its walls
    (:meth:`~motionlab.fields.navigation.NavigationFunction.descent_terms_at`);
    any other field, or kernels given one by one (a test's vectorised
    reference), are called in turn.
    """
    if psi is gradient is clearance is None and isinstance(nav, NavigationFunction):
        return nav.descent_terms_at
    psi_fn = nav.psi_at if psi is None else psi
    gradient_fn = nav.psi_gradient_at if gradient is None else gradient
    clearance_fn = nav.clearance_at if clearance is None else clearance

    def terms(x: float, y: float) -> tuple[float, float, float, float]:
        gx, gy = gradient_fn(x, y)
        return psi_fn(x, y), gx, gy, clearance_fn(x, y)

    return terms


def _descend(
    world: World,
    nav: DescentField,
    *,
    max_steps: int,
    tol: float,
    psi: PointFn | None = None,
    gradient: GradientFn | None = None,
    clearance: PointFn | None = None,
) -> tuple[Status, FloatArray, int, int, dict[str, Any]]:
    """The line-search descent; ``(status, path, steps, evaluations, info)``.

    One point at a time on Python floats: ``psi``, ``gradient`` and
    ``clearance`` default to ``nav``'s single-point methods (a test passes
    the vectorised ones, the slow reference this must equal). Each trial
    point is evaluated once for all three (the gradient and the clearance of
    a rejected trial go unused; an accepted one's start the next step).
    """
    # nav's own single-point kernels also refine a stall's critical point.
    own = gradient is None
    terms = _point_terms(nav, psi, gradient, clearance)
    start, goal = check_world(world).require_start_goal()
    x, y = float(start[0]), float(start[1])
    gx_goal, gy_goal = float(goal[0]), float(goal[1])
    scale = world.scale
    t_min = 1e-12 * scale
    t = 0.05 * scale
    path = [(x, y)]
    psi_q, gx, gy, clear = terms(x, y)
    evaluations = 1
    for step in range(max_steps):
        if math.hypot(x - gx_goal, y - gy_goal) <= tol:
            return Status.REACHED, np.array(path), step, evaluations, {}
        g_norm = math.hypot(gx, gy)
        if not (math.isfinite(g_norm) and g_norm > 0):
            break
        dx, dy = -gx / g_norm, -gy / g_norm
        # A straight step shorter than the clearance stays in the free disk round q.
        cap = 0.5 * clear
        t = min(2.0 * t, cap, scale)
        # No decrease down to t_min is a stall (a critical point), except
        # where the free disk itself is smaller: a start a hair off a wall
        # (within the tolerance, in a crack between two circles) may only
        # step a fraction of its clearance, and psi falls steeply there.
        floor = min(t_min, 1e-9 * cap)
        accepted = False
        while t >= floor and t > 0:
            tx, ty = x + t * dx, y + t * dy
            psi_t, gtx, gty, clear_t = terms(tx, ty)
            evaluations += 1
            # Strictly below, also where the Armijo margin rounds away.
            if psi_t < psi_q and psi_t <= psi_q - ARMIJO * t * g_norm:
                turn = -(gtx * dx + gty * dy) / math.hypot(gtx, gty)
                if psi_t == -math.inf or turn >= COS_MAX_TURN:
                    accepted = True
                    break
            t *= 0.5
        if not accepted:
            break
        x, y, psi_q, gx, gy, clear = tx, ty, psi_t, gtx, gty, clear_t
        path.append((x, y))
        if psi_q == -math.inf:  # landed exactly on the goal
            return Status.REACHED, np.array(path), step + 1, evaluations, {}
    else:
        reached = math.hypot(x - gx_goal, y - gy_goal) <= tol
        status = Status.REACHED if reached else Status.MAX_STEPS
        return status, np.array(path), max_steps, evaluations, {}
    q = np.array([x, y])
    info = _stall_info(nav, q, clear, single_point=own)
    return Status.LOCAL_MINIMUM, np.array(path), len(path) - 1, evaluations, info


def _stall_info(
    nav: DescentField, q: FloatArray, clearance: float, *, single_point: bool = False
) -> dict[str, Any]:
    """Where the descent stalled, and the critical point there (Newton on grad psi).

    The critical-point search's own Newton refinement for one seed
    (:func:`~motionlab.fields.critical.root_near`), steps capped at half the
    stall point's ``clearance`` (its distance to the nearest wall).
    ``single_point``: it runs on ``nav``'s single-point kernels
    (``psi_gradient_at``, ``psi_hessian_at``, ``clearance_at``), equal to the
    vectorised ones to rounding and free of NumPy's per-call cost.
    """
    x0, y0 = float(q[0]), float(q[1])
    kernels = None
    if single_point:
        kernels = (
            nav.psi_gradient_at,
            nav.psi_hessian_at,
            lambda x, y: nav.clearance_at(x, y) > 0,
            None,
        )

    def free(p: FloatArray) -> NDArray[np.bool_]:
        return np.asarray(np.isfinite(nav.psi(p)))

    info: dict[str, Any] = {"stopped_at": q.tolist()}
    x = root_near(
        nav.psi_gradient,
        nav.psi_hessian,
        free,
        q,
        cap=0.5 * clearance,
        xtol=1e-10 * max(1.0, abs(x0), abs(y0)),
        kernels=kernels,
    )
    if x is not None:
        at = nav.psi_at(float(x[0]), float(x[1])) if single_point else float(nav.psi(x))
        if math.isfinite(at):
            hessian = (
                nav.psi_hessian_at(float(x[0]), float(x[1])) if single_point else nav.psi_hessian(x)
            )
            kind = classify_hessian(hessian)[0]
            info["critical_point"] = {
                "point": x.tolist(),
                "kind": kind,
                "value": float(nav.value(x)),
            }
    return info


Descent = tuple[Status, FloatArray, int, int, dict[str, Any]]


def _sphere_field(world: World) -> FieldBuilder:
    """The sphere-world navigation function of ``world``, by kappa."""
    return lambda kappa: navigation_function(world, kappa)


def _search_kappa(
    world: World, field: FieldBuilder, *, max_steps: int, tol: float, kappa_max: int
) -> tuple[float | None, list[dict[str, Any]], dict[float, Descent]]:
    """:func:`auto_kappa`, also returning every descent it ran, by kappa."""
    trials: list[dict[str, Any]] = []
    runs: dict[float, Descent] = {}

    def succeeds(k: float) -> bool:
        runs[k] = _descend(world, field(k), max_steps=max_steps, tol=tol)
        status, _, steps, _, _ = runs[k]
        trials.append({"kappa": k, "status": status.value, "steps": steps})
        return status is Status.REACHED

    for k in range(1, kappa_max + 1):
        if succeeds(float(k)):
            for tenth in range(1, 10) if k > 1 else ():
                candidate = round(k - 1 + tenth * AUTO_KAPPA_RESOLUTION, 10)
                if succeeds(candidate):
                    return candidate, trials, runs
            return float(k), trials, runs
    return None, trials, runs


def auto_kappa(
    world: World,
    *,
    field: FieldBuilder | None = None,
    max_steps: int = 20_000,
    tol: float | None = None,
    kappa_max: int = AUTO_KAPPA_MAX,
) -> tuple[float | None, list[dict[str, Any]]]:
    """The smallest kappa, to 0.1, for which descent from the start reaches the goal.

    Tries ``kappa = 1, 2, ..., kappa_max``; at the first integer ``k`` that
    succeeds, tries ``k - 0.9, k - 0.8, ..., k - 0.1`` in ascending order and
    returns the first success. Success is *checked* at every candidate, never
    assumed monotone in kappa; values below ``k - 1`` are not revisited (every
    integer below ``k`` failed). Each descent is this planner's line search.
    Whether the chosen kappa's field has spurious minima elsewhere is a
    separate check (the sphere world's: :func:`navigation_descent` runs
    :func:`~motionlab.fields.navigation.navigation_critical_points` on the
    chosen kappa only).

    Parameters
    ----------
    world : World
        With start and goal.
    field : callable, optional
        ``kappa -> DescentField``: the field to descend at each kappa tried
        (e.g. a star world's navigation function); default the sphere-world
        navigation function of ``world``.
    max_steps : int
        Line-search steps per descent.
    tol : float, optional
        Goal tolerance, default ``1e-6 * world.scale``.
    kappa_max : int
        The largest integer kappa tried.

    Returns
    -------
    kappa : float or None
        ``None`` when no kappa up to ``kappa_max`` succeeds.
    trials : list of dict
        ``{kappa, status, steps}`` for every descent run, in order.

    Examples
    --------
    >>> from motionlab.worlds import default_world
    >>> auto_kappa(default_world())[0]
    4.4
    """
    tol = 1e-6 * world.scale if tol is None else tol
    build = _sphere_field(world) if field is None else field
    found, trials, _ = _search_kappa(
        world, build, max_steps=max_steps, tol=tol, kappa_max=kappa_max
    )
    return found, trials


def is_automatic(world: World, kappa: object) -> bool:
    """Whether ``kappa`` asks for the automatic choice: ``'auto'``, or None on a world whose
    ``navigation.kappa`` is ``auto``."""
    return kappa == "auto" or (
        kappa is None and world.navigation is not None and world.navigation.kappa is None
    )


def _choose_kappa(
    world: World, kappa: float | str | None, *, max_steps: int, tol: float
) -> tuple[float, dict[str, Any], dict[float, Descent]]:
    if not is_automatic(world, kappa):
        if isinstance(kappa, str):
            raise ParameterError(f"kappa: expected a number >= 1 or 'auto', got {kappa!r}")
        return resolve_kappa(world, kappa), {}, {}
    found, trials, runs = _search_kappa(
        world, _sphere_field(world), max_steps=max_steps, tol=tol, kappa_max=AUTO_KAPPA_MAX
    )
    info: dict[str, Any] = {
        "kappa_search": trials,
        "kappa_resolution": AUTO_KAPPA_RESOLUTION,
        "auto_found": found is not None,
    }
    return (float(AUTO_KAPPA_MAX) if found is None else found), info, runs


def resolve_kappa_choice(
    world: World,
    kappa: float | str | None,
    *,
    max_steps: int = 20_000,
    tol: float | None = None,
) -> tuple[float, dict[str, Any]]:
    """The kappa a navigation function of ``world`` uses, and how it was chosen.

    The one rule for :func:`navigation_descent` and ``motionlab.field``: a
    number is checked (:func:`~motionlab.fields.navigation.resolve_kappa`);
    ``'auto'`` (or None on a world whose ``navigation.kappa`` is ``auto``) is
    the smallest kappa, to 0.1, whose descent with budget ``max_steps``
    reaches the goal (:func:`auto_kappa`), or ``AUTO_KAPPA_MAX`` when none
    does.

    Returns
    -------
    kappa : float
    info : dict
        Empty for a given kappa; for the automatic choice ``kappa_search``
        (every descent tried), ``kappa_resolution`` and ``auto_found``.
    """
    tol = 1e-6 * world.scale if tol is None else tol
    k, info, _ = _choose_kappa(world, kappa, max_steps=check_max_steps(max_steps), tol=tol)
    return k, info


def is_sphere_world(world: World) -> bool:
    """A disk boundary and circular obstacles only (the sphere-world function's domain)."""
    from motionlab.geometry.shapes import Circle
    from motionlab.worlds import DiskBoundary

    return isinstance(world.boundary, DiskBoundary) and all(
        isinstance(o, Circle) for o in world.obstacles
    )


def navigation_descent(
    world: World,
    *,
    kappa: float | str | None = None,
    max_steps: int = 20_000,
    tol: float | None = None,
    lam: float | str | None = None,
) -> PlanResult:
    """Descend the navigation function of a world from start to goal.

    A sphere world (disk boundary, circular obstacles) uses its own
    sphere-world function (below). Any other bounded world whose boundary and
    obstacles are stars or trees of stars (box or polygon boundaries, polygon
    obstacles) uses the star-world construction, ``phi_model o h_lambda`` with
    a certified lambda: :func:`motionlab.planners.star_navigation.star_navigation_descent`.

    Parameters
    ----------
    world : World
        With start and goal: a sphere world, or a world of stars and trees of stars.
    kappa : float, 'auto' or None
        ``>= 1``; ``None``: the world's ``navigation.kappa`` (``auto`` there
        means automatic), else 1. ``'auto'``: the smallest kappa to 0.1 whose
        descent reaches the goal (:func:`auto_kappa`), reported in
        ``params['kappa']``; ``info`` then also says whether phi still has
        spurious local minima elsewhere at that kappa.
    max_steps : int
        Line-search steps per descent.
    tol : float, optional
        Goal tolerance, default ``1e-6 * world.scale``.
    lam : float, 'auto' or None
        The star-to-sphere map's lambda (star worlds only; None: the world's
        ``navigation.lam``, else ``'auto'``, grown until the certificate
        holds). A sphere world has no map: ``params['lam']`` is None there.

    Returns
    -------
    PlanResult
        ``path`` the accepted iterates (straight steps; ``length`` their exact
        sum), ``steps`` the accepted steps, ``info['evaluations']`` the psi
        evaluations, ``info['phi_start']``/``info['phi_end']``; for a star
        world also ``info['certificate']``.

    Raises
    ------
    WorldError
        No start/goal.
    ParameterError
        A bad kappa, lam, max_steps or tol, or a world out of the star
        construction's reach (naming the wall and why).
    """
    max_steps = check_max_steps(max_steps)
    check_world(world).require_start_goal()
    if not is_sphere_world(world):
        from motionlab.planners.star_navigation import star_navigation_descent

        return star_navigation_descent(world, kappa=kappa, lam=lam, max_steps=max_steps, tol=tol)
    navigation_function(world, 1.0)  # sphere-world check before any search
    tol = 1e-6 * world.scale if tol is None else tol
    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise ParameterError(f"tol: must be a finite number > 0, got {tol!r}")
    automatic = is_automatic(world, kappa)
    k, info, runs = _choose_kappa(world, kappa, max_steps=max_steps, tol=tol)
    nav = navigation_function(world, k)
    # The search already ran the chosen kappa's descent: it is not run twice.
    done = runs.get(k)
    if done is None:
        done = _descend(world, nav, max_steps=max_steps, tol=tol)
    status, path, steps, evaluations, extra = done
    info.update(extra)
    if automatic:
        morse = navigation_critical_points(world, k)
        info["spurious_minima"] = [p.to_dict() for p in morse.spurious_minima]
        info["has_spurious_minima"] = bool(morse.spurious_minima)
        info["morse_holds"] = morse.holds
    info["evaluations"] = evaluations
    phis = nav.value(path)
    info["phi_start"] = float(phis[0])
    info["phi_end"] = float(phis[-1])
    length = polyline_length(path)
    return PlanResult(
        planner="navigation",
        status=status,
        path=path,
        length=length,
        params={"kappa": k, "tol": tol, "max_steps": max_steps, "lam": None},
        steps=steps,
        info=info,
    )
