"""World files (YAML or JSON, the same keys) and the problem set's circle syntax.

The schema is DESIGN.md section 6. Every problem is reported as one
:class:`~motionlab.errors.WorldError` line naming the file, the field, the
value and what is allowed; unknown keys name the nearest valid key.
"""

from __future__ import annotations

import ast
import difflib
import json
import re
from collections.abc import Callable, Hashable, Mapping
from functools import partial
from pathlib import Path
from typing import Any, TypeVar

import yaml

from motionlab.errors import ParameterError, WorldError
from motionlab.geometry.shapes import Circle, Polygon, Shape, as_point
from motionlab.worlds.world import (
    Boundary,
    BoxBoundary,
    DiskBoundary,
    NavigationParams,
    PolygonBoundary,
    PotentialParams,
    RRArm,
    World,
    check_world,
)

__all__ = [
    "default_world",
    "load_world",
    "loads_world",
    "parse_circles",
    "parse_world_text",
    "save_world",
    "world_from_dict",
    "world_to_dict",
]

T = TypeVar("T")

TOP_KEYS = ("name", "boundary", "start", "goal", "obstacles", "potential", "navigation", "arm")

PROBLEM4_CIRCLES = "[((-7,2),2), ((0,-5),3), ((4,1),4)]"

SUFFIXES = (".yaml", ".yml", ".json")


# The deepest a world file nests containers: the top mapping, obstacles,
# an obstacle, its polygon, holes, a ring, a point (7); anything far deeper
# is refused before a parser or the loader recurses into it.
MAX_NESTING = 32


