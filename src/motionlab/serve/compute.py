"""What each API endpoint computes: the library's entry points, as plain JSON data.

Every function here takes plain data (a world-file mapping or text, option
values) and returns plain data, so that it can run in a worker process and
be timed in-process by ``benchmarks/serve.py``. This module is the one place
where the playground meets the library: the planners' specs, the option
checks and the JSON of a plan are read from the library's own code paths
(the same ones ``motionlab plan --json``, ``field`` and ``cspace`` use), not
rebuilt.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motionlab.errors import ParameterError, WorldError
from motionlab.fields.result import FieldFn
from motionlab.jsonable import to_jsonable
from motionlab.serve.limits import Limits, check_world_size, over
from motionlab.specs import check_box
from motionlab.worlds import World, world_from_dict, world_to_dict
from motionlab.worlds.io import parse_world_text

__all__ = [
    "PLANNER_SPECS",
    "check",
    "cspace",
    "field",
    "parse_world",
    "plan",
    "planner_specs",
    "rle",
]

FloatArray = NDArray[np.float64]

_TURN = {
    "name": "turn",
    "type": "choice",
    "default": "left",
    "choices": ["left", "right"],
    "help": "direction at a hit (left: obstacle on the robot's right)",
}


def _steps(default: int, unit: str) -> dict[str, Any]:
    return {
        "name": "max_steps",
        "type": "int",
        "default": default,
        "min": 1,
        "max": 100_000,
        "help": f"budget of {unit}; status max_steps when spent",
    }


# The planners' declared options, in the shape of ``motionlab planners --json``.
PLANNER_SPECS: tuple[dict[str, Any], ...] = (
    {
        "name": "bug1",
        "summary": "circumnavigate each obstacle, leave at its point closest to the goal",
        "budget_unit": "motion segments",
        "reference": "Lumelsky & Stepanov 1987, doi:10.1007/BF01840369",
        "options": [
            _TURN,
            {
                "name": "return_mode",
                "type": "choice",
                "default": "shorter",
                "choices": ["shorter", "reverse"],
                "help": "reach the leave point the shorter way round, or by turning back",
            },
            _steps(10_000, "motion segments"),
        ],
    },
    {
        "name": "bug2",
        "summary": "follow the m-line; leave an obstacle where the m-line is met closer",
        "budget_unit": "motion segments",
        "reference": "Lumelsky & Stepanov 1987, doi:10.1007/BF01840369",
        "options": [_TURN, _steps(10_000, "motion segments")],
    },
    {
        "name": "tangent-bug",
        "summary": "range sensor: motion to goal via tangents, boundary following",
        "budget_unit": "motion segments",
        "reference": "Kamon, Rivlin & Rimon 1998, doi:10.1177/027836499801700904",
        "options": [
            {
                "name": "sensor_range",
                "type": "float",
                "default": math.inf,
                "min": 0,
                "max": math.inf,
                "help": "sensor range R: 0 (contact), a number, or inf",
            },
            _TURN,
            _steps(10_000, "motion segments"),
        ],
    },
    {
        "name": "potential",
        "summary": "gradient descent on attractive + repulsive potential",
        "budget_unit": "descent steps",
        "reference": "Khatib 1986, doi:10.1177/027836498600500106",
        "options": [
            {"name": n, "type": "float", "default": None, "min": 0, "help": h}
            for n, h in (
                ("zeta", "attractive gain"),
                ("d_star", "quadratic/conic switch distance"),
                ("eta", "repulsive gain"),
                ("q_star", "repulsion range"),
            )
        ]
        + [_steps(5_000, "descent steps")],
    },
    {
        "name": "navigation",
        "summary": "descent on the sphere-world navigation function",
        "budget_unit": "descent steps",
        "reference": "Rimon & Koditschek 1992, doi:10.1109/70.163777",
        "options": [
            {
                "name": "kappa",
                "type": "float",
                "default": None,
                "min": 1,
                "max": 200,
                "help": "navigation function kappa >= 1, or 'auto'",
            },
            _steps(20_000, "descent steps"),
        ],
    },
    {
        "name": "shortest",
        "summary": "exact shortest path on the tangent visibility graph",
        "budget_unit": "graph edges checked",
        "reference": "Lozano-Perez & Wesley 1979, doi:10.1145/359156.359164",
        "options": [_steps(200_000, "graph edges checked")],
    },
)


def planner_specs() -> list[dict[str, Any]]:
    """Every planner's spec: name, summary, budget unit, reference, options."""
    return [to_jsonable(spec) for spec in PLANNER_SPECS]


