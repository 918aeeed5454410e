"""What a field evaluation returns, :class:`FieldValue`, and the types ``FieldFn`` (a field
or its gradient as a function of points) and ``Box`` (a region ``(xmin, ymin, xmax, ymax)``,
the order of :meth:`motionlab.World.bounds` and shapely's ``bounds``) that the kernels, the
command and the pictures share."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motionlab._arrays import frozen_array

__all__ = ["Box", "FieldFn", "FieldValue"]

FieldFn = Callable[[NDArray[np.float64]], NDArray[np.float64]]
Box = tuple[float, float, float, float]


@dataclass(frozen=True, slots=True)
class FieldValue:
    """Value, gradient and Hessian of a scalar field at points ``(..., 2)``.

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

    Arrays are read-only copies of those given, and cannot be made
    writeable again.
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