def _nesting_error(line: int | None = None, column: int | None = None) -> WorldError:
    at = "" if line is None else f" at line {line}, column {column}"
    return WorldError(
        f"nested deeper than {MAX_NESTING} levels{at} "
        "(a world file needs at most 7: world, obstacles, obstacle, polygon, holes, ring, point)"
    )


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader with YAML 1.2 core-schema scalars, no duplicate keys
    and a nesting limit.

    PyYAML follows YAML 1.1, where ``1e-3`` and ``0o7`` are strings, ``010``
    is 8, ``1:30`` is 90 and ``yes`` is true; YAML 1.2 (and JSON, for the
    forms JSON has) read ``1e-3`` as a float, ``0o7`` as 7, ``010`` as 10 and
    ``yes`` as a string, and so do users. The implicit resolvers are those
    of the YAML 1.2 core schema (null, bool, int, float), plus ``<<`` merge
    keys. A key given twice in one mapping is refused, naming it, instead of
    the last one silently winning; nesting deeper than :data:`MAX_NESTING`
    is refused before the composer recurses into it.

    References
    ----------
    YAML Ain't Markup Language version 1.2.2, section 10.3 (core schema),
    https://yaml.org/spec/1.2.2/#103-core-schema
    """

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        self._depth += 1
        try:
            if self._depth > MAX_NESTING:
                mark = self.peek_event().start_mark
                raise _nesting_error(mark.line + 1, mark.column + 1)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node: Any, deep: bool = False) -> Any:
        if isinstance(node, yaml.MappingNode):
            seen: set[Any] = set()
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue
                key = self.construct_object(key_node, deep=True)
                if isinstance(key, Hashable) and key in seen:
                    mark = key_node.start_mark
                    raise WorldError(
                        f"duplicate key {key!r} at line {mark.line + 1}, column {mark.column + 1} "
                        "(each key may appear once in a mapping)"
                    )
                if isinstance(key, Hashable):
                    seen.add(key)
        return super().construct_mapping(node, deep=deep)


def _yaml_int(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> int:
    """A YAML 1.2 core integer: decimal (``010`` is 10), ``0o`` octal or ``0x`` hex."""
    text = str(loader.construct_scalar(node))
    base = {"0o": 8, "0x": 16}.get(text[:2], 10)
    return int(text if base == 10 else text[2:], base)


_CORE_SCHEMA: tuple[tuple[str, str, str], ...] = (
    ("null", r"^(?:~|null|Null|NULL|)$", "~nN"),
    ("bool", r"^(?:true|True|TRUE|false|False|FALSE)$", "tTfF"),
    ("int", r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$", "-+0123456789"),
    (
        "float",
        r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
        r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$",
        "-+0123456789.",
    ),
    ("merge", r"^(?:<<)$", "<"),
)
# Start from no implicit resolvers (PyYAML's are YAML 1.1's): only the core schema's.
_Loader.yaml_implicit_resolvers = {}
for _tag, _pattern, _first in _CORE_SCHEMA:
    _Loader.add_implicit_resolver(f"tag:yaml.org,2002:{_tag}", re.compile(_pattern), list(_first))
# The empty scalar (a key with no value) is null, as in PyYAML.
_Loader.add_implicit_resolver("tag:yaml.org,2002:null", re.compile(r"^$"), [""])
_Loader.add_constructor("tag:yaml.org,2002:int", _yaml_int)


class _Dumper(yaml.SafeDumper):
    """PyYAML's safe dumper quoting by the loader's (YAML 1.2) rules.

    A string that YAML 1.2 reads as a number (a name ``"1e3"`` or ``"0o7"``)
    is quoted, so that :func:`save_world` and :func:`load_world` round-trip.
    """


_Dumper.yaml_implicit_resolvers = _Loader.yaml_implicit_resolvers

# A JSON string (escapes included): brackets inside it do not nest.
_JSON_STRING = re.compile(r'"(?:[^"\\]|\\.)*"', re.DOTALL)


def _check_json_nesting(text: str) -> None:
    """Refuse JSON nested deeper than :data:`MAX_NESTING` before parsing it.

    Python's JSON parser recurses once per level and fails with a
    ``RecursionError`` near a thousand; the depth is counted here over the
    brackets outside strings instead.
    """
    blanked = _JSON_STRING.sub(lambda m: " " * len(m.group()), text)
    depth = 0
    for match in re.finditer(r"[\[\]{}]", blanked):
        depth += 1 if match.group() in "[{" else -1
        if depth > MAX_NESTING:
            line = text.count("\n", 0, match.start()) + 1
            column = match.start() - (text.rfind("\n", 0, match.start()) + 1) + 1
            raise _nesting_error(line, column)


def _json_object(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """A JSON object, refusing a key given twice (JSON itself leaves that open)."""
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise WorldError(f"duplicate key {key!r} (each key may appear once in an object)")
        out[key] = value
    return out


def _check_nesting(data: object) -> None:
    """Refuse data nested deeper than :data:`MAX_NESTING`, level by level.

    Containers are visited once per level (shared ones, as YAML aliases make,
    are not walked twice), so the check costs at most :data:`MAX_NESTING`
    passes over the distinct containers and never recurses.
    """
    level: list[object] = [data]
    for _ in range(MAX_NESTING):
        children: dict[int, object] = {}
        for item in level:
            values = item.values() if isinstance(item, Mapping) else item
            for child in values:  # type: ignore[attr-defined]
                if isinstance(child, (Mapping, list, tuple)):
                    children[id(child)] = child
        if not children:
            return
        level = list(children.values())
    raise WorldError(f"world: {_nesting_error()}")


def _check_keys(mapping: Mapping[str, Any], allowed: tuple[str, ...], where: str) -> None:
    for key in mapping:
        if key not in allowed:
            near = difflib.get_close_matches(str(key), allowed, n=1)
            hint = f"; did you mean '{near[0]}'?" if near else ""
            raise WorldError(f"{where}: unknown key '{key}'{hint} (allowed: {', '.join(allowed)})")


def _mapping(value: object, where: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise WorldError(f"{where}: expected a mapping, got {value!r}")
    return value


def _field(where: str, build: Callable[[], T]) -> T:
    """Run ``build``, prefixing any :class:`WorldError` with the field path."""
    try:
        return build()
    except WorldError as err:
        message = str(err)
        # Messages that already start with the field path are not prefixed twice.
        head = where.split(".")[0]
        if message.startswith((f"{head}.", f"{head}:")):
            raise WorldError(message) from None
        raise WorldError(f"{where}: {message}") from None
    except TypeError as err:
        raise WorldError(f"{where}: {err}") from None


def _shape_from_dict(entry: object, where: str) -> Shape:
    data = _mapping(entry, where)
    if len(data) != 1:
        raise WorldError(
            f"{where}: expected exactly one of 'circle' or 'polygon', got {list(data)}"
        )
    _check_keys(data, ("circle", "polygon"), where)
    if "circle" in data:
        circle = _mapping(data["circle"], f"{where}.circle")
        _check_keys(circle, ("center", "radius"), f"{where}.circle")
        for key in ("center", "radius"):
            if key not in circle:
                raise WorldError(f"{where}.circle: missing '{key}'")
        return _field(f"{where}.circle", lambda: Circle(circle["center"], circle["radius"]))
    poly = data["polygon"]
    if isinstance(poly, Mapping):
        _check_keys(poly, ("shell", "holes"), f"{where}.polygon")
        if "shell" not in poly:
            raise WorldError(f"{where}.polygon: missing 'shell'")
        holes = poly.get("holes") or []
        if not isinstance(holes, list):
            raise WorldError(f"{where}.polygon.holes: expected a list of rings, got {holes!r}")
        return _field(f"{where}.polygon", lambda: Polygon(poly["shell"], holes))
    return _field(f"{where}.polygon", lambda: Polygon(poly))


def _boundary_from_dict(entry: object) -> Boundary | None:
    if entry is None:
        return None
    data = _mapping(entry, "boundary")
    if len(data) != 1:
        raise WorldError(
            f"boundary: expected exactly one of 'circle', 'box', 'polygon', got {list(data)}"
        )
    _check_keys(data, ("circle", "box", "polygon"), "boundary")
    if "circle" in data:
        circle = _mapping(data["circle"], "boundary.circle")
        _check_keys(circle, ("center", "radius"), "boundary.circle")
        if "radius" not in circle:
            raise WorldError("boundary.circle: missing 'radius'")
        return _field(
            "boundary", lambda: DiskBoundary(circle.get("center", (0, 0)), circle["radius"])
        )
    if "box" in data:
        box = _mapping(data["box"], "boundary.box")
        _check_keys(box, ("min", "max"), "boundary.box")
        for key in ("min", "max"):
            if key not in box:
                raise WorldError(f"boundary.box: missing '{key}'")
        return _field("boundary", lambda: BoxBoundary(box["min"], box["max"]))
    return PolygonBoundary(data["polygon"])


def _params(entry: object, where: str, cls: Callable[..., T], keys: tuple[str, ...]) -> T | None:
    if entry is None:
        return None
    data = _mapping(entry, where)
    _check_keys(data, keys, where)
    values = {k: (tuple(v) if isinstance(v, list) else v) for k, v in data.items()}
    return cls(**values)


def _navigation(entry: object) -> NavigationParams | None:
    if entry is None:
        return None
    data = _mapping(entry, "navigation")
    _check_keys(data, ("kappa", "lam", "trees"), "navigation")
    kappa = data.get("kappa", 1.0)
    lam = data.get("lam")
    return NavigationParams(
        None if kappa == "auto" else kappa,
        None if lam == "auto" else lam,
        _trees(data.get("trees", {})),
    )


def _trees(entry: object) -> tuple[tuple[int, tuple[tuple[tuple[float, float], ...], ...]], ...]:
    """``navigation.trees``: obstacle index -> list of star pieces (rings of points)."""
    data = _mapping(entry, "navigation.trees")
    out = []
    for key, pieces in data.items():
        where = f"navigation.trees[{key!r}]"
        index = int(key) if isinstance(key, str) and key.isdigit() else key
        if isinstance(index, bool) or not isinstance(index, int) or index < 0:
            raise WorldError(f"{where}: expected an obstacle index (a whole number >= 0)")
        if not isinstance(pieces, list) or len(pieces) < 2:
            raise WorldError(f"{where}: expected a list of at least 2 pieces (rings of points)")
        rings = []
        for k, ring in enumerate(pieces):
            try:
                pts = tuple((float(p[0]), float(p[1])) for p in ring if len(p) == 2)
            except (TypeError, ValueError):
                pts = ()
            if len(pts) < 3 or len(pts) != len(ring):
                raise WorldError(f"{where}[{k}]: expected a ring of at least 3 [x, y] points")
            rings.append(pts)
        out.append((index, tuple(rings)))
    return tuple(sorted(out))


def _arm(entry: object) -> RRArm | None:
    if entry is None:
        return None
    data = _mapping(entry, "arm")
    _check_keys(data, ("base", "links", "width", "start", "goal"), "arm")
    values: dict[str, Any] = {k: (tuple(v) if isinstance(v, list) else v) for k, v in data.items()}
    return RRArm(**values)


def world_from_dict(data: object) -> World:
    """Build a validated :class:`World` from a world-file mapping.

    Parameters
    ----------
    data : mapping
        Keys as in DESIGN.md section 6.

    Returns
    -------
    World
        The validated world.

    Raises
    ------
    WorldError
        Naming the field, the value and the rule broken.
    """
    top = _mapping(data, "world")
    _check_nesting(top)
    _check_keys(top, TOP_KEYS, "world")
    obstacles_raw = top.get("obstacles") or []
    if not isinstance(obstacles_raw, list):
        raise WorldError(f"obstacles: expected a list, got {obstacles_raw!r}")
    obstacles = tuple(_shape_from_dict(o, f"obstacles[{i}]") for i, o in enumerate(obstacles_raw))
    name = top.get("name")
    if name is not None and not isinstance(name, str):
        raise WorldError(f"name: expected a string, got {name!r}")
    return World(
        obstacles=obstacles,
        boundary=_boundary_from_dict(top.get("boundary")),
        start=None if top.get("start") is None else as_point(top["start"], "start"),
        goal=None if top.get("goal") is None else as_point(top["goal"], "goal"),
        potential=_field(
            "potential",
            lambda: _params(
                top.get("potential"),
                "potential",
                PotentialParams,
                ("zeta", "d_star", "eta", "q_star"),
            ),
        ),
        navigation=_field("navigation", lambda: _navigation(top.get("navigation"))),
        arm=_arm(top.get("arm")),
        name=name,
    )


def _shape_to_dict(shape: Shape) -> dict[str, Any]:
    if isinstance(shape, Circle):
        return {"circle": {"center": list(shape.center), "radius": shape.radius}}
    shell = [list(v) for v in shape.vertices]
    if not shape.holes:
        return {"polygon": shell}
    holes = [[list(v) for v in hole] for hole in shape.holes]
    return {"polygon": {"shell": shell, "holes": holes}}


def world_to_dict(world: World) -> dict[str, Any]:
    """The world-file mapping of ``world`` (inverse of :func:`world_from_dict`).

    Parameters
    ----------
    world : World
        Any world.

    Returns
    -------
    dict
        Plain data with the keys of a world file (lists, numbers, strings).
    """
    check_world(world)
    out: dict[str, Any] = {}
    if world.name is not None:
        out["name"] = world.name
    b = world.boundary
    if isinstance(b, DiskBoundary):
        out["boundary"] = {"circle": {"center": list(b.center), "radius": b.radius}}
    elif isinstance(b, BoxBoundary):
        out["boundary"] = {"box": {"min": list(b.min), "max": list(b.max)}}
    elif isinstance(b, PolygonBoundary):
        out["boundary"] = {"polygon": [list(v) for v in b.vertices]}
    if world.start is not None:
        out["start"] = list(world.start)
    if world.goal is not None:
        out["goal"] = list(world.goal)
    out["obstacles"] = [_shape_to_dict(o) for o in world.obstacles]
    if world.potential is not None:
        p = world.potential
        out["potential"] = {
            "zeta": p.zeta,
            "d_star": p.d_star,
            "eta": list(p.eta) if isinstance(p.eta, tuple) else p.eta,
            "q_star": list(p.q_star) if isinstance(p.q_star, tuple) else p.q_star,
        }
    if world.navigation is not None:
        kappa = world.navigation.kappa
        out["navigation"] = {"kappa": "auto" if kappa is None else kappa}
        if world.navigation.lam is not None:
            out["navigation"]["lam"] = world.navigation.lam
        if world.navigation.trees:
            out["navigation"]["trees"] = {
                i: [[list(p) for p in ring] for ring in rings]
                for i, rings in world.navigation.trees
            }
    if world.arm is not None:
        arm = world.arm
        arm_dict: dict[str, Any] = {"base": list(arm.base), "links": list(arm.links)}
        if arm.width:
            arm_dict["width"] = arm.width
        if arm.start is not None:
            arm_dict["start"] = list(arm.start)
        if arm.goal is not None:
            arm_dict["goal"] = list(arm.goal)
        out["arm"] = arm_dict
    return out


def load_world(path: str | Path) -> World:
    """Read and validate a world file (``.yaml``, ``.yml`` or ``.json``).

    YAML is read by the YAML 1.2 core schema (``1e-3`` is a float, ``0o7`` is
    7, ``yes`` is text), as JSON is; a key given twice is refused, a UTF-8
    byte-order mark read past, nesting beyond :data:`MAX_NESTING` refused.

    Parameters
    ----------
    path : str or pathlib.Path
        The world file.

    Returns
    -------
    World
        The validated world.

    Raises
    ------
    WorldError
        ``"<file>: <field>: <problem>"`` for a missing, empty, unparsable or
        invalid file.
    """
    path = _as_path(path, "world file")
    if path.suffix.lower() not in SUFFIXES and not path.is_dir():
        raise WorldError(
            f"{path}: unknown file type {path.suffix or '(no suffix)'!r}; "
            f"a world file ends in {', '.join(SUFFIXES)}"
        )
    try:
        # utf-8-sig: a byte-order mark, as some editors write, is read past
        # in YAML and JSON alike.
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise WorldError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise WorldError(
            f"{path}: is a directory, expected a world file (.yaml or .json)"
        ) from None
    except (OSError, UnicodeDecodeError) as err:
        raise WorldError(f"{path}: cannot read: {err}") from None
    return loads_world(text, str(path), json_only=path.suffix.lower() == ".json")


def loads_world(text: str, source: str = "world", *, json_only: bool = False) -> World:
    """Parse and validate a world from the text of a world file (YAML or JSON).

    The same safe loader as :func:`load_world` (PyYAML's ``SafeLoader`` with
    YAML 1.2 floats; JSON is YAML too), for text that comes from elsewhere
    than a file, such as the playground's paste box.

    Parameters
    ----------
    text : str
    source : str
        Named at the start of every message (a file name, or ``"world"``).
    json_only : bool
        Parse as JSON, not YAML.

    Returns
    -------
    World
        The validated world.

    Raises
    ------
    WorldError
        ``"<source>: <field>: <problem>"`` for empty, unparsable or invalid text.
    """
    data = parse_world_text(text, source, json_only=json_only)
    try:
        world = world_from_dict(data)
    except WorldError as err:
        raise WorldError(f"{source}: {err}") from None
    return world


def parse_world_text(text: str, source: str = "world", *, json_only: bool = False) -> object:
    """The data of a world file's text, read with the safe loader; not yet validated.

    Raises
    ------
    WorldError
        ``"<source>: ..."`` for empty or unparsable text.
    """
    if not text.strip():
        raise WorldError(f"{source}: file is empty; expected a world (YAML or JSON mapping)")
    try:
        if json_only:
            _check_json_nesting(text)
            return json.loads(text, object_pairs_hook=_json_object)
        return yaml.load(text, _Loader)
    except WorldError as err:
        raise WorldError(f"{source}: {err}") from None
    except json.JSONDecodeError as err:
        raise WorldError(
            f"{source}: not valid JSON at line {err.lineno}, column {err.colno}: {err.msg}"
        ) from None
    except yaml.YAMLError as err:
        raise WorldError(f"{source}: not valid YAML{_yaml_detail(err)}") from None


def _as_path(path: object, what: str) -> Path:
    """``path`` as a :class:`~pathlib.Path`, or :class:`ParameterError` for a non-path."""
    if isinstance(path, Path):
        return path
    if isinstance(path, str) or hasattr(path, "__fspath__"):
        return Path(path)
    raise ParameterError(f"{what}: expected a file name (str or Path), got {path!r}")


def _yaml_detail(err: yaml.YAMLError) -> str:
    """Where and what went wrong in a YAML parse, on one line."""
    mark = getattr(err, "problem_mark", None)
    problem = getattr(err, "problem", None) or " ".join(str(err).split())
    where = "" if mark is None else f" at line {mark.line + 1}, column {mark.column + 1}"
    return f"{where}: {problem}"


def save_world(world: World, path: str | Path) -> None:
    """Write ``world`` as YAML or JSON (by the file's suffix: .yaml, .yml or .json).

    Parameters
    ----------
    world : World
        The world to write; :func:`load_world` reads it back equal.
    path : str or pathlib.Path
        The file; its suffix chooses the format.

    Raises
    ------
    WorldError
        For another suffix.
    """
    check_world(world)
    path = _as_path(path, "world file")
    if path.suffix.lower() not in SUFFIXES:
        raise WorldError(f"{path}: a world file ends in {', '.join(SUFFIXES)}")
    data = world_to_dict(world)
    if path.suffix.lower() == ".json":
        path.write_text(json.dumps(data, indent=2, allow_nan=False) + "\n", encoding="utf-8")
    else:
        path.write_text(yaml.dump(data, Dumper=_Dumper, sort_keys=False), encoding="utf-8")


def parse_circles(text: str) -> tuple[Circle, ...]:
    """Parse the problem set's obstacle syntax, a list of ``((x, y), r)``.

    Uses :func:`ast.literal_eval` (a literal parser, never ``eval``).

    Parameters
    ----------
    text : str
        The list, as in ``"[((-7,2),2), ((0,-5),3)]"``; one ``((x, y), r)``
        alone is a list of one.

    Returns
    -------
    tuple of Circle
        The circles, in order.

    Raises
    ------
    WorldError
        For text that is not such a list, or a circle that breaks a rule.

    Examples
    --------
    >>> parse_circles("[((-7,2),2), ((0,-5),3)]")[1]
    Circle(center=(0.0, -5.0), radius=3.0)
    """
    if not isinstance(text, str):
        raise WorldError(f"circles: expected text like [((x, y), r), ...], got {text!r}")
    try:
        value = ast.literal_eval(text.strip())
    except (ValueError, SyntaxError, MemoryError, RecursionError):
        raise WorldError(
            f"circles: cannot parse {text!r}; expected a list like [((x, y), r), ...]"
        ) from None
    if isinstance(value, tuple) and len(value) == 2 and not isinstance(value[0], tuple | list):
        value = [value]
    if not isinstance(value, (list, tuple)):
        raise WorldError(f"circles: expected a list of ((x, y), r), got {value!r}")
    circles = []
    for i, item in enumerate(value):
        if not isinstance(item, (list, tuple)) or len(item) != 2:
            raise WorldError(f"circles[{i}]: expected ((x, y), r), got {item!r}")
        center, radius = item
        circles.append(_field(f"circles[{i}]", partial(Circle, center, radius)))
    return tuple(circles)


def default_world() -> World:
    """The problem set's disk world (problem 4).

    Boundary radius 10 at the origin, start (-9, 0), goal (9, 0), obstacles
    ``[((-7,2),2), ((0,-5),3), ((4,1),4)]``.

    Returns
    -------
    World
        The same world as ``examples/problem4_disk_world.yaml``.
    """
    return World(
        obstacles=parse_circles(PROBLEM4_CIRCLES),
        boundary=DiskBoundary((0.0, 0.0), 10.0),
        start=(-9.0, 0.0),
        goal=(9.0, 0.0),
        name="problem 4 disk world",
    )
