"""Descent of a star-world navigation function (Rimon & Koditschek 1992), polygon worlds.

The function is built and its lambda certified by
:func:`motionlab.fields.star.star_navigation.star_navigation_function`; the
descent is the sphere-world planner's line search on ``psi``
(:mod:`motionlab.planners.navigation`), which needs only ``psi``, its
gradient and Hessian, and keeps each straight step inside the free disk
round the current point. ``info['certified']`` says whether the certificate
held; when it did not, the descent still runs (its status tells where it
ended) but nothing guarantees the goal is the only attractor.

References
----------
E. Rimon and D. E. Koditschek, "Exact robot navigation using artificial
potential functions", IEEE Trans. Robotics and Automation 8(5) (1992) 501-518,
doi:10.1109/70.163777.
"""

from __future__ import annotations

import math
from typing import Any, cast

import numpy as np

from motionlab.errors import ParameterError
from motionlab.fields.star.star_navigation import (
    StarNavigationFunction,
    star_navigation_function,
)
from motionlab.planners.navigation import _descend
from motionlab.planners.result import PlanResult
from motionlab.worlds import World

__all__ = ["resolve_star_choices", "star_navigation_descent"]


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
    resolution: int = 100,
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
        The certificate's grid cells along the world's longest side.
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
    star = nav

    def psi(x: float, y: float) -> float:
        return float(star.psi(np.array([x, y])))

    def gradient(x: float, y: float) -> tuple[float, float]:
        g = star.psi_gradient(np.array([x, y]))
        return float(g[0]), float(g[1])

    def clearance(x: float, y: float) -> float:
        return float(world.clearance(np.array([x, y])))

    # _descend reads nav only through these callables and _stall_info's vectorised
    # psi, psi_gradient, psi_hessian and value, which both functions provide.
    status, path, steps, evaluations, extra = _descend(
        world,
        cast(Any, nav),
        max_steps=max_steps,
        tol=tol,
        psi=psi,
        gradient=gradient,
        clearance=clearance,
    )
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
