"""Navigation functions of star worlds: ``phi = phi_model o h_lambda``, with a certified lambda.

Rimon & Koditschek (1992, sec. V) build a navigation function on a star world
by composing the sphere-world function of a model world with the star-to-sphere
map ``h_lambda`` (:mod:`motionlab.fields.star.star_map`): for ``lambda`` large
enough ``h_lambda`` is a diffeomorphism of the free space onto the model's free
space, and a diffeomorphism carries critical points, their kinds and the value
1 on the boundary over unchanged. The value, gradient and Hessian are those of
the model function in log form (:mod:`motionlab.fields.navigation`) at
``p = h(q)``, pulled back by the chain rule::

    grad (f o h) = Dh^T grad f(p),
    Hess (f o h) = Dh^T Hess f(p) Dh + sum_k (df/dp_k)(p) Hess h_k,

with ``Dh`` and ``Hess h_k`` exact (jets). The same holds for the log-ratio
``psi`` that the descent and the critical-point search use.

The certificate (``lam='auto'``)
--------------------------------
No closed form gives the smallest lambda that works, so lambda is grown
(doubled from ``LAMBDA_START``) until three checks hold:

1. **det Dh > 0 on the free space.** ``det Dh`` and its exact gradient are
   sampled on boxes laid to cover the free space: (a) the cells of a uniform
   grid of spacing ``delta`` over the workspace; (b) boundary layers: along
   the normal into free space at points of each of the world's walls
   ``LAYER_SPREAD * delta`` apart, at offsets growing geometrically (ratio
   ``LAYER_RATIO``) from ``LAYER_LOW * delta / max(1, lambda)`` to ``delta``
   (the switches change over a layer whose width shrinks like ``1 / lambda``,
   which a uniform grid alone would miss), each box reaching half-way to the
   next offset across the wall and half-way to the next ray along it; (c)
   rosettes round every polygon vertex (where ``beta`` has its kinks and
   purged leaves meet their parents), ``ROSETTE_RADII`` radii from
   ``1e-7 * scale`` to ``delta`` by ``ROSETTE_DIRECTIONS`` directions. A box
   with centre ``q``, unit axes ``n`` and ``t`` and half-extents ``r_n, r_t``
   is accepted when ``det Dh(q) > 2 (|d_n det Dh(q)| r_n + |d_t det Dh(q)| r_t)``:
   the first-order Taylor bound over the box with a factor 2 for the
   curvature, ``d_n, d_t`` the exact directional derivatives (second-order
   jets of ``h``). Boxes that fail are split in two across their dominant
   term and their halves checked the same way, until every box passes, a
   ``det <= 0`` is found, or the evaluation budget is spent: the boxes are
   refined only where the margin fails, so a coarse start costs little
   where ``det Dh`` is far from 0 and is as fine as needed where it is not.
   This is a *numerical* Lipschitz margin -- the Lipschitz constant is
   estimated from the exact gradient at each box's centre, not bounded over
   the box -- so it is strong evidence, not a proof. The vertices of a
   polygon are kinks of its ``beta``; the layer samples keep
   ``1e-6 * scale`` away from them.
2. **Boundaries onto model circles.** Every sampled boundary point of wall
   ``i`` maps to within ``1e-9 * scale`` of the model circle ``(p_i, rho_i)``.
3. **Critical points.** The model sphere world's function, searched by
   :func:`motionlab.fields.critical.find_critical_points` (through
   :func:`motionlab.fields.navigation.navigation_critical_points`), has the
   goal as its only minimum, exactly one saddle per obstacle and no maximum
   (the Morse relation ``#min - #saddle + #max = 1 - M`` on a disk with ``M``
   holes). Once check 1 holds, ``h`` is a diffeomorphism, so these are exactly
   the composed function's critical points: each is pulled back by Newton's
   method on ``h(q) = p`` and classified again by the composed Hessian, which
   must agree. (Searching the composed function directly would need a grid
   as fine as its switching layers, which are thin where ``h`` stretches.)

The model's ``kappa`` (``kappa='auto'``) is the smallest whole number for
which the model sphere world itself has exactly these critical points.
When no lambda up to ``LAMBDA_MAX`` certifies, the function is still returned,
with ``certificate.holds`` false and the status saying so.

References
----------
.. [1] E. Rimon and D. E. Koditschek, "Exact robot navigation using artificial
   potential functions", IEEE Trans. Robotics and Automation 8(5) (1992)
   501-518, doi:10.1109/70.163777.
.. [2] E. Rimon and D. E. Koditschek, "The construction of analytic
   diffeomorphisms for exact robot navigation on star worlds", Trans. AMS
   327(1) (1991) 71-116, doi:10.1090/S0002-9947-1991-1000144-1.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab._linalg import solve_2x2
from motionlab.errors import ParameterError, WorldError
from motionlab.fields.critical import CriticalPoint
from motionlab.fields.navigation import (
    MorseCount,
    NavigationFunction,
    navigation_critical_points,
)
from motionlab.fields.result import FieldValue
from motionlab.fields.star.beta import (
    CircleFunction,
    ObstacleFunction,
    PolygonFunction,
    inside_ring,
    kernel_center,
    monotone_polygon,
    wall_jets,
)
from motionlab.fields.star.jet import Jet, PointJet, compose, compose_at, stack_chunks
from motionlab.fields.star.star_map import StarMap, model_world, saturation_lengths
from motionlab.fields.star.trees import PurgeMap, StarTree, decompose, explicit_tree
from motionlab.geometry.collision import clearance_exceeds
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.worlds import BoxBoundary, DiskBoundary, PolygonBoundary, World

__all__ = [
    "LAMBDA_MAX",
    "LAMBDA_START",
    "Certificate",
    "ComposedMap",
    "PointState",
    "StarNavigationFunction",
    "StarWorld",
    "build_star_navigation_function",
    "star_morse_count",
    "star_navigation_function",
    "star_walls",
]

FloatArray = NDArray[np.float64]

LAMBDA_START = 1e-3
# The smallest lambda a purge's own check tries (StarWorld.purge_lambdas).
PURGE_LAMBDA_START = 1.0 / 16.0
# Points per evaluation pass of the map (ComposedMap.jets): the walls inside it go
# WALL_CHUNK points at a time (their edge tables), the switches and radial maps
# CHUNK at a time. Problem 2's second-order map at 8192 points, 25 interleaved runs
# (minimum / quartile, ms): 2048 points 78 / 84, 4096 points 74 / 80, 8192 73 / 78;
# each pass costs a few milliseconds however few its points.
CHUNK = 4096
# Functions kept by star_navigation_function (one per world and parameters).
CACHE_SIZE = 8
# Certificate samples per block of the det Dh check (it stops at the first failing block).
BLOCK = 8192
LAMBDA_MAX = 1e6
KAPPA_MAX = 50
# Offsets of the boundary-layer samples, as fractions of the grid spacing.
# The layer offsets grow by LAYER_RATIO, from LAYER_LOW / max(1, lambda) of the grid
# spacing to the spacing: the switching layers thin like 1 / lambda, and the
# samples must reach inside them. Along each wall the layers' rays are
# LAYER_SPREAD grid spacings apart: a layer box is long along its wall and thin
# across it, and the check splits it along the wall where its margin fails.
LAYER_RATIO = 2.0
LAYER_LOW = 1e-4
LAYER_SPREAD = 4
# The rosettes round every polygon vertex: this many radii (geometric, from
# 1e-7 scale to the grid spacing) by this many directions.
ROSETTE_RADII = 40
ROSETTE_DIRECTIONS = 24
# A sample's centre is free when its clearance exceeds this fraction of the world's
# scale (beyond rounding: a rosette ray along an edge lies on the wall).
FREE_MARGIN = 1e-12


@dataclass(frozen=True, slots=True, eq=False)
class StarWorld:
    """A world read for the construction.

    Attributes
    ----------
    walls : tuple of ObstacleFunction
        The star world after every purge: the boundary, then one wall per obstacle
        (a tree's root for a tree of stars).
    original : tuple of ObstacleFunction
        The world's own walls in the same order (a tree's whole polygon), for
        sampling its boundaries.
    trees : dict of int to StarTree
        The obstacles (by index) decomposed into trees of stars.
    pieces : dict of int to tuple of PolygonFunction
        Each tree's pieces' obstacle functions (a leaf's with its tip), the
        root's the one in ``walls``.
    """

    walls: tuple[ObstacleFunction, ...]
    original: tuple[ObstacleFunction, ...]
    trees: dict[int, StarTree]
    pieces: dict[int, tuple[PolygonFunction, ...]]

    def purges(
        self,
        saturation: FloatArray,
        goal: FloatArray,
        goal_saturation: float,
        lam: float | tuple[float, ...],
    ) -> tuple[PurgeMap, ...]:
        """Every purge in order, leaves first (each tree in turn), with the switch
        lambda ``lam`` (one for all, or one per purge in that order)."""
        present: dict[int, list[int]] = {
            i: list(range(len(t.pieces))) for i, t in self.trees.items()
        }
        out: list[PurgeMap] = []
        for i, tree in self.trees.items():
            pieces = self.pieces[i]
            for leaf in tree.purge_order():
                stage: list[ObstacleFunction] = [self.walls[0]]
                sat = [saturation[0]]
                index = -1
                for j in range(1, len(self.walls)):
                    if j - 1 in self.trees:
                        for k in present[j - 1]:
                            if j - 1 == i and k == leaf:
                                index = len(stage)
                            stage.append(self.pieces[j - 1][k])
                            sat.append(saturation[j])
                    else:
                        stage.append(self.walls[j])
                        sat.append(saturation[j])
                chord = tree.chords[leaf]
                assert chord is not None
                a, b = chord
                d = (b - a) / np.hypot(*(b - a))
                normal = np.array([-d[1], d[0]])
                center = tree.centers[leaf]
                if (a - center) @ normal < 0:
                    normal = -normal
                out.append(
                    PurgeMap(
                        pieces[leaf],
                        tuple(stage),
                        index,
                        np.array(sat),
                        normal,
                        float((a - center) @ normal),
                        goal,
                        goal_saturation,
                        lam if isinstance(lam, (int, float)) else lam[len(out)],
                    )
                )
                present[i].remove(leaf)
        return tuple(out)

    def purge_lambdas(
        self,
        saturation: FloatArray,
        goal: FloatArray,
        goal_saturation: float,
        points: FloatArray,
        lam_max: float,
    ) -> tuple[float, ...]:
        """Each purge's own lambda, in purge order: the smallest ``PURGE_LAMBDA_START *
        2^k`` (up to ``lam_max``) whose purge has ``det Df > 0`` at every one of
        ``points`` (free points of the world) carried through the purges before it.

        The smaller a purge's lambda, the thicker its switching layer: the purge
        moves its leaf's boundary onto the chord (a few units) within that layer, so
        the layer's thickness sets how much ``h`` stretches next to the leaf
        (:func:`motionlab.planners.star_navigation.descend_starts` says why that
        matters). This is a selection rule only; the certificate checks the composed
        map with its margin. ``lam_max`` when no lambda up to it passes.
        """
        template = self.purges(saturation, goal, goal_saturation, 1.0)
        pts = np.asarray(points, dtype=float)
        chosen: list[float] = []
        for purge in template:
            # The walls' functions do not depend on lambda: evaluated once per purge.
            terms = purge.unswitched(pts, second=False)
            lam_l = PURGE_LAMBDA_START
            while True:
                trial = min(lam_l, lam_max)
                with np.errstate(all="ignore"):
                    fx, fy = purge.switched(terms, trial)
                det = fx.gx * fy.gy - fx.gy * fy.gx
                if lam_l >= lam_max or bool(np.all(np.isfinite(det)) and np.all(det > 0)):
                    break
                lam_l *= 2.0
            chosen.append(trial)
            pts = np.stack([fx.v, fy.v], axis=-1)
        return tuple(chosen)


def star_walls(world: World) -> StarWorld:
    """The obstacle functions of a star world or a world of trees of stars.

    Raises
    ------
    ParameterError
        For a world outside the method's reach, naming the wall and why:
        no boundary, a boundary that is not star-shaped, an obstacle that is
        neither star-shaped nor decomposed into a tree of stars, or a start or
        goal inside an obstacle's hole; or a tree given in the world file
        (``navigation.trees``) for no polygon obstacle, with a piece that is
        not a star, or whose pieces' union is not the polygon.
    """
    b = world.boundary
    walls: list[ObstacleFunction] = []
    original: list[ObstacleFunction] = []
    trees: dict[int, StarTree] = {}
    pieces: dict[int, tuple[PolygonFunction, ...]] = {}
    given = dict(world.navigation.trees) if world.navigation is not None else {}
    for i in given:
        if not (i < len(world.obstacles) and isinstance(world.obstacles[i], Polygon)):
            raise ParameterError(
                f"navigation.trees[{i}]: no polygon obstacle {i} (the world has "
                f"{len(world.obstacles)} obstacles)"
            )
    if b is None:
        raise ParameterError(
            "boundary: a star-world navigation function needs a bounded workspace "
            "(a disk, box or star-shaped polygon boundary)"
        )
    if isinstance(b, DiskBoundary):
        walls.append(CircleFunction(center=np.array(b.center), outer=True, radius=b.radius))
    else:
        assert isinstance(b, (BoxBoundary, PolygonBoundary))
        verts = np.array(b.shape.vertices, dtype=float)
        walls.append(monotone_polygon(verts, kernel_center(verts, "boundary"), True))
    original.append(walls[0])
    for i, shape in enumerate(world.obstacles):
        name = f"obstacles[{i}] ({shape.describe()})"
        if isinstance(shape, Circle):
            walls.append(
                CircleFunction(center=np.array(shape.center), outer=False, radius=shape.radius)
            )
            original.append(walls[-1])
            continue
        assert isinstance(shape, Polygon)
        _check_holes(world, shape, name)
        verts = np.array(shape.vertices, dtype=float)
        tree: StarTree | None = None
        if i in given:
            tree = _given_tree(shape, given[i], name)
        else:
            try:
                center = kernel_center(verts, name)
            except ParameterError:
                tree = decompose(verts, name)
        if tree is None:
            walls.append(monotone_polygon(verts, center, False))
            original.append(walls[-1])
            continue
        trees[i] = tree
        r = tree.root
        funcs = tuple(
            monotone_polygon(v, c, False) for v, c in zip(tree.pieces, tree.centers, strict=True)
        )
        pieces[i] = funcs
        walls.append(funcs[r])
        original.append(PolygonFunction(center=tree.centers[r], outer=False, vertices=verts))
    return StarWorld(tuple(walls), tuple(original), trees, pieces)


@dataclass(frozen=True, slots=True, eq=False)
class ComposedMap:
    """``h_lambda o f_K o ... o f_1``: the purges, then the star-to-sphere map.

    Same interface as :class:`StarMap` (``jets``, ``__call__``, ``jacobian``,
    ``centers``, ``radii``, ``lam``, ``walls``); the jets are composed by the
    chain rule (:func:`motionlab.fields.star.jet.compose`).
    """

    purges: tuple[PurgeMap, ...]
    star: StarMap

    @property
    def centers(self) -> FloatArray:
        return self.star.centers

    @property
    def radii(self) -> FloatArray:
        return self.star.radii

    @property
    def lam(self) -> float:
        return self.star.lam

    @property
    def walls(self) -> tuple[ObstacleFunction, ...]:
        return self.star.walls

    def jets(
        self, points: ArrayLike, second: bool = True, betas: list[Jet] | None = None
    ) -> tuple[Jet, Jet]:
        """The composed map's jets; ``betas`` (the star stage's) only without purges.

        Many points are evaluated ``CHUNK`` at a time: the walls' edge terms are
        arrays of points by edges, and in chunks they stay in the processor's
        cache (the same numbers, several times faster than one pass).
        """
        pts = np.asarray(points, dtype=float)
        shape = pts.shape[:-1]
        flat = pts.reshape(-1, 2)
        xs, ys = [], []
        # At least one pass, so that no points give empty jets of their shape.
        for lo in range(0, max(len(flat), 1), CHUNK):
            part = None if betas is None else [_rows(b, lo, lo + CHUNK) for b in betas]
            hx, hy = self._jets(flat[lo : lo + CHUNK], second, part)
            xs.append(hx)
            ys.append(hy)
        return stack_chunks(xs, shape), stack_chunks(ys, shape)

    def _jets(self, pts: FloatArray, second: bool, betas: list[Jet] | None) -> tuple[Jet, Jet]:
        """The jets at flat points ``(K, 2)``."""
        if not self.purges:
            return self.star.jets(pts, second, betas)
        current = self.purges[0].jets(pts, second)
        for purge in self.purges[1:]:
            p = np.stack([current[0].v, current[1].v], axis=-1)
            current = compose(purge.jets(p, second), current)
        p = np.stack([current[0].v, current[1].v], axis=-1)
        return compose(self.star.jets(p, second), current)

    def jets_at(self, x: float, y: float) -> tuple[PointJet, PointJet]:
        """:meth:`jets` (first order) at the one point ``(x, y)``, on Python floats
        (:class:`~motionlab.fields.star.jet.PointJet`): each stage's same formulas,
        composed by the same chain rule.

        Raises ZeroDivisionError on a wall (where the arrays give NaN).
        """
        if not self.purges:
            return self.star.jets_at(x, y)
        current = self.purges[0].jets_at(x, y)
        for purge in self.purges[1:]:
            current = compose_at(purge.jets_at(current[0].v, current[1].v), current)
        return compose_at(self.star.jets_at(current[0].v, current[1].v), current)

    def __call__(self, points: ArrayLike) -> FloatArray:
        hx, hy = self.jets(points, second=False)
        return np.stack([hx.v, hy.v], axis=-1)

    def jacobian(self, points: ArrayLike) -> FloatArray:
        hx, hy = self.jets(points, second=False)
        return np.stack([hx.g, hy.g], axis=-2)


def _rows(jet: Jet, lo: int, hi: int) -> Jet:
    """Rows ``lo:hi`` of a jet over flat points."""

    def cut(a: FloatArray | None) -> FloatArray | None:
        return None if a is None else a.reshape(-1)[lo:hi]

    v = cut(jet.v)
    gx, gy = cut(jet.gx), cut(jet.gy)
    assert v is not None and gx is not None and gy is not None
    return Jet(v, gx, gy, cut(jet.hxx), cut(jet.hxy), cut(jet.hyy))


def _given_tree(shape: Polygon, rings: Any, name: str) -> StarTree:
    """The world file's tree for ``shape``: star pieces whose union is the polygon."""
    import shapely

    tree = explicit_tree([np.array(r, dtype=float) for r in rings], f"navigation.trees of {name}")
    poly = shapely.Polygon(shape.vertices)
    union = shapely.union_all([shapely.Polygon(r) for r in rings])
    if union.symmetric_difference(poly).area > 1e-9 * poly.area:
        raise ParameterError(f"navigation.trees of {name}: the pieces' union is not the polygon")
    return tree


