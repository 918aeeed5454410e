"""Closed-form solves of 2 x 2 linear systems, many at once.

``np.linalg.solve`` on a stack raises ``LinAlgError`` as soon as one matrix
is singular; the planners and searches here solve thousands of systems per
batch, some of them at points where the matrix degenerates, and want inf or
NaN in those rows only (Cramer's rule, written out, gives exactly that). Run
inside ``np.errstate`` where singular rows are expected.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["solve_2x2", "solve_2x2_stack"]

FloatArray = NDArray[np.float64]


def solve_2x2(
    a00: Any, a01: Any, a10: Any, a11: Any, r0: Any, r1: Any
) -> tuple[FloatArray, FloatArray]:
    """``[[a00, a01], [a10, a11]]^-1 [r0, r1]`` by Cramer's rule, elementwise over arrays."""
    det = a00 * a11 - a01 * a10
    return (a11 * r0 - a01 * r1) / det, (a00 * r1 - a10 * r0) / det


def solve_2x2_stack(matrix: FloatArray, rhs: FloatArray) -> FloatArray:
    """``matrix^-1 rhs`` for stacks: ``matrix (..., 2, 2)``, ``rhs (..., 2)`` -> ``(..., 2)``."""
    m, r = matrix, rhs
    return np.stack(
        solve_2x2(m[..., 0, 0], m[..., 0, 1], m[..., 1, 0], m[..., 1, 1], r[..., 0], r[..., 1]),
        axis=-1,
    )
