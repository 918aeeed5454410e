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
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import NDArray

from motionlab.errors import ParameterError, WorldError
from motionlab.fields.result import FieldFn
from motionlab.jsonable import to_jsonable
from motionlab.serve.limits import Limits, check_world_size, over
from motionlab.specs import check_box
from motionlab.worlds import World, world_from_dict, world_to_dict
from motionlab.worlds.io import parse_world_text

if TYPE_CHECKING:
    from motionlab.fields.navigation import NavigationFunction
    from motionlab.fields.star.star_navigation import StarNavigationFunction

__all__ = [
    "check",
    "cspace",
    "field",
    "parse_world",
    "plan",
    "planner_specs",
    "rle",
]

FloatArray = NDArray[np.float64]


def planner_specs() -> list[dict[str, Any]]:
    """Every planner's spec, exactly the list ``motionlab planners --json`` prints.

    Returns
    -------
    list of dict
        ``{name, summary, budget_unit, reference, space, pictures, options}``
        per planner, from :data:`motionlab.planners.registry.PLANNERS`.
    """
    from motionlab.planners.registry import planner_specs_json

    return planner_specs_json()


def planner_options(planner: str, options: object) -> dict[str, Any]:
    """``options`` checked against planner ``planner``'s declared spec; empty values dropped.

    The checks are the spec's own (:meth:`motionlab.specs.OptionSpec.check`,
    or :meth:`~motionlab.specs.OptionSpec.parse` for text such as ``"inf"``
    or ``"auto"`` from a form field), so a value the library refuses is
    refused here with the library's message, named ``options.<name>``.

    Parameters
    ----------
    planner : str
        A registry name.
    options : mapping or None
        Option values by name; ``None`` or ``""`` leaves an option at its default.

    Returns
    -------
    dict
        The given options, checked and normalised.
    """
    from motionlab.planners.registry import planner_spec

    spec = planner_spec(planner)
    if options is None:
        return {}
    if not isinstance(options, Mapping):
        raise ParameterError(f"options: expected a mapping, got {options!r}")
    out: dict[str, Any] = {}
    for key, value in options.items():
        option = spec.option(key) if isinstance(key, str) else None
        if option is None:
            allowed = ", ".join(o.name for o in spec.options) or "none"
            raise ParameterError(
                f"options.{key}: not an option of planner {planner!r} (allowed: {allowed})"
            )
        if value is None or value == "":
            continue
        label = f"options.{key}"
        out[key] = (
            option.parse(value, label)
            if isinstance(value, str) and option.type != "choice"
            else option.check(value, label, required=True)
        )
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
    data: dict[str, Any] = result.to_dict()  # JSON-ready already: not walked a second time
    return data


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
    from motionlab.fields.field import critical_points as find_critical_points
    from motionlab.fields.field import field as build_field
    from motionlab.fields.registry import field_spec

    parsed = parse_world(world, limits)
    # The field's parameters are its spec's; the descent is the planner of the same name.
    declared = [o.name for o in field_spec(kind).options]
    planner = kind
    given = dict(params) if isinstance(params, Mapping) else {}
    if params is not None and not isinstance(params, Mapping):
        raise ParameterError(f"params: expected a mapping, got {params!r}")
    for key in given:
        if key not in declared:
            allowed = ", ".join(declared)
            raise ParameterError(f"params.{key}: not a parameter of kind {kind!r} ({allowed})")
    options = planner_options(planner, given)
    if options.get("kappa") == "auto":
        raise ParameterError("params.kappa: the field needs a number >= 1, not 'auto'")
    fld = build_field(kind, parsed, **{k: v for k, v in options.items() if k in declared})
    value = fld.value
    gradient: FieldFn = fld.gradient
    if kind == "navigation":
        # psi's gradient has phi's direction without underflowing (as the CLI's);
        # the sphere-world and the star-world functions both have it.
        nav = cast("NavigationFunction | StarNavigationFunction", fld.implementation)
        gradient = nav.psi_gradient
    used = {k: v for k, v in fld.parameters().items() if v is not None}
    box = fld.region if region is None else check_box(region, "region")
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
    if critical:
        critical_points = [c.to_dict() for c in find_critical_points(fld, box)]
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