def _check_holes(world: World, shape: Polygon, name: str) -> None:
    """A hole holding neither start nor goal is unreachable: the shell alone is the obstacle."""
    import shapely

    for k, hole in enumerate(shape.holes):
        ring = shapely.Polygon(hole)
        for label, p in (("start", world.start), ("goal", world.goal)):
            if p is not None and ring.contains(shapely.Point(p)):
                raise ParameterError(
                    f"{name}: the {label} lies in hole {k}, a region no navigation "
                    "function of the outer free space reaches"
                )


@dataclass(frozen=True, slots=True)
class Certificate:
    """What was checked for one ``(lambda, kappa)``, and whether it all held.

    Attributes
    ----------
    lam, kappa : float
    holds : bool
        All three checks of the module notes passed.
    det_min : float
        Smallest ``det Dh`` over the samples.
    det_margin : float
        Smallest ``det Dh(q) - 2 |grad det Dh(q)| r_q`` (``>= 0`` passes).
    samples : int
    spacing : float
        The grid spacing ``delta``.
    boundary_error : float
        Largest distance of a mapped boundary sample from its model circle,
        over the world's scale.
    minima, saddles, maxima : int or None
        The composed function's critical points (None when not searched:
        the first check failed).
    critical_points : tuple of CriticalPoint
    """

    lam: float
    kappa: float
    holds: bool
    det_min: float
    det_margin: float
    samples: int
    spacing: float
    boundary_error: float
    minima: int | None = None
    saddles: int | None = None
    maxima: int | None = None
    critical_points: tuple[CriticalPoint, ...] = field(default=(), repr=False)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping."""
        return {
            "lambda": self.lam,
            "kappa": self.kappa,
            "holds": self.holds,
            "det_min": self.det_min,
            "det_margin": self.det_margin,
            "samples": self.samples,
            "spacing": self.spacing,
            "boundary_error": self.boundary_error,
            "minima": self.minima,
            "saddles": self.saddles,
            "maxima": self.maxima,
        }


@dataclass(frozen=True, slots=True, eq=False)
class StarNavigationFunction:
    """``phi = phi_model o h_lambda`` on a star world (module notes).

    Every method takes points ``q : (..., 2) array_like``; outside the
    closure of free space the results are NaN.

    Attributes
    ----------
    world : World
    star_map : StarMap
    model : NavigationFunction
        The model sphere world's function (its ``centers``, ``radii``, ``kappa``).
    certificate : Certificate or None
    trials : tuple of dict
        ``Certificate.to_dict()`` of every lambda tried, in order.
    """

    world: World
    star_map: ComposedMap
    model: NavigationFunction
    certificate: Certificate | None = None
    trials: tuple[dict[str, Any], ...] = ()
    _regions: tuple[_Region, ...] = field(init=False, repr=False, compare=False, default=())

    def __post_init__(self) -> None:
        object.__setattr__(self, "_regions", _free_regions(self.world))

    @property
    def goal(self) -> FloatArray:
        """The goal ``(2,)``."""
        return self.model.goal

    @property
    def lam(self) -> float:
        """``lambda``."""
        return self.star_map.lam

    @property
    def kappa(self) -> float:
        """The model function's ``kappa``."""
        return self.model.kappa

    @property
    def obstacle_count(self) -> int:
        """``M``."""
        return self.model.obstacle_count

    def _repr_svg_(self) -> str:
        """Level sets of ``psi`` and descent arrows over the star world, as SVG, for Jupyter."""
        from motionlab.plotting.notebook import navigation_svg

        return navigation_svg(self, self.world, f"star-world navigation, kappa = {self.kappa:g}")

    def free(self, points: ArrayLike) -> NDArray[np.bool_]:
        """True strictly inside the free space (a clearance above 0)."""
        return clearance_exceeds(self.world, points)

    def _free_at(self, x: float, y: float, strict: bool = False) -> bool:
        """:meth:`World.is_free` (or, ``strict``, :meth:`free`) at one point: certified on
        Python floats where the point is clearly free
        (:func:`~motionlab.fields.star.beta.inside_ring`, circle tests with a margin),
        else the world's own predicate."""
        if all(region.holds(x, y) for region in self._regions):
            return True
        pt = np.array([x, y])
        return bool((self.free(pt) if strict else self.world.is_free(pt))[()])

    def map_at(self, x: float, y: float) -> tuple[PointJet, PointJet]:
        """``h`` and ``Dh`` at the one point ``(x, y)``: :meth:`ComposedMap.jets_at`, or on
        a wall to rounding (where the floats would divide by 0) the arrays' value with
        their NaN and inf rules."""
        try:
            return self.star_map.jets_at(x, y)
        except (ZeroDivisionError, ValueError):
            with np.errstate(all="ignore"):
                hx, hy = self.star_map.jets(np.array([x, y]), second=False)
            return (
                PointJet(float(hx.v), float(hx.gx), float(hx.gy)),
                PointJet(float(hy.v), float(hy.gx), float(hy.gy)),
            )

    def model_state_at(self, x: float, y: float) -> PointState:
        """:meth:`model_state` at the one point ``(x, y)``, on Python floats: the map by
        :meth:`map_at`, the model by
        :meth:`~motionlab.fields.navigation.NavigationFunction.descent_terms_at`; the
        same formulas as the arrays, equal to rounding, and the same NaN rules (outside
        free space ``psi`` and the model gradient are NaN, ``h`` and ``Dh`` are not)."""
        hx, hy = self.map_at(x, y)
        if not self._free_at(x, y):
            nan = math.nan
            return PointState(nan, hx.v, hy.v, hx.gx, hx.gy, hy.gx, hy.gy, nan, nan)
        with np.errstate(all="ignore"):
            psi, fx, fy, _ = self.model.descent_terms_at(hx.v, hy.v)
        if math.isnan(psi):
            # on a wall h(q) is on the model circle to rounding (see _model_at)
            psi = math.inf
        return PointState(psi, hx.v, hy.v, hx.gx, hx.gy, hy.gx, hy.gy, fx, fy)

    def _model_at(
        self, points: ArrayLike, log: bool, order: int
    ) -> tuple[Jet, Jet, FloatArray, FloatArray | None, FloatArray | None]:
        """``h``'s jets at ``points``, and ``f``'s value, gradient and Hessian (up to
        ``order``) at ``h(points)`` in the model world, for ``f = psi`` (log) or ``phi``."""
        pts = np.asarray(points, dtype=float)
        if pts.shape[-1:] != (2,):
            raise ParameterError(f"points: expected an array of shape (..., 2), got {pts.shape}")
        hx, hy = self.star_map.jets(pts, second=order >= 2)
        p = np.stack([hx.v, hy.v], axis=-1)
        inside = self.world.is_free(pts)
        m = self.model
        with np.errstate(all="ignore"):
            p = np.where(inside[..., None], p, np.nan)
            value = m.psi(p) if log else m.value(p)
            # On a wall h(q) is on the model circle to rounding, possibly a hair
            # outside: the value there is the wall's, 1 (psi = +inf).
            value = np.where(inside & np.isnan(value), np.inf if log else 1.0, value)
            fg = None if order < 1 else (m.psi_gradient(p) if log else m.gradient(p))
            fh = None if order < 2 else (m.psi_hessian(p) if log else m.hessian(p))
        return hx, hy, value, fg, fh

    def _pulled(
        self, points: ArrayLike, log: bool, order: int
    ) -> tuple[FloatArray, FloatArray | None, FloatArray | None]:
        """``(f o h, grad, Hessian)`` up to ``order`` for ``f = psi`` (log) or ``phi``."""
        hx, hy, value, fg, fh = self._model_at(points, log, order)
        if fg is None:
            return value, None, None
        with np.errstate(all="ignore"):
            grad = _pull_gradient(hx, hy, fg)
            if fh is None:
                return value, grad, None
            return value, grad, _pull_hessian(hx, hy, fg, fh)

    def value(self, q: ArrayLike) -> FloatArray:
        """``phi(q)``, shape ``(...)``: 0 at the goal, 1 on every boundary."""
        return self._pulled(q, False, 0)[0]

    def gradient(self, q: ArrayLike) -> FloatArray:
        """``grad phi``, ``(..., 2)``."""
        g = self._pulled(q, False, 1)[1]
        assert g is not None
        return g

    def hessian(self, q: ArrayLike) -> FloatArray:
        """The Hessian of ``phi``, ``(..., 2, 2)``."""
        h = self._pulled(q, False, 2)[2]
        assert h is not None
        return h

    def psi(self, q: ArrayLike) -> FloatArray:
        """``psi_model o h``, increasing in ``phi``; ``-inf`` at the goal, ``+inf`` on walls."""
        return self._pulled(q, True, 0)[0]

    def psi_gradient(self, q: ArrayLike) -> FloatArray:
        """``grad (psi o h)``, ``(..., 2)``; a positive multiple of ``grad phi``."""
        g = self._pulled(q, True, 1)[1]
        assert g is not None
        return g

    def psi_and_gradient(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``(psi o h, grad (psi o h))`` in one pass, ``(...)`` and ``(..., 2)``."""
        value, grad, _ = self._pulled(q, True, 1)
        assert grad is not None
        return value, grad

    def psi_and_model_gradient(self, q: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(psi o h, grad (psi o h), Dh^-1 grad psi_model(h))`` in one pass.

        The third is the model world's gradient carried back to the workspace by
        the inverse Jacobian: ``-Dh^-1 grad psi_model`` is the direction whose
        image under ``h`` is the model's steepest descent, and a descent direction
        of ``psi o h`` (its slope is ``-|grad psi_model|^2``) wherever
        ``det Dh != 0``. NaN where ``det Dh`` is 0 or outside free space.
        """
        hx, hy, value, fg, _ = self._model_at(q, True, 1)
        assert fg is not None
        with np.errstate(all="ignore"):
            grad = _pull_gradient(hx, hy, fg)
            back = np.stack(solve_2x2(hx.gx, hx.gy, hy.gx, hy.gy, fg[..., 0], fg[..., 1]), axis=-1)
        return value, grad, back

    def model_state(self, q: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """``(psi o h, h(q), Dh, grad psi_model(h(q)))`` in one pass, shapes ``(...)``,
        ``(..., 2)``, ``(..., 2, 2)`` and ``(..., 2)``: what a descent controlled in
        the model world needs (the model point, the map's Jacobian to carry model
        steps back, and the model's gradient). NaN outside free space.
        """
        hx, hy, value, fg, _ = self._model_at(q, True, 1)
        assert fg is not None
        point = np.stack([hx.v, hy.v], axis=-1)
        return value, point, np.stack([hx.g, hy.g], axis=-2), fg

    def psi_hessian(self, q: ArrayLike) -> FloatArray:
        """The Hessian of ``psi o h``, ``(..., 2, 2)``."""
        h = self._pulled(q, True, 2)[2]
        assert h is not None
        return h

    def evaluate(self, points: ArrayLike) -> FieldValue:
        """Value, gradient and Hessian of ``phi``; ``inf`` value outside free space."""
        value, grad, hess = self._pulled(points, False, 2)
        assert grad is not None and hess is not None
        smooth = np.all(np.isfinite(hess), axis=(-2, -1)) & np.isfinite(value)
        value = np.where(np.isnan(value), np.inf, value)
        notes = () if bool(np.all(smooth)) else ("outside free space or on a wall",)
        return FieldValue(np.asarray(value), grad, hess, np.asarray(smooth), notes)

    def length_scale(self) -> float:
        """The model's length scale pulled back: divided by the largest stretch of ``h``."""
        return float(self.model.length_scale() / max(_max_stretch(self), 1e-300))

    def parameters(self) -> dict[str, Any]:
        """The resolved parameters and the certificate, JSON-ready."""
        out: dict[str, Any] = {
            "lambda": self.lam,
            "kappa": self.kappa,
            "model_centers": self.model.centers.tolist(),
            "model_radii": self.model.radii.tolist(),
            "purge_lambdas": [p.lam for p in self.star_map.purges],
        }
        if self.certificate is not None:
            out["certificate"] = self.certificate.to_dict()
        return out


@dataclass(frozen=True, slots=True)
class PointState:
    """:meth:`StarNavigationFunction.model_state` at one point, as Python floats:
    ``psi o h``, the model point ``h = (px, py)``, ``Dh = [[a, b], [c, d]]`` and
    ``grad psi_model(h) = (fx, fy)``."""

    psi: float
    px: float
    py: float
    a: float
    b: float
    c: float
    d: float
    fx: float
    fy: float

    def back(self) -> tuple[float, float]:
        """``Dh^-1 grad psi_model`` by Cramer's rule (as ``solve_2x2``), NaN where
        ``det Dh`` is 0."""
        det = self.a * self.d - self.b * self.c
        if det == 0.0:
            return math.nan, math.nan
        return (self.d * self.fx - self.b * self.fy) / det, (
            self.a * self.fy - self.c * self.fx
        ) / det


@dataclass(frozen=True, slots=True)
class _Region:
    """One wall's certified test that a point is strictly on its free side
    (:meth:`StarNavigationFunction._free_at`): a disk (inside for the boundary,
    outside for an obstacle) or a ring with its holes."""

    outer: bool
    ring: tuple[tuple[float, float], ...] = ()
    holes: tuple[tuple[tuple[float, float], ...], ...] = ()
    disk: tuple[float, float, float] | None = None

    def holds(self, x: float, y: float) -> bool:
        if self.disk is not None:
            cx, cy, r = self.disk
            d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy)
            r2 = r * r
            margin = 1e-12 * (d2 + r2)
            return d2 < r2 - margin if self.outer else d2 > r2 + margin
        inside = inside_ring(self.ring, x, y)
        if inside is None:
            return False
        if self.outer:
            return inside
        if not inside:
            return True
        return any(inside_ring(hole, x, y) is True for hole in self.holes)


def _free_regions(world: World) -> tuple[_Region, ...]:
    """The :class:`_Region` of every wall of ``world``."""

    def ring(points: Any) -> tuple[tuple[float, float], ...]:
        return tuple((float(px), float(py)) for px, py in points)

    out: list[_Region] = []
    b = world.boundary
    if isinstance(b, DiskBoundary):
        out.append(_Region(True, disk=(float(b.center[0]), float(b.center[1]), float(b.radius))))
    elif isinstance(b, (BoxBoundary, PolygonBoundary)):
        out.append(_Region(True, ring(b.shape.vertices)))
    for shape in world.obstacles:
        if isinstance(shape, Circle):
            c = shape.center
            out.append(_Region(False, disk=(float(c[0]), float(c[1]), float(shape.radius))))
        else:
            assert isinstance(shape, Polygon)
            out.append(_Region(False, ring(shape.vertices), tuple(ring(h) for h in shape.holes)))
    return tuple(out)


def _pull_gradient(hx: Jet, hy: Jet, fg: FloatArray) -> FloatArray:
    """``Dh^T grad f``."""
    fx, fy = fg[..., 0], fg[..., 1]
    return np.stack([fx * hx.gx + fy * hy.gx, fx * hx.gy + fy * hy.gy], axis=-1)


def _pull_hessian(hx: Jet, hy: Jet, fg: FloatArray, fh: FloatArray) -> FloatArray:
    """``Dh^T Hess f Dh + sum_k (df/dp_k) Hess h_k``."""
    jac = np.stack([hx.g, hy.g], axis=-2)
    first = np.einsum("...ki,...kl,...lj->...ij", jac, fh, jac)
    return np.asarray(first + fg[..., 0, None, None] * hx.H + fg[..., 1, None, None] * hy.H)


def _max_stretch(nav: StarNavigationFunction) -> float:
    """Largest singular value of ``Dh`` over a grid of the free space."""
    pts = _grid(nav.world, 64)
    jac = nav.star_map.jacobian(pts[nav.free(pts)])
    with np.errstate(invalid="ignore"):
        s = np.linalg.norm(jac, ord=2, axis=(-2, -1))
    return float(np.nanmax(s)) if s.size else 1.0


def _grid(world: World, n: int) -> FloatArray:
    """An ``n``-per-longest-side grid over the world's bounds, ``(K, 2)``."""
    x0, y0, x1, y1 = world.bounds()
    h = max(x1 - x0, y1 - y0) / n
    xs = np.arange(x0 + 0.5 * h, x1, h)
    ys = np.arange(y0 + 0.5 * h, y1, h)
    return np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)


