"""Bisection of a bracket where a yes/no test changes: the one home of it in motionlab.

The planners look for the first place along a path where something becomes
true (the goal comes into view, the robot meets a wall, a closer reachable
point appears). They sample the path, find the first sample where the test
holds, then narrow the bracket between it and the sample before. The answer
must be a parameter *where the test holds* (a point from which the goal is
in view, not one a hair before), which :func:`scipy.optimize.bisect` does not
promise: it returns a root estimate of a continuous function, on either side.
Hence this small loop, with a budget fixed by the bracket and the tolerance.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from motionlab.errors import ParameterError

__all__ = ["first_true"]

# 2**-200 of any bracket is far below a double's resolution of it.
MAX_HALVINGS = 200


def first_true(holds: Callable[[float], bool], lo: float, hi: float, tol: float) -> float:
    """Narrow ``[lo, hi]`` to where ``holds`` turns true, and return the true end.

    Parameters
    ----------
    holds : callable
        ``holds(t) -> bool``; assumed false at ``lo`` and true at ``hi``
        (neither end is evaluated).
    lo, hi : float
        The bracket, ``lo < hi``.
    tol : float
        Stop once ``hi - lo <= tol`` (> 0).

    Returns
    -------
    float
        A ``t`` with ``holds(t)`` (or ``hi`` itself), within ``tol`` of the
        last ``t`` where it fails; at most ``ceil(log2((hi - lo) / tol))``
        evaluations, and never more than 200.

    Raises
    ------
    ParameterError
        When ``tol`` is not a positive number or the bracket is not finite.

    Examples
    --------
    >>> first_true(lambda t: t * t >= 2.0, 1.0, 2.0, 1e-12)  # doctest: +ELLIPSIS
    1.41421356237...
    """
    if not tol > 0:
        raise ParameterError(f"tol: must be > 0, got {tol!r}")
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ParameterError(f"bracket: must be finite, got [{lo!r}, {hi!r}]")
    for _ in range(MAX_HALVINGS):
        if hi - lo <= tol:
            break
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:  # the bracket is down to adjacent doubles
            break
        if holds(mid):
            hi = mid
        else:
            lo = mid
    return hi
