"""Every critical point of a planar field in a box, refined, deduplicated and classified.

The search is generic: it needs only vectorised callables for the value,
gradient and Hessian over ``(..., 2)`` arrays, a box, a free-space mask and a
length scale, so the potential and the navigation function share it.

Why nothing is missed
---------------------
The box is covered by a grid of spacing ``h = length_scale / samples_per_scale``
and the gradient is sampled at every free grid vertex in one vectorised call.
Two seed sets are refined by Newton's method with the analytic Hessian,
vectorised over all seeds at once (Levenberg-Marquardt damping, steps capped
at ``4 h``; with single-point kernels the last few seeds go on one by one
on Python floats, the same iteration without NumPy's per-call cost); seeds
that run out of iterations go one by one through
:func:`scipy.optimize.root` (Powell's hybrid method) and a final Newton
polish:

1. **Index (winding-number) cells.** For each cell whose four corners are
   free, the winding number of ``grad f`` round the cell's boundary is the sum
   of the four wrapped angle increments over 2 pi. By the Poincare-Hopf /
   Brouwer degree argument a cell with a nonzero winding number contains a
   critical point, whatever the field. The count is exact as long as the
   gradient direction turns by less than pi between adjacent samples; where
   it turns by more than pi/2 between two samples the cell is treated as
   unresolved and seeded too, so a fast-turning gradient never silently
   aliases.
2. **Gradient-norm minima.** Critical points whose indices cancel inside one
   cell (a minimum and a saddle closer than ``h``, or a degenerate point of
   index 0) give winding number 0, so every grid vertex where ``|grad f|^2``
   is no larger than at any of its eight neighbours, and at most half the
   largest, is seeded as well: near a critical point ``|grad f|^2`` falls to 0
   at least quadratically, which the grid resolves once ``h`` is below the
   distance over which the field's shape changes -- hence ``h`` is tied to
   the field's length scale (for the potential: the smallest of ``d*``,
   ``Q*``, obstacle radii and edges). The "at most half" rule drops plateaus
   (the conic attraction has constant ``|grad f|``) and their rims.

The tests check the argument on fields whose critical points are known
independently: random separable cosines (closed form), a minimum-saddle pair
inside one cell (winding number 0, found by the second set), a sum of
Gaussians against Newton from a finer grid, and random circle worlds, whose
potential must satisfy the Morse count #min - #saddle + #max = 1 - n.

A cell of winding number +1 with no root near it holds an extremum on a
kink, where the gradient jumps instead of vanishing (e.g. a potential's
minimum on a polygon hole's medial axis); it is located from values with
Nelder-Mead and flagged ``smooth=False`` (see :func:`_kink_extremum` for its
accuracy). Saddles on kinks (winding -1 without a root) are not located.

Roots are kept when they lie in the box and in free space after Newton
converged to a step below ``xtol`` (``1e-10`` times the box size, at least
``1e-10``); points closer than ``1e-7`` times the box size are merged. Kinds
come from the Hessian's eigenvalues; when the Hessian is not available or
singular there, the values on a small circle round the point decide (all
above: minimum, all below: maximum, otherwise saddle).

References
----------
J. Milnor, *Topology from the Differentiable Viewpoint*, 1965 (index and
degree of vector fields). H. Choset et al., *Principles of Robot Motion*,
2005, ch. 4.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal, cast

import numpy as np
from numpy.typing import NDArray

from motionlab._linalg import solve_2x2, solve_2x2_stack
from motionlab.errors import ParameterError
from motionlab.fields.result import Box, FieldFn, classify_hessian
from motionlab.geometry.angles import angle_difference
from motionlab.specs import check_box

__all__ = ["CriticalKind", "CriticalPoint", "find_critical_points", "root_near"]

FloatArray = NDArray[np.float64]
MaskFn = Callable[[FloatArray], NDArray[np.bool_]]
# Single-point kernels on Python floats: (x, y) -> (gx, gy) and ((hxx, hxy), (hyx, hyy)).
PointGradient = Callable[[float, float], tuple[float, float]]
PointHessian = Callable[[float, float], tuple[tuple[float, float], tuple[float, float]]]
PointMask = Callable[[float, float], bool]
PointJet = Callable[
    [float, float], tuple[tuple[float, float], tuple[tuple[float, float], tuple[float, float]]]
]
CriticalKind = Literal["minimum", "saddle", "maximum"]

# Largest grid the search builds (vertices); beyond it the caller must give a
# coarser scale or a smaller box.
MAX_VERTICES = 4_000_000
# Newton stops a seed as stalled when over this many iterations |g|^2 fell by
# less than 1 - STALL_DECREASE: converging (even linearly, at a degenerate
# root) it falls by orders of magnitude in that many steps.
STALL_WINDOW = 10
STALL_DECREASE = 0.99
# Batches of at most this many points go through the single-point kernels,
# when given (a vectorised call on a few points costs ~100 us of NumPy overhead).
SMALL_BATCH = 16
# With single-point kernels, Newton's method goes on seed by seed on Python
# floats once at most this many seeds still run: one vectorised iteration
# costs about as much as this many single-point ones (~1.5 ms, most of it
# NumPy's per-call overhead), and a seed creeping along a valley of |g| for
# tens of iterations then costs tens of microseconds per iteration, not 1 ms.
SEED_BY_SEED = 48


@dataclass(frozen=True, slots=True)
class CriticalPoint:
    """A critical point of a field.

    Parameters
    ----------
    point : (x, y)
    kind : {'minimum', 'saddle', 'maximum'}
    value : float
        The field there.
    eigenvalues : (float, float)
        The Hessian's eigenvalues, ascending (``nan`` if not available).
    smooth : bool
        False where the field has no Hessian at the point: an extremum on a
        kink (the gradient jumps there; ``0`` is in the field's generalised
        gradient), or a root of the gradient on a seam where the Hessian
        jumps (a potential's goal on an obstacle's ``Q*`` shell). The
        eigenvalues are then ``nan`` and the kind comes from the values
        round the point.
    """

    point: tuple[float, float]
    kind: CriticalKind
    value: float
    eigenvalues: tuple[float, float] = (float("nan"), float("nan"))
    smooth: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "point", (float(self.point[0]), float(self.point[1])))
        lo, hi = self.eigenvalues
        object.__setattr__(self, "eigenvalues", (float(lo), float(hi)))

    def to_dict(self) -> dict[str, object]:
        """JSON-ready ``{point, kind, value, smooth}``."""
        return {
            "point": list(self.point),
            "kind": self.kind,
            "value": self.value,
            "smooth": self.smooth,
        }


def _seeds(
    gradient: FieldFn, free: MaskFn, region: Box, h: float, where: MaskFn | None = None
) -> tuple[FloatArray, FloatArray]:
    """Newton seeds ``(S, 2)`` and the centres ``(C, 2)`` of cells of winding number +1.

    The grid's vertices are those of ``region`` in free space (and in
    ``where``, when given); the gradient is evaluated at those only.
    """
    xmin, ymin, xmax, ymax = region
    # Counted in floats first: a huge box over a small scale overflows an int.
    fx = max(float(np.ceil((xmax - xmin) / h)), 2.0) + 1.0
    fy = max(float(np.ceil((ymax - ymin) / h)), 2.0) + 1.0
    if not fx * fy <= MAX_VERTICES:
        raise ParameterError(
            f"region: a grid of {fx:.0f} x {fy:.0f} vertices (spacing {h:.3g}, from the "
            f"field's length scale) is needed for this box; allowed at most {MAX_VERTICES} "
            "(give a smaller region)"
        )
    nx, ny = int(fx), int(fy)
    xs = np.linspace(xmin, xmax, nx)
    ys = np.linspace(ymin, ymax, ny)
    grid = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1)
    ok = np.asarray(free(grid), dtype=bool)
    if where is not None:
        ok &= np.asarray(where(grid), dtype=bool)
    g = np.full(grid.shape, np.nan)
    g[ok] = np.asarray(gradient(grid[ok]), dtype=float).reshape(-1, 2)
    ok &= np.all(np.isfinite(g), axis=-1)
    # Vertices outside free space get angle 0 rather than NaN: their cells are
    # dropped below (cell_ok), and NaN would slow the wrapping ~5x.
    theta = np.where(ok, np.arctan2(g[..., 1], g[..., 0]), 0.0)
    norm2 = np.where(ok, np.einsum("...k,...k->...", g, g), np.inf)

    # 1. Winding number round each cell: corners (i,j) -> (i+1,j) -> (i+1,j+1) -> (i,j+1).
    c00, c10, c11, c01 = theta[:-1, :-1], theta[1:, :-1], theta[1:, 1:], theta[:-1, 1:]
    steps = np.stack(
        [
            angle_difference(c00, c10),
            angle_difference(c10, c11),
            angle_difference(c11, c01),
            angle_difference(c01, c00),
        ]
    )
    cell_ok = ok[:-1, :-1] & ok[1:, :-1] & ok[1:, 1:] & ok[:-1, 1:]
    winding = np.rint(steps.sum(axis=0) / (2 * np.pi))
    unresolved = np.any(np.abs(steps) > np.pi / 2, axis=0)
    flagged = cell_ok & ((winding != 0) | unresolved)
    centres = 0.5 * (grid[:-1, :-1] + grid[1:, 1:])
    seeds = [centres[flagged]]

    # 2. Vertices where |grad|^2 is a local minimum over the 8 neighbours.
    # A plateau of equal norms (the conic attraction has |grad| constant) is no
    # minimum, nor is its rim where the norm starts rising: the vertex must also
    # be at most half its highest neighbour. Near a critical point |grad|^2 grows
    # at least quadratically with distance, so the vertex nearest to it (within
    # h / sqrt2) is far below the farthest of its neighbours (beyond h).
    # Neighbours off the grid or in forbidden space count as higher for "lowest"
    # and are ignored for "highest".
    lowest = _ring_extreme(norm2, np.minimum, np.inf)
    finite = np.where(np.isfinite(norm2), norm2, 0.0)
    highest = _ring_extreme(finite, np.maximum, 0.0)
    is_min = ok & (norm2 <= lowest) & (norm2 <= 0.5 * highest)
    seeds.append(grid[is_min])
    return np.concatenate(seeds), centres[cell_ok & (winding == 1)]


def _ring_extreme(values: FloatArray, extreme: np.ufunc, outside: float) -> FloatArray:
    """``extreme`` (``np.minimum`` or ``np.maximum``) over each entry's 8 neighbours.

    Neighbours off the array count as ``outside``. This is
    ``scipy.ndimage.minimum_filter`` / ``maximum_filter`` with a 3 x 3 ring
    footprint and ``mode="constant"`` (the tests hold it to them), written
    with NumPy's shifted views because importing ``scipy.ndimage`` (its
    array-API dispatch layer) costs ~0.3 s, more than every search's filter
    together, and nothing else on this path needs it.
    """
    padded = np.pad(values, 1, constant_values=outside)
    rows, cols = values.shape
    out = np.full_like(values, outside)
    for di in range(3):
        for dj in range(3):
            if di != 1 or dj != 1:
                extreme(out, padded[di : di + rows, dj : dj + cols], out=out)
    return out


def _small_batches(
    many: FieldFn,
    one: Callable[[float, float], object],
    shape: tuple[int, ...],
) -> FieldFn:
    """``many``, except that a batch of at most ``SMALL_BATCH`` points goes through ``one``."""

    def fn(x: FloatArray) -> FloatArray:
        pts = np.asarray(x, dtype=float)
        flat = pts.reshape(-1, 2)
        if len(flat) > SMALL_BATCH:
            return np.asarray(many(pts), dtype=float)
        out = np.array([one(p, q) for p, q in flat.tolist()], dtype=float)
        return out.reshape(*pts.shape[:-1], *shape)

    return fn


def _classify(
    value: FieldFn, hessian: FieldFn, x: FloatArray, h: float, at: float
) -> tuple[CriticalKind, tuple[float, float]]:
    """The kind of the critical point ``x`` (where the field is ``at``) and its eigenvalues."""
    kind, eigenvalues = classify_hessian(hessian(x), rtol=1e-8)
    if kind in ("minimum", "maximum", "saddle"):
        return cast(CriticalKind, kind), eigenvalues
    # No usable Hessian: compare with the values on a small circle round x.
    angles = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    ring = x + 1e-3 * h * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    delta = np.asarray(value(ring)) - at
    if np.all(delta > 0):
        return "minimum", eigenvalues
    if np.all(delta < 0):
        return "maximum", eigenvalues
    return "saddle", eigenvalues


def find_critical_points(
    value: FieldFn,
    gradient: FieldFn,
    hessian: FieldFn,
    region: Box,
    free: MaskFn,
    length_scale: float,
    *,
    samples_per_scale: float = 8.0,
    xtol: float | None = None,
    max_newton: int = 100,
    singular: Sequence[tuple[float, float]] = (),
    gradient_at: PointGradient | None = None,
    hessian_at: PointHessian | None = None,
    free_at: PointMask | None = None,
    jet_at: PointJet | None = None,
    where: MaskFn | None = None,
) -> list[CriticalPoint]:
    """All critical points of a field in ``region``, classified.

    Parameters
    ----------
    value, gradient, hessian : callable
        ``(..., 2) -> (...)``, ``(..., 2)``, ``(..., 2, 2)``; vectorised.
    region : (xmin, ymin, xmax, ymax)
    free : callable
        ``(..., 2) -> (...)`` bool, true in free space.
    length_scale : float
        The shortest length over which the field's shape changes; the grid
        spacing is ``length_scale / samples_per_scale`` (see the module notes
        for why this makes the search complete).
    samples_per_scale : float
    xtol : float, optional
        Newton stops when a step is below this (default ``1e-10 * size`` of
        the region, at least ``1e-10``).
    max_newton : int
        Newton iteration budget per seed.
    singular : sequence of (x, y)
        Points where the field itself is singular and which the caller
        handles (the navigation function's goal, where ``psi = -inf``): the
        cell of index +1 round such a point holds no root, and no extremum is
        searched from values within ``1.5 h`` of it.
    gradient_at, hessian_at : callable, optional
        ``gradient`` and ``hessian`` at one point ``(x, y)`` on Python floats,
        returning ``(gx, gy)`` and ``((hxx, hxy), (hyx, hyy))``; both or
        neither. When given they replace the vectorised calls wherever the
        search evaluates at most ``SMALL_BATCH`` points (the last seeds of
        Newton's method, the one-by-one refinement and classification),
        where NumPy's per-call cost outweighs the work, and Newton's method
        goes on seed by seed on them once at most ``SEED_BY_SEED`` seeds
        still run (the same iteration, on Python floats). They must equal the
        vectorised ones to rounding: the result is then the same.
    free_at : callable, optional
        ``free`` at one point ``(x, y)``, for the seed-by-seed iterations
        (default: ``free`` on a one-point array).
    jet_at : callable, optional
        ``(gradient_at(x, y), hessian_at(x, y))`` in one call (equal to the
        two), for the seed-by-seed iterations' trial points, where both are
        needed once a step is taken.
    where : callable, optional
        ``(..., 2) -> (...)`` bool: the part of the region to seed from (a
        neck between two obstacles, say); the grid's vertices outside it are
        left out as if forbidden, while Newton's method still moves in all of
        free space. Default: all of the region.

    Returns
    -------
    list of CriticalPoint
        Sorted by value, then by x and y.

    Raises
    ------
    ParameterError
        For an empty region, a non-positive scale, a grid too large or only one
        of ``gradient_at`` and ``hessian_at``.
    """
    xmin, ymin, xmax, ymax = check_box(region, "region")
    if not (np.isfinite(length_scale) and length_scale > 0):
        raise ParameterError(f"length_scale: must be a finite number > 0, got {length_scale!r}")
    size = max(xmax - xmin, ymax - ymin)
    h = length_scale / samples_per_scale
    if (gradient_at is None) != (hessian_at is None):
        raise ParameterError("gradient_at, hessian_at: give both single-point kernels or neither")
    xtol = 1e-10 * max(size, 1.0) if xtol is None else xtol
    seeds, index_one = _seeds(gradient, free, (xmin, ymin, xmax, ymax), h, where)
    kernels: _PointKernels | None = None
    if gradient_at is not None and hessian_at is not None:
        gradient = _small_batches(gradient, gradient_at, (2,))
        hessian = _small_batches(hessian, hessian_at, (2, 2))
        if free_at is None:

            def free_at(x: float, y: float) -> bool:
                return bool(np.asarray(free(np.array([x, y]))))

        kernels = (gradient_at, hessian_at, free_at, jet_at)

    found: list[FloatArray] = []
    merge = 1e-7 * max(size, 1.0)
    slack = 1e-9 * max(size, 1.0)

    def fun(x: FloatArray) -> FloatArray:
        return np.asarray(gradient(x), dtype=float)

    def jac(x: FloatArray) -> FloatArray:
        hx = np.asarray(hessian(x), dtype=float)
        if not np.all(np.isfinite(hx)):
            # On a non-smooth set: a central difference of the gradient instead.
            e = 1e-7 * max(size, 1.0)
            cols = [(fun(x + e * d) - fun(x - e * d)) / (2 * e) for d in np.eye(2)]
            hx = np.stack(cols, axis=1)
        return hx

    # Newton from a poor seed may wander far or into forbidden space (inf, nan):
    # such runs are discarded, so their floating-point warnings are noise.
    with np.errstate(all="ignore"):
        roots, failed = _newton_all(
            gradient, hessian, free, seeds, xtol, max_newton, 4 * h, kernels
        )
    # Newton's roots (still to be polished) first, then the refined seeds.
    candidates = [(x, True) for x in roots]
    for seed in failed:
        with np.errstate(all="ignore"):
            x = _refine(fun, jac, free, seed, xtol, max_newton)
        if x is not None:
            candidates.append((x, False))
    for x, newton in candidates:
        # A point within the merge distance of one already kept is that point
        # (checked first: most candidates are seeds that reached the same root,
        # and Newton's roots are polished only if they are not).
        if any(np.linalg.norm(x - y) <= merge for y in found):
            continue
        if newton:
            with np.errstate(all="ignore"):
                x = _polish(gradient, hessian, x[None, :])[0]
            if any(np.linalg.norm(x - y) <= merge for y in found):
                continue
        # Every kept point must be a root to rounding.
        with np.errstate(all="ignore"):
            gx, hx = fun(x), jac(x)
        if not _root_to_rounding(gx, hx, xtol):
            continue
        inside = xmin - slack <= x[0] <= xmax + slack and ymin - slack <= x[1] <= ymax + slack
        if not inside:
            continue
        found.append(x)

    points = []
    # The values of every point kept, in one call.
    values = np.asarray(value(np.reshape(found, (-1, 2))), dtype=float).reshape(-1)
    for x, v in zip(found, values.tolist(), strict=True):
        kind, eig = _classify(value, hessian, x, h, v)
        smooth = bool(np.all(np.isfinite(eig)))
        points.append(CriticalPoint((float(x[0]), float(x[1])), kind, v, eig, smooth))

    # A cell of index +1 with no root near it holds an extremum where the gradient
    # jumps (a kink: e.g. a potential's minimum on a medial axis, in the corner of a
    # hole). No root exists to converge to, so the extremum itself is searched.
    kinks: list[FloatArray] = []
    skip = [np.asarray(p, dtype=float) for p in singular]
    for centre in index_one:
        if any(np.max(np.abs(x - centre)) <= 1.5 * h for x in [*found, *kinks, *skip]):
            continue
        with np.errstate(all="ignore"):
            hit = _kink_extremum(value, free, centre, h, xtol)
        if hit is None:
            continue
        x, kind = hit
        if any(np.linalg.norm(x - y) <= merge for y in [*found, *kinks]):
            continue
        kinks.append(x)
        nan = float("nan")
        points.append(
            CriticalPoint((float(x[0]), float(x[1])), kind, float(value(x)), (nan, nan), False)
        )
    points.sort(key=lambda c: (c.value, c.point))
    return points


def root_near(
    gradient: FieldFn,
    hessian: FieldFn,
    free: MaskFn,
    seed: FloatArray,
    *,
    cap: float,
    xtol: float,
    max_newton: int = 100,
    kernels: tuple[PointGradient, PointHessian, PointMask, PointJet | None] | None = None,
) -> FloatArray | None:
    """The root of ``gradient`` that Newton's method reaches from ``seed``, or None.

    The search's own refinement for one seed (:func:`find_critical_points`):
    damped Newton with the analytic Hessian (:func:`_newton_all`, steps capped
    at ``cap`` and kept in ``free`` space), then polished (:func:`_polish`); a
    seed that runs out of iterations or stalls is retried by SciPy's hybrid
    method (:func:`_refine`), which only then is imported. The point is kept
    only if it is a root to rounding, as the search keeps its points.

    Parameters
    ----------
    gradient, hessian : callable
        ``(..., 2) -> (..., 2)`` and ``(..., 2, 2)``, vectorised.
    free : callable
        ``(..., 2) -> (...)`` bool: where steps may land.
    seed : (2,) array_like
        Where Newton starts (a descent's stall point, say).
    cap : float
        The longest step, > 0.
    xtol : float
        Newton stops when a step is below this.
    max_newton : int
        Iteration budget.
    kernels : tuple, optional
        ``(gradient_at, hessian_at, free_at, jet_at)`` on Python floats (``jet_at``
        may be None): Newton then runs on them, free of NumPy's per-call cost.

    Returns
    -------
    (2,) ndarray or None
    """
    start = np.asarray(seed, dtype=float).reshape(1, 2)
    if kernels is not None:
        gradient = _small_batches(gradient, kernels[0], (2,))
        hessian = _small_batches(hessian, kernels[1], (2, 2))
    with np.errstate(all="ignore"):
        roots, failed = _newton_all(gradient, hessian, free, start, xtol, max_newton, cap, kernels)
        if len(roots):
            x: FloatArray | None = _polish(gradient, hessian, roots[:1])[0]
        elif len(failed):
            x = _refine(
                lambda p: np.asarray(gradient(p), dtype=float),
                lambda p: np.asarray(hessian(p), dtype=float),
                free,
                failed[0],
                xtol,
                max_newton,
            )
        else:
            return None
        if x is None or not np.all(np.isfinite(x)):
            return None
        g = np.asarray(gradient(x), dtype=float).reshape(2)
        h = np.asarray(hessian(x), dtype=float).reshape(2, 2)
    return x if _root_to_rounding(g, h, xtol) else None


def _root_to_rounding(g: FloatArray, h: FloatArray, xtol: float) -> bool:
    """Whether a gradient ``g`` with Hessian ``h`` is zero to rounding: ``|g|`` within
    what a step of ``xtol`` explains (``g = H delta`` near a root)."""
    return bool(np.linalg.norm(g) <= 10 * xtol * max(float(np.linalg.norm(h)), 1e-300))


def _kink_extremum(
    value: FieldFn, free: MaskFn, centre: FloatArray, h: float, xtol: float
) -> tuple[FloatArray, CriticalKind] | None:
    """A minimum or maximum of ``value`` within ``1.5 h`` of ``centre`` (Nelder-Mead), or None.

    Nelder-Mead needs no derivative, so it converges on a kink where Newton on
    the gradient cannot; the kind is confirmed by the values round the point.
    Values alone locate an extremum only to about ``sqrt(machine eps)`` times
    the field's scale (near it ``f`` changes by less than rounding), so a kink
    extremum is accurate to ~1e-8 relative, not to ``xtol``.
    """
    # scipy.optimize (~0.5 s to import) is imported by the two fallbacks that
    # use it, not with the module, which all that draws a CriticalPoint imports.
    from scipy.optimize import minimize

    simplex = centre + 0.5 * h * np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    fatol = 1e-15 * max(abs(float(value(centre))), 1.0)
    for sign, wanted in ((1.0, "minimum"), (-1.0, "maximum")):
        res = minimize(
            lambda x, s=sign: s * float(value(x)),
            centre,
            method="Nelder-Mead",
            options={"xatol": xtol, "fatol": fatol, "maxiter": 1000, "initial_simplex": simplex},
        )
        x = np.asarray(res.x, dtype=float)
        if not (np.all(np.isfinite(x)) and np.max(np.abs(x - centre)) <= 1.5 * h):
            continue
        if not bool(np.asarray(free(x))):
            continue
        angles = np.linspace(0, 2 * np.pi, 64, endpoint=False)
        ring = x + 1e-3 * h * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
        delta = sign * (np.asarray(value(ring)) - float(value(x)))
        if np.all(delta > 0):
            return x, wanted  # type: ignore[return-value]
    return None


_PointKernels = tuple[PointGradient, PointHessian, PointMask, PointJet | None]


def _newton_all(
    gradient: FieldFn,
    hessian: FieldFn,
    free: MaskFn,
    seeds: FloatArray,
    xtol: float,
    max_newton: int,
    cap: float,
    kernels: _PointKernels | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Levenberg-Marquardt on ``grad f = 0`` from every seed at once, in vectorised calls.

    The Jacobian of the gradient is the Hessian ``H``; each seed solves
    ``(H^T H + lam s I) step = -H^T g`` (``s`` the scale of ``H^T H``) and keeps
    the step only if it lowers ``|g|`` and stays free, shrinking ``lam`` then
    and growing it otherwise. As ``lam -> 0`` this is Newton's method, so it
    converges quadratically at a nondegenerate root, while a singular Hessian
    (the conic attraction's is rank one) or a kink never stops it. Steps are
    capped at ``cap``. Returns the converged points ``(R, 2)``, still to be
    polished (:func:`_polish`), and the seeds ``(F, 2)`` that ran out of
    iterations, which :func:`_refine` tries one by one. With single-point
    ``kernels`` (gradient, Hessian, free), the seeds still running once at
    most ``SEED_BY_SEED`` do go on one by one (:func:`_newton_one`, the same
    iteration on Python floats).
    """
    x = np.array(seeds, dtype=float).reshape(-1, 2)
    n = len(x)
    state = np.zeros(n, dtype=int)  # 0 running, 1 converged, -1 failed, 2 stalled
    lam = np.full(n, 1e-6)
    g = np.asarray(gradient(x), dtype=float).reshape(-1, 2)
    state[~np.all(np.isfinite(g), axis=1)] = -1
    # |g|^2 at the last stall check, every STALL_WINDOW iterations.
    checked = np.einsum("pk,pk->p", g, g)
    for it in range(max_newton):
        if it and it % STALL_WINDOW == 0:
            now = np.einsum("pk,pk->p", g, g)
            stalled = (state == 0) & ~(now < STALL_DECREASE * checked)
            state[stalled] = 2
            checked = now
        run = np.flatnonzero(state == 0)
        if run.size == 0:
            break
        if kernels is not None and run.size <= SEED_BY_SEED:
            for i in run.tolist():
                xi, gi, state[i] = _newton_one(
                    x[i], g[i], lam[i], checked[i], it, xtol, max_newton, cap, kernels
                )
                x[i], g[i] = xi, gi
            break
        xr, gr = x[run], g[run]
        hm = np.array(hessian(xr), dtype=float).reshape(-1, 2, 2)
        bad = ~np.all(np.isfinite(hm), axis=(1, 2))
        if bad.any():
            # No Hessian on a kink: a central difference of the gradient there.
            e = 1e-7 * cap
            cols = [
                (gradient(xr[bad] + e * d) - gradient(xr[bad] - e * d)) / (2 * e) for d in np.eye(2)
            ]
            hm[bad] = np.stack(cols, axis=-1)
        jtj = np.einsum("pki,pkj->pij", hm, hm)
        jtg = np.einsum("pki,pk->pi", hm, gr)
        scale = 0.5 * (jtj[:, 0, 0] + jtj[:, 1, 1]) + 1e-300
        a = jtj + (lam[run] * scale)[:, None, None] * np.eye(2)
        step = -solve_2x2_stack(a, jtg)
        size = np.linalg.norm(step, axis=1)
        step *= np.minimum(1.0, cap / np.where(size > 0, size, 1.0))[:, None]
        size = np.minimum(size, cap)
        trial = xr + step
        gt = np.asarray(gradient(trial), dtype=float).reshape(-1, 2)
        better = np.all(np.isfinite(gt), axis=1) & np.asarray(free(trial), dtype=bool)
        better &= np.einsum("pk,pk->p", gt, gt) < np.einsum("pk,pk->p", gr, gr)
        # Converged: a (nearly) undamped Newton step below xtol, taken or not (at a
        # root to rounding |g| may not fall further), or |g| exactly zero.
        # A root, not a stall where H^T g = 0 (e.g. on the conic attraction, whose
        # Hessian annihilates its own gradient): g = H delta with |delta| ~ xtol.
        hnorm = np.sqrt(np.einsum("pij,pij->p", hm, hm))
        root_like = np.linalg.norm(gr, axis=1) <= 10 * xtol * hnorm
        newton_small = (size <= xtol) & (lam[run] <= 1e-4) & root_like
        acc = run[better]
        x[acc], g[acc] = trial[better], gt[better]
        lam[acc] = np.maximum(lam[acc] / 4, 1e-12)
        rej = run[~better]
        lam[rej] *= 4
        state[run[newton_small]] = 1
        state[acc[~np.any(gt[better], axis=1)]] = 1
        state[rej[(lam[rej] > 1e12) & (state[rej] == 0)]] = -1
    # Seeds whose damping blew up sit at a local minimum of |g| that is no root
    # (e.g. along the curve behind an obstacle where attraction and repulsion
    # nearly cancel); SciPy's hybrid method minimises the same merit and would
    # stall there too, so only seeds that ran out of budget are retried, and
    # of the seeds that stalled (|g| no longer falling) one per place they
    # stalled at: seeds drawn into the same shallow valley of |g| (a critical
    # pair that has just merged and vanished) all end there, and retrying each
    # would run the same failing search again.
    original = np.asarray(seeds, dtype=float).reshape(-1, 2)
    retry = [original[state == 0]]
    ends: list[FloatArray] = []
    for i in np.flatnonzero(state == 2):
        if not any(np.max(np.abs(x[i] - e)) <= cap for e in ends):
            ends.append(x[i])
            retry.append(original[i : i + 1])
    return x[state == 1], np.concatenate(retry)


def _newton_one(
    x0: FloatArray,
    g0: FloatArray,
    lam: float,
    checked: float,
    start: int,
    xtol: float,
    max_newton: int,
    cap: float,
    kernels: _PointKernels,
) -> tuple[tuple[float, float], tuple[float, float], int]:
    """One seed of :func:`_newton_all` from iteration ``start`` on: ``(x, g, state)``.

    The same damped step, acceptance, stall check and stops, with its state
    (``x``, ``g = grad f(x)``, ``lam``, ``|g|^2`` at the last stall check)
    handed over, on Python floats through single-point kernels. State ``0``
    ran out of iterations, ``1`` converged, ``-1`` failed, ``2`` stalled.
    """
    gradient_at, hessian_at, free_at, jet_at = kernels
    x, y = float(x0[0]), float(x0[1])
    gx, gy = float(g0[0]), float(g0[1])
    lam, checked = float(lam), float(checked)
    e = 1e-7 * cap
    # The Hessian at x: from the jet at the trial point when a step was taken
    # (with jet_at), else evaluated when needed.
    hess = None
    for it in range(start, max_newton):
        # (Iteration start's stall check was made before the hand-over.)
        if it > start and it % STALL_WINDOW == 0:
            now = gx * gx + gy * gy
            if not now < STALL_DECREASE * checked:
                return (x, y), (gx, gy), 2
            checked = now
        if hess is None:
            hess = hessian_at(x, y)
        (h00, h01), (h10, h11) = hess
        if not all(math.isfinite(v) for v in (h00, h01, h10, h11)):
            # No Hessian on a kink: a central difference of the gradient there.
            ax, ay = gradient_at(x + e, y)
            bx, by = gradient_at(x - e, y)
            cx, cy = gradient_at(x, y + e)
            dx, dy = gradient_at(x, y - e)
            h00, h10 = (ax - bx) / (2 * e), (ay - by) / (2 * e)
            h01, h11 = (cx - dx) / (2 * e), (cy - dy) / (2 * e)
        j00 = h00 * h00 + h10 * h10
        j01 = h00 * h01 + h10 * h11
        j11 = h01 * h01 + h11 * h11
        damping = lam * (0.5 * (j00 + j11) + 1e-300)
        hnorm = math.sqrt(h00 * h00 + h01 * h01 + h10 * h10 + h11 * h11)
        root_like = math.sqrt(gx * gx + gy * gy) <= 10 * xtol * hnorm
        try:
            s0, s1 = solve_2x2(
                j00 + damping, j01, j01, j11 + damping, h00 * gx + h10 * gy, h01 * gx + h11 * gy
            )
        except ZeroDivisionError:  # a singular system: no step (NaN in the vectorised one)
            better = newton_small = False
        else:
            sx, sy = -float(s0), -float(s1)
            size = math.sqrt(sx * sx + sy * sy)
            if size > cap:
                sx, sy, size = sx * (cap / size), sy * (cap / size), cap
            tx, ty = x + sx, y + sy
            if jet_at is None:
                (gtx, gty), trial_hess = gradient_at(tx, ty), None
            else:
                (gtx, gty), trial_hess = jet_at(tx, ty)
            better = math.isfinite(gtx) and math.isfinite(gty) and free_at(tx, ty)
            better = better and gtx * gtx + gty * gty < gx * gx + gy * gy
            newton_small = size <= xtol and lam <= 1e-4 and root_like
        if better:
            x, y, gx, gy, hess = tx, ty, gtx, gty, trial_hess
            lam = max(lam / 4, 1e-12)
        else:
            lam *= 4
        if newton_small or (better and gx == 0.0 and gy == 0.0):
            return (x, y), (gx, gy), 1
        if not better and lam > 1e12:
            return (x, y), (gx, gy), -1
    return (x, y), (gx, gy), 0


def _polish(gradient: FieldFn, hessian: FieldFn, x: FloatArray, rounds: int = 3) -> FloatArray:
    """A few undamped Newton steps ``(R, 2)``, each kept only where it lowers ``|g|``."""
    x = x.copy()
    for _ in range(rounds):
        if len(x) == 0:
            break
        g = np.asarray(gradient(x), dtype=float).reshape(-1, 2)
        hm = np.asarray(hessian(x), dtype=float).reshape(-1, 2, 2)
        step = solve_2x2_stack(hm, g)
        trial = x - step
        gt = np.asarray(gradient(trial), dtype=float).reshape(-1, 2)
        better = np.all(np.isfinite(trial), axis=1) & np.all(np.isfinite(gt), axis=1)
        better &= np.linalg.norm(gt, axis=1) < np.linalg.norm(g, axis=1)
        x[better] = trial[better]
    return x


def _refine(
    fun: FieldFn, jac: FieldFn, free: MaskFn, seed: FloatArray, xtol: float, max_newton: int
) -> FloatArray | None:
    """A root of ``fun`` from ``seed`` (scipy's hybr, then Newton to ``xtol``), or None."""
    from scipy.optimize import root

    try:
        sol = root(fun, seed, jac=jac, method="hybr", options={"xtol": 1e-13})
    except (ValueError, FloatingPointError, np.linalg.LinAlgError):
        return None
    x = np.asarray(sol.x, dtype=float)
    if not np.all(np.isfinite(x)):
        return None
    # Newton polishing to xtol with the analytic Hessian (hybr's own stop is relative).
    for _ in range(max_newton):
        if not (np.all(np.isfinite(x)) and bool(np.asarray(free(x)))):
            return None
        g = fun(x)
        if not np.all(np.isfinite(g)):
            return None
        if not np.any(g):
            return x
        try:
            step = np.linalg.solve(jac(x), g)
        except np.linalg.LinAlgError:
            return None
        x = x - step
        if np.linalg.norm(step) <= xtol:
            return x if bool(np.asarray(free(x))) else None
    return None
