"""One home for turning results into plain JSON values."""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["to_jsonable"]


def to_jsonable(value: Any) -> Any:
    """``value`` as plain JSON data.

    Mappings, sequences and arrays become dicts and lists; NumPy scalars
    Python numbers; enums their value; non-finite floats the strings
    ``"inf"``, ``"-inf"`` and ``"nan"`` (JSON has no such numbers); anything
    else unknown its text.

    Examples
    --------
    >>> to_jsonable({"length": float("inf"), "path": np.zeros((1, 2))})
    {'length': 'inf', 'path': [[0.0, 0.0]]}
    """
    kind = type(value)
    # Exact-type fast paths first: a result's JSON is mostly floats in lists.
    if kind is float:
        return value if math.isfinite(value) else str(value)
    if kind is list or kind is tuple:
        return [to_jsonable(v) for v in value]
    if kind is dict:
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, enum.Enum):
        return to_jsonable(value.value)
    if isinstance(value, (int, np.integer)) and not isinstance(value, np.bool_):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, (float, np.floating)):
        number = float(value)
        return number if math.isfinite(number) else str(number)
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "biu" or (value.dtype.kind == "f" and np.isfinite(value).all()):
            return value.tolist()
        return to_jsonable(value.tolist())
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, set, frozenset)):
        return [to_jsonable(v) for v in value]
    return str(value)
