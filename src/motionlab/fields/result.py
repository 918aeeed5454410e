"""What a field evaluation returns, :class:`FieldValue`, and the types ``FieldFn`` (a field
or its gradient as a function of points) and ``Box`` (a region ``(xmin, ymin, xmax, ymax)``,
the order of :meth:`motionlab.World.bounds` and shapely's ``bounds``) that the kernels, the
command and the pictures share."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab._arrays import frozen_array

__all__ = ["Box", "FieldFn", "FieldValue", "classify_hessian"]

FieldFn = Callable[[NDArray[np.float64]], NDArray[np.float64]]
Box = tuple[float, float, float, float]


@dataclass(frozen=True, slots=True)
class FieldValue:
    """Value, gradient and Hessian of a scalar field at points ``(..., 2)``.

    Arrays are read-only copies of those given, and cannot be made writeable
    again.

    Parameters
    ----------
    value : (...) ndarray
        The field; ``inf`` inside a forbidden region.
    gradient : (..., 2) ndarray
        The analytic gradient; ``nan`` where the field is not differentiable.
    hessian : (..., 2, 2) ndarray
        The analytic Hessian; ``nan`` wherever ``smooth`` is false, so that a
        wrong second derivative is never returned.
    smooth : (...) bool ndarray
        True where the field is twice differentiable at the point (further than
        the evaluation's tolerance from every set where it is not).
    notes : tuple of str
        Why some points are not smooth (one line per kind of set met).
    """

    value: NDArray[np.float64]
    gradient: NDArray[np.float64]
    hessian: NDArray[np.float64]
    smooth: NDArray[np.bool_]
    notes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        for name in ("value", "gradient", "hessian", "smooth"):
            object.__setattr__(self, name, frozen_array(getattr(self, name)))
        object.__setattr__(self, "notes", tuple(self.notes))


def classify_hessian(hess: ArrayLike, *, rtol: float = 1e-8) -> tuple[str, tuple[float, float]]:
    """The kind of a critical point from the Hessian there, and its eigenvalues.

    The one home of this rule (the critical-point search, the descents' stall
    reports): both eigenvalues positive is a minimum, both negative a
    maximum, one of each a saddle.

    Parameters
    ----------
    hess : (2, 2) array_like
        The Hessian; symmetrised before its eigenvalues are taken.
    rtol : float
        An eigenvalue within ``rtol`` times the larger magnitude of zero makes
        the point ``'degenerate'`` (the Hessian does not decide).

    Returns
    -------
    kind : {'minimum', 'saddle', 'maximum', 'degenerate', 'unknown'}
        ``'unknown'`` when the Hessian is not finite (it does not exist there).
    eigenvalues : (float, float)
        Ascending; ``nan`` when unknown.

    Examples
    --------
    >>> classify_hessian([[2.0, 0.0], [0.0, -1.0]])
    ('saddle', (-1.0, 2.0))
    """
    h = np.asarray(hess, dtype=float)
    if not np.all(np.isfinite(h)):
        return "unknown", (float("nan"), float("nan"))
    lo, hi = (float(v) for v in np.linalg.eigvalsh(0.5 * (h + h.T)))
    size = max(abs(lo), abs(hi), 1e-300)
    if abs(lo) <= rtol * size or abs(hi) <= rtol * size:
        return "degenerate", (lo, hi)
    kind = "minimum" if lo > 0 else "maximum" if hi < 0 else "saddle"
    return kind, (lo, hi)
