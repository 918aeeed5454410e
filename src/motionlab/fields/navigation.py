"""Sphere-world navigation functions: value, gradient and Hessian, stable for large kappa.

For a sphere world (an outer disk of centre ``q_0`` and radius ``r_0`` holding
disjoint disk obstacles ``(q_i, r_i)``) Koditschek & Rimon define

.. math::

    \\varphi(q) = \\frac{\\gamma}{(\\gamma^\\kappa + \\beta)^{1/\\kappa}},\\qquad
    \\gamma = |q - q_{goal}|^2,\\quad \\beta = \\prod_{i=0}^{n} \\beta_i,

with ``beta_0 = r_0^2 - |q - q_0|^2`` and ``beta_i = |q - q_i|^2 - r_i^2``. For
``kappa`` large enough ``phi`` is a navigation function: ``0`` at the goal, ``1``
on every boundary, with the goal its only minimum.

Why a logarithmic form
----------------------
Taken literally the formula overflows and underflows: on the problem set's
world ``gamma^50`` reaches ``1e130``, ``beta`` is a product of many small or
large factors, and ``phi`` rounds to ``1.0`` while its gradient is still a
perfectly representable ``1e-120``. Everything here is evaluated from the
logarithms ``lgam = log gamma`` and ``lb_i = log beta_i`` (each ``beta_i``
summed in double-double arithmetic, see :func:`_wall_beta`) and the single normaliser
``M = log(gamma^kappa + beta) = logaddexp(kappa lgam, sum lb_i)``:

* ``phi = exp(-log1p(beta / gamma^kappa) / kappa)``, the log1p as a ``logaddexp``;
* ``grad phi = D^(-1-1/kappa) (beta grad gamma - (gamma / kappa) grad beta)``
  with ``D = gamma^kappa + beta``, and ``grad beta = sum_i (prod_{j != i} beta_j)
  grad beta_i``; every product is one ``exp`` of a sum of logarithms minus
  ``M``, so no factor ever overflows and no singular ``1 / beta_i`` appears;
* the Hessian likewise, with the pairwise products ``prod_{l != i, j} beta_l``.

One point at a time (a descent's line search) the same formulas run on
Python floats (:meth:`NavigationFunction.psi_at`,
:meth:`NavigationFunction.psi_gradient_at`, and
:meth:`NavigationFunction.descent_terms_at`, which gives a trial point's
``psi``, gradient and clearance in one pass over the walls): the same
logarithms and the same double-double wall terms, without NumPy's per-call
cost on a single point; they equal the vectorised methods to rounding
(tested to 1e-12).

The log-ratio ``psi = log(gamma^kappa / beta) = kappa lgam - sum lb_i`` is a
strictly increasing function of ``phi`` (``phi = (1 + exp(-psi))^(-1/kappa)``),
with the same critical points and the same descent directions; the planner
compares ``psi`` values, which stay distinguishable where ``phi`` itself has
rounded to ``1``.

References
----------
.. [1] D. E. Koditschek and E. Rimon, "Robot navigation functions on manifolds
   with boundary", Advances in Applied Mathematics 11 (1990) 412-442,
   doi:10.1016/0196-8858(90)90017-S.
.. [2] E. Rimon and D. E. Koditschek, "Exact robot navigation using artificial
   potential functions", IEEE Trans. Robotics and Automation 8(5) (1992) 501-518,
   doi:10.1109/70.163777.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import partial
from typing import TYPE_CHECKING, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab._arrays import frozen_array
from motionlab.errors import ParameterError, WorldError
from motionlab.fields.registry import MAX_KAPPA
from motionlab.fields.result import Box
from motionlab.geometry.shapes import Circle, as_points
from motionlab.specs import check_box, check_number
from motionlab.worlds import DiskBoundary, World, check_world

if TYPE_CHECKING:
    from motionlab.fields.critical import CriticalPoint

__all__ = [
    "MorseCount",
    "NavigationFunction",
    "navigation_critical_points",
    "navigation_function",
    "resolve_kappa",
]

FloatArray = NDArray[np.float64]
# The error-free transformations run on arrays and on single floats alike.
Real = TypeVar("Real", float, FloatArray)


def _wall_beta(pts: FloatArray, centers: FloatArray, radii: FloatArray) -> FloatArray:
    """``|q - c|^2 - r^2`` to nearly full relative accuracy, even next to the wall.

    ``pts`` is ``(..., 2)`` against ``m`` walls, the result ``(m, ...)``: wall
    first, so that every operation runs over the points of one wall in one
    stretch of memory (with the walls last, NumPy loops over ``m`` in its
    inner loop, about ten times slower on a grid).
    Next to a wall the three squares cancel; rounded once each they would leave
    a relative error of ``4 eps (d^2 + r^2) / |beta|``. Where that could exceed
    ``32 eps`` the differences and squares are recomputed exactly as
    double-double pairs (error-free transformations; NumPy has no fused
    multiply-add) and only the final sum is rounded. Elsewhere (most points
    of a grid) the plain sum already is that accurate.
    """
    x, y = pts[..., 0], pts[..., 1]
    # (m, 1, ..., 1): each wall's centre and radius against every point.
    shape = (len(radii),) + (1,) * x.ndim
    cx, cy, r = (np.reshape(v, shape) for v in (centers[:, 0], centers[:, 1], radii))
    dx = x - cx
    dy = y - cy
    squares = dx * dx + dy * dy
    r2 = r * r
    beta = squares - r2
    near = np.abs(beta) < (squares + r2) / 8.0
    if not np.any(near):
        return np.asarray(beta)
    if beta.size <= _SMALL_WALL_BATCH:
        # A few points (a Newton step): every entry at once costs less than
        # picking out the near ones; elementwise, the values are the same (far
        # entries, whose splitting may overflow, are discarded).
        with np.errstate(over="ignore", invalid="ignore"):
            exact = _wall_beta_exact(x, y, cx, cy, r)
        return np.asarray(np.where(near, exact, beta))
    # The near pairs only: wall ``k // n`` against point ``k % n``.
    flat = np.flatnonzero(near)
    wall, point = np.divmod(flat, x.size)
    px, py = x.reshape(-1)[point], y.reshape(-1)[point]
    beta.reshape(-1)[flat] = _wall_beta_exact(
        px, py, centers[wall, 0], centers[wall, 1], radii[wall]
    )
    return np.asarray(beta)


# Up to this many (point, wall) pairs, _wall_beta's exact branch runs on all of them.
_SMALL_WALL_BATCH = 256


def _wall_beta_exact(x: Real, y: Real, cx: Real, cy: Real, r: Real) -> Real:
    """:func:`_wall_beta` in double-double arithmetic, elementwise (arrays or floats).

    Every difference and square is split into its rounded value and its exact
    error (Knuth's TwoSum, Dekker's square with Veltkamp's split, written out:
    a descent calls this one point at a time, where each function call
    costs as much as the arithmetic); only the final sum is rounded.
    """
    # dx + ex = x - cx and dy + ey = y - cy exactly (TwoSum).
    dx = x - cx
    t = dx - x
    ex = (x - (dx - t)) + (-cx - t)
    dy = y - cy
    t = dy - y
    ey = (y - (dy - t)) + (-cy - t)
    # px + qx = dx^2, py + qy = dy^2, pr + qr = r^2 exactly (Dekker, Veltkamp).
    px = dx * dx
    c = 134217729.0 * dx
    hi = c - (c - dx)
    lo = dx - hi
    qx = ((hi * hi - px) + 2.0 * hi * lo) + lo * lo
    py = dy * dy
    c = 134217729.0 * dy
    hi = c - (c - dy)
    lo = dy - hi
    qy = ((hi * hi - py) + 2.0 * hi * lo) + lo * lo
    pr = r * r
    c = 134217729.0 * r
    hi = c - (c - r)
    lo = r - hi
    qr = ((hi * hi - pr) + 2.0 * hi * lo) + lo * lo
    # s1 + e1 = px + py and s2 + e2 = s1 - pr exactly (TwoSum).
    s1 = px + py
    t = s1 - px
    e1 = (px - (s1 - t)) + (py - t)
    s2 = s1 - pr
    t = s2 - s1
    e2 = (s1 - (s2 - t)) + (-pr - t)
    tail = e1 + e2 + qx + qy - qr + 2.0 * (dx * ex + dy * ey) + ex * ex + ey * ey
    return s2 + tail


def _wall_beta_at(x: float, y: float, cx: float, cy: float, r: float) -> float:
    """:func:`_wall_beta` for one point and one wall, on Python floats."""
    dx = x - cx
    dy = y - cy
    squares = dx * dx + dy * dy
    r2 = r * r
    beta = squares - r2
    if abs(beta) >= (squares + r2) / 8.0:
        return beta
    return float(_wall_beta_exact(x, y, cx, cy, r))


def _logaddexp_at(a: float, b: float) -> float:
    """``numpy.logaddexp`` on two floats, branch for branch."""
    if a == b:
        return a + math.log(2.0)
    d = a - b
    if d > 0:
        return a + math.log1p(math.exp(-d))
    if d <= 0:
        return b + math.log1p(math.exp(d))
    return d  # NaN


def _log_at(v: float) -> float:
    """``numpy.log`` on one float: ``-inf`` at 0, NaN below."""
    return math.log(v) if v > 0.0 else (-math.inf if v == 0.0 else math.nan)


def _exp_at(v: float) -> float:
    """``numpy.exp`` on one float: ``inf`` past the largest double."""
    try:
        return math.exp(v)
    except OverflowError:
        return math.inf


def resolve_kappa(world: World, kappa: float | None) -> float:
    """The kappa to use: ``kappa``, else the world's, else 1; checked to be in ``[1, MAX_KAPPA]``.

    A world whose ``navigation.kappa`` is ``auto`` needs a given ``kappa``
    here (the automatic choice runs descents: see ``motionlab.field``).

    ``kappa >= 1`` keeps ``gamma^kappa = |q - q_goal|^(2 kappa)`` twice
    differentiable at the goal, which the Hessian (and Morse theory) needs.
    ``kappa <= MAX_KAPPA`` (``1e6``) keeps ``kappa log gamma`` and its products
    finite; far below it (kappa ~ 1e3 on a world of size 10) ``phi`` already
    equals 1 in double precision everywhere but next to the goal.

    Parameters
    ----------
    world : World
        Its ``navigation.kappa`` is used when ``kappa`` is ``None``.
    kappa : float or None
        The kappa asked for.

    Returns
    -------
    float
        The kappa, in ``[1, MAX_KAPPA]``.

    Raises
    ------
    ParameterError
        For a kappa that is not a finite number in ``[1, MAX_KAPPA]``.
    """
    if kappa is None and world.navigation is not None and world.navigation.kappa is None:
        raise ParameterError(
            "kappa: the world's navigation.kappa is 'auto', chosen by descents; build the "
            "function with motionlab.field('navigation', world) or give a number"
        )
    if kappa is None:
        kappa = world.navigation.kappa if world.navigation is not None else 1.0
    return check_number(kappa, "kappa", minimum=1.0, maximum=MAX_KAPPA)


@dataclass(frozen=True, slots=True, eq=False)
class NavigationFunction:
    """The navigation function of one sphere world and one kappa.

    Build it with :func:`navigation_function`. Wall ``0`` is the outer disk,
    walls ``1..n`` are the obstacles, each as ``beta_i = s_i (|q - c_i|^2 - r_i^2)``
    with ``s_0 = -1`` and ``s_i = +1``.

    Every method takes points ``q : (..., 2) array_like``. Inside the free
    space the results are finite; on a boundary ``phi = 1``; outside the
    closure of free space (where some ``beta_i < 0``) they are NaN.

    Attributes
    ----------
    goal : (2,) ndarray
    kappa : float
    centers : (n + 1, 2) ndarray
    radii : (n + 1,) ndarray
    signs : (n + 1,) ndarray
    """

    goal: FloatArray
    kappa: float
    centers: FloatArray
    radii: FloatArray
    signs: FloatArray

    _walls: tuple[tuple[float, float, float, float], ...] = field(
        init=False, repr=False, default=()
    )
    _goal: tuple[float, float] = field(init=False, repr=False, default=(0.0, 0.0))

    def __post_init__(self) -> None:
        # Frozen copies: evaluating never depends on arrays a caller can still change.
        for name in ("goal", "centers", "radii", "signs"):
            object.__setattr__(self, name, frozen_array(getattr(self, name), dtype=float))
        # The walls as Python floats, for the single-point methods.
        walls = zip(self.centers.tolist(), self.radii.tolist(), self.signs.tolist(), strict=True)
        object.__setattr__(self, "_walls", tuple((c[0], c[1], r, s) for c, r, s in walls))
        object.__setattr__(self, "_goal", (float(self.goal[0]), float(self.goal[1])))

    def _log_terms_at(self, x: float, y: float) -> tuple[float, list[float]]:
        """:meth:`_log_terms` at one point ``(x, y)``: ``log gamma`` and the ``log beta_i``."""
        gx, gy = self._goal
        lgam = 2.0 * _log_at(math.hypot(x - gx, y - gy))
        lb = []
        for cx, cy, r, s in self._walls:
            v = s * _wall_beta_at(x, y, cx, cy, r)
            lb.append(math.log(v) if v > 0.0 else _log_at(v))
        return lgam, lb

    def _jet_at(
        self, x: float, y: float, second: bool
    ) -> tuple[float, float, float, float, float, float, float]:
        """``(psi, d psi/dx, d psi/dy, clearance, hxx, hxy, hyy)`` at ``(x, y)``, one pass.

        The one home of the single-point ``psi`` terms: each wall's offset,
        ``beta_i`` (its plain sum, or the double-double one next to the wall,
        as :func:`_wall_beta`) and logarithm are computed once, and every sum
        runs over the walls in order, as the vectorised methods do. The
        Hessian entries only with ``second`` (else NaN).
        """
        goal_x, goal_y = self._goal
        exp, log, hypot = math.exp, math.log, math.hypot
        rx, ry = x - goal_x, y - goal_y
        lgam = 2.0 * _log_at(hypot(rx, ry))
        try:
            inv_gamma = exp(-lgam)
        except OverflowError:
            inv_gamma = math.inf
        two_k = 2.0 * self.kappa
        gx = two_k * rx * inv_gamma
        gy = two_k * ry * inv_gamma
        lbeta = 0.0
        clear = math.inf
        first = True
        wxx = wxy = wyy = 0.0
        for cx, cy, r, s in self._walls:
            dx = x - cx
            dy = y - cy
            squares = dx * dx + dy * dy
            r2 = r * r
            beta = squares - r2
            if abs(beta) < (squares + r2) / 8.0:
                beta = _wall_beta_exact(x, y, cx, cy, r)
            v = s * beta
            lb = log(v) if v > 0.0 else _log_at(v)
            lbeta += lb
            try:
                inv_beta = exp(-lb)
            except OverflowError:
                inv_beta = math.inf
            two_s = 2.0 * s
            bx = two_s * dx
            by = two_s * dy
            gx -= bx * inv_beta
            gy -= by * inv_beta
            c = s * (hypot(dx, dy) - r)
            # min() over the walls: the first wall, then any strictly below.
            if first or c < clear:
                clear = c
                first = False
            if second:
                inv_beta2 = inv_beta * inv_beta
                diag = two_s * inv_beta
                wxx += diag - bx * bx * inv_beta2
                # 0 * inv_beta as the identity's off-diagonal gives (NaN on a wall).
                wxy += 0.0 * inv_beta - bx * by * inv_beta2
                wyy += diag - by * by * inv_beta2
        psi = self.kappa * lgam - lbeta
        if not second:
            return psi, gx, gy, clear, math.nan, math.nan, math.nan
        inv_gamma2 = inv_gamma * inv_gamma
        hxx = two_k * (inv_gamma - 2.0 * rx * rx * inv_gamma2)
        # 0 * inv_gamma as the identity's off-diagonal gives (NaN at the goal).
        hxy = two_k * (0.0 * inv_gamma - 2.0 * rx * ry * inv_gamma2)
        hyy = two_k * (inv_gamma - 2.0 * ry * ry * inv_gamma2)
        return psi, gx, gy, clear, hxx - wxx, hxy - wxy, hyy - wyy

    def psi_at(self, x: float, y: float) -> float:
        """:meth:`psi` at the single point ``(x, y)`` (Python floats, no arrays)."""
        return self._jet_at(x, y, False)[0]

    def psi_gradient_at(self, x: float, y: float) -> tuple[float, float]:
        """:meth:`psi_gradient` at the single point ``(x, y)``."""
        return self._jet_at(x, y, False)[1:3]

    def descent_terms_at(self, x: float, y: float) -> tuple[float, float, float, float]:
        """``(psi, d psi/dx, d psi/dy, clearance)`` at ``(x, y)`` in one pass over the walls.

        What one trial point of the descent's line search needs: the values of
        :meth:`psi_at`, :meth:`psi_gradient_at` and :meth:`clearance_at`, with
        each wall's offset and logarithm computed once instead of three times.
        """
        return self._jet_at(x, y, False)[:4]

    def psi_jet_at(
        self, x: float, y: float
    ) -> tuple[tuple[float, float], tuple[tuple[float, float], tuple[float, float]]]:
        """:meth:`psi_gradient_at` and :meth:`psi_hessian_at` at ``(x, y)`` in one pass.

        What one Newton step of the critical-point search needs at its trial point.
        """
        _, gx, gy, _, hxx, hxy, hyy = self._jet_at(x, y, True)
        return (gx, gy), ((hxx, hxy), (hxy, hyy))

    def psi_hessian_at(self, x: float, y: float) -> tuple[tuple[float, float], tuple[float, float]]:
        """:meth:`psi_hessian` at the single point ``(x, y)``, as ``((hxx, hxy), (hyx, hyy))``.

        The same terms as the vectorised method, summed over the walls in the
        same order: the critical-point search's Newton polish and the
        descent's stall report call it one point at a time.
        """
        return self.psi_jet_at(x, y)[1]

    def gradient_at(self, x: float, y: float) -> tuple[float, float]:
        """:meth:`gradient` (``grad phi``) at the single point ``(x, y)``.

        The same logarithms and sums, in the same order, on Python floats.
        """
        lgam, lb = self._log_terms_at(x, y)
        k = self.kappa
        lbeta = sum(lb)
        big_m = (1.0 + 1.0 / k) * _logaddexp_at(k * lgam, lbeta)
        first = 2.0 * _exp_at(lbeta - big_m)
        gx = first * (x - self._goal[0])
        gy = first * (y - self._goal[1])
        sx = sy = 0.0
        for i, (cx, cy, _, s) in enumerate(self._walls):
            # sum_{j != i} lb_j, summed in order as _exclusive does.
            excl = sum(lb[:i] + lb[i + 1 :])
            w = _exp_at(lgam + excl - big_m)
            sx += w * (2.0 * s * (x - cx))
            sy += w * (2.0 * s * (y - cy))
        return gx - sx / k, gy - sy / k

    def clearance(self, q: ArrayLike) -> FloatArray:
        """Distance from ``q`` ``(..., 2)`` to the nearest wall (negative inside one), ``(...)``."""
        pts = as_points(q)
        x, y = pts[..., 0], pts[..., 1]
        # Wall by wall on (...) arrays: a minimum over a short last axis costs more.
        out: FloatArray | None = None
        for cx, cy, r, s in self._walls:
            d = s * (np.hypot(x - cx, y - cy) - r)
            out = d if out is None else np.minimum(out, d)
        return np.asarray(out)

    def clearance_at(self, x: float, y: float) -> float:
        """Distance from ``(x, y)`` to the nearest wall (negative inside one)."""
        return min(s * (math.hypot(x - cx, y - cy) - r) for cx, cy, r, s in self._walls)

    @property
    def obstacle_count(self) -> int:
        """Number of disk obstacles (walls minus the outer boundary)."""
        return len(self.radii) - 1

    def _log_walls(self, q: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(points, log gamma (...), log beta_i (m, ...))``, wall first (:func:`_wall_beta`)."""
        pts = as_points(q)
        signs = self.signs.reshape((-1,) + (1,) * (pts.ndim - 1))
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = pts - self.goal
            lgam = 2.0 * np.log(np.hypot(rel[..., 0], rel[..., 1]))
            lb = np.log(signs * _wall_beta(pts, self.centers, self.radii))
        return pts, lgam, lb

    def _log_terms(self, q: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(points, log gamma (...), log beta_i (..., m))``."""
        pts, lgam, lb = self._log_walls(q)
        return pts, lgam, np.moveaxis(lb, 0, -1)

    def _logs(self, q: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """``(q - goal, log gamma, log beta_i (..., m), grad beta_i (..., m, 2))``."""
        pts, lgam, lb = self._log_terms(q)
        grad_b = 2.0 * self.signs[:, None] * (pts[..., None, :] - self.centers)
        return pts - self.goal, lgam, lb, grad_b

    @staticmethod
    def _exclusive(lb: FloatArray) -> FloatArray:
        """``sum_{j != i} lb_j`` for each ``i`` (summed, not subtracted, so a wall
        at ``beta_i = 0`` does not poison the others)."""
        m = lb.shape[-1]
        out = np.empty_like(lb)
        for i in range(m):
            out[..., i] = np.delete(lb, i, axis=-1).sum(axis=-1)
        return out

    def _normaliser(self, lgam: FloatArray, lbeta: FloatArray) -> FloatArray:
        """``M = log(gamma^kappa + beta)``."""
        return np.asarray(np.logaddexp(self.kappa * lgam, lbeta))

    def value(self, q: ArrayLike) -> FloatArray:
        """``phi(q)``, shape ``(...)``."""
        _, lgam, lb = self._log_walls(q)
        # Summed wall after wall, in order (as the single-point methods do).
        lbeta = lb.sum(axis=0)
        with np.errstate(invalid="ignore"):
            # phi = (1 + beta / gamma^kappa)^(-1/kappa): the exponent is <= 0 by
            # construction, so rounding never lifts phi above 1.
            return np.exp(-np.logaddexp(0.0, lbeta - self.kappa * lgam) / self.kappa)

    def psi(self, q: ArrayLike) -> FloatArray:
        """``psi = log(gamma^kappa / beta)``, shape ``(...)``; increasing in ``phi``.

        ``-inf`` at the goal, ``+inf`` on every boundary.
        """
        _, lgam, lb = self._log_walls(q)
        with np.errstate(invalid="ignore"):
            return np.asarray(self.kappa * lgam - lb.sum(axis=0))

    def psi_gradient(self, q: ArrayLike) -> FloatArray:
        """``grad psi = 2 kappa (q - goal) / gamma - sum_i grad beta_i / beta_i``, ``(..., 2)``.

        A positive multiple of ``grad phi`` (same direction, same zeros).
        """
        pts, lgam, lb = self._log_walls(q)
        out = np.empty(pts.shape)
        # 1 / gamma and 1 / beta_i overflow to inf within a subnormal distance of the
        # goal or a wall, as the single-point path does.
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            inv_gamma = np.exp(-lgam)
            inv_beta = np.exp(-lb)
            rel = pts - self.goal
            # One coordinate and one wall at a time, on (...) arrays: the terms
            # 2 s_i (q - c_i) / beta_i of grad beta_i / beta_i, summed in wall order.
            for axis in (0, 1):
                coord = pts[..., axis]
                walls = 0.0
                for wall, inv_b in zip(self._walls, inv_beta, strict=True):
                    centre, sign = wall[axis], wall[3]
                    walls = walls + 2.0 * sign * (coord - centre) * inv_b
                out[..., axis] = 2.0 * self.kappa * rel[..., axis] * inv_gamma - walls
        return out

    def psi_hessian(self, q: ArrayLike) -> FloatArray:
        """The Hessian of ``psi``, ``(..., 2, 2)``.

        At a critical point it is a positive multiple of the Hessian of ``phi``
        (``grad phi = c grad psi`` with ``c > 0``), so it classifies the same.
        """
        rel, lgam, lb, grad_b = self._logs(q)
        eye = np.eye(2)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            inv_gamma = np.exp(-lgam)[..., None, None]
            inv_beta = np.exp(-lb)[..., None, None]
            outer = rel[..., :, None] * rel[..., None, :]
            goal_part = 2.0 * self.kappa * (eye * inv_gamma - 2.0 * outer * inv_gamma**2)
            hess_b = 2.0 * self.signs[:, None, None] * eye
            grad_outer = grad_b[..., :, None] * grad_b[..., None, :]
            wall_part = (hess_b * inv_beta - grad_outer * inv_beta**2).sum(axis=-3)
            return np.asarray(goal_part - wall_part)

    def _repr_svg_(self) -> str:
        """Contours of ``psi`` and descent arrows over the sphere world, as SVG, for Jupyter."""
        from motionlab.plotting.notebook import navigation_svg

        world = World(
            tuple(Circle(c, r) for c, r in zip(self.centers[1:], self.radii[1:], strict=True)),
            DiskBoundary(self.centers[0], float(self.radii[0])),
            None,
            tuple(self.goal),
        )
        return navigation_svg(self, world, f"navigation, kappa = {self.kappa:g}")

    def length_scale(self, *, gaps: bool = True) -> float:
        """The shortest length over which phi's shape changes, for critical-point grids.

        The smallest of: obstacle radii, gaps between walls, the goal's clearance,
        and ``r_0 / kappa`` -- critical points near an obstacle sit where
        ``kappa |grad gamma| / gamma`` balances ``|grad beta_i| / beta_i``, at a
        distance of order ``|q - q_goal| / (2 kappa)`` from it. With
        ``gaps=False`` the gaps between two obstacles are left out: they set
        the scale only in the neck between the two (:meth:`necks`).
        """
        c, r = self.centers, self.radii
        lengths = [float(r[0]) / self.kappa]
        lengths += [float(v) for v in r[1:]]
        for i in range(1, len(r)):
            lengths.append(float(r[0] - np.hypot(*(c[i] - c[0])) - r[i]))
            for j in range(1, i) if gaps else ():
                lengths.append(float(np.hypot(*(c[i] - c[j])) - r[i] - r[j]))
        d = np.hypot(*(self.goal - c).T)
        lengths.append(float(np.min(self.signs * (d - r))))
        return min(lengths)

    def neck_pairs(self, scale: float) -> list[tuple[int, int, float]]:
        """``(i, j, gap)`` for each pair of obstacles (wall indices) closer than ``scale``.

        In the order of :meth:`necks`, one entry per neck.
        """
        c, r = self.centers, self.radii
        out: list[tuple[int, int, float]] = []
        for i in range(1, len(r)):
            for j in range(1, i):
                gap = float(np.hypot(*(c[i] - c[j]))) - float(r[i] + r[j])
                if gap < scale:
                    out.append((i, j, gap))
        return out

    def far_from_goal(self, q: ArrayLike, reach: float) -> NDArray[np.bool_]:
        """Where ``q`` is at least ``reach`` from the goal, ``(...)`` bool."""
        pts = as_points(q)
        return np.asarray(
            np.hypot(pts[..., 0] - self._goal[0], pts[..., 1] - self._goal[1]) >= reach
        )

    def near_walls(self, q: ArrayLike, walls: tuple[int, ...], reach: float) -> NDArray[np.bool_]:
        """Where every wall in ``walls`` (indices) is within ``reach``, ``(...)`` bool."""
        pts = as_points(q)
        out = np.ones(pts.shape[:-1], dtype=bool)
        for i in walls:
            cx, cy, r, s = self._walls[i]
            out &= s * (np.hypot(pts[..., 0] - cx, pts[..., 1] - cy) - r) <= reach
        return out

    def necks(self, scale: float) -> list[tuple[Box, float]]:
        """Boxes round each gap narrower than ``scale`` between two obstacles, with the gap.

        One entry per pair of :meth:`neck_pairs`, its box :meth:`neck_box`.
        """
        return [(self.neck_box(i, j, scale), gap) for i, j, gap in self.neck_pairs(scale)]

    def neck_box(self, i: int, j: int, scale: float) -> Box:
        """The box round the neck of obstacles ``i`` and ``j`` (wall indices).

        The neck is where both are within ``scale`` (the lens of the disks of
        radii ``r_i + scale`` and ``r_j + scale``); its box is the square
        round the lens's chord midpoint that holds the lens, widened by
        ``scale`` on every side. Outside every neck the gap's shape varies
        over lengths of at least ``scale``, so a critical-point grid needs the
        gap's spacing only here.
        """
        c, r = self.centers, self.radii
        d = float(np.hypot(*(c[i] - c[j])))
        big_i, big_j = float(r[i]) + scale, float(r[j]) + scale
        # The chord of the two circles: at x from c_i along the centre line.
        x = (d * d + big_i * big_i - big_j * big_j) / (2.0 * d)
        half_chord = math.sqrt(max(big_i * big_i - x * x, 0.0))
        thickness = big_i + big_j - d
        mid = c[i] + (c[j] - c[i]) * (x / d)
        w = max(half_chord, thickness) + scale
        return (float(mid[0] - w), float(mid[1] - w), float(mid[0] + w), float(mid[1] + w))

    def gradient(self, q: ArrayLike) -> FloatArray:
        """``grad phi(q)``, shape ``(..., 2)``."""
        rel, lgam, lb, grad_b = self._logs(q)
        k = self.kappa
        lbeta = lb.sum(axis=-1)
        with np.errstate(invalid="ignore", over="ignore"):
            big_m = (1.0 + 1.0 / k) * self._normaliser(lgam, lbeta)
            excl = self._exclusive(lb)
            first = 2.0 * np.exp(lbeta - big_m)[..., None] * rel
            weights = np.exp(lgam[..., None] + excl - big_m[..., None])
            second = (weights[..., None] * grad_b).sum(axis=-2) / k
            return np.asarray(first - second)

    def hessian(self, q: ArrayLike) -> FloatArray:
        """The Hessian of ``phi`` at ``q``, shape ``(..., 2, 2)``.

        With ``D = gamma^kappa + beta``, ``a = -1/kappa`` and ``u = beta grad gamma
        - (gamma/kappa) grad beta`` (so that ``grad phi = D^(a-1) u``):
        ``H = D^a [(a - 1) (u/D) (grad D/D)^T + J(u)/D]``, every quotient
        evaluated as an ``exp`` of logarithms.
        """
        rel, lgam, lb, grad_b = self._logs(q)
        k = self.kappa
        m = lb.shape[-1]
        lbeta = lb.sum(axis=-1)
        eye = np.eye(2)
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            big_m = self._normaliser(lgam, lbeta)
            excl = self._exclusive(lb)
            grad_gamma = 2.0 * rel
            b = np.exp(lbeta - big_m)[..., None]
            # grad beta / D and gamma grad beta / D
            w1 = np.exp(excl - big_m[..., None])
            gb = (w1[..., None] * grad_b).sum(axis=-2)
            ggb = (np.exp(lgam)[..., None, None] * w1[..., None] * grad_b).sum(axis=-2)
            # gamma^(k-1) / D (k = 1: 1 / D, avoiding 0 * log 0 at the goal)
            gk = np.exp(-big_m) if k == 1.0 else np.exp((k - 1.0) * lgam - big_m)
            grad_d = k * gk[..., None] * grad_gamma + gb
            u = b * grad_gamma - ggb / k
            # gamma Hess(beta) / D: the diagonal part sum_i 2 s_i prod_{j != i} beta_j
            # plus the cross terms grad beta_i grad beta_j^T prod_{l != i, j} beta_l.
            ghb = (np.exp(lgam[..., None] + excl - big_m[..., None]) * 2.0 * self.signs).sum(
                axis=-1
            )
            ghb = ghb[..., None, None] * eye
            for i in range(m):
                for j in range(m):
                    if i == j:
                        continue
                    keep = [t for t in range(m) if t not in (i, j)]
                    pair = lb[..., keep].sum(axis=-1)
                    w = np.exp(lgam + pair - big_m)[..., None, None]
                    ghb = ghb + w * grad_b[..., i, :, None] * grad_b[..., j, None, :]
            ju = (
                grad_gamma[..., :, None] * gb[..., None, :]
                + 2.0 * b[..., None] * eye
                - (gb[..., :, None] * grad_gamma[..., None, :] + ghb) / k
            )
            a = -1.0 / k
            scale = np.exp(a * big_m)[..., None, None]
            return np.asarray(scale * ((a - 1.0) * u[..., :, None] * grad_d[..., None, :] + ju))


def navigation_function(world: World, kappa: float | None = None) -> NavigationFunction:
    """The navigation function of a sphere world.

    Parameters
    ----------
    world : World
        Must be a sphere world: a disk boundary, circular obstacles, a goal.
    kappa : float, optional
        ``>= 1``; default the world's ``navigation.kappa``, else 1.

    Returns
    -------
    NavigationFunction

    Raises
    ------
    WorldError
        When the world is not a sphere world or has no goal.
    ParameterError
        For a bad kappa.

    Examples
    --------
    >>> from motionlab.worlds import default_world
    >>> nav = navigation_function(default_world(), kappa=2)
    >>> float(nav.value(nav.goal))
    0.0
    """
    b = check_world(world).boundary
    if not isinstance(b, DiskBoundary):
        kind = "no boundary" if b is None else f"a {type(b).__name__}"
        raise WorldError(
            f"boundary: a navigation function needs a sphere world (a disk boundary "
            f"'boundary: {{circle: ...}}' and circular obstacles); this world has {kind}"
        )
    for i, shape in enumerate(world.obstacles):
        if not isinstance(shape, Circle):
            raise WorldError(
                f"obstacles[{i}] ({shape.describe()}): a navigation function needs a sphere "
                f"world, where every obstacle is a circle"
            )
    if world.goal is None:
        raise WorldError("goal: a navigation function needs a goal point")
    k = resolve_kappa(world, kappa)
    circles = world.circles
    centers = np.array([b.center, *(c.center for c in circles)], dtype=float)
    radii = np.array([b.radius, *(c.radius for c in circles)], dtype=float)
    signs = np.array([-1.0] + [1.0] * len(circles))
    goal = np.array(world.goal, dtype=float)
    return NavigationFunction(goal=goal, kappa=k, centers=centers, radii=radii, signs=signs)


def _no_critical_point_near_goal(nav: NavigationFunction, rho: float) -> bool:
    """Whether ``grad psi`` provably has no zero at ``0 < |q - q_goal| <= rho``.

    There the goal's term ``2 kappa (q - q_goal) / gamma`` has length
    ``2 kappa / |q - q_goal| >= 2 kappa / rho``, and each wall's term
    ``grad beta_i / beta_i`` has length ``2 |q - q_i| / |beta_i|``, at most
    ``2 (D_i + rho) / ((D_i - rho)^2 - r_i^2)`` for an obstacle at distance
    ``D_i`` from the goal and ``2 (D_0 + rho) / (r_0^2 - (D_0 + rho)^2)`` for
    the outer disk (the disk of radius ``rho`` clear of every wall). When the
    first bound beats the sum of the others (with a margin for rounding), the
    two cannot cancel.
    """
    walls = 0.0
    for cx, cy, r, s in nav._walls:
        d = math.hypot(nav._goal[0] - cx, nav._goal[1] - cy)
        near, far = d - rho, d + rho
        beta = far * far - r * r if s < 0 else near * near - r * r
        if not (near > (r if s > 0 else -math.inf) and (s > 0 or far < r)):
            return False
        walls += 2.0 * far / abs(beta)
    return 2.0 * nav.kappa / rho > (1.0 + 1e-9) * walls


@dataclass(frozen=True, slots=True)
class MorseCount:
    """Every critical point of phi in free space and the Morse relation's check.

    On a disk with ``n`` disk holes (Euler characteristic ``1 - n``) a Morse
    function that is 1 on the boundary and points outwards there satisfies
    ``minima - saddles + maxima = 1 - n`` (Koditschek & Rimon 1990, sec. 3).

    Parameters
    ----------
    points : tuple of CriticalPoint
        Sorted by value; the goal (the minimum phi = 0) is first.
    minima, saddles, maxima : int
    expected : int
        ``1 - n``.
    holds : bool
        Whether ``minima - saddles + maxima == expected`` for the points found
        (false when the search region does not cover the whole disk).
    covers : bool
        Whether the search region covered the whole disk (else the count is
        not a check of the relation).
    """

    points: tuple[CriticalPoint, ...]
    minima: int
    saddles: int
    maxima: int
    expected: int
    holds: bool
    covers: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "points", tuple(self.points))

    @property
    def spurious_minima(self) -> tuple[CriticalPoint, ...]:
        """The minima other than the goal."""
        return tuple(p for p in self.points if p.kind == "minimum" and p.value > 0)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready mapping."""
        return {
            "critical_points": [p.to_dict() for p in self.points],
            "minima": self.minima,
            "saddles": self.saddles,
            "maxima": self.maxima,
            "morse_sum": self.minima - self.saddles + self.maxima,
            "morse_expected": self.expected,
            "morse_holds": self.holds,
            "region_covers_disk": self.covers,
        }


def navigation_critical_points(
    world: World,
    kappa: float | None = None,
    *,
    region: tuple[float, float, float, float] | None = None,
    samples_per_scale: float = 4.0,
) -> MorseCount:
    """Every critical point of phi in the free space, classified, with the Morse check.

    Uses the generic :func:`motionlab.fields.critical.find_critical_points` on
    ``psi = log(gamma^kappa / beta)``, which has the same critical points away
    from the goal, the same kinds, and a gradient that neither underflows (as
    ``grad phi`` does, to ``1e-120`` at kappa = 50) nor vanishes at the goal.
    The goal itself, where ``psi = -inf``, is added as the minimum ``phi = 0``
    (it is one: ``phi >= 0`` with equality only there) with phi's Hessian
    ``2 beta^(-1/kappa) I`` giving its eigenvalues.

    Parameters
    ----------
    world : World
        A sphere world (disk boundary, circular obstacles) with a goal.
    kappa : float, optional
        As in :func:`resolve_kappa`.
    region : (float, float, float, float), optional
        The search box ``(xmin, ymin, xmax, ymax)``; by default the boundary
        disk's box, which makes the count a check of the Morse relation.
    samples_per_scale : float
        Grid vertices per length scale of the search.

    Returns
    -------
    MorseCount
        The critical points, their counts and whether the relation holds.
    """
    from motionlab.fields.critical import CriticalPoint, MaskFn, find_critical_points

    nav = navigation_function(world, kappa)
    assert isinstance(world.boundary, DiskBoundary)

    def free(pts: FloatArray) -> NDArray[np.bool_]:
        # Where psi is finite: strictly inside every wall (the goal, psi = -inf,
        # is left to the gradient, which is not finite there either). From the
        # distances alone, without psi's logarithms over the whole grid.
        return np.asarray(nav.clearance(pts) > 0)

    disk_box = world.boundary.shape.bounds()
    box = disk_box if region is None else check_box(region, "region")
    covers = box[0] <= disk_box[0] and box[1] <= disk_box[1]
    covers = covers and box[2] >= disk_box[2] and box[3] >= disk_box[3]
    # The whole box on the grid of the widest scale that resolves everything but
    # the narrow gaps between two obstacles; each such neck on its own finer grid.
    coarse = nav.length_scale(gaps=False)
    singular = [(float(nav.goal[0]), float(nav.goal[1]))]
    # The grid's cells next to the goal (psi = -inf) seed Newton runs that
    # cannot converge; where the disk of radius rho = 4 h round the goal
    # provably holds no other critical point, the vertices within h of the
    # goal are left out of the coarse grid. A cell that loses a vertex lies
    # within (1 + sqrt 2) h < rho of the goal, so it held no root, and any
    # root beyond rho keeps its nearest vertex and that vertex's neighbours
    # (within (1/sqrt 2 + sqrt 2) h of it): the seeds of every other root stay.
    h = coarse / samples_per_scale
    rho = 4.0 * h
    off_goal: MaskFn | None = None
    if _no_critical_point_near_goal(nav, rho):
        off_goal = partial(nav.far_from_goal, reach=rho - 3.0 * h)
    searches: list[tuple[Box, float, MaskFn | None]] = [(box, coarse, off_goal)]
    for i, j, gap in nav.neck_pairs(coarse):
        neck = nav.neck_box(i, j, coarse)
        sub = (
            max(neck[0], box[0]),
            max(neck[1], box[1]),
            min(neck[2], box[2]),
            min(neck[3], box[3]),
        )
        if sub[0] < sub[2] and sub[1] < sub[3]:
            # Seeds only where both obstacles are within twice the coarse scale:
            # that holds every point within the scale of the neck (where both
            # are within it), as the box does, and is a tenth of the box or less
            # (the coarse grid resolves everything farther out).
            in_neck = partial(nav.near_walls, walls=(i, j), reach=2.0 * coarse)
            searches.append((sub, gap, in_neck))
    merge = 1e-7 * max(box[2] - box[0], box[3] - box[1], 1.0)
    found: list[CriticalPoint] = []
    for region_, scale, where in searches:
        for p in find_critical_points(
            nav.value,
            nav.psi_gradient,
            nav.psi_hessian,
            region_,
            free,
            scale,
            samples_per_scale=samples_per_scale,
            singular=singular,
            gradient_at=nav.psi_gradient_at,
            hessian_at=nav.psi_hessian_at,
            free_at=lambda x, y: nav.clearance_at(x, y) > 0,
            jet_at=nav.psi_jet_at,
            where=where,
        ):
            if all(math.dist(p.point, q.point) > merge for q in found):
                found.append(p)
    found.sort(key=lambda c: (c.value, c.point))
    eig = np.linalg.eigvalsh(nav.hessian(nav.goal))
    goal = CriticalPoint(
        (float(nav.goal[0]), float(nav.goal[1])), "minimum", 0.0, (float(eig[0]), float(eig[1]))
    )
    # The goal is psi's singularity: a cell of index +1 round it without a root
    # of grad psi, where the finder searches no extremum from values (it is
    # told the goal is singular); anything it reports there is replaced by the
    # exact goal.
    near_goal = 1e-6 * world.scale
    found = [p for p in found if math.dist(p.point, goal.point) > near_goal]
    g_in = box[0] <= goal.point[0] <= box[2] and box[1] <= goal.point[1] <= box[3]
    points = (goal, *found) if g_in else tuple(found)
    counts = {
        kind: sum(p.kind == kind for p in points) for kind in ("minimum", "saddle", "maximum")
    }
    expected = 1 - nav.obstacle_count
    total = counts["minimum"] - counts["saddle"] + counts["maximum"]
    return MorseCount(
        points=points,
        minima=counts["minimum"],
        saddles=counts["saddle"],
        maxima=counts["maximum"],
        expected=expected,
        holds=covers and total == expected,
        covers=covers,
    )
