"""The torus T^2 = SO(2) x SO(2): angle wrapping, shortest differences, distance.

Angle wrapping itself lives in :mod:`motionlab.geometry.angles` (re-exported
here for the C-space's callers). The circle metric
is the one of OMPL's ``SO2StateSpace::distance`` (Sucan, Moll & Kavraki 2012):
the length of the shorter arc between two angles; the torus metric is the
Euclidean combination of the two circle distances (the flat metric on
``[0, 2 pi)^2`` with both axes wrapping).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.geometry.angles import TWO_PI, angle_difference, wrap_angle

__all__ = [
    "TWO_PI",
    "angle_difference",
    "so2_distance",
    "torus_distance",
    "torus_interpolate",
    "wrap_angle",
]

FloatArray = NDArray[np.float64]


def so2_distance(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Length of the shorter arc between angles ``a`` and ``b`` (in ``[0, pi]``)."""
    return np.abs(angle_difference(a, b))


def torus_distance(p: ArrayLike, q: ArrayLike) -> FloatArray:
    """Flat-torus distance between configurations ``p`` and ``q``, each ``(..., 2)``.

    Parameters
    ----------
    p, q : (..., 2) array_like
        Configurations ``(q1, q2)``, broadcast against each other.

    Returns
    -------
    (...) ndarray
        The Euclidean norm of the shortest per-axis angle differences.
    """
    d = angle_difference(p, q)
    return np.asarray(np.hypot(d[..., 0], d[..., 1]))


def torus_interpolate(p: ArrayLike, q: ArrayLike, t: ArrayLike) -> FloatArray:
    """Points along the shortest torus geodesic from ``p`` to ``q``, unwrapped.

    Parameters
    ----------
    p, q : (2,) array_like
    t : (M,) array_like
        Fractions in ``[0, 1]``.

    Returns
    -------
    (M, 2) ndarray
        ``p + t * angle_difference(p, q)``: continuous (not wrapped), so the
        motion can be drawn and checked as one straight segment.
    """
    p_arr = np.asarray(p, dtype=float)
    d = angle_difference(p_arr, q)
    return np.asarray(p_arr + np.asarray(t, dtype=float)[:, None] * d)
