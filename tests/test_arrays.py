"""The freezing helpers of ``motionlab._arrays``, one by one.

(``tests/test_frozen.py`` checks that every result type uses them.)
"""

from __future__ import annotations

import dataclasses
from types import MappingProxyType

import numpy as np
import pytest

from motionlab._arrays import freeze, frozen_array, readonly


def test_readonly_clears_the_write_flag_of_the_same_array() -> None:
    array = np.arange(4.0)
    same = readonly(array)
    assert same is array and not array.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        array[0] = 1.0


def test_frozen_array_converts_to_the_given_type_and_c_order() -> None:
    fortran = np.asfortranarray(np.arange(6).reshape(2, 3))
    frozen = frozen_array(fortran, dtype=np.float64)
    assert frozen.dtype == np.float64 and frozen.flags.c_contiguous
    np.testing.assert_array_equal(frozen, fortran)


def test_frozen_array_refuses_python_objects() -> None:
    with pytest.raises(TypeError, match="expected numbers, got an array of object"):
        frozen_array(np.array([1, "a"], dtype=object))


@dataclasses.dataclass(frozen=True)
class _Record:
    x: float


def test_freeze_maps_each_container_kind_and_keeps_immutable_values() -> None:
    record = _Record(1.0)
    frozen = freeze({"set": {1, 2}, "tuple": (1, [2]), "record": record, "text": "a", "none": None})
    assert isinstance(frozen, MappingProxyType)
    assert frozen["set"] == frozenset({1, 2}) and isinstance(frozen["set"], frozenset)
    assert frozen["tuple"] == (1, (2,))
    assert frozen["record"] is record and frozen["text"] == "a" and frozen["none"] is None
    object_array = np.array([record], dtype=object)
    assert freeze(object_array) is object_array