@dataclass(frozen=True, slots=True)
class _Samples:
    """Certificate samples: points ``(K, 2)``, unit directions ``n (K, 2)`` and the
    half-extents ``(r_n, r_t)`` of the box each stands for, along ``n`` and across it;
    the first ``cells`` are the uniform grid's."""

    points: FloatArray
    normal: FloatArray
    r_n: FloatArray
    r_t: FloatArray
    delta: float
    cells: int = 0


_Boxes = tuple[FloatArray, FloatArray, FloatArray, FloatArray]


def _joined(
    pts: list[FloatArray], normals: list[FloatArray], r_n: list[FloatArray], r_t: list[FloatArray]
) -> _Boxes:
    """Lists of box parts joined into one set of boxes."""
    return np.concatenate(pts), np.concatenate(normals), np.concatenate(r_n), np.concatenate(r_t)


def _free_boxes(world: World, boxes: _Boxes) -> _Boxes:
    """The boxes (points, directions, ``r_n``, ``r_t``) whose centres are strictly free,
    beyond rounding (a rosette ray along an edge lies on the wall): a clearance above
    ``FREE_MARGIN * scale``, each wall measured only where it may decide it
    (:func:`~motionlab.geometry.collision.clearance_exceeds`; a rosette round a vertex
    is near its own polygon, seldom another wall)."""
    keep = clearance_exceeds(world, boxes[0], FREE_MARGIN * world.scale)
    out = tuple(np.ascontiguousarray(a[keep]) for a in boxes)
    for a in out:
        a.flags.writeable = False
    return out  # type: ignore[return-value]


