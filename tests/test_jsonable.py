"""The one JSON conversion every command uses."""

from __future__ import annotations

import json
import math

import numpy as np

from motionlab.jsonable import to_jsonable
from motionlab.planners.result import Status


def test_non_finite_numbers_become_strings_and_the_rest_plain_json() -> None:
    data = {
        "inf": math.inf,
        "ninf": -np.inf,
        "nan": np.float64("nan"),
        "array": np.arange(4).reshape(2, 2),
        "int": np.int64(3),
        "flag": np.bool_(True),
        "status": Status.REACHED,
        "tuple": (1.5, 2),
    }
    out = to_jsonable(data)
    assert out == {
        "inf": "inf",
        "ninf": "-inf",
        "nan": "nan",
        "array": [[0, 1], [2, 3]],
        "int": 3,
        "flag": True,
        "status": "reached",
        "tuple": [1.5, 2],
    }
    assert json.loads(json.dumps(out, allow_nan=False)) == out


def test_float_arrays_with_and_without_non_finite_values_match_element_wise_conversion() -> None:
    finite = np.array([[0.5, -2.0], [1e300, 3.25]])
    mixed = np.array([1.0, np.inf, -np.inf, np.nan])
    assert to_jsonable(finite) == [[0.5, -2.0], [1e300, 3.25]]
    assert to_jsonable(mixed) == [1.0, "inf", "-inf", "nan"]
    assert to_jsonable(np.array([True, False])) == [True, False]
    assert to_jsonable([np.float32(0.5), [math.inf]]) == [0.5, ["inf"]]
