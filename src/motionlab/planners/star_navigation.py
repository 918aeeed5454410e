"""Descent of a star-world navigation function (Rimon & Koditschek 1992), polygon worlds.

The function is built and its lambda certified by
:func:`motionlab.fields.star.star_navigation.star_navigation_function`; the
descent (:func:`descend_starts`) is the sphere-world planner's line search on
``psi`` (:mod:`motionlab.planners.navigation`) along the model world's steepest
descent carried back by ``Dh^-1``, each step corrected by Newton's method onto
the preimage of its model target and tested exactly against the walls (why,
with the measurements: :func:`descend_starts`).
``info['certified']`` says whether the certificate held; when it did not,
the descent still runs (its status tells where it ended) but nothing
guarantees the goal is the only attractor.

References
----------
E. Rimon and D. E. Koditschek, "Exact robot navigation using artificial
potential functions", IEEE Trans. Robotics and Automation 8(5) (1992) 501-518,
doi:10.1109/70.163777.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab._linalg import solve_2x2_stack
from motionlab.errors import ParameterError
from motionlab.fields.star.star_navigation import (
    StarNavigationFunction,
    star_navigation_function,
)
from motionlab.geometry.collision import segments_free
from motionlab.planners.navigation import ARMIJO, COS_MAX_TURN, _stall_info
from motionlab.planners.result import PlanResult, Status
from motionlab.worlds import World

__all__ = ["descend_starts", "resolve_star_choices", "star_navigation_descent"]

FloatArray = NDArray[np.float64]
Descent = tuple[Status, FloatArray, int, int, dict[str, Any]]
# Line-search candidates evaluated together per start (t, t / 2, ...), at most
# CANDIDATE_POINTS points per batch in all.
CANDIDATES = 8
CANDIDATE_POINTS = 2048
# Newton corrections of one candidate, and how near its model target it must land
# (a fraction of the model step).
NEWTON = 4
ETA = 0.1


def descend_starts(
    world: World,
    nav: StarNavigationFunction,
    starts: ArrayLike,
    *,
    max_steps: int = 20_000,
    tol: float | None = None,
) -> list[Descent]:
    """Line-search descents of ``psi o h`` along the model world's steepest descent,
    from many starts in lockstep; ``(status, path, steps, evaluations, info)`` per start.

    Why the descents crept (problem 2, lambda 128, kappa 8; 100 seeded starts)
    ---------------------------------------------------------------------------
    The model disks are small beside their obstacles (the U's has radius 0.375), and
    outside the switching layers ``h`` is near the identity, so the part of the model's
    free space that lies over an obstacle's footprint is the image of the thin layer
    (width about ``1 / lambda`` and less) along that obstacle's walls. A model flow line
    that crosses a footprint is pulled back into that layer: in the workspace it hugs
    the wall (to 1e-6 and closer) round the obstacle's corners, and ``Dh`` there is
    badly conditioned (singular values 103 and 0.15 in the U's pocket 7e-3 from its
    inner wall, 9e5 and 7e-4 at 8e-7 below the top arm), while the model function at
    ``h(q)`` is not (Hessian eigenvalues -0.6 and 0.7). Evidence: it is neither a
    spurious minimum (``h`` certified, ``|grad psi|`` 0.4 where the runs stall) nor a
    wrong gradient (central differences agree to 3e-5).

    1. With the sphere-world rule (step along ``-grad psi``, capped by half the
       clearance) 20 of 100 starts were not at the goal after 3000 steps,
       all within 7e-3 of a wall (18 along the U, 2 along the pentagon), 7
       of them at one place by the U's inner wall: the composed Hessian is
       conditioned like ``Dh`` squared (eigenvalues 0.18 and 7.7e3), the
       gradient turned by more than ``MAX_TURN`` within 1e-4 of a step, and
       ``psi`` fell by 5e-5 a step.
    2. The rule below (the model's steepest descent carried back, each step
       tested exactly against the walls instead of capped by the clearance)
       brings 6 of those 20 to the goal and the rest out of the pocket's inner
       corner: 14 of 100 not at the goal after 3000 steps, all within 4e-5 of
       the underside of the U's top arm and within 3e-3 of one of its corners
       (the arm's tip (11, 7.5), a kink of ``beta``, or the junction
       (13.5, 7.5) of the purged leaf).
       There ``Dh``'s singular values reach 9e5 and 7e-4, and either
       ``psi``'s decrease per step has fallen to its rounding (1e-10 at
       ``psi`` = 13: the purges' rounding, stretched by ``Dh``) or ``psi``
       rises again beyond 3e-8 of a step. A step budget cannot fix that, nor
       do larger model disks about the same centres (``radius_fraction`` 0.9:
       13 of 100).
    3. The cause, measured: the composed switching layer along the purged leaf
       (the U's top arm) is about 1e-5 thick. Along the normal from its
       underside at x = 12, the model point's distance to the U's model circle
       is 0.008 at 1e-8 from the wall, 0.70 at 1e-6, 2.8 at 1e-5 and 3.9 from
       1e-4 on: the purge's switch leaves ``1 - sigma_L`` growing like 700 per
       unit of distance, and the root's own layer is about 1e-2 thick in the
       purged coordinates. The model flow lines that pass the U's model disk
       on the leaf's side are pulled back into that layer. At one stall (start
       (5.994, 5.072), 3000 steps): clearance 7.7e-7, the model point 0.88 from
       its circle, ``Dh``'s singular values 9e5 and 7e-4 (``det Dh`` 674: no
       fold), and ``psi`` along ``d`` rising again beyond 1e-6 of a step
       (curvature about 1e4), so the accepted steps are 2e-7 long and
       ``psi`` falls by 1e-10 a step. Two changes tried, neither enough: the purge with a
       lambda of its own (4, certified with the star map's 128) makes the
       layer 30 times thicker, and the same 14 stall at the leaf's corners at
       clearance 2e-5 to 2e-4; and descending the model's own function and
       pulling each model step back by Newton's method on ``h(q) = p`` (a prototype,
       not kept): the underside from x = 12 to 11.00003, at clearance 2e-6,
       is the image of a model segment 2e-3 long, and at the tip's corner the
       accepted model steps fall to 2e-8 (Newton fails beyond: the map round
       the corner at that distance is too nonlinear).
    4. Why both fell short, measured along the stall above: ``psi`` along ``d``
       is noisy by 1e-10 to 1e-9 for every step below 1e-6 (one rounding of
       ``x = 11``, 1.8e-15, moves the model point by 1e-9 where ``Dh`` stretches
       by 9e5), and curved beyond (2e4 along the wall, so a straight step leaves
       the curved preimage of the model's flow line): the straight steps that
       still decrease ``psi`` shrink to 1e-9. With the purge's lambda 2 the
       stretch is 1.5e4, the rounding 1e-11, but the curvature the same, and
       the same 32 of the first 200 starts still crept at the arm's corners at
       clearance 3e-5 to 5e-4 (steps 2e-7). With both the purge's own lambda
       (:meth:`motionlab.fields.star.star_navigation.StarWorld.purge_lambdas`)
       and the Newton-corrected steps below, those 32 and 60 more reach the
       goal; with the corrected steps alone (lambda 128 for the purge) none of
       the 32 does (they stop 1e-5 from the tip's corner: rounding again).

    The rule
    --------
    The direction is ``d = -Dh^-1 grad psi_model(h(q))``, normalised: the model
    world's steepest descent carried back through ``h`` (no inverse map is
    needed, only the Jacobian's). Its slope is ``grad (psi o h) . d =
    -|grad psi_model|^2 / |Dh^-1 grad psi_model| < 0``, so it descends ``psi o h``,
    and its flow is the image of the model's gradient flow, which reaches the
    goal from almost every start (Rimon & Koditschek 1992) and is well
    conditioned. A candidate step ``t`` aims at the model point ``h(x) + t Dh d``
    (the model's steepest descent, a model step ``t |Dh d|``): from ``x + t d``,
    at most ``NEWTON`` Newton corrections on ``h(y) = h(x) + t Dh d``, until
    ``h(y)`` lies within ``ETA`` times the model step of it, so the step lands on the
    curved preimage of the model's path where a straight step would leave it.
    The line search is the sphere-world planner's otherwise: the step ``t``
    doubles, is capped by the world's size, and is halved until ``h(y)`` is that
    near its target, ``psi`` drops by the Armijo margin ``ARMIJO * t * |slope|``,
    the new direction turns by less than ``MAX_TURN`` and the straight step
    ``x y`` meets no wall (exactly,
    :func:`motionlab.geometry.intersect.segments_enter`, so the path never leaves
    free space and may run along a wall closer than its step); so ``psi`` (and
    ``phi``) strictly decrease from vertex to vertex. Every start still moving
    evaluates its next candidates ``t, t/2, ...`` (and their corrections) in one
    batch with all the other starts' (one pass of the map), and the first
    candidate that passes is taken, the one a sequential halving would reach;
    ``evaluations`` counts the map evaluations the sequential rule would use.
    """
    pts = np.array(starts, dtype=float).reshape(-1, 2)
    goal = np.asarray(world.goal, dtype=float)
    scale = world.scale
    tol = 1e-6 * scale if tol is None else tol
    t_min = 1e-12 * scale
    n = len(pts)
    x = pts.copy()
    state = _State(x, *_model_state(nav, x))
    t = np.full(n, 0.05 * scale)
    paths: list[list[FloatArray]] = [[p.copy()] for p in pts]
    results: list[Descent | None] = [None] * n
    evaluations = np.ones(n, dtype=int)
    active = np.arange(n)

    def finish(k: int, status: Status, steps: int, info: dict[str, Any]) -> None:
        results[k] = (status, np.array(paths[k]), steps, int(evaluations[k]), info)

    def stalled(k: int) -> None:
        stall = _stall_info(cast(Any, nav), x[k], float(world.clearance(x[k])))
        finish(k, Status.LOCAL_MINIMUM, len(paths[k]) - 1, stall)

    for step in range(max_steps):
        near = np.hypot(*(x[active] - goal).T) <= tol
        for k in active[near]:
            finish(int(k), Status.REACHED, step, {})
        active = active[~near]
        b = state.back[active]
        b_norm = np.hypot(b[:, 0], b[:, 1])
        flat = ~(np.isfinite(b_norm) & (b_norm > 0))
        for k in active[flat]:
            stalled(int(k))
        active, b, b_norm = active[~flat], b[~flat], b_norm[~flat]
        if not len(active):
            break
        d = -b / b_norm[:, None]
        # the model step per unit of t: Dh d = -grad psi_model / |Dh^-1 grad psi_model|
        v = -state.model_gradient[active] / b_norm[:, None]
        t[active] = np.minimum(2.0 * t[active], scale)
        moved, stuck = _line_search(nav, state, t, evaluations, active, d, v, t_min)
        for k in stuck:
            stalled(int(k))
        for k in moved:
            paths[k].append(x[k].copy())
        landed = moved[state.psi[moved] == -math.inf]
        for k in landed:
            finish(int(k), Status.REACHED, step + 1, {})
        active = np.setdiff1d(moved, landed)
        if not len(active):
            break
    for k in active:
        near_goal = bool(np.hypot(*(x[k] - goal)) <= tol)
        finish(int(k), Status.REACHED if near_goal else Status.MAX_STEPS, max_steps, {})
    return [r for r in results if r is not None]


@dataclass(slots=True)
class _State:
    """Per start: the point ``x``, ``psi o h`` there, the model point ``h(x)``, ``Dh``,
    ``grad psi_model(h(x))`` and ``back = Dh^-1 grad psi_model`` (updated in place)."""

    x: FloatArray
    psi: FloatArray
    model_point: FloatArray
    jacobian: FloatArray
    model_gradient: FloatArray
    back: FloatArray

    def take(self, k: NDArray[np.intp], other: tuple[FloatArray, ...]) -> None:
        """Rows ``k`` replaced by ``other = (x, psi, model point, Dh, gradient, back)``."""
        self.x[k], self.psi[k], self.model_point[k] = other[0], other[1], other[2]
        self.jacobian[k], self.model_gradient[k], self.back[k] = other[3], other[4], other[5]


def _model_state(
    nav: StarNavigationFunction, points: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """``(psi, h, Dh, grad psi_model, Dh^-1 grad psi_model)`` at ``points (K, 2)``."""
    with np.errstate(all="ignore"):
        psi, point, jac, fm = nav.model_state(points)
        back = _inverse_times(jac, fm)
    return psi, point, jac, fm, back


def _inverse_times(jac: FloatArray, r: FloatArray) -> FloatArray:
    """``Dh^-1 r`` for stacks of 2 x 2 ``Dh`` (NaN where ``det Dh`` is 0)."""
    with np.errstate(all="ignore"):
        return solve_2x2_stack(jac, r)


def _line_search(
    nav: StarNavigationFunction,
    state: _State,
    t: FloatArray,
    evaluations: NDArray[np.int_],
    active: NDArray[np.intp],
    d: FloatArray,
    v: FloatArray,
    t_min: float,
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """One step of every start in ``active`` (``state`` and ``t`` updated in place);
    ``d`` the unit workspace direction, ``v = Dh d`` the model step per unit of ``t``;
    returns the starts that moved and those whose step fell below ``t_min``.

    A candidate ``t`` aims at the model point ``h(x) + t v``: from ``x + t d``, Newton's
    method on ``h(y) = h(x) + t v`` (at most ``NEWTON`` corrections) until ``h(y)`` is
    within ``ETA t |v|`` of it (descend_starts, the rule)."""
    if len(active) == 1:
        return _line_search_one(nav, state, t, evaluations, int(active[0]), d[0], v[0], t_min)
    return _line_search_batch(nav, state, t, evaluations, active, d, v, t_min)


def _line_search_batch(
    nav: StarNavigationFunction,
    state: _State,
    t: FloatArray,
    evaluations: NDArray[np.int_],
    active: NDArray[np.intp],
    d: FloatArray,
    v: FloatArray,
    t_min: float,
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """:func:`_line_search` on arrays: every start's candidates ``t, t/2, ...`` (and their
    corrections) in one evaluation of the map per round."""
    moved: list[NDArray[np.intp]] = []
    stuck: list[NDArray[np.intp]] = []
    rows = np.arange(len(active))
    step = t[active].copy()
    speed = np.hypot(v[:, 0], v[:, 1])
    rate = np.einsum("ij,ij->i", state.model_gradient[active], -v)
    while len(rows):
        c = max(1, min(CANDIDATES, CANDIDATE_POINTS // len(rows)))
        trial_t = step[rows, None] * 0.5 ** np.arange(c)[None, :]
        valid = trial_t >= t_min
        k = active[rows]
        x = state.x[k, None, :]
        target = state.model_point[k, None, :] + trial_t[..., None] * v[rows, None, :]
        reach = ETA * trial_t * speed[rows, None]
        y = np.where(valid[..., None], x + trial_t[..., None] * d[rows, None, :], np.nan)
        cand = _candidates(nav, y, valid)
        cost = valid.astype(int)
        for _ in range(NEWTON):
            miss = cand[1] - target
            far = np.all(np.isfinite(miss), axis=-1) & (
                np.hypot(miss[..., 0], miss[..., 1]) > reach
            )
            if not np.any(far):
                break
            y[far] = y[far] - _inverse_times(cand[2][far], miss[far])
            again = _candidates(nav, y, far)
            for mine, new in zip(cand, again, strict=True):
                mine[far] = new[far]
            cost += far
        psi_y, point_y, _, _, back_y = cand
        q = state.psi[k, None]
        miss = point_y - target
        with np.errstate(all="ignore"):
            turn = -(back_y[..., 0] * d[rows, None, 0] + back_y[..., 1] * d[rows, None, 1]) / (
                np.hypot(back_y[..., 0], back_y[..., 1])
            )
            ok = (psi_y < q) & (psi_y <= q - ARMIJO * trial_t * rate[rows, None])
            ok &= (psi_y == -math.inf) | (turn >= COS_MAX_TURN)
            ok &= np.hypot(miss[..., 0], miss[..., 1]) <= reach
        ok &= valid
        ok[ok] = segments_free(nav.world, np.broadcast_to(x, y.shape)[ok], y[ok])
        hit = np.any(ok, axis=1)
        first = np.argmax(ok, axis=1)
        spent = np.cumsum(cost, axis=1)
        evaluations[k] += np.where(hit, spent[np.arange(len(rows)), first], spent[:, -1])
        won = rows[hit]
        kw, fw = active[won], first[hit]
        state.take(kw, (y[hit, fw], *(a[hit, fw] for a in cand)))
        t[kw] = trial_t[hit, fw]
        moved.append(kw)
        lost = ~hit & ~valid[:, -1]
        stuck.append(active[rows[lost]])
        again_rows = ~hit & valid[:, -1]
        step[rows[again_rows]] = trial_t[again_rows, -1] * 0.5
        rows = rows[again_rows]
    return np.concatenate(moved), np.concatenate(stuck)


def _line_search_one(
    nav: StarNavigationFunction,
    state: _State,
    t: FloatArray,
    evaluations: NDArray[np.int_],
    k: int,
    d: FloatArray,
    v: FloatArray,
    t_min: float,
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """:func:`_line_search` for one start, its candidates ``t, t/2, ...`` one at a time
    on Python floats (:meth:`StarNavigationFunction.model_state_at`): the same rule and
    the same tests in the same order, stopping at the first candidate that passes (the
    one the batch takes), so no candidate beyond it is evaluated."""
    x0, x1 = float(state.x[k, 0]), float(state.x[k, 1])
    m0, m1 = float(state.model_point[k, 0]), float(state.model_point[k, 1])
    d0, d1 = float(d[0]), float(d[1])
    v0, v1 = float(v[0]), float(v[1])
    q = float(state.psi[k])
    speed = math.hypot(v0, v1)
    g0, g1 = float(state.model_gradient[k, 0]), float(state.model_gradient[k, 1])
    rate = g0 * -v0 + g1 * -v1
    trial = float(t[k])
    none = np.zeros(0, dtype=np.intp)
    here = np.array([k], dtype=np.intp)
    while trial >= t_min:
        target0, target1 = m0 + trial * v0, m1 + trial * v1
        reach = ETA * trial * speed
        y0, y1 = x0 + trial * d0, x1 + trial * d1
        cand = nav.model_state_at(y0, y1)
        evaluations[k] += 1
        for _ in range(NEWTON):
            miss0, miss1 = cand.px - target0, cand.py - target1
            if not (math.isfinite(miss0) and math.isfinite(miss1)):
                break
            if not math.hypot(miss0, miss1) > reach:
                break
            det = cand.a * cand.d - cand.b * cand.c
            if det == 0.0:
                break
            y0 = y0 - (cand.d * miss0 - cand.b * miss1) / det
            y1 = y1 - (cand.a * miss1 - cand.c * miss0) / det
            cand = nav.model_state_at(y0, y1)
            evaluations[k] += 1
        b0, b1 = cand.back()
        psi_y = cand.psi
        miss = math.hypot(cand.px - target0, cand.py - target1)
        norm = math.hypot(b0, b1)
        turn = -(b0 * d0 + b1 * d1) / norm if norm > 0.0 else math.nan
        ok = (
            psi_y < q
            and psi_y <= q - ARMIJO * trial * rate
            and (psi_y == -math.inf or turn >= COS_MAX_TURN)
            and miss <= reach
        )
        if ok and bool(segments_free(nav.world, np.array([[x0, x1]]), np.array([[y0, y1]]))[0]):
            state.take(
                here,
                (
                    np.array([[y0, y1]]),
                    np.array([psi_y]),
                    np.array([[cand.px, cand.py]]),
                    np.array([[[cand.a, cand.b], [cand.c, cand.d]]]),
                    np.array([[cand.fx, cand.fy]]),
                    np.array([[b0, b1]]),
                ),
            )
            t[k] = trial
            return here, none
        trial *= 0.5
    return none, here


def _candidates(
    nav: StarNavigationFunction, y: FloatArray, mask: NDArray[np.bool_]
) -> list[FloatArray]:
    """:func:`_model_state` at ``y[mask]``, scattered into NaN arrays of ``y``'s shape."""
    shape = mask.shape
    out = [
        np.full(shape, np.nan),
        np.full((*shape, 2), np.nan),
        np.full((*shape, 2, 2), np.nan),
        np.full((*shape, 2), np.nan),
        np.full((*shape, 2), np.nan),
    ]
    if np.any(mask):
        for full, part in zip(out, _model_state(nav, y[mask]), strict=True):
            full[mask] = part
    return out


def resolve_star_choices(
    world: World, kappa: float | str | None, lam: float | str | None
) -> tuple[float | str, float | str]:
    """``(kappa, lam)`` with None replaced by the world's ``navigation`` values, else ``'auto'``."""
    nav = world.navigation
    if kappa is None:
        given = nav.kappa if nav is not None else None
        kappa = "auto" if given is None else given
    if lam is None:
        given = nav.lam if nav is not None else None
        lam = "auto" if given is None else given
    return kappa, lam


def star_navigation_descent(
    world: World,
    *,
    kappa: float | str | None = None,
    lam: float | str | None = None,
    max_steps: int = 20_000,
    tol: float | None = None,
    resolution: int = 160,
    nav: StarNavigationFunction | None = None,
) -> PlanResult:
    """Descend the navigation function of a world of stars (and trees of stars).

    Parameters
    ----------
    world : World
        Bounded, with start and goal; obstacles circles or polygons that are
        stars or trees of stars.
    kappa : float, 'auto' or None
        The model sphere world's kappa (None: the world's ``navigation.kappa``,
        else ``'auto'``).
    lam : float, 'auto' or None
        Lambda of the map (None: the world's ``navigation.lam``, else
        ``'auto'``); ``'auto'`` grows it until the certificate holds.
    max_steps : int
        Line-search steps.
    tol : float, optional
        Goal tolerance, default ``1e-6 * world.scale``.
    resolution : int
        The certificate's grid cells along the world's longest side (the
        field's default too, so a plan and a field of one world share the
        function built once).
    nav : StarNavigationFunction, optional
        A function already built for this world (descents from many starts
        share one).

    Returns
    -------
    PlanResult
        ``params`` the resolved ``lam`` (lambda) and ``kappa``; ``info['certificate']``
        the certificate's numbers, ``info['lambda_search']`` every lambda tried.
    """
    if isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) or max_steps < 1:
        raise ParameterError(f"max_steps: expected a whole number >= 1, got {max_steps!r}")
    world.require_start_goal()
    tol = 1e-6 * world.scale if tol is None else tol
    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise ParameterError(f"tol: must be a finite number > 0, got {tol!r}")
    kappa, lam = resolve_star_choices(world, kappa, lam)
    if nav is None:
        nav = star_navigation_function(world, lam=lam, kappa=kappa, resolution=resolution)
    start = np.array([world.start], dtype=float)
    status, path, steps, evaluations, extra = descend_starts(
        world, nav, start, max_steps=max_steps, tol=tol
    )[0]
    info: dict[str, Any] = dict(extra)
    cert = nav.certificate
    info["certified"] = bool(cert is not None and cert.holds)
    if cert is not None:
        info["certificate"] = cert.to_dict()
    info["lambda_search"] = list(nav.trials)
    info["evaluations"] = evaluations
    phis = nav.value(path)
    info["phi_start"] = float(phis[0])
    info["phi_end"] = float(phis[-1])
    length = float(np.sum(np.hypot(*np.diff(path, axis=0).T))) if len(path) > 1 else 0.0
    return PlanResult(
        planner="navigation",
        status=status,
        path=path,
        length=length,
        params={"kappa": nav.kappa, "lam": nav.lam, "tol": tol, "max_steps": max_steps},
        steps=steps,
        info=info,
    )