@functools.lru_cache(maxsize=2)
def _cells_and_rosettes(
    world: World, walls: tuple[ObstacleFunction, ...], n: int
) -> tuple[_Boxes, _Boxes]:
    """The grid cells and the rosettes round every polygon vertex (kinks of ``beta``,
    and junctions of purged leaves) of the module notes, free centres only: the same
    for every lambda, so kept for the build's lambdas (worlds and walls are immutable)."""
    x0, y0, x1, y1 = world.bounds()
    delta = max(x1 - x0, y1 - y0) / n
    grid = _grid(world, n)
    half = np.full(len(grid), delta / 2)
    cells = _free_boxes(world, (grid, np.broadcast_to([1.0, 0.0], grid.shape), half, half))
    radii = np.geomspace(1e-7 * world.scale, delta, ROSETTE_RADII)
    ring_gap = 0.5 * (radii[1] / radii[0] - 1.0)
    angles = np.linspace(0.0, 2.0 * np.pi, ROSETTE_DIRECTIONS, endpoint=False)
    dirs = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    pts, normals, r_n, r_t = [np.zeros((0, 2))], [np.zeros((0, 2))], [np.zeros(0)], [np.zeros(0)]
    for wall in walls:
        if not isinstance(wall, PolygonFunction):
            continue
        for v in wall.vertices:
            rose = (v + radii[:, None, None] * dirs[None, :, :]).reshape(-1, 2)
            pts.append(rose)
            normals.append(np.broadcast_to(dirs[None], (len(radii), *dirs.shape)).reshape(-1, 2))
            r_n.append(np.repeat(radii * ring_gap, len(angles)))
            r_t.append(np.repeat(radii * np.pi / len(angles), len(angles)))
    rosettes = _free_boxes(world, _joined(pts, normals, r_n, r_t))
    return cells, rosettes


