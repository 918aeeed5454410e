"""Seeded random worlds for benchmarks: disk worlds of circles, box worlds of polygons.

Every generator draws from a private :class:`numpy.random.Generator` (never
the global RNG), so the same seed always gives the same world, whatever
process or machine builds it. Obstacles are placed by rejection sampling
with a fixed budget of attempts; a density that cannot be met within the
budget raises :class:`~motionlab.errors.ParameterError` instead of looping.

The disk worlds are the problem set's setting (boundary radius 10 at the
origin, start (-9, 0), goal (9, 0)); the polygon worlds use the box
[-10, 10]^2 with the same start and goal.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, Literal, TypeVar

import numpy as np

from motionlab.errors import ParameterError
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.worlds.world import BoxBoundary, DiskBoundary, World

__all__ = [
    "WORLD_KINDS",
    "ObstacleCount",
    "random_disk_world",
    "random_polygon_world",
    "random_world",
]

WorldKind = Literal["disk", "polygons"]
WORLD_KINDS: tuple[str, ...] = ("disk", "polygons")

# An exact number of obstacles, or an inclusive range (min, max) drawn per world.
ObstacleCount = int | tuple[int, int]

START = (-9.0, 0.0)
GOAL = (9.0, 0.0)
DISK_RADIUS = 10.0
BOX_HALF = 10.0

# Attempts per requested obstacle before the density is declared impossible.
TRIES_PER_OBSTACLE = 400


def _rng(rng_or_seed: np.random.Generator | int) -> np.random.Generator:
    if isinstance(rng_or_seed, np.random.Generator):
        return rng_or_seed
    if isinstance(rng_or_seed, bool) or not isinstance(rng_or_seed, (int, np.integer)):
        raise ParameterError(
            f"rng_or_seed: expected a numpy Generator or an integer seed, got {rng_or_seed!r}"
        )
    if rng_or_seed < 0:
        raise ParameterError(f"rng_or_seed: seed must be >= 0, got {rng_or_seed!r}")
    return np.random.default_rng(int(rng_or_seed))


def _count(rng: np.random.Generator, n_obstacles: ObstacleCount) -> int:
    lo, hi = (n_obstacles, n_obstacles) if isinstance(n_obstacles, int) else n_obstacles
    for value in (lo, hi):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
            raise ParameterError(
                f"n_obstacles: expected a whole number >= 0 or a range (min, max), "
                f"got {n_obstacles!r}"
            )
    if lo > hi:
        raise ParameterError(f"n_obstacles: range min {lo} exceeds max {hi}")
    return int(rng.integers(lo, hi + 1))


def _size_range(value: tuple[float, float], name: str) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}: expected (min, max), got {value!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo <= hi):
        raise ParameterError(f"{name}: need finite 0 < min <= max, got {value!r}")
    return lo, hi


def _gap(value: float) -> float:
    gap = float(value)
    if not (math.isfinite(gap) and gap > 0):
        raise ParameterError(f"min_gap: must be a finite number > 0, got {value!r}")
    return gap


T = TypeVar("T")


def _place(n: int, propose: Callable[[], T | None], what: str) -> list[T]:
    """Rejection sampling with a budget: ``propose`` returns an accepted shape or None."""
    placed: list[T] = []
    budget = TRIES_PER_OBSTACLE * max(n, 1)
    for _ in range(budget):
        if len(placed) == n:
            break
        shape = propose()
        if shape is not None:
            placed.append(shape)
    if len(placed) < n:
        raise ParameterError(
            f"n_obstacles: could place only {len(placed)} of {n} {what} in {budget} attempts; "
            "ask for fewer or smaller obstacles or a smaller min_gap"
        )
    return placed


def random_disk_world(
    rng_or_seed: np.random.Generator | int,
    *,
    n_obstacles: ObstacleCount = (2, 6),
    radius_range: tuple[float, float] = (0.8, 2.5),
    min_gap: float = 0.3,
) -> World:
    """A random sphere world: disjoint circles inside the disk of radius 10.

    Parameters
    ----------
    rng_or_seed : numpy.random.Generator or int
        The generator to draw from, or a seed for a fresh private one.
    n_obstacles : int or (int, int)
        Number of circles, or an inclusive range drawn uniformly.
    radius_range : (float, float)
        Radii are uniform in ``[min, max]``.
    min_gap : float
        Least clearance between two circles, a circle and the boundary, and a
        circle and the start or goal.

    Returns
    -------
    World
        Boundary radius 10 at the origin, start (-9, 0), goal (9, 0).

    Raises
    ------
    ParameterError
        On bad parameters, or when the circles cannot be placed within the
        attempt budget (the density is too high).
    """
    rng = _rng(rng_or_seed)
    n = _count(rng, n_obstacles)
    r_lo, r_hi = _size_range(radius_range, "radius_range")
    gap = _gap(min_gap)
    if r_lo + gap >= DISK_RADIUS - gap:
        raise ParameterError(
            f"radius_range: min radius {r_lo} with min_gap {gap} does not fit in the "
            f"boundary of radius {DISK_RADIUS}"
        )
    # Disks of radius r + gap/2 are disjoint and lie in the boundary disk: an area bound.
    if n * (r_lo + gap / 2) ** 2 >= DISK_RADIUS**2:
        raise ParameterError(
            f"n_obstacles: {n} circles of radius >= {r_lo} with gap {gap} cannot fit in a "
            f"disk of radius {DISK_RADIUS}"
        )
    centers: list[tuple[float, float]] = []
    radii: list[float] = []

    # Scalar arithmetic: a handful of comparisons per proposal, where NumPy's
    # per-call overhead would be most of the cost of drawing a world.
    # One draw of three doubles per proposal: NumPy's uniform(low, high) is
    # low + (high - low) * random(), so these are the values three calls drew.
    r_top = min(r_hi, DISK_RADIUS - 2 * gap)

    def propose() -> Circle | None:
        u_radius, u_rho, u_theta = rng.random(3).tolist()
        r = r_lo + (r_top - r_lo) * u_radius
        reach = DISK_RADIUS - r - gap
        rho = reach * math.sqrt(u_rho)
        theta = 2 * math.pi * u_theta
        cx, cy = rho * math.cos(theta), rho * math.sin(theta)
        if any(math.hypot(px - cx, py - cy) <= r + gap for px, py in (START, GOAL)):
            return None
        for (ox, oy), other in zip(centers, radii, strict=True):
            if math.hypot(ox - cx, oy - cy) <= other + r + gap:
                return None
        centers.append((cx, cy))
        radii.append(r)
        return Circle(centers[-1], r)

    circles = _place(n, propose, "circles")
    return World(
        obstacles=tuple(circles),
        boundary=DiskBoundary((0.0, 0.0), DISK_RADIUS),
        start=START,
        goal=GOAL,
    )


def _star_polygon(
    rng: np.random.Generator, center: np.ndarray, size: float, convex: bool
) -> Polygon | None:
    """A polygon around ``center`` within radius ``size``: convex or not, as asked.

    Vertices at sorted (jittered) angles round the centre make a star-shaped,
    hence simple, polygon. All on one circle: convex; alternating radii:
    usually not, and a draw with the wrong convexity is rejected.
    """
    k = int(rng.integers(3, 8)) if convex else 2 * int(rng.integers(3, 6))
    jitter = rng.uniform(-0.25, 0.25, size=k)
    angles = (np.arange(k) + jitter) * (2 * math.pi / k) + rng.uniform(0.0, 2 * math.pi)
    if convex:
        radii = np.full(k, size)
    else:
        radii = (
            np.where(
                np.arange(k) % 2 == 0,
                rng.uniform(0.85, 1.0, size=k),
                rng.uniform(0.25, 0.5, size=k),
            )
            * size
        )
    shell = center + radii[:, None] * np.column_stack([np.cos(angles), np.sin(angles)])
    polygon = Polygon(shell)
    return polygon if polygon.is_convex == convex else None


def random_polygon_world(
    rng_or_seed: np.random.Generator | int,
    *,
    n_obstacles: ObstacleCount = (2, 6),
    size_range: tuple[float, float] = (1.0, 3.0),
    min_gap: float = 0.3,
    nonconvex_fraction: float = 0.5,
) -> World:
    """A random box world of disjoint convex and non-convex polygons.

    Parameters
    ----------
    rng_or_seed : numpy.random.Generator or int
        The generator to draw from, or a seed for a fresh private one.
    n_obstacles : int or (int, int)
        Number of polygons, or an inclusive range drawn uniformly.
    size_range : (float, float)
        Circumradius of each polygon about its centre, uniform in ``[min, max]``.
    min_gap : float
        Least clearance between two polygons, a polygon and the box, and a
        polygon and the start or goal.
    nonconvex_fraction : float
        Probability that a polygon is non-convex (a star with alternating radii).

    Returns
    -------
    World
        Box boundary [-10, 10]^2, start (-9, 0), goal (9, 0).

    Raises
    ------
    ParameterError
        On bad parameters, or when the polygons cannot be placed within the
        attempt budget.
    """
    import shapely
    from shapely.geometry import Point as ShapelyPoint

    rng = _rng(rng_or_seed)
    n = _count(rng, n_obstacles)
    s_lo, s_hi = _size_range(size_range, "size_range")
    gap = _gap(min_gap)
    if not 0.0 <= float(nonconvex_fraction) <= 1.0:
        raise ParameterError(f"nonconvex_fraction: must be in [0, 1], got {nonconvex_fraction!r}")
    if s_lo + gap >= BOX_HALF:
        raise ParameterError(
            f"size_range: min size {s_lo} with min_gap {gap} does not fit in the box "
            f"[-{BOX_HALF}, {BOX_HALF}]^2"
        )
    boundary = BoxBoundary((-BOX_HALF, -BOX_HALF), (BOX_HALF, BOX_HALF))
    # Only the boundary's ring matters for clearance: polygons are placed inside the box.
    box_ring = boundary.shape.to_shapely().exterior
    endpoints = [ShapelyPoint(START), ShapelyPoint(GOAL)]
    placed: list[Any] = []

    def propose() -> Polygon | None:
        size = float(rng.uniform(s_lo, min(s_hi, BOX_HALF - gap)))
        reach = BOX_HALF - size - gap
        center = rng.uniform(-reach, reach, size=2)
        convex = bool(rng.random() >= nonconvex_fraction)
        polygon = _star_polygon(rng, center, size, convex)
        if polygon is None:
            return None
        geom = polygon.to_shapely()
        if shapely.distance(geom, box_ring) <= gap:
            return None
        if any(shapely.distance(geom, p) <= gap for p in endpoints):
            return None
        if any(shapely.distance(geom, other) <= gap for other in placed):
            return None
        placed.append(geom)
        return polygon

    polygons = _place(n, propose, "polygons")
    return World(
        obstacles=tuple(polygons),
        boundary=boundary,
        start=START,
        goal=GOAL,
    )


def random_world(
    kind: str, rng_or_seed: np.random.Generator | int, *, n_obstacles: ObstacleCount = (2, 6)
) -> World:
    """A random world of ``kind`` (``'disk'`` or ``'polygons'``) with default sizes."""
    if kind == "disk":
        return random_disk_world(rng_or_seed, n_obstacles=n_obstacles)
    if kind == "polygons":
        return random_polygon_world(rng_or_seed, n_obstacles=n_obstacles)
    raise ParameterError(f"kind: unknown world kind {kind!r} (allowed: {', '.join(WORLD_KINDS)})")
