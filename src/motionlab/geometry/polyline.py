"""Lengths along a polyline: the one home of ``|p[k+1] - p[k]|`` sums in motionlab.

A sampled path, a descent's iterates or a torus path are polylines ``(N, 2)``;
their edge lengths, the arc length at each vertex and the total length are
computed here (``np.hypot`` per edge: no overflow for large coordinates).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["cumulative_lengths", "polyline_length", "segment_lengths"]

FloatArray = NDArray[np.float64]


def segment_lengths(points: ArrayLike) -> FloatArray:
    """Length of each edge of the polyline ``points``.

    Parameters
    ----------
    points : (N, 2) array_like
        The vertices in order; fewer than two give no edges.

    Returns
    -------
    (max(N - 1, 0),) ndarray

    Examples
    --------
    >>> segment_lengths([(0, 0), (3, 4), (3, 5)]).tolist()
    [5.0, 1.0]
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(pts) < 2:
        return np.zeros(0)
    d = np.diff(pts, axis=0)
    return np.asarray(np.hypot(d[:, 0], d[:, 1]))


def cumulative_lengths(points: ArrayLike) -> FloatArray:
    """Arc length from the first vertex to each vertex of the polyline ``points``.

    Parameters
    ----------
    points : (N, 2) array_like

    Returns
    -------
    (N,) ndarray
        Starting at 0 (empty for no points).
    """
    edges = segment_lengths(points)
    n = len(np.asarray(points, dtype=float).reshape(-1, 2))
    return np.concatenate([[0.0], np.cumsum(edges)]) if n else np.zeros(0)


def polyline_length(points: ArrayLike) -> float:
    """Total length of the polyline ``points`` (0 for fewer than two vertices).

    Parameters
    ----------
    points : (N, 2) array_like

    Returns
    -------
    float
    """
    return float(segment_lengths(points).sum())
