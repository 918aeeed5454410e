"""The declared specs and the one parameter validator (motionlab.specs)."""

from __future__ import annotations

import inspect
import math

import numpy as np
import pytest

from motionlab.errors import ParameterError, WorldError
from motionlab.fields.registry import KAPPA, POTENTIAL_OPTIONS
from motionlab.planners.registry import PLANNERS
from motionlab.specs import OptionSpec, check_box, check_choice, check_number, check_whole


def test_numpy_numbers_are_accepted_and_bools_and_strings_refused() -> None:
    assert check_whole(np.int64(10), "max_steps", minimum=1) == 10
    assert isinstance(check_whole(np.int32(3), "max_steps", minimum=1), int)
    assert check_number(np.float32(0.5), "zeta", minimum=0, min_exclusive=True) == 0.5
    assert check_number(np.int64(2), "zeta") == 2.0
    for bad in (True, "3", None, 2.5, float("nan")):
        with pytest.raises(ParameterError, match=r"^max_steps: .*whole number >= 1, got "):
            check_whole(bad, "max_steps", minimum=1)
    for bad in (False, "1", None, [1.0]):
        with pytest.raises(ParameterError, match=r"^zeta: expected a finite number > 0, got "):
            check_number(bad, "zeta", minimum=0, min_exclusive=True)


def test_a_box_is_xmin_ymin_xmax_ymax_as_shapely_bounds() -> None:
    import shapely

    import motionlab as ml

    # One order everywhere: a shape's bounds, shapely's, World.bounds and a field's
    # default region are all (xmin, ymin, xmax, ymax), and check_box takes them as they are.
    square = ml.Polygon([(1, -2), (4, -2), (4, 5), (1, 5)])
    assert square.bounds() == shapely.box(1, -2, 4, 5).bounds == (1.0, -2.0, 4.0, 5.0)
    assert check_box(square.bounds()) == (1.0, -2.0, 4.0, 5.0)
    world = ml.World(obstacles=[square], boundary=ml.BoxBoundary([-3, -6], [9, 8]), goal=(0, 0))
    assert ml.field("potential", world).region == world.bounds() == (-3.0, -6.0, 9.0, 8.0)
    assert check_box(np.array([0, -1, np.float32(2), 1])) == (0.0, -1.0, 2.0, 1.0)
    for bad in ("0,0,1,1", [0, 0, 1], [0, 0, True, 1], [0, 0, "1", 1], None):
        with pytest.raises(ParameterError, match=r"^region: expected "):
            check_box(bad)
    # (xmin, xmax, ymin, ymax) read in this order is empty: refused, naming the order.
    with pytest.raises(
        ParameterError, match=r"^box: need xmin < xmax and ymin < ymax in \(xmin, ymin"
    ):
        check_box((0, 1, 0, 1), "box")
    with pytest.raises(ParameterError, match=r"^region: must be a finite number"):
        check_box((0, 0, math.inf, 1))


def test_messages_state_the_range() -> None:
    with pytest.raises(
        ParameterError, match=r"^kappa: must be a number from 1 to 1e\+06, got 0.5$"
    ):
        check_number(0.5, "kappa", minimum=1, maximum=1e6)
    with pytest.raises(ParameterError, match=r"finite number or 'inf', >= 0, got nan"):
        check_number(math.nan, "sensor_range", minimum=0, maximum=math.inf)
    assert check_number(math.inf, "sensor_range", minimum=0, maximum=math.inf) == math.inf
    with pytest.raises(ParameterError, match=r"must be a finite number > 0, got inf"):
        check_number(math.inf, "tol", minimum=0, min_exclusive=True)
    with pytest.raises(WorldError, match=r"^potential.zeta: "):
        check_number(0, "potential.zeta", minimum=1e-6, error=WorldError)
    with pytest.raises(ParameterError, match=r"^turn: expected one of 'left', 'right', got 'up'$"):
        check_choice("up", "turn", ("left", "right"))


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_every_option_is_a_keyword_of_the_function_with_the_same_default(name: str) -> None:
    spec = PLANNERS[name]
    parameters = inspect.signature(spec.load()).parameters
    names = [o.name for o in spec.options]
    assert len(set(names)) == len(names) and "max_steps" in names
    for option in spec.options:
        p = parameters[option.name]
        assert p.kind is inspect.Parameter.KEYWORD_ONLY, option.name
        assert p.default == option.default, option.name
        # The default passes the option's own check.
        assert option.check(option.default) == option.default
    # Nothing the function takes is missing from the spec.
    keywords = {n for n, p in parameters.items() if p.kind is inspect.Parameter.KEYWORD_ONLY}
    assert keywords == set(names)


def test_option_to_dict_has_the_documented_shape() -> None:
    for spec in PLANNERS.values():
        data = spec.to_dict()
        assert {"name", "summary", "budget_unit", "reference", "options"} <= set(data)
        assert "doi:" in data["reference"]
        for option in data["options"]:
            assert {"name", "type", "default", "help"} <= set(option)
            assert option["type"] in ("int", "float", "choice")
            if option["type"] == "choice":
                assert option["default"] in option["choices"]
            else:
                assert "min" in option


def test_parse_reads_words_infinity_and_whole_numbers() -> None:
    sensor = PLANNERS["tangent-bug"].option("sensor_range")
    steps = PLANNERS["tangent-bug"].option("max_steps")
    assert sensor is not None and steps is not None
    assert sensor.parse("inf") == math.inf and sensor.parse("2") == 2.0
    assert steps.parse("1e3") == 1000 and isinstance(steps.parse("1e3"), int)
    assert KAPPA.parse(" AUTO ") == "auto" and KAPPA.parse("3") == 3.0
    with pytest.raises(ParameterError, match=r"^--max-steps: .*whole number >= 1, got '2.5'$"):
        steps.parse("2.5")
    with pytest.raises(ParameterError, match=r"^--kappa: .* or 'auto', got 'x'$"):
        KAPPA.parse("x")


def test_per_obstacle_options_take_one_number_or_a_sequence() -> None:
    eta = next(o for o in POTENTIAL_OPTIONS if o.name == "eta")
    assert eta.check([1, np.float64(2.0)]) == (1.0, 2.0)
    with pytest.raises(ParameterError, match=r"^eta\[1\]: "):
        eta.check([1.0, -1.0])
    plain = OptionSpec("x", "float", 1.0, "help", minimum=0.0)
    with pytest.raises(ParameterError):
        plain.check([1.0])
