"""The star-to-sphere map ``h_lambda`` of Rimon & Koditschek, with its exact derivatives.

A star world (workspace ``W`` star-shaped about ``q_0``, obstacles ``O_i``
star-shaped about ``q_i``, goal ``q_d``) is mapped onto a *model sphere world*:
disks ``(p_i, rho_i)`` inside a model boundary disk ``(p_0, rho_0)``, goal
``p_d``. Here ``p_i = q_i`` and ``p_d = q_d``; ``rho_i`` is a fraction of the
distance from ``q_i`` to ``O_i``'s boundary, so each model disk lies inside its
obstacle (the model disks are then disjoint because the obstacles are), and
``rho_0`` is the largest distance from ``q_0`` to the workspace boundary, so
every model disk and the goal lie inside the model boundary.

The map (Rimon & Koditschek 1992, sec. IV; 1991, sec. 3)
---------------------------------------------------------
The analytic switches are built from saturated, dimensionless versions of the
goal and obstacle functions, ``gamma = g / (g + l_d^2)`` with ``g = |q - q_d|^2``
and ``b_i = beta_i / (beta_i + l_i)``, ``l_i`` the gap from wall ``i`` to the
nearest other wall or the goal and ``l_d`` the goal's clearance. Each ``b_i``
is itself an obstacle function of ``O_i`` (same zero set and sign, nonzero
gradient on the boundary, analytic where ``beta_i`` is) and ``gamma``
vanishes only at the goal, so the construction is Rimon & Koditschek's; the
saturation keeps every factor of order 1 away from its own wall. Without it
the product ``gamma bar b_i`` of small factors next to an obstacle near the
goal (problem 2's pentagon: ``~1e-8``) would make that obstacle's switching
layer ``1e-7`` wide and the map's Jacobian huge there. Then

.. math::

    \\sigma_i = \\frac{\\gamma \\bar b_i}{\\gamma \\bar b_i + \\lambda b_i},\\qquad
    \\bar b_i = \\prod_{j \\ne i} b_j,\\qquad \\sigma_d = 1 - \\sum_i \\sigma_i,

and ``h = sigma_d T_d + sum_i sigma_i T_i`` with ``T_d(q) = q - q_d + p_d = q``,
so ``h(q) = q + sum_i sigma_i (T_i(q) - q)``. On the boundary of ``O_i``
(``b_i = 0``) ``sigma_i = 1`` and every other switch is 0, so ``h = T_i``
there exactly; at the goal every ``sigma_i = 0`` and ``h`` is the identity.

Radial maps. For a polygon obstacle ``T_i(q) = p_i + (rho_i + beta_i) (q -
q_i) / |q - q_i|``: it sends the boundary (``beta_i = 0``) onto the circle of
radius ``rho_i`` and, since ``beta_i`` grows like the distance to the boundary
along each ray from a kernel point, it is increasing along every ray there.
A circular obstacle is already a sphere: ``T_i`` is the identity and its model
disk is itself. The workspace boundary uses

.. math::

    T_0(q) = p_0 + \\rho_0 \\frac{q - q_0}{\\sqrt{|q - q_0|^2 + 2 \\rho_0 \\beta_0(q)}},

which sends ``beta_0 = 0`` onto the circle of radius ``rho_0``, is analytic at
``q_0`` itself (a free point, where the published ``(q - q_0) / |q - q_0|`` form
is singular), and is the identity for a disk boundary of radius ``rho_0``.

No switch product overflows: every ``b_i`` and ``gamma`` is of order 1 on the
world, and there are few walls; the model function, where the large powers
live, is evaluated in log form (:mod:`motionlab.fields.navigation`).

All derivatives are exact: the map is evaluated on second-order jets
(:mod:`motionlab.fields.star.jet`), so its Jacobian and the Hessians of its
components come from the formula itself.

References
----------
.. [1] E. Rimon and D. E. Koditschek, "The construction of analytic
   diffeomorphisms for exact robot navigation on star worlds", Trans. AMS
   327(1) (1991) 71-116, doi:10.1090/S0002-9947-1991-1000144-1.
.. [2] E. Rimon and D. E. Koditschek, "Exact robot navigation using artificial
   potential functions", IEEE Trans. Robotics and Automation 8(5) (1992)
   501-518, doi:10.1109/70.163777.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.errors import ParameterError
from motionlab.fields.star.beta import CircleFunction, ObstacleFunction, wall_jets
from motionlab.fields.star.jet import AnyJet, Jet, PointJet, coordinates, point_coordinates

__all__ = [
    "StarMap",
    "goal_function",
    "goal_of",
    "model_world",
    "saturated",
    "saturation_lengths",
    "switch",
]

FloatArray = NDArray[np.float64]


def model_world(
    walls: tuple[ObstacleFunction, ...], goal: FloatArray, radius_fraction: float
) -> tuple[FloatArray, FloatArray]:
    """Model centres ``(M + 1, 2)`` and radii ``(M + 1,)``; wall 0 is the boundary.

    Raises
    ------
    ParameterError
        When the model disks would not fit (a fraction outside ``(0, 1)``).
    """
    if not 0.0 < radius_fraction < 1.0:
        raise ParameterError(
            f"radius_fraction: must be strictly between 0 and 1, got {radius_fraction!r}"
        )
    centers = np.array([w.center for w in walls], dtype=float)
    radii = np.empty(len(walls))
    outer = walls[0]
    radii[0] = outer.reach()
    for i, w in enumerate(walls[1:], start=1):
        radii[i] = w.center_clearance() * (
            1.0 if isinstance(w, CircleFunction) else radius_fraction
        )
    gap = radii[0] - np.hypot(*(centers[1:] - centers[0]).T) - radii[1:]
    if np.any(gap <= 0) or np.hypot(*(goal - centers[0])) >= radii[0]:
        raise ParameterError(
            "boundary: the model sphere world does not fit inside its boundary disk "
            "(the workspace must be star-shaped about its centre)"
        )
    return centers, radii


def saturation_lengths(
    walls: tuple[ObstacleFunction, ...], goal: FloatArray
) -> tuple[FloatArray, float]:
    """``(l_i (M + 1,), l_d)``: each wall's gap to the nearest other wall or the goal,
    and the goal's clearance (module notes)."""
    import shapely

    shapes = [w.boundary_geometry() for w in walls]
    point = shapely.Point(goal)
    gaps = np.empty(len(walls))
    for i, a in enumerate(shapes):
        others = [a.distance(b) for j, b in enumerate(shapes) if j != i]
        gaps[i] = min([*others, a.distance(point)])
    return gaps, float(min(a.distance(point) for a in shapes))