def _det_samples(world: World, walls: tuple[ObstacleFunction, ...], n: int, lam: float) -> _Samples:
    """The grid cells, the boundary-layer boxes and the rosettes of the module notes
    (free centres only), in that order."""
    x0, y0, x1, y1 = world.bounds()
    delta = max(x1 - x0, y1 - y0) / n
    cells, rosettes = _cells_and_rosettes(world, walls, n)
    pts, normals, r_n, r_t = [np.zeros((0, 2))], [np.zeros((0, 2))], [np.zeros(0)], [np.zeros(0)]
    low = LAYER_LOW / max(1.0, lam)
    count = int(np.ceil(np.log(1.0 / low) / np.log(LAYER_RATIO))) + 1
    offsets = np.geomspace(low, 1.0, count) * delta
    edges = np.concatenate([[0.0], np.sqrt(offsets[1:] * offsets[:-1]), [offsets[-1] * 1.1]])
    half_gaps = 0.5 * np.diff(edges) + 0.5 * np.abs(edges[1:] + edges[:-1] - 2 * offsets)
    near_vertex = 1e-6 * world.scale
    for wall in walls:
        count = max(8, int(np.ceil(_perimeter(wall) / (delta * LAYER_SPREAD))))
        boundary, ray = wall.sample_boundary_normals(count)
        spacing = _perimeter(wall) / count
        if isinstance(wall, PolygonFunction):
            diff = boundary[:, None, :] - wall.vertices[None, :, :]
            far = np.min(np.hypot(diff[..., 0], diff[..., 1]), axis=1) > near_vertex
            boundary, ray = boundary[far], ray[far]
        layer = boundary[:, None, :] + offsets[None, :, None] * ray[:, None, :]
        shape = layer.shape[:2]
        pts.append(layer.reshape(-1, 2))
        normals.append(np.broadcast_to(ray[:, None, :], (*shape, 2)).reshape(-1, 2))
        r_n.append(np.broadcast_to(half_gaps, shape).reshape(-1))
        r_t.append(np.full(shape[0] * shape[1], spacing / 2))
    layers = _free_boxes(world, _joined(pts, normals, r_n, r_t))
    parts = (cells, layers, rosettes)
    return _Samples(
        np.concatenate([part[0] for part in parts]),
        np.concatenate([part[1] for part in parts]),
        np.concatenate([part[2] for part in parts]),
        np.concatenate([part[3] for part in parts]),
        delta,
        len(cells[0]),
    )


