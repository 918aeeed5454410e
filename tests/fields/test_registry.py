"""The field specs (motionlab.fields.registry): options, world-file keys, ranges."""

from __future__ import annotations

import inspect
import math

import pytest

import motionlab as ml
from motionlab.errors import ParameterError
from motionlab.fields.registry import FIELDS, KAPPA, POTENTIAL_OPTIONS, field_spec


@pytest.mark.parametrize("name", sorted(FIELDS))
def test_field_specs_list_the_world_file_keys(name: str) -> None:
    for option in FIELDS[name].options:
        assert option.world_key == f"{name}.{option.name}"


@pytest.mark.parametrize("name", sorted(FIELDS))
def test_every_option_is_a_keyword_of_the_builder(name: str) -> None:
    spec = field_spec(name)
    assert spec is FIELDS[name]
    keywords = inspect.signature(spec.load()).parameters
    assert {o.name for o in spec.options} <= set(keywords)
    # The defaults resolve to the declared ones and build the field.
    resolved = spec.resolve({})
    assert resolved == {o.name: o.default for o in spec.options}
    built = ml.field(name, ml.default_world())
    assert built.kind == name


def test_unknown_kind_lists_the_kinds() -> None:
    with pytest.raises(
        ParameterError, match=r"^kind: unknown field 'heat' \(allowed: potential, navigation\)$"
    ):
        field_spec("heat")


def test_potential_ranges_keep_the_arithmetic_finite() -> None:
    for option in POTENTIAL_OPTIONS:
        assert option.minimum is not None and option.maximum is not None
        assert option.minimum > 0 and math.isfinite(option.maximum)
        with pytest.raises(ParameterError, match="from 1e-06 to"):
            option.check(1e308)
    # kappa: a number from 1 to MAX_KAPPA or the word 'auto'.
    assert KAPPA.check("auto") == "auto" and KAPPA.check(2) == 2.0
    with pytest.raises(ParameterError, match=r"^kappa: "):
        KAPPA.check(0.5)