def goal_function(points: FloatArray, goal: FloatArray, saturation: float, second: bool) -> Jet:
    """``gamma = g / (g + l_d^2)``, ``g = |q - q_d|^2`` (module notes)."""
    return goal_of(*coordinates(points, second), goal, saturation)


def goal_of(x: AnyJet, y: AnyJet, goal: FloatArray, saturation: float) -> AnyJet:
    """:func:`goal_function` of the coordinate jets ``x``, ``y`` (arrays of points or one point)."""
    g = (x - float(goal[0])).square() + (y - float(goal[1])).square()
    return g / (g + saturation**2)


def saturated(betas: list[AnyJet], saturation: FloatArray) -> list[AnyJet]:
    """The saturated ``b_j = beta_j / (beta_j + l_j)`` (module notes)."""
    return [bj / (bj + float(lj)) for bj, lj in zip(betas, saturation, strict=True)]


def switch(
    betas: list[AnyJet],
    saturation: FloatArray,
    gamma: AnyJet,
    i: int,
    lam: float,
    b: list[AnyJet] | None = None,
) -> AnyJet:
    """``sigma_i = gamma bar b_i / (gamma bar b_i + lambda b_i)``.

    With the saturated ``b_j = beta_j / (beta_j + l_j)`` (module notes);
    ``b``: :func:`saturated` of ``betas``, when already computed.
    """
    if b is None:
        b = saturated(betas, saturation)
    num = gamma
    for j, bj in enumerate(b):
        if j != i:
            num = num * bj
    return num / (num + b[i] * lam)


