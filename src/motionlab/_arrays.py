"""Freezing helpers shared by the frozen result and shape types.

A frozen dataclass stops attribute assignment but not writes into the
arrays, lists and dicts it holds. These helpers make what a result holds
immutable too:

- :func:`frozen_array` copies an array into memory owned by an immutable
  ``bytes`` object, so the copy is read-only and ``setflags(write=True)``
  raises (NumPy refuses to make writeable an array whose memory is not);
  the caller's array is never aliased.
- :func:`freeze` turns nested data (mappings, lists, arrays) into read-only
  mappings, tuples and frozen arrays, all the way down.
- :func:`readonly` clears the write flag of a fresh array (a copy made for
  one caller, such as a shape's vertices as an array).
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, DTypeLike, NDArray

__all__ = ["freeze", "frozen_array", "readonly"]

A = TypeVar("A", bound=np.ndarray[Any, Any])


def readonly(array: A) -> A:
    """Mark ``array`` read-only in place and return it.

    For arrays made fresh for one caller; what a result keeps goes through
    :func:`frozen_array` instead, which cannot be made writeable again.
    """
    array.setflags(write=False)
    return array


def frozen_array(values: ArrayLike, dtype: DTypeLike | None = None) -> NDArray[Any]:
    """A read-only copy of ``values`` that cannot be made writeable again.

    Parameters
    ----------
    values : array_like
        Numbers (not Python objects).
    dtype : data-type, optional
        The copy's type; by default that of ``values``.

    Returns
    -------
    ndarray
        Same shape and values, C-ordered, backed by a ``bytes`` object.

    Examples
    --------
    >>> a = frozen_array([[0.0, 1.0]])
    >>> a.flags.writeable
    False
    >>> a.setflags(write=True)
    Traceback (most recent call last):
    ...
    ValueError: cannot set WRITEABLE flag to True of this array
    """
    array = np.asarray(values, dtype=dtype)
    if array.dtype.hasobject:
        raise TypeError(f"frozen_array: expected numbers, got an array of {array.dtype}")
    return np.frombuffer(array.tobytes(), dtype=array.dtype).reshape(array.shape)


_ATOMS = frozenset({bool, int, float, str, complex, bytes})


def freeze(value: Any) -> Any:
    """``value`` made immutable all the way down.

    Mappings become read-only mappings (:class:`types.MappingProxyType`) of
    frozen values, lists and tuples tuples, sets frozensets, arrays
    :func:`frozen_array` copies; anything else (numbers, strings, frozen
    dataclasses) is kept as it is.

    Parameters
    ----------
    value : object
        JSON-like data, possibly nested, with arrays.

    Returns
    -------
    object
        The frozen equivalent.

    Examples
    --------
    >>> params = freeze({"eta": [1, 2]})
    >>> params["eta"]
    (1, 2)
    """
    if value is None or type(value) in _ATOMS:
        return value  # the common case first: a number or a string is immutable
    if isinstance(value, Mapping):
        return MappingProxyType({k: freeze(v) for k, v in value.items()})
    if isinstance(value, (list, tuple)):
        return tuple(freeze(v) for v in value)
    if isinstance(value, (set, frozenset)):
        return frozenset(freeze(v) for v in value)
    if isinstance(value, np.ndarray) and not value.dtype.hasobject:
        return frozen_array(value)
    return value
