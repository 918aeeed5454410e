"""The :class:`World`: boundary, obstacles, start, goal and optional parameters.

A world is frozen and validated on construction (DESIGN.md section 4): finite
numbers, positive radii, simple polygons, pairwise disjoint obstacles strictly
inside the boundary, start and goal in free space. Each failure raises
:class:`~motionlab.errors.WorldError` naming the obstacle index and the rule.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.errors import ParameterError, WorldError
from motionlab.geometry import collision
from motionlab.geometry.shapes import (
    Circle,
    Outside,
    Point,
    Polygon,
    Region,
    Shape,
    as_point,
    check_length,
    ring_signed_area,
)

_T = TypeVar("_T")

__all__ = [
    "Boundary",
    "BoxBoundary",
    "DiskBoundary",
    "NavigationParams",
    "PolygonBoundary",
    "PotentialParams",
    "RRArm",
    "World",
    "check_world",
]


@dataclass(frozen=True, slots=True)
class DiskBoundary:
    """The world is the open disk of ``radius`` around ``center``.

    Parameters
    ----------
    center : (float, float)
    radius : float
        Greater than 0.
    """

    center: Point
    radius: float

    def __init__(self, center: Sequence[float], radius: float) -> None:
        object.__setattr__(self, "center", as_point(center, "boundary.circle.center"))
        object.__setattr__(self, "radius", check_length(radius, "boundary.circle.radius"))

    @property
    def shape(self) -> Circle:
        """The disk as a :class:`Circle`; free space is its interior."""
        return Circle(self.center, self.radius)


@dataclass(frozen=True, slots=True)
class BoxBoundary:
    """The world is the open axis-aligned box ``min < (x, y) < max``.

    Parameters
    ----------
    min : (float, float)
        The lower-left corner.
    max : (float, float)
        The upper-right corner.
    """

    min: Point
    max: Point

    def __init__(self, min: Sequence[float], max: Sequence[float]) -> None:
        lo = as_point(min, "boundary.box.min")
        hi = as_point(max, "boundary.box.max")
        if not (lo[0] < hi[0] and lo[1] < hi[1]):
            raise WorldError(
                f"boundary.box: min {list(lo)} must be below max {list(hi)} in x and y"
            )
        object.__setattr__(self, "min", lo)
        object.__setattr__(self, "max", hi)

    @property
    def shape(self) -> Polygon:
        """The box as a counter-clockwise :class:`Polygon`."""
        (x0, y0), (x1, y1) = self.min, self.max
        return Polygon([(x0, y0), (x1, y0), (x1, y1), (x0, y1)])


@dataclass(frozen=True, slots=True)
class PolygonBoundary:
    """The world is the interior of a simple polygon.

    Parameters
    ----------
    vertices : tuple of (float, float)
        The polygon's vertices in order (at least 3).
    """

    vertices: tuple[Point, ...]

    def __init__(self, vertices: Sequence[Sequence[float]]) -> None:
        try:
            polygon = Polygon(vertices)
        except WorldError as err:
            raise WorldError(f"boundary.{err}") from None
        object.__setattr__(self, "vertices", polygon.vertices)

    @property
    def shape(self) -> Polygon:
        """The boundary as a counter-clockwise :class:`Polygon`."""
        return Polygon(self.vertices)


Boundary = DiskBoundary | BoxBoundary | PolygonBoundary
_BOUNDARIES = (DiskBoundary, BoxBoundary, PolygonBoundary)


@dataclass(frozen=True, slots=True)
class PotentialParams:
    """Attractive/repulsive potential parameters (Choset et al. ch. 4).

    Parameters
    ----------
    zeta : float
        The attraction's gain.
    d_star : float
        Distance to the goal at which the attraction turns from quadratic to conic.
    eta : float or tuple of float
        The repulsion's gain: one number for every obstacle or one per obstacle.
    q_star : float or tuple of float
        The repulsion's range: one number for every obstacle or one per obstacle.
    """

    zeta: float = 1.0
    d_star: float = 1.0
    eta: float | tuple[float, ...] = 1.0
    q_star: float | tuple[float, ...] = 1.0

    def __post_init__(self) -> None:
        # The same rules as the flags and keywords (motionlab.fields.registry).
        from motionlab.fields.registry import POTENTIAL_OPTIONS

        for option in POTENTIAL_OPTIONS:
            value = getattr(self, option.name)
            checked = option.check(
                value, f"potential.{option.name}", error=WorldError, required=True
            )
            object.__setattr__(self, option.name, checked)

    def per_obstacle(self, name: str, count: int) -> tuple[float, ...]:
        """``eta`` or ``q_star`` expanded to one value per obstacle."""
        value = getattr(self, name)
        if isinstance(value, tuple):
            if len(value) != count:
                raise WorldError(
                    f"potential.{name}: has {len(value)} entries but the world has "
                    f"{count} obstacles; give one number or one per obstacle"
                )
            return value
        return (float(value),) * count


@dataclass(frozen=True, slots=True)
class NavigationParams:
    """Sphere-world navigation function parameters (Rimon & Koditschek 1992).

    Parameters
    ----------
    kappa : float or None
        A number from 1 to 1e6, or ``None`` for "choose automatically"
        (the world file's ``kappa: auto``).
    lam : float or None
        A world of stars only: the star-to-sphere map's lambda (``> 0``), or
        ``None`` for "grow it until the certificate holds" (``lam: auto``, the
        default).
    trees : tuple of (int, pieces)
        Trees of stars given explicitly: obstacle index and its star-shaped
        pieces (each a ring of points, their union the obstacle); the others
        are decomposed automatically.
    """

    kappa: float | None = 1.0
    lam: float | None = None
    trees: tuple[tuple[int, tuple[tuple[tuple[float, float], ...], ...]], ...] = ()

    def __post_init__(self) -> None:
        # The same rules as --kappa/--lambda and the keywords (motionlab.fields.registry).
        from motionlab.fields.registry import KAPPA, LAMBDA

        if self.kappa is not None:
            kappa = KAPPA.check(self.kappa, "navigation.kappa", error=WorldError)
            object.__setattr__(self, "kappa", None if kappa == "auto" else kappa)
        if self.lam is not None:
            lam = LAMBDA.check(self.lam, "navigation.lam", error=WorldError)
            object.__setattr__(self, "lam", None if lam == "auto" else lam)


@dataclass(frozen=True, slots=True)
class RRArm:
    """A planar revolute-revolute arm.

    ``q1`` is link 1's absolute angle, ``q2`` link 2's angle relative to link 1.

    Parameters
    ----------
    base : (float, float)
        The first joint's position.
    links : (float, float)
        The two link lengths, each > 0.
    width : float
        Links are segments, or capsules of half-width ``width`` when it is > 0.
    start, goal : (float, float), optional
        Configurations ``(q1, q2)`` in radians for the torus path.
    """

    base: Point = (0.0, 0.0)
    links: tuple[float, float] = (1.0, 1.0)
    width: float = 0.0
    start: Point | None = None
    goal: Point | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "base", as_point(self.base, "arm.base"))
        links = self.links
        if isinstance(links, (str, bytes)) or not isinstance(links, Sequence) or len(links) != 2:
            raise WorldError(f"arm.links: expected two link lengths [l1, l2], got {links!r}")
        object.__setattr__(
            self,
            "links",
            (check_length(links[0], "arm.links[0]"), check_length(links[1], "arm.links[1]")),
        )
        object.__setattr__(self, "width", check_length(self.width, "arm.width", allow_zero=True))
        for name in ("start", "goal"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, as_point(value, f"arm.{name}"))

    @property
    def reach(self) -> float:
        """Largest distance of the arm's tip from the base."""
        return self.links[0] + self.links[1]


def _size(shape: Shape) -> float:
    """How thick ``shape`` is: a circle's radius, a polygon's ``2 area / perimeter``.

    ``2 area / perimeter`` is the inradius of a triangle or a regular polygon
    and about half the width of a thin sliver or ring wall.
    """
    if isinstance(shape, Circle):
        return shape.radius
    area = sum(abs(ring_signed_area(r)) for r in shape.rings[:1]) - sum(
        abs(ring_signed_area(r)) for r in shape.rings[1:]
    )
    return 2.0 * area / shape.perimeter


def _pair_gap(a: Shape, b: Shape) -> float:
    """Distance between two obstacles (0 when they touch or overlap)."""
    if isinstance(a, Circle) and isinstance(b, Circle):
        gap = math.dist(a.center, b.center) - a.radius - b.radius
        return max(gap, 0.0)
    if isinstance(a, Circle) or isinstance(b, Circle):
        circle, poly = (a, b) if isinstance(a, Circle) else (b, a)
        assert isinstance(circle, Circle) and isinstance(poly, Polygon)
        from shapely.geometry import Point as ShapelyPoint

        shapely_poly = poly.to_shapely()
        centre = ShapelyPoint(circle.center)
        if shapely_poly.contains(centre):
            return 0.0
        # A circle inside a hole is fine as long as it clears the hole's ring.
        return max(float(shapely_poly.distance(centre)) - circle.radius, 0.0)
    assert isinstance(a, Polygon) and isinstance(b, Polygon)
    return float(a.to_shapely().distance(b.to_shapely()))


def _inside_boundary_margin(boundary: Boundary, shape: Shape) -> float:
    """Smallest clearance between ``shape`` and the boundary (<= 0: not strictly inside)."""
    from shapely.geometry import Point as ShapelyPoint

    if isinstance(boundary, DiskBoundary):
        if isinstance(shape, Circle):
            return boundary.radius - math.dist(boundary.center, shape.center) - shape.radius
        # The disk is convex: the shell's vertices decide.
        far = max(math.dist(boundary.center, v) for v in shape.vertices)
        return boundary.radius - far
    region = boundary.shape.to_shapely()
    ring = region.exterior
    if isinstance(shape, Circle):
        if not region.contains(ShapelyPoint(shape.center)):
            return -1.0
        return float(ring.distance(ShapelyPoint(shape.center))) - shape.radius
    poly = shape.to_shapely()
    if not region.contains(poly):
        return -1.0
    return float(ring.distance(poly))


def point_clearance(
    world_boundary: Boundary | None, obstacles: Sequence[Shape], p: Point
) -> str | None:
    """Why ``p`` is not in free space, or ``None`` when it is."""
    from shapely.geometry import Point as ShapelyPoint

    for i, shape in enumerate(obstacles):
        if isinstance(shape, Circle):
            inside = math.dist(shape.center, p) <= shape.radius
        else:
            inside = bool(shape.to_shapely().intersects(ShapelyPoint(p)))
        if inside:
            return f"lies inside obstacle {i} ({shape.describe()})"
    if world_boundary is not None:
        if isinstance(world_boundary, DiskBoundary):
            outside = math.dist(world_boundary.center, p) >= world_boundary.radius
        else:
            region = world_boundary.shape.to_shapely()
            outside = not region.contains(ShapelyPoint(p))
        if outside:
            return "lies outside the boundary"
    return None


@dataclass(frozen=True, slots=True)
class World:
    """A planar world: boundary, obstacles, and what a planner needs.

    Parameters
    ----------
    obstacles : sequence of Circle or Polygon
        Pairwise disjoint obstacles, strictly inside the boundary.
    boundary : DiskBoundary, BoxBoundary, PolygonBoundary or None
        The free region's outer limit; ``None`` is the unbounded plane.
    start, goal : (2,) array_like, optional
        Start and goal points, in free space.
    potential : PotentialParams, optional
    navigation : NavigationParams, optional
    arm : RRArm, optional
        For configuration-space worlds.
    name : str, optional

    Raises
    ------
    WorldError
        When any rule of DESIGN.md section 4 is broken.
    """

    obstacles: tuple[Shape, ...] = ()
    boundary: Boundary | None = None
    start: Point | None = None
    goal: Point | None = None
    potential: PotentialParams | None = None
    navigation: NavigationParams | None = None
    arm: RRArm | None = None
    name: str | None = field(default=None, compare=False)
    # Derived values computed once per world (bounds, scale, walls): the world is frozen.
    _derived: dict[str, Any] = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self._check_types()
        object.__setattr__(self, "obstacles", tuple(self.obstacles))
        for name in ("start", "goal"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, as_point(value, name))
        self.validate()

    def _check_types(self) -> None:
        """Refuse a field of the wrong kind before any rule is checked on it."""
        obstacles = self.obstacles
        if isinstance(obstacles, (str, bytes, Mapping)) or not isinstance(obstacles, Iterable):
            raise WorldError(
                f"obstacles: expected a sequence of Circle and Polygon, got {obstacles!r}"
            )
        kinds: tuple[tuple[str, tuple[type, ...], str], ...] = (
            ("boundary", _BOUNDARIES, "a DiskBoundary, BoxBoundary or PolygonBoundary"),
            ("potential", (PotentialParams,), "a PotentialParams"),
            ("navigation", (NavigationParams,), "a NavigationParams"),
            ("arm", (RRArm,), "an RRArm"),
            ("name", (str,), "a string"),
        )
        for name, allowed, what in kinds:
            value = getattr(self, name)
            if value is not None and not isinstance(value, allowed):
                raise WorldError(f"{name}: expected {what} or None, got {value!r}")

    def validate(self) -> None:
        """Check the world's rules; raise :class:`WorldError` naming the first broken one."""
        for i, shape in enumerate(self.obstacles):
            if not isinstance(shape, (Circle, Polygon)):
                raise WorldError(f"obstacles[{i}]: expected a Circle or Polygon, got {shape!r}")
        tol = 1e-9 * self.scale
        for i, shape in enumerate(self.obstacles):
            size = _size(shape)
            if size <= tol:
                measure = "radius" if isinstance(shape, Circle) else "2 area / perimeter"
                raise WorldError(
                    f"obstacles[{i}] ({shape.describe()}): its size ({measure}) {size:g} is not "
                    f"above the geometric tolerance 1e-9 x world scale = {tol:g}; every path "
                    "would pass through it as a touch, so obstacles must be larger"
                )
        for i, a in enumerate(self.obstacles):
            for j in range(i):
                if _pair_gap(a, self.obstacles[j]) <= 0:
                    raise WorldError(
                        f"obstacles[{i}] ({a.describe()}) overlaps or touches obstacles[{j}] "
                        f"({self.obstacles[j].describe()}); obstacles must be disjoint"
                    )
        if self.boundary is not None:
            for i, shape in enumerate(self.obstacles):
                if _inside_boundary_margin(self.boundary, shape) <= 0:
                    raise WorldError(
                        f"obstacles[{i}] ({shape.describe()}) is not strictly inside the boundary"
                    )
        for name in ("start", "goal"):
            p = getattr(self, name)
            if p is not None:
                why = point_clearance(self.boundary, self.obstacles, p)
                if why is not None:
                    raise WorldError(f"{name} {list(p)} {why}; it must be in free space")
        if self.potential is not None and isinstance(self.potential.eta, tuple):
            self.potential.per_obstacle("eta", len(self.obstacles))
        if self.potential is not None and isinstance(self.potential.q_star, tuple):
            self.potential.per_obstacle("q_star", len(self.obstacles))
        if self.arm is not None and (self.arm.start is not None or self.arm.goal is not None):
            # The arm's configurations are start and goal too: collision-free, exactly.
            from motionlab.cspace.intervals import check_arm_configurations

            check_arm_configurations(self)

    @property
    def circles(self) -> tuple[Circle, ...]:
        """The circular obstacles, in order."""
        return tuple(o for o in self.obstacles if isinstance(o, Circle))

    @property
    def is_sphere_world(self) -> bool:
        """True for a disk boundary with only circular obstacles."""
        return isinstance(self.boundary, DiskBoundary) and all(
            isinstance(o, Circle) for o in self.obstacles
        )

    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` covering boundary, obstacles, start and goal."""
        cached: tuple[float, float, float, float] | None = self._derived.get("bounds")
        if cached is None:
            cached = self._derived["bounds"] = self._bounds()
        return cached

    def _bounds(self) -> tuple[float, float, float, float]:
        boxes: list[tuple[float, float, float, float]] = []
        if self.boundary is not None:
            boxes.append(self.boundary.shape.bounds())
        boxes.extend(o.bounds() for o in self.obstacles)
        for p in (self.start, self.goal):
            if p is not None:
                boxes.append((p[0], p[1], p[0], p[1]))
        if self.arm is not None:
            bx, by = self.arm.base
            r = self.arm.reach
            boxes.append((bx - r, by - r, bx + r, by + r))
        if not boxes:
            return (-1.0, -1.0, 1.0, 1.0)
        # A few boxes of finite floats: plain min and max (no array for a handful).
        return (
            float(min(b[0] for b in boxes)),
            float(min(b[1] for b in boxes)),
            float(max(b[2] for b in boxes)),
            float(max(b[3] for b in boxes)),
        )

    @property
    def scale(self) -> float:
        """A length typical of the world, for relative tolerances (``1e-9 * scale``)."""
        x0, y0, x1, y1 = self.bounds()
        return max(x1 - x0, y1 - y0, 1.0)

    @property
    def walls(self) -> tuple[tuple[int, Region], ...]:
        """Every forbidden region with its index: obstacles ``0..n-1``, the boundary ``-1``."""
        cached: tuple[tuple[int, Region], ...] | None = self._derived.get("walls")
        if cached is None:
            out: list[tuple[int, Region]] = list(enumerate(self.obstacles))
            if self.boundary is not None:
                out.append((-1, Outside(self.boundary.shape)))
            cached = self._derived["walls"] = tuple(out)
        return cached

    def derived(self, key: str, compute: Callable[[], _T]) -> _T:
        """The value ``compute()`` gives for this world, computed on first use and kept.

        For what modules derive from a world once (a collision index, say):
        the world is frozen, so the value never goes stale, and it is found
        without hashing the world as a cache keyed by worlds would.
        """
        if key not in self._derived:
            self._derived[key] = compute()
        value: _T = self._derived[key]
        return value

    def wall(self, index: int) -> Region:
        """The region of obstacle ``index`` (``-1``: the boundary's outside)."""
        if index == -1:
            if self.boundary is None:
                raise WorldError("this world has no boundary")
            return self.walls[-1][1]
        if (
            isinstance(index, bool)
            or not isinstance(index, (int, np.integer))
            or not (0 <= index < len(self.obstacles))
        ):
            raise ParameterError(
                f"wall: expected an obstacle index from 0 to {len(self.obstacles) - 1} "
                f"or -1 (the boundary), got {index!r}"
            )
        return self.obstacles[int(index)]

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Distance from ``points`` ``(..., 2)`` to the nearest wall (negative inside one)."""
        return collision.clearance(self, points)

    def is_free(self, points: ArrayLike, tol: float | None = None) -> NDArray[np.bool_]:
        """True where ``points`` ``(..., 2)`` are in free space or on its boundary (within ``tol``).

        ``tol`` defaults to ``1e-9 * scale`` (DESIGN.md section 7).
        """
        return collision.is_free(self, points, tol)

    def _repr_svg_(self) -> str:
        """The world drawn as SVG (Jupyter shows it; matplotlib is imported here)."""
        from motionlab.plotting.notebook import world_svg

        return world_svg(self)

    def require_start_goal(self) -> tuple[Point, Point]:
        """Return ``(start, goal)`` or raise :class:`WorldError` if either is missing."""
        if self.start is None or self.goal is None:
            missing = "start" if self.start is None else "goal"
            raise WorldError(
                f"{missing}: this command needs a {missing} point; give it in the "
                f"world file or with --{missing} X,Y"
            )
        return self.start, self.goal


def check_world(world: object, name: str = "world") -> World:
    """Return ``world`` if it is a :class:`World`, else raise :class:`ParameterError`.

    Every public function that takes a world starts with this, so that a
    wrong argument (``None``, a file name, a dict) is one clear message
    rather than an ``AttributeError`` deep inside.

    Parameters
    ----------
    world : object
        The candidate.
    name : str
        The argument's name, for the message.

    Returns
    -------
    World
        ``world`` itself.
    """
    if not isinstance(world, World):
        hint = (
            "; load a world file with motionlab.load_world"
            if isinstance(world, (str, Mapping)) or hasattr(world, "__fspath__")
            else ""
        )
        raise ParameterError(f"{name}: expected a motionlab World, got {world!r}{hint}")
    return world