@dataclass(frozen=True, slots=True, eq=False)
class StarMap:
    """``h_lambda`` from a star world onto its model sphere world (module notes).

    Attributes
    ----------
    walls : tuple of ObstacleFunction
        Wall 0 is the workspace boundary, walls ``1..M`` the obstacles.
    centers, radii : (M + 1, 2), (M + 1,) ndarray
        The model world's disks (``p_i``, ``rho_i``).
    goal : (2,) ndarray
    lam : float
        ``lambda > 0``.
    saturation : (M + 1,) ndarray
        ``l_i``.
    goal_saturation : float
        ``l_d``.
    """

    walls: tuple[ObstacleFunction, ...]
    centers: FloatArray
    radii: FloatArray
    goal: FloatArray
    lam: float
    saturation: FloatArray
    goal_saturation: float

    def _radial(self, i: int, x: AnyJet, y: AnyJet, beta: AnyJet) -> tuple[AnyJet, AnyJet] | None:
        """``T_i(q) - q`` as two jets, or None for the identity."""
        wall = self.walls[i]
        if isinstance(wall, CircleFunction) and not wall.outer:
            return None
        q = wall.center
        dx, dy = x - float(q[0]), y - float(q[1])
        p = self.centers[i]
        if wall.outer:
            rho = float(self.radii[0])
            factor = (dx.square() + dy.square() + beta * (2.0 * rho)).sqrt().reciprocal() * rho
        else:
            factor = (beta + float(self.radii[i])) / (dx.square() + dy.square()).sqrt()
        return (dx * factor + float(p[0]) - x, dy * factor + float(p[1]) - y)

    def betas(self, points: FloatArray, second: bool = True) -> list[Jet]:
        """``beta_i`` for ``i = 0..M`` as jets (independent of lambda, so reusable)."""
        return wall_jets(self.walls, points, second)

    def switches(self, points: FloatArray, betas: list[Jet], second: bool = True) -> list[Jet]:
        """``sigma_i`` for ``i = 0..M`` as jets."""
        return self._switches(*coordinates(points, second), betas)

    def _switches(self, x: AnyJet, y: AnyJet, betas: list[AnyJet]) -> list[AnyJet]:
        gamma = goal_of(x, y, self.goal, self.goal_saturation)
        b = saturated(betas, self.saturation)
        return [switch(betas, self.saturation, gamma, i, self.lam, b) for i in range(len(betas))]

    def _moved(self, x: AnyJet, y: AnyJet, betas: list[AnyJet]) -> tuple[AnyJet, AnyJet]:
        """``h = q + sum_i sigma_i (T_i(q) - q)`` from the coordinates and the walls' betas."""
        sigmas = self._switches(x, y, betas)
        hx, hy = x, y
        for i, sigma in enumerate(sigmas):
            move = self._radial(i, x, y, betas[i])
            if move is None:
                continue
            hx = hx + sigma * move[0]
            hy = hy + sigma * move[1]
        return hx, hy

    def jets_at(self, x: float, y: float) -> tuple[PointJet, PointJet]:
        """:meth:`jets` (first order) at the one point ``(x, y)``, on Python floats: the
        same formulas, the walls by :meth:`ObstacleFunction.jet_at`.

        Raises ZeroDivisionError on a wall (where the arrays give NaN).
        """
        betas = [w.jet_at(x, y) for w in self.walls]
        return self._moved(*point_coordinates(x, y), betas)

    def jets(
        self, points: ArrayLike, second: bool = True, betas: list[Jet] | None = None
    ) -> tuple[Jet, Jet]:
        """``h = (h_x, h_y)`` at ``points (..., 2)`` as jets (value, gradient, Hessian).

        ``betas``: :meth:`betas` at the same points, when already computed.
        """
        pts = np.asarray(points, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            if betas is None:
                betas = self.betas(pts, second)
            return self._moved(*coordinates(pts, second), betas)

    def __call__(self, points: ArrayLike) -> FloatArray:
        """``h(q)``, ``(..., 2)``."""
        hx, hy = self.jets(points, second=False)
        return np.stack([hx.v, hy.v], axis=-1)

    def jacobian(self, points: ArrayLike) -> FloatArray:
        """``Dh``, ``(..., 2, 2)`` with ``[..., k, l] = d h_k / d q_l``."""
        hx, hy = self.jets(points, second=False)
        return np.stack([hx.g, hy.g], axis=-2)