def _perimeter(wall: ObstacleFunction) -> float:
    if isinstance(wall, CircleFunction):
        return 2.0 * math.pi * wall.radius
    assert isinstance(wall, PolygonFunction)
    d = np.roll(wall.vertices, -1, axis=0) - wall.vertices
    return float(np.sum(np.hypot(d[:, 0], d[:, 1])))


def _det_margin(
    star_map: ComposedMap, samples: _Samples, betas: list[Jet] | None
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """``(det Dh, |d_n det| r_n, |d_t det| r_t, h)`` at the samples, ``BLOCK`` at a time
    (``h``, ``(K, 2)``, the images, reused as the pull-back's guesses).

    Stops after the first block with a ``det Dh <= 0`` (or not finite): the arrays
    returned then cover only the samples evaluated, a prefix, and the check fails
    on them (a lambda too small fails at its first folded block, not after them all).
    """
    parts = []
    for lo in range(0, len(samples.points), BLOCK):
        cut = slice(lo, lo + BLOCK)
        block = _Samples(
            samples.points[cut],
            samples.normal[cut],
            samples.r_n[cut],
            samples.r_t[cut],
            samples.delta,
        )
        part = None if betas is None else [_rows(b, lo, lo + BLOCK) for b in betas]
        det, d_n, d_t, image = _block_margin(star_map, block, part)
        parts.append((det, d_n, d_t, image))
        if not (np.all(np.isfinite(det)) and np.min(det) > 0):
            break
    if not parts:
        empty = np.zeros(0)
        return empty, empty, empty, np.zeros((0, 2))
    return (
        np.concatenate([p[0] for p in parts]),
        np.concatenate([p[1] for p in parts]),
        np.concatenate([p[2] for p in parts]),
        np.concatenate([p[3] for p in parts]),
    )


def _block_margin(
    star_map: ComposedMap, samples: _Samples, betas: list[Jet] | None
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """:func:`_det_margin` of one block."""
    hx, hy = star_map.jets(samples.points, second=True, betas=betas)
    assert hx.hxx is not None and hx.hxy is not None and hx.hyy is not None
    assert hy.hxx is not None and hy.hxy is not None and hy.hyy is not None
    det = hx.gx * hy.gy - hx.gy * hy.gx
    # d det / dq_l = d(hx_x)/dl hy_y + hx_x d(hy_y)/dl - d(hx_y)/dl hy_x - hx_y d(hy_x)/dl
    ddx = hx.hxx * hy.gy + hx.gx * hy.hxy - hx.hxy * hy.gx - hx.gy * hy.hxx
    ddy = hx.hxy * hy.gy + hx.gx * hy.hyy - hx.hyy * hy.gx - hx.gy * hy.hxy
    nx, ny = samples.normal[:, 0], samples.normal[:, 1]
    d_n = np.abs(ddx * nx + ddy * ny) * samples.r_n
    d_t = np.abs(-ddx * ny + ddy * nx) * samples.r_t
    return det, d_n, d_t, np.stack([hx.v, hy.v], axis=-1)


@dataclass(frozen=True, slots=True)
class _DetResult:
    """The check's outcome; ``points`` and ``images``: the first pass's grid cells and
    their images under ``h`` (finite ones), when every sample was evaluated."""

    holds: bool
    det_min: float
    margin: float
    evaluations: int
    worst: tuple[float, float] | None = None
    points: FloatArray = field(default_factory=lambda: np.zeros((0, 2)), repr=False)
    images: FloatArray = field(default_factory=lambda: np.zeros((0, 2)), repr=False)


def _det_check(
    world: World, star_map: ComposedMap, samples: _Samples, betas: list[Jet] | None, budget: int
) -> _DetResult:
    """The adaptive Lipschitz-margin check of ``det Dh > 0`` (module notes, check 1).

    A box passes when ``det > 2 (|d_n det| r_n + |d_t det| r_t)``; a box that
    does not is split in two across its dominant term, until every box passes,
    some ``det <= 0`` is found, or ``budget`` evaluations are spent.
    """
    current = samples
    cur_betas: list[Jet] | None = betas
    evaluations, det_min, margin_min = 0, math.inf, math.inf
    first: tuple[FloatArray, FloatArray] | None = None
    while len(current.points):
        det, d_n, d_t, image = _det_margin(star_map, current, cur_betas)
        if first is None and len(det) == len(current.points):
            # the grid cells' images: the pull-back's guesses (the layers' and
            # rosettes' sit where h stretches most, and Newton stalls from there)
            cells = slice(0, current.cells)
            finite = np.all(np.isfinite(image[cells]), axis=1)
            first = (current.points[cells][finite], image[cells][finite])
        evaluations += len(det)
        if not np.all(np.isfinite(det)) or not np.all(np.isfinite(d_n + d_t)):
            return _DetResult(False, -math.inf, -math.inf, evaluations)
        margin = det - 2.0 * (d_n + d_t)
        det_min = min(det_min, float(np.min(det)))
        if det_min <= 0:
            at = current.points[int(np.argmin(det))]
            worst = (float(at[0]), float(at[1]))
            return _DetResult(False, det_min, float(np.min(margin)), evaluations, worst)
        ok = margin > 0
        if np.any(ok):
            margin_min = min(margin_min, float(np.min(margin[ok])))
        bad = ~ok
        if not np.any(bad):
            break
        if evaluations + 2 * int(np.sum(bad)) > budget:
            at = current.points[int(np.argmin(margin))]
            worst = (float(at[0]), float(at[1]))
            return _DetResult(False, det_min, float(np.min(margin)), evaluations, worst)
        split_n = (d_n > d_t)[bad]
        p, nrm = current.points[bad], current.normal[bad]
        r_n, r_t = current.r_n[bad].copy(), current.r_t[bad].copy()
        tang = np.stack([-nrm[:, 1], nrm[:, 0]], axis=-1)
        axis = np.where(split_n[:, None], nrm, tang)
        step = np.where(split_n, r_n, r_t) / 2.0
        r_n = np.where(split_n, r_n / 2.0, r_n)
        r_t = np.where(split_n, r_t, r_t / 2.0)
        kids = np.concatenate([p + step[:, None] * axis, p - step[:, None] * axis])
        keep = clearance_exceeds(world, kids)
        current = _Samples(
            kids[keep],
            np.concatenate([nrm, nrm])[keep],
            np.concatenate([r_n, r_n])[keep],
            np.concatenate([r_t, r_t])[keep],
            samples.delta,
        )
        cur_betas = None
    if first is None:
        return _DetResult(True, det_min, margin_min, evaluations)
    return _DetResult(True, det_min, margin_min, evaluations, None, *first)


def _boundary_error(
    star_map: ComposedMap, original: tuple[ObstacleFunction, ...], n: int, scale: float
) -> float:
    """Largest ``| |h(b) - p_i| - rho_i | / scale`` over sampled points of the world's walls.

    Every wall's samples are mapped in one evaluation (the map is evaluated point by
    point, so these are the numbers of one evaluation per wall, without its fixed
    cost of a few milliseconds each time).
    """
    samples = [wall.sample_boundary(n) for wall in original]
    images = np.split(star_map(np.concatenate(samples)), np.cumsum([len(b) for b in samples])[:-1])
    worst = 0.0
    for i, hb in enumerate(images):
        r = np.hypot(*(hb - star_map.centers[i]).T)
        worst = max(worst, float(np.max(np.abs(r - star_map.radii[i]))) / scale)
    return worst


def _model_sphere_world(centers: FloatArray, radii: FloatArray, goal: FloatArray) -> World:
    return World(
        obstacles=tuple(Circle(c, r) for c, r in zip(centers[1:], radii[1:], strict=True)),
        boundary=DiskBoundary(centers[0], radii[0]),
        goal=(float(goal[0]), float(goal[1])),
    )


def _morse_ok(count: MorseCount, obstacles: int) -> bool:
    return count.holds and count.minima == 1 and count.saddles == obstacles and count.maxima == 0


def _model_kappa(model: World, obstacles: int, kappa: float | str) -> tuple[float, MorseCount]:
    """``kappa`` (or for ``'auto'`` the smallest whole kappa whose model function has the
    goal, one saddle per obstacle and nothing else) with the model's critical points."""
    if kappa != "auto":
        if isinstance(kappa, (str, bool)) or not isinstance(kappa, (int, float)):
            raise ParameterError(f"kappa: expected a number >= 1 or 'auto', got {kappa!r}")
        value = float(kappa)
        if not (math.isfinite(value) and value >= 1.0):
            raise ParameterError(f"kappa: must be a finite number >= 1, got {kappa!r}")
        return value, navigation_critical_points(model, value)
    for k in range(1, KAPPA_MAX + 1):
        count = navigation_critical_points(model, float(k))
        if _morse_ok(count, obstacles):
            return float(k), count
    raise ParameterError(
        f"kappa: no whole kappa up to {KAPPA_MAX} makes the model sphere world's function "
        "a navigation function; give kappa explicitly"
    )


def _pull_back(
    nav: StarNavigationFunction, targets: FloatArray, guesses: FloatArray, images: FloatArray
) -> list[FloatArray | None]:
    """The ``q`` with ``h(q) = target`` for each of ``targets (n, 2)``, or None.

    Newton's method from the guess whose image is nearest (:func:`_newton_preimage`).
    """
    tol = 1e-12 * nav.world.scale
    near = np.argmin(np.hypot(*(images[None] - targets[:, None]).transpose(2, 0, 1)), axis=1)
    return [
        _newton_preimage(nav, (float(tx), float(ty)), guesses[k], tol)
        for (tx, ty), k in zip(targets, near, strict=True)
    ]


def _newton_preimage(
    nav: StarNavigationFunction, target: tuple[float, float], guess: FloatArray, tol: float
) -> FloatArray | None:
    """Newton's method on ``h(q) = target`` from ``guess``, one point on Python floats
    (:meth:`StarNavigationFunction.map_at`), with a backtracking line search that keeps
    each iterate strictly free and shrinks the residual; the ``q`` reached when a step
    is below ``tol``, or when the step halves to ``1e-12`` with the residual within
    ``tol``; None otherwise (or after 100 steps)."""
    tx, ty = target

    def residual(x: float, y: float) -> tuple[float, float, float, float, float, float]:
        hx, hy = nav.map_at(x, y)
        return hx.v - tx, hy.v - ty, hx.gx, hx.gy, hy.gx, hy.gy

    qx, qy = float(guess[0]), float(guess[1])
    r0, r1, a, b, c, d = residual(qx, qy)
    for _ in range(100):
        det = a * d - b * c
        if not all(math.isfinite(v) for v in (a, b, c, d)) or det == 0.0:
            return None
        sx, sy = (d * r0 - b * r1) / det, (a * r1 - c * r0) / det
        t = 1.0
        while True:
            x, y = qx - t * sx, qy - t * sy
            if nav._free_at(x, y, strict=True):
                trial = residual(x, y)
                if math.hypot(trial[0], trial[1]) < math.hypot(r0, r1):
                    r0, r1, a, b, c, d = trial
                    break
            t *= 0.5
            if t <= 1e-12:
                return np.array([qx, qy]) if math.hypot(r0, r1) <= tol else None
        qx, qy = x, y
        if math.hypot(t * sx, t * sy) <= tol:
            return np.array([qx, qy])
    return None


def _composed_critical_points(
    nav: StarNavigationFunction,
    model_points: tuple[CriticalPoint, ...],
    guesses: tuple[FloatArray, FloatArray] | None = None,
) -> list[CriticalPoint]:
    """The model's critical points pulled back through ``h``, classified by the composed Hessian.

    Given ``det Dh > 0`` (check 1) ``h`` is a diffeomorphism onto the model's free
    space, so these are all of ``phi``'s critical points. Each preimage is solved
    by Newton's method on ``h(q) = p`` (:func:`_pull_back`), from ``guesses``
    (free points and their images: the certificate's grid cells) or, without them,
    a 200-per-side grid (also for the points the cells' Newton runs miss); the
    kind is read from the Hessian of ``psi o h`` there (``phi``'s at the goal),
    independently of the model's.
    """

    def grid_guesses() -> tuple[FloatArray, FloatArray]:
        grid = _grid(nav.world, 200)
        grid = grid[nav.free(grid)]
        with np.errstate(all="ignore"):
            images = nav.star_map(grid)
        ok = np.all(np.isfinite(images), axis=1)
        return grid[ok], images[ok]

    targets = [p for p in model_points if p.value != 0.0]
    wanted = np.array([p.point for p in targets]).reshape(-1, 2)
    found = _pull_back(nav, wanted, *(grid_guesses() if guesses is None else guesses))
    missed = [k for k, q in enumerate(found) if q is None]
    if guesses is not None and missed:
        # Newton from the sample whose image is nearest can stall in a thin layer
        # (problem 2's U saddle, 1e-3 below its bottom arm): the grid's guesses again
        again = _pull_back(nav, wanted[missed], *grid_guesses())
        for k, q in zip(missed, again, strict=True):
            found[k] = q
    preimages = dict(zip([id(p) for p in targets], found, strict=True))
    # the preimages' Hessians and values in one evaluation
    solved = [q for q in found if q is not None]
    at = np.array(solved).reshape(-1, 2)
    hessians = nav.psi_hessian(at) if len(solved) else np.zeros((0, 2, 2))
    values = nav.value(at) if len(solved) else np.zeros(0)
    row = {id(q): k for k, q in enumerate(solved)}
    out: list[CriticalPoint] = []
    for point in model_points:
        if point.value == 0.0:
            eig = np.linalg.eigvalsh(nav.hessian(nav.goal))
            g = (float(nav.goal[0]), float(nav.goal[1]))
            out.append(CriticalPoint(g, "minimum", 0.0, (float(eig[0]), float(eig[1]))))
            continue
        q = preimages[id(point)]
        if q is None:
            continue
        hess = hessians[row[id(q)]]
        eig = np.linalg.eigvalsh(0.5 * (hess + hess.T))
        kind: Any = "minimum" if eig[0] > 0 else "maximum" if eig[1] < 0 else "saddle"
        out.append(
            CriticalPoint(
                (float(q[0]), float(q[1])),
                kind,
                float(values[row[id(q)]]),
                (float(eig[0]), float(eig[1])),
            )
        )
    return out


def star_navigation_function(
    world: World,
    *,
    lam: float | str = "auto",
    kappa: float | str = "auto",
    radius_fraction: float = 0.5,
    resolution: int = 160,
    lambda_max: float = LAMBDA_MAX,
    det_budget: int = 2_000_000,
) -> StarNavigationFunction:
    """The navigation function of a star world (module notes), built once per world
    and choice of parameters in a process.

    Worlds are frozen and hashable, and the function is immutable, so the last
    ``CACHE_SIZE`` functions built are kept: ``ml.plan('navigation', world)``,
    ``ml.field('navigation', world)`` and the critical points of one world share
    one build and one certificate. Arguments that are not hashable are built
    every time. Parameters, returns and raises: :func:`build_star_navigation_function`.
    """
    key = (world, lam, kappa, radius_fraction, resolution, lambda_max, det_budget)
    try:
        hash(key)
    except TypeError:
        return _build(*key)
    return _cached_build(*key)


def _build(
    world: World,
    lam: float | str,
    kappa: float | str,
    radius_fraction: float,
    resolution: int,
    lambda_max: float,
    det_budget: int,
) -> StarNavigationFunction:
    return build_star_navigation_function(
        world,
        lam=lam,
        kappa=kappa,
        radius_fraction=radius_fraction,
        resolution=resolution,
        lambda_max=lambda_max,
        det_budget=det_budget,
    )


_cached_build = functools.lru_cache(maxsize=CACHE_SIZE)(_build)


def build_star_navigation_function(
    world: World,
    *,
    lam: float | str = "auto",
    kappa: float | str = "auto",
    radius_fraction: float = 0.5,
    resolution: int = 160,
    lambda_max: float = LAMBDA_MAX,
    det_budget: int = 2_000_000,
) -> StarNavigationFunction:
    """The navigation function of a star world (module notes).

    Parameters
    ----------
    world : World
        A bounded world whose boundary and obstacles are star-shaped
        (circles, convex or star-shaped polygons), with a goal.
    lam : float or 'auto'
        ``lambda > 0``; ``'auto'`` grows it (doubling from ``LAMBDA_START``)
        until the certificate holds.
    kappa : float or 'auto'
        The model function's ``kappa >= 1``; ``'auto'``: the smallest whole
        kappa for which the model sphere world's function is Morse-correct.
    radius_fraction : float
        ``rho_i`` as a fraction of the distance from a polygon's centre to its
        boundary, in ``(0, 1)``.
    resolution : int
        Certificate grid cells along the world's longest side.
    lambda_max : float
        The budget: largest lambda tried by ``'auto'``.
    det_budget : int
        Largest number of ``det Dh`` evaluations of one lambda's check.

    Returns
    -------
    StarNavigationFunction
        With ``certificate`` for the lambda returned (for ``'auto'`` the first
        that certified, else the last tried, with ``holds`` false).

    Raises
    ------
    WorldError
        No goal.
    ParameterError
        A world outside the method's reach (:func:`star_walls`) or a bad parameter.
    """
    if world.goal is None:
        raise WorldError("goal: a navigation function needs a goal point")
    if isinstance(resolution, bool) or not isinstance(resolution, int) or resolution < 8:
        raise ParameterError(f"resolution: expected a whole number >= 8, got {resolution!r}")
    star_world = star_walls(world)
    walls = star_world.walls
    goal = np.array(world.goal, dtype=float)
    centers, radii = model_world(walls, goal, radius_fraction)
    obstacles = len(walls) - 1
    k, model_count = _model_kappa(_model_sphere_world(centers, radii, goal), obstacles, kappa)
    signs = np.array([-1.0] + [1.0] * (len(walls) - 1))
    model = NavigationFunction(goal=goal, kappa=k, centers=centers, radii=radii, signs=signs)
    scale = world.scale
    sat, goal_sat = saturation_lengths(star_world.original, goal)
    # Samples (and, without purges, their lambda-free betas) shared by every
    # lambda <= 1, made when the first such lambda is certified.
    fixed: list[tuple[_Samples, list[Jet] | None]] = []

    def samples_for(lam_value: float) -> tuple[_Samples, list[Jet] | None]:
        if lam_value > 1.0:
            return _det_samples(world, star_world.original, resolution, lam_value), None
        if not fixed:
            shared = _det_samples(world, star_world.original, resolution, 1.0)
            shared_betas: list[Jet] | None = None
            if not star_world.trees:
                with np.errstate(all="ignore"):
                    shared_betas = wall_jets(walls, shared.points, True)
            fixed.append((shared, shared_betas))
        return fixed[0]

    # each purge's own lambda (StarWorld.purge_lambdas), from the lambda-1 samples
    purge_lams: tuple[float, ...] = ()
    if star_world.trees:
        points = samples_for(1.0)[0].points
        purge_lams = star_world.purge_lambdas(sat, goal, goal_sat, points, lambda_max)

    def certify(lam_value: float) -> tuple[StarNavigationFunction, Certificate]:
        samples, betas = samples_for(lam_value)
        smap = ComposedMap(
            star_world.purges(sat, goal, goal_sat, purge_lams),
            StarMap(walls, centers, radii, goal, lam_value, sat, goal_sat),
        )
        with np.errstate(all="ignore"):
            det = _det_check(world, smap, samples, betas, det_budget)
        det_min, det_margin = det.det_min, det.margin
        err = _boundary_error(smap, star_world.original, 4 * resolution, scale)
        base = StarNavigationFunction(world, smap, model)
        ok = det.holds and err <= 1e-9
        n_s, delta = det.evaluations, samples.delta
        cert = Certificate(lam_value, k, False, det_min, det_margin, n_s, delta, err)
        if not ok:
            return base, cert
        guesses = (det.points, det.images) if len(det.points) else None
        points = _composed_critical_points(base, model_count.points, guesses)
        mins = sum(p.kind == "minimum" for p in points)
        sads = sum(p.kind == "saddle" for p in points)
        maxs = sum(p.kind == "maximum" for p in points)
        holds = (
            _morse_ok(model_count, obstacles)
            and len(points) == len(model_count.points)
            and (mins, sads, maxs) == (1, obstacles, 0)
        )
        cert = Certificate(
            lam_value,
            k,
            holds,
            det_min,
            det_margin,
            n_s,
            delta,
            err,
            mins,
            sads,
            maxs,
            tuple(points),
        )
        return base, cert

    if lam != "auto":
        number = isinstance(lam, (int, float, np.integer, np.floating)) and not isinstance(
            lam, bool
        )
        if not (number and math.isfinite(float(lam)) and float(lam) > 0):
            raise ParameterError(f"lambda: expected a number > 0 or 'auto', got {lam!r}")
        nav, cert = certify(float(lam))
        return StarNavigationFunction(world, nav.star_map, model, cert, (cert.to_dict(),))
    trials: list[dict[str, Any]] = []
    lam_value = LAMBDA_START
    while True:
        nav, cert = certify(lam_value)
        trials.append(cert.to_dict())
        if cert.holds or lam_value * 2 > lambda_max:
            return StarNavigationFunction(world, nav.star_map, model, cert, tuple(trials))
        lam_value *= 2.0


def star_morse_count(
    nav: StarNavigationFunction, region: tuple[float, float, float, float] | None = None
) -> MorseCount:
    """Every critical point of ``phi`` in ``region`` ``(xmin, ymin, xmax, ymax)`` (default:
    the world's bounds), with the
    Morse check ``minima - saddles + maxima = 1 - M``.

    With a certificate that holds, ``h`` is a diffeomorphism and the points are the
    model's pulled back and classified by the composed Hessian (module notes,
    check 3); otherwise they are searched on the composed function directly
    (:func:`motionlab.fields.critical.find_critical_points`), which may miss
    points inside switching layers thinner than its grid.
    """
    from motionlab.fields.critical import find_critical_points

    x0, y0, x1, y1 = nav.world.bounds()
    box = (x0, y0, x1, y1) if region is None else region
    cert = nav.certificate
    if cert is not None and cert.holds:
        found: list[CriticalPoint] = list(cert.critical_points)
    else:
        found = find_critical_points(
            nav.value, nav.gradient, nav.hessian, box, nav.free, nav.length_scale()
        )
    inside = [p for p in found if box[0] <= p.point[0] <= box[2] and box[1] <= p.point[1] <= box[3]]
    inside.sort(key=lambda p: p.value)
    mins = sum(p.kind == "minimum" for p in inside)
    sads = sum(p.kind == "saddle" for p in inside)
    maxs = sum(p.kind == "maximum" for p in inside)
    expected = 1 - nav.obstacle_count
    covers = box[0] <= x0 and box[1] <= y0 and box[2] >= x1 and box[3] >= y1
    holds = covers and mins - sads + maxs == expected
    return MorseCount(tuple(inside), mins, sads, maxs, expected, holds, covers)
