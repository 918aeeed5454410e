"""Small NumPy helpers shared by the frozen result and shape types."""

from __future__ import annotations

from typing import Any, TypeVar

import numpy as np

__all__ = ["readonly"]

A = TypeVar("A", bound=np.ndarray[Any, Any])


def readonly(array: A) -> A:
    """Mark ``array`` read-only in place and return it.

    Frozen dataclasses cannot stop writes into an array they hold; clearing
    NumPy's ``writeable`` flag does, so results and shapes stay immutable.
    """
    array.setflags(write=False)
    return array
