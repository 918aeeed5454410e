"""Angles on the circle: the one home of angle wrapping in motionlab.

Every module that reduces an angle modulo ``2 pi`` (the torus of the arm's
C-space, arcs and sensor sectors, the winding numbers of the critical-point
search, the follower's turning angles) uses these two functions, so that the
one subtle case is handled once: ``np.mod`` of a tiny negative angle rounds
to ``2 pi`` itself, which is folded to 0 here.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["TWO_PI", "angle_difference", "wrap_angle", "wrap_angle_float"]

TWO_PI = 2.0 * math.pi

FloatArray = NDArray[np.float64]


def wrap_angle(angle: ArrayLike) -> FloatArray:
    """Angles mapped into ``[0, 2 pi)``.

    Parameters
    ----------
    angle : array_like
        Any shape.

    Returns
    -------
    ndarray
        Same shape, in ``[0, 2 pi)`` (``np.mod`` can return ``2 pi`` for tiny
        negative inputs; those are folded to 0).

    Examples
    --------
    >>> float(wrap_angle(-1e-300))
    0.0
    """
    wrapped = np.mod(np.asarray(angle, dtype=float), TWO_PI)
    return np.where(wrapped >= TWO_PI, 0.0, wrapped)


def wrap_angle_float(angle: float) -> float:
    """:func:`wrap_angle` of one float, in scalar arithmetic (the same value).

    Python's ``%`` on floats is NumPy's ``mod`` (both take the sign of the
    divisor and round the same way), without an array round trip.

    Examples
    --------
    >>> wrap_angle_float(-1e-300), round(wrap_angle_float(-math.pi / 2), 12)
    (0.0, 4.712388980385)
    """
    wrapped = float(angle) % TWO_PI
    return 0.0 if wrapped >= TWO_PI else wrapped


def angle_difference(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Shortest signed difference ``b - a`` on the circle, in ``[-pi, pi)``.

    ``a + angle_difference(a, b)`` equals ``b`` modulo ``2 pi``.

    Parameters
    ----------
    a, b : array_like
        Angles in radians, broadcast against each other.

    Returns
    -------
    ndarray
        ``b - a`` wrapped into ``[-pi, pi)``.
    """
    d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
    return wrap_angle(d + math.pi) - math.pi