def _spec(name: object) -> Mapping[str, Any]:
    for spec in PLANNER_SPECS:
        if spec["name"] == name:
            return spec
    allowed = ", ".join(s["name"] for s in PLANNER_SPECS)
    raise ParameterError(f"planner: unknown planner {name!r} (allowed: {allowed})")


def _number(value: object, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ParameterError(f"{where}: expected a number, got {value!r}")
    try:
        number = float(value)
    except ValueError:
        raise ParameterError(f"{where}: expected a number, got {value!r}") from None
    if math.isnan(number):
        raise ParameterError(f"{where}: expected a number, got {value!r}")
    return number


def _option(option: Mapping[str, Any], value: object, planner: str) -> object:
    """One option value checked against its declared type and range."""
    where = f"options.{option['name']}"
    if "choices" in option:
        if value not in option["choices"]:
            allowed = ", ".join(map(str, option["choices"]))
            raise ParameterError(f"{where}: must be one of {allowed}, got {value!r}")
        return value
    if option["name"] == "kappa" and value == "auto":
        return value
    number = _number(value, where)
    low, high = option.get("min"), option.get("max", math.inf)
    if low is not None and number < low:
        raise ParameterError(f"{where}: must be >= {low:g}, got {value!r}")
    if number > high or (math.isinf(number) and not math.isinf(high)):
        raise ParameterError(f"{where}: must be <= {high:g}, got {value!r}")
    if option["type"] == "int":
        if not number.is_integer():
            raise ParameterError(f"{where}: expected a whole number, got {value!r}")
        return int(number)
    return number


def planner_options(planner: str, options: object) -> dict[str, Any]:
    """``options`` checked against planner ``planner``'s spec; ``None`` values dropped."""
    spec = _spec(planner)
    if options is None:
        return {}
    if not isinstance(options, Mapping):
        raise ParameterError(f"options: expected a mapping, got {options!r}")
    declared = {o["name"]: o for o in spec["options"]}
    out: dict[str, Any] = {}
    for key, value in options.items():
        if key not in declared:
            allowed = ", ".join(declared) or "none"
            raise ParameterError(
                f"options.{key}: not an option of planner {planner!r} (allowed: {allowed})"
            )
        if value is not None and value != "":
            out[key] = _option(declared[key], value, planner)
    return out


def parse_world(data: object, limits: Limits | None = None) -> World:
    """A world from a world-file mapping or its YAML/JSON text (the files' safe loader).

    With ``limits``, the obstacle and vertex counts are checked before the
    world is built.
    """
    if isinstance(data, str):
        data = parse_world_text(data, "world")
    if data is None:
        raise WorldError("world: missing (a world-file mapping or its YAML text)")
    if limits is not None:
        check_world_size(data, limits)
    try:
        return world_from_dict(data)
    except WorldError as err:
        raise WorldError(f"world: {err}") from None


def check(world: object, limits: Limits | None = None) -> dict[str, Any]:
    """``motionlab check``'s verdict on a world, with the world as a mapping and as YAML."""
    import yaml

    from motionlab.cli.check import check_world

    parsed = parse_world(world, limits)
    summary = check_world(parsed, "world")
    data = world_to_dict(parsed)
    return {
        "valid": True,
        "summary": summary,
        "world": to_jsonable(data),
        "yaml": yaml.safe_dump(data, sort_keys=False),
    }


def plan(
    world: object, planner: str, options: object = None, limits: Limits | None = None
) -> dict[str, Any]:
    """Exactly what ``motionlab plan --json`` prints for this world, planner and options."""
    checked = planner_options(planner, options)
    steps = checked.get("max_steps")
    if limits is not None and steps is not None and steps > limits.max_steps:
        raise over("max_steps", steps, limits.max_steps)
    return _plan(parse_world(world, limits), planner, checked)


def _plan(world: World, planner: str, options: Mapping[str, Any]) -> dict[str, Any]:
    from motionlab.planners.registry import run_planner

    try:
        world.require_start_goal()
    except WorldError as err:
        raise WorldError(f"world: {err}") from None
    result = run_planner(planner, world, **options)
    data: dict[str, Any] = to_jsonable(result.to_dict())
    return data


def _region(region: object, world: World, margin: float) -> tuple[float, float, float, float]:
    from motionlab.fields.field import default_region

    if region is None:
        return default_region(world, margin)
    return check_box(region, "region")


def _float32(values: FloatArray) -> list[float | None]:
    """Grid values rounded to float32 precision, non-finite as ``None`` (JSON null)."""
    flat = np.asarray(values, dtype=np.float32).astype(float).ravel()
    return [float(v) if math.isfinite(v) else None for v in flat]


def field(
    world: object,
    kind: str = "potential",
    params: object = None,
    region: object = None,
    resolution: int = 100,
    arrows: int = 20,
    critical: bool = True,
    limits: Limits | None = None,
) -> dict[str, Any]:
    """A field's value grid, gradient arrows, critical points and the descent from the start.

    Parameters
    ----------
    world : mapping or str
    kind : {'potential', 'navigation'}
    params : mapping, optional
        ``zeta, d_star, eta, q_star`` (potential) or ``kappa`` (navigation).
    region : [xmin, ymin, xmax, ymax], optional
        Default: as ``motionlab field``'s (the boundary's box, else the
        obstacles' box grown by 2 Q*).
    resolution : int
        Grid points per axis of the value grid.
    arrows : int
        Gradient arrows per axis.
    critical : bool
        Search the critical points (the slow part); ``None`` in the result when not.

    Returns
    -------
    dict
        ``region, resolution, values`` (row-major, ``values[iy * resolution + ix]``,
        ``None`` off the free space), ``gradient: {points, directions}`` (unit
        vectors of ``-grad``), ``critical_points`` (``field --critical-points
        --json``), ``descent`` (``plan --json`` of the matching planner, or
        ``None`` without a start), ``params``.
    """
    from motionlab.fields.critical import find_critical_points

    parsed = parse_world(world, limits)
    planner = {"potential": "potential", "navigation": "navigation"}.get(kind)
    if planner is None:
        raise ParameterError(f"kind: must be one of potential, navigation, got {kind!r}")
    spec = {o["name"]: o for o in _spec(planner)["options"]}
    given = dict(params) if isinstance(params, Mapping) else {}
    if params is not None and not isinstance(params, Mapping):
        raise ParameterError(f"params: expected a mapping, got {params!r}")
    for key in given:
        if key not in spec or key == "max_steps":
            allowed = ", ".join(k for k in spec if k != "max_steps")
            raise ParameterError(f"params.{key}: not a parameter of kind {kind!r} ({allowed})")
    options = planner_options(planner, given)
    if options.get("kappa") == "auto":
        raise ParameterError("params.kappa: the field needs a number >= 1, not 'auto'")
    value: FieldFn
    gradient: FieldFn
    hessian: FieldFn
    if kind == "potential":
        from motionlab.fields.potential import PotentialField

        pot = PotentialField.from_world(parsed, **options)
        value, gradient, hessian = pot.value, pot.gradient, pot.hessian
        scale, margin, used = (
            pot.length_scale,
            2 * max(pot.q_star, default=pot.d_star),
            pot.parameters(),
        )
    else:
        from motionlab.fields.navigation import navigation_function

        nav = navigation_function(parsed, options.get("kappa"))
        # psi's gradient has phi's direction without underflowing (as the CLI's).
        value, gradient, hessian = nav.value, nav.psi_gradient, nav.psi_hessian
        scale, margin, used = nav.length_scale(), 0.0, {"kappa": nav.kappa}
    box = _region(region, parsed, margin)
    n = int(resolution)
    xs = np.linspace(box[0], box[2], n)
    ys = np.linspace(box[1], box[3], n)
    grid = np.stack(np.meshgrid(xs, ys), axis=-1)
    free = parsed.clearance(grid) > 0
    with np.errstate(all="ignore"):
        values = np.where(free, value(grid), np.nan)
    m = int(arrows)
    ax = np.linspace(box[0], box[2], m + 2)[1:-1]
    ay = np.linspace(box[1], box[3], m + 2)[1:-1]
    points = np.stack(np.meshgrid(ax, ay), axis=-1).reshape(-1, 2)
    points = points[parsed.clearance(points) > 0]
    with np.errstate(all="ignore"):
        g = -np.asarray(gradient(points))
        norm = np.linalg.norm(g, axis=-1, keepdims=True)
        directions = np.where(norm > 0, g / norm, 0.0)
    critical_points: list[Any] | None = None
    if critical and kind == "navigation":
        from motionlab.fields.navigation import navigation_critical_points

        morse = navigation_critical_points(parsed, options.get("kappa"), region=box)
        critical_points = [c.to_dict() for c in morse.points]
    elif critical:

        def is_free(pts: FloatArray) -> NDArray[np.bool_]:
            return np.asarray(parsed.clearance(pts) > 0)

        found = find_critical_points(value, gradient, hessian, box, is_free, scale)
        critical_points = [c.to_dict() for c in found]
    descent = None
    if parsed.start is not None and parsed.goal is not None:
        descent = _plan(parsed, planner, options)
    return {
        "kind": kind,
        "region": list(box),
        "resolution": n,
        "values": _float32(values),
        "gradient": {"points": points.tolist(), "directions": directions.tolist()},
        "critical_points": to_jsonable(critical_points),
        "descent": descent,
        "params": to_jsonable(dict(used)),
    }


def rle(values: NDArray[np.integer[Any]]) -> list[int]:
    """Run-length code of a flat integer array: ``[value, count, value, count, ...]``.

    Examples
    --------
    >>> rle(np.array([0, 0, 3, 3, 3, 1]))
    [0, 2, 3, 3, 1, 1]
    """
    flat = np.asarray(values).ravel()
    if flat.size == 0:
        return []
    starts = np.flatnonzero(np.r_[True, flat[1:] != flat[:-1]])
    counts = np.diff(np.r_[starts, flat.size])
    return np.column_stack([flat[starts], counts]).ravel().astype(int).tolist()


def cspace(
    world: object, resolution: int = 256, path: bool = True, limits: Limits | None = None
) -> dict[str, Any]:
    """The arm's C-space: ``motionlab cspace --json`` plus the raster and the torus path.

    Returns
    -------
    dict
        ``cspace --json``'s keys (``resolution, free_fraction, components,
        obstacles``), ``arm`` (base, links, start, goal), ``labels`` (the
        component label of each cell, 0 on C-obstacles, row-major
        ``[i1, i2]``, run-length coded by :func:`rle`), ``owner`` (for each
        cell the first wall in collision as its index in ``obstacles`` plus
        one, 0 when free, run-length coded) and ``path`` (``cspace --path
        --json``'s ``path``, or ``None`` without arm start and goal).
    """
    from motionlab.cspace.arm import require_arm
    from motionlab.cspace.intervals import check_arm_configurations
    from motionlab.cspace.raster import cspace_map

    parsed = parse_world(world, limits)
    arm = require_arm(parsed)
    try:
        check_arm_configurations(parsed)
    except WorldError as err:
        raise WorldError(f"world: {err}") from None
    cmap = cspace_map(parsed, resolution)
    masks = np.asarray(cmap.masks)
    owner = np.where(masks.any(axis=0), masks.argmax(axis=0) + 1, 0) if len(masks) else None
    out: dict[str, Any] = to_jsonable(cmap.to_dict())
    out["arm"] = {
        "base": list(arm.base),
        "links": list(arm.links),
        "start": None if arm.start is None else list(arm.start),
        "goal": None if arm.goal is None else list(arm.goal),
    }
    out["labels"] = rle(cmap.labels)
    out["owner"] = rle(owner) if owner is not None else rle(np.zeros(cmap.labels.size, int))
    out["path"] = None
    if path and arm.start is not None and arm.goal is not None:
        from motionlab.cli.cspace import path_json
        from motionlab.cspace.path import torus_path

        result = torus_path(parsed, resolution=cmap.resolution)
        out["path"] = to_jsonable(path_json(result))
    return out
