"""Trees of stars: decomposing a non-star polygon, and purging its leaves into their parents.

Rimon & Koditschek (1991, sec. 5) reach obstacles that are not star-shaped
but are unions of stars arranged as a tree: each leaf overlaps its parent, and
a *purging* transformation, analytic and the identity on every other
boundary, pushes the leaf into its parent; purges compose, leaves first, until
every obstacle is a star, and then the star-to-sphere map applies.

Decomposition
-------------
A polygon that is not star-shaped is cut along a chord that extends one edge
at a reflex vertex to the next boundary point (the classic convex
decomposition by reflex extensions); pieces that are still not stars are cut
again. Every extension of both edges at every reflex vertex is tried, shortest
chord first, depth first with a budget, and the first decomposition whose tree
passes the purge conditions below is kept. The chords of a simple polygon cut
it into pieces whose adjacency graph is a tree; its root is the piece with
the most neighbours (the largest on ties).

Each leaf is extended across its chord into its parent by a triangular *tip*
(the chord's endpoints and a point at depth ``TIP_DEPTH`` of the parent's
width behind the chord's midpoint), so leaf and parent overlap in a set with
interior, and the leaf's centre ``c_l`` is the tip's centroid. Conditions
checked (a ``ParameterError`` names the obstacle otherwise): the tip lies
inside the parent, the leaf with its tip is star-shaped about ``c_l``, and
every ray from ``c_l`` to the leaf's free boundary crosses the chord (so the
free boundary can be pushed onto the chord).

The purge (one leaf ``L`` into its parent ``P`` across the chord line ``e``)
--------------------------------------------------------------------------
With ``n`` the chord's unit normal into the leaf and ``h_e`` the distance of
``c_l`` from the chord's line,

.. math::

    T_L(q) = c_l + (q - c_l) \\frac{h_e + \\beta_L(q)}
              {\\sqrt{((q - c_l) \\cdot n)^2 + \\beta_L(q)^2}},

which sends each point of the leaf's free boundary (``beta_L = 0``) along its
ray from ``c_l`` onto the chord (the part of ``P``'s boundary inside ``L``),
increasing along the ray there; the ``beta_L^2`` in the root keeps it analytic
where ``(q - c_l) . n`` vanishes (a line through free space), unlike the bare
central projection. The purge is ``f(q) = q + sigma_L (T_L(q) - q)`` with the
switch ``sigma_L`` of :mod:`motionlab.fields.star.star_map` built from every
wall present at that stage (including ``P``), so ``f`` is the identity on
every other boundary exactly (``sigma_L = 0`` there) and ``T_L`` on the
leaf's. Its image of the tree minus the leaf is the tree with ``P`` in place
of ``P u L``. This is Rimon & Koditschek's purging transformation [1]_ (sec.
5): a leaf is flattened onto the part of its parent's boundary it covers, so
that after the purges only stars are left for the star-to-sphere map.

The purge's own lambda
----------------------
Within its switching layer the purge moves the leaf's boundary the whole way
onto the chord (problem 2's U: up to 2.6, its top arm's tip onto the chord
at ``x = 13.5``), so ``f`` stretches the normal direction there by about that
distance over the layer's width, which shrinks like ``1 / lambda``; behind it
the star map's own layer stretches again. With the star map's lambda (128 on
problem 2) for both, the composed layer along the leaf was about ``1e-5``
thick, ``Dh``'s singular values reached ``9e5`` and ``7e-4`` there, and a
point's rounding alone (``1.8e-15`` at ``x = 11``) moved the model point by
``1e-9``: more than the model's whole path round the leaf's tip corner at the
clearance the descent hugged it, so descents stalled at the arm's corners.
Each purge therefore gets its own lambda
(:meth:`~motionlab.fields.star.star_navigation.StarWorld.purge_lambdas`): the
smallest ``1/16 * 2^k`` whose purge has ``det Df > 0`` at the certificate's
samples (2 on problem 2, where 1 folds beside the quadrilateral); the
certificate then checks the composed map as for any other lambda. The
thicker layer (about 60 times on problem 2) is what lets the descent
(:func:`motionlab.planners.star_navigation.descend_starts`) round the leaf's
corners.

Junctions
---------
Where the leaf's free boundary meets the parent's (problem 2's U: ``(13.5,
9)``, straight, and ``(13.5, 7.5)``, a concave corner) both ``beta_L`` and
``beta_P`` vanish, but ``T_L`` fixes the junction itself, so the purge's
displacement vanishes there and ``det Df`` stays positive (checked on
rosettes round each junction down to ``1e-7`` of the world's size). The fold
that once kept problem 2 from certifying was not the purge's: the cut leaves
the root with a vertex between collinear edges (the chord and the rest of
its side), where the R-conjunction dips, and the root's centre sees its far
corners at grazing angles, where ``R_0``'s conjunction is not monotone along
the rays; :class:`~motionlab.fields.star.beta.PolygonFunction` merges
collinear edges and :func:`~motionlab.fields.star.beta.monotone_polygon`
picks a conjunction that is monotone along the rays.

References
----------
.. [1] E. Rimon and D. E. Koditschek, "The construction of analytic
   diffeomorphisms for exact robot navigation on star worlds", Trans. AMS
   327(1) (1991) 71-116, doi:10.1090/S0002-9947-1991-1000144-1.
.. [2] J. M. Keil, "Decomposing a polygon into simpler components", SIAM J.
   Computing 14(4) (1985) 799-817, doi:10.1137/0214056.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Generic

import numpy as np
from numpy.typing import NDArray

from motionlab.errors import ParameterError
from motionlab.fields.star.beta import (
    ObstacleFunction,
    PolygonFunction,
    kernel_center,
    wall_jets,
)
from motionlab.fields.star.jet import AnyJet, Jet, PointJet, coordinates, point_coordinates
from motionlab.fields.star.star_map import goal_of, saturated, switch

__all__ = ["TIP_DEPTH", "PurgeMap", "StarTree", "decompose", "explicit_tree"]

FloatArray = NDArray[np.float64]

# The tip's depth behind the chord, as a fraction of the parent's width there.
TIP_DEPTH = 0.3
# Largest number of cut attempts of one decomposition.
MAX_CUTS = 200


@dataclass(frozen=True, slots=True)
class StarTree:
    """A polygon as a tree of star-shaped pieces.

    Attributes
    ----------
    pieces : tuple of (K, 2) ndarray
        Counter-clockwise pieces; a leaf's includes its tip into its parent.
    parents : tuple of int
        ``parents[k]`` is piece ``k``'s parent, ``-1`` for the root.
    chords : tuple of ((2,) ndarray, (2,) ndarray) or None
        The chord piece ``k`` shares with its parent (None for the root).
    centers : tuple of (2,) ndarray
        Each piece's star centre (a leaf's: its tip's centroid).
    """

    pieces: tuple[FloatArray, ...]
    parents: tuple[int, ...]
    chords: tuple[tuple[FloatArray, FloatArray] | None, ...]
    centers: tuple[FloatArray, ...]

    @property
    def root(self) -> int:
        """Index of the root piece."""
        return self.parents.index(-1)

    def purge_order(self) -> list[int]:
        """Non-root pieces, every child before its parent."""
        depth = []
        for k in range(len(self.parents)):
            d, p = 0, self.parents[k]
            while p != -1:
                d, p = d + 1, self.parents[p]
            depth.append(d)
        return sorted((k for k in range(len(depth)) if depth[k] > 0), key=lambda k: -depth[k])


def _ccw(ring: FloatArray) -> FloatArray:
    x, y = ring[:, 0], ring[:, 1]
    area = 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
    return ring if area > 0 else ring[::-1].copy()


def _is_star(ring: FloatArray) -> bool:
    try:
        kernel_center(ring, "piece")
    except ParameterError:
        return False
    return True


def _chords(ring: FloatArray) -> list[tuple[FloatArray, FloatArray]]:
    """Extensions of both edges at every reflex vertex to the next boundary point."""
    import shapely

    poly = shapely.Polygon(ring)
    n = len(ring)
    size = float(np.max(np.ptp(ring, axis=0)))
    out = []
    for k in range(n):
        prev, v, nxt = ring[k - 1], ring[k], ring[(k + 1) % n]
        cross = (v[0] - prev[0]) * (nxt[1] - v[1]) - (v[1] - prev[1]) * (nxt[0] - v[0])
        if cross >= 0:
            continue  # convex corner
        for d in (v - prev, v - nxt):
            d = d / np.hypot(*d)
            far = v + 4.0 * size * d
            hit = shapely.LineString([v + 1e-9 * size * d, far]).intersection(poly.exterior)
            pts = [np.array(g.coords[0]) for g in getattr(hit, "geoms", [hit]) if not g.is_empty]
            if not pts:
                continue
            end = min(pts, key=lambda p: float(np.hypot(*(p - v))))
            mid = 0.5 * (v + end)
            if poly.contains(shapely.Point(mid)):
                out.append((v.copy(), end))
    out.sort(key=lambda c: float(np.hypot(*(c[1] - c[0]))))
    return out


def _split(ring: FloatArray, chord: tuple[FloatArray, FloatArray]) -> list[FloatArray]:
    import shapely
    from shapely.ops import split

    poly = shapely.Polygon(ring)
    a, b = chord
    d = (b - a) / np.hypot(*(b - a))
    size = float(np.max(np.ptp(ring, axis=0)))
    line = shapely.LineString([a - 1e-9 * size * d, b + 1e-9 * size * d])
    parts = split(poly, line)
    out = []
    for g in parts.geoms:
        ring = np.array(g.exterior.coords[:-1], dtype=float)
        # the cut line was lengthened by 1e-9 size: drop the near-duplicate vertices
        gap = np.hypot(*(ring - np.roll(ring, -1, axis=0)).T)
        out.append(_ccw(ring[gap > 1e-7 * size]))
    return out


def _pieces(ring: FloatArray, budget: list[int]) -> list[list[FloatArray]]:
    """Candidate decompositions of ``ring`` into star pieces, best first (lazy-ish)."""
    if _is_star(ring):
        return [[ring]]
    out: list[list[FloatArray]] = []
    for chord in _chords(ring):
        if budget[0] <= 0:
            break
        budget[0] -= 1
        parts = _split(ring, chord)
        if len(parts) != 2:
            continue
        left = _pieces(parts[0], budget)
        right = _pieces(parts[1], budget)
        if left and right:
            out.append(left[0] + right[0])
        if len(out) >= 4:
            break
    return out


def _shared_chord(
    a: FloatArray, b: FloatArray, size: float
) -> tuple[FloatArray, FloatArray] | None:
    import shapely

    inter = shapely.Polygon(a).intersection(shapely.Polygon(b))
    if inter.geom_type not in ("LineString", "MultiLineString"):
        return None
    line = shapely.line_merge(inter) if inter.geom_type == "MultiLineString" else inter
    if line.geom_type != "LineString" or line.length <= 1e-9 * size:
        return None
    c = np.array(line.coords, dtype=float)
    return c[0], c[-1]


def _build(rings: list[FloatArray], name: str) -> StarTree:
    """Tree, tips and centres for star pieces of one polygon (module notes)."""
    import shapely

    size = max(float(np.max(np.ptp(r, axis=0))) for r in rings)
    n = len(rings)
    adj: dict[int, dict[int, tuple[FloatArray, FloatArray]]] = {k: {} for k in range(n)}
    for i in range(n):
        for j in range(i):
            chord = _shared_chord(rings[i], rings[j], size)
            if chord is not None:
                adj[i][j] = chord
                adj[j][i] = chord
    root = max(range(n), key=lambda k: (len(adj[k]), shapely.Polygon(rings[k]).area))
    parents = [-2] * n
    parents[root] = -1
    order = [root]
    for k in order:
        for j in adj[k]:
            if parents[j] == -2:
                parents[j] = k
                order.append(j)
    if -2 in parents:
        raise ParameterError(f"{name}: its star pieces do not form a connected tree")
    pieces: list[FloatArray] = [r.copy() for r in rings]
    chords: list[tuple[FloatArray, FloatArray] | None] = [None] * n
    centers: list[FloatArray] = [np.zeros(2)] * n
    centers[root] = kernel_center(rings[root], f"{name}: root piece")
    for k in order[1:]:
        p = parents[k]
        a, b = adj[k][p]
        pieces[k], centers[k] = _tip(rings[k], rings[p], a, b, name)
        chords[k] = (a, b)
    return StarTree(tuple(pieces), tuple(parents), tuple(chords), tuple(centers))


def _tip(
    leaf: FloatArray, parent: FloatArray, a: FloatArray, b: FloatArray, name: str
) -> tuple[FloatArray, FloatArray]:
    """The leaf with a triangular tip behind chord ``a b`` into the parent, and its centre."""
    import shapely

    mid = 0.5 * (a + b)
    d = (b - a) / np.hypot(*(b - a))
    normal = np.array([-d[1], d[0]])
    if shapely.Polygon(parent).contains(shapely.Point(mid + 1e-6 * normal)):
        into_parent = normal
    else:
        into_parent = -normal
    ray = shapely.LineString([mid + 1e-9 * into_parent, mid + 1e6 * into_parent])
    hit = ray.intersection(shapely.Polygon(parent).exterior)
    width = shapely.Point(mid).distance(hit) if not hit.is_empty else 0.0
    depth = TIP_DEPTH * min(width, float(np.hypot(*(b - a))))
    apex = mid + depth * into_parent
    center = (a + b + apex) / 3.0
    # insert the apex between the chord's endpoints in the leaf's ring
    n = len(leaf)
    ring = None
    for k in range(n):
        p, q = leaf[k], leaf[(k + 1) % n]
        if {tuple(np.round(p, 12)), tuple(np.round(q, 12))} == {
            tuple(np.round(a, 12)),
            tuple(np.round(b, 12)),
        }:
            ring = np.insert(leaf, k + 1, apex, axis=0)
            break
    tip = shapely.Polygon([a, b, apex])
    if ring is None or not shapely.Polygon(parent).buffer(1e-9).contains(tip):
        raise ParameterError(f"{name}: a leaf's tip does not fit inside its parent piece")
    ring = _ccw(ring)
    if not _sees(ring, center):
        raise ParameterError(f"{name}: a leaf is not star-shaped about its tip's centre")
    # every leaf vertex beyond the chord projects from the centre inside the chord
    m = -into_parent  # unit normal into the leaf
    h_e = float((a - center) @ m)
    for v in ring:
        s = float((v - center) @ m)
        if s <= 1e-12:
            continue
        x = center + (v - center) * (h_e / s)
        t = float((x - a) @ d) / float(np.hypot(*(b - a)))
        if not -1e-9 <= t <= 1 + 1e-9:
            raise ParameterError(
                f"{name}: a leaf's boundary is not seen through its chord from its centre"
            )
    return ring, center


def _sees(ring: FloatArray, center: FloatArray) -> bool:
    """Whether ``center`` is strictly inside the kernel of ``ring``."""
    ends = np.roll(ring, -1, axis=0)
    d = ends - ring
    side = d[:, 0] * (center[1] - ring[:, 1]) - d[:, 1] * (center[0] - ring[:, 0])
    return bool(np.all(side > 1e-12 * float(np.max(np.ptp(ring, axis=0))) ** 2))


def decompose(vertices: FloatArray, name: str) -> StarTree:
    """A non-star polygon as a tree of stars (module notes).

    Raises
    ------
    ParameterError
        When no decomposition within the budget passes the purge conditions.
    """
    ring = _ccw(np.asarray(vertices, dtype=float))
    errors = []
    for rings in _pieces(ring, [MAX_CUTS]):
        try:
            return _build(rings, name)
        except ParameterError as exc:
            errors.append(str(exc))
    why = errors[0] if errors else f"{name}: no decomposition into star pieces was found"
    raise ParameterError(f"{why} (not star-shaped and not decomposed into a tree of stars)")


def explicit_tree(pieces: list[FloatArray], name: str) -> StarTree:
    """A tree from pieces given by the user (their union must be the obstacle)."""
    rings = [_ccw(np.asarray(p, dtype=float)) for p in pieces]
    for k, r in enumerate(rings):
        if not _is_star(r):
            raise ParameterError(f"{name}: tree piece {k} is not star-shaped")
    return _build(rings, name)


@dataclass(frozen=True, slots=True, eq=False)
class PurgeMap:
    """``f(q) = q + sigma_L (T_L(q) - q)``: one leaf pushed into its parent (module notes).

    Attributes
    ----------
    leaf : PolygonFunction
        The leaf with its tip, centred at ``c_l``.
    walls : tuple of ObstacleFunction
        Every wall present at this stage, the leaf at ``index``.
    index : int
    saturation : (W,) ndarray
    normal : (2,) ndarray
        The chord's unit normal into the leaf.
    height : float
        ``h_e``.
    goal : (2,) ndarray
    goal_saturation, lam : float
        ``l_d`` and the purge's own lambda (module notes).
    """

    leaf: PolygonFunction
    walls: tuple[ObstacleFunction, ...]
    index: int
    saturation: FloatArray
    normal: FloatArray
    height: float
    goal: FloatArray
    goal_saturation: float
    lam: float

    def jets(self, points: FloatArray, second: bool = True) -> tuple[Jet, Jet]:
        """``f`` at ``points (..., 2)`` as jets."""
        return self.switched(self.unswitched(points, second), self.lam)

    def unswitched(self, points: FloatArray, second: bool = True) -> PurgeTerms[Jet]:
        """Everything in ``f`` at ``points (..., 2)`` that does not depend on ``lambda``."""
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            betas = wall_jets(self.walls, points, second)
            return self._terms(*coordinates(points, second), betas)

    def _terms(self, x: AnyJet, y: AnyJet, betas: list[AnyJet]) -> PurgeTerms[AnyJet]:
        """``(b, gamma, mx, my)`` of :class:`PurgeTerms` from the coordinates and the betas."""
        gamma = goal_of(x, y, self.goal, self.goal_saturation)
        beta = betas[self.index]
        c = self.leaf.center
        dx, dy = x - float(c[0]), y - float(c[1])
        along = dx * float(self.normal[0]) + dy * float(self.normal[1])
        factor = (beta + self.height) / (along.square() + beta.square()).sqrt()
        mx = dx * factor + float(c[0]) - x
        my = dy * factor + float(c[1]) - y
        return PurgeTerms(x, y, saturated(betas, self.saturation), gamma, mx, my)

    def jets_at(self, x: float, y: float) -> tuple[PointJet, PointJet]:
        """:meth:`jets` (first order) at the one point ``(x, y)``, on Python floats.

        Raises ZeroDivisionError on a wall (where the arrays give NaN).
        """
        betas = [w.jet_at(x, y) for w in self.walls]
        return self._switch(self._terms(*point_coordinates(x, y), betas), self.lam)

    def switched(self, terms: PurgeTerms[Jet], lam: float) -> tuple[Jet, Jet]:
        """``f = q + sigma_L (T_L(q) - q)`` from its ``lambda``-free ``terms``, with ``lam``."""
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            return self._switch(terms, lam)

    def _switch(self, terms: PurgeTerms[AnyJet], lam: float) -> tuple[AnyJet, AnyJet]:
        sigma = switch([], self.saturation, terms.gamma, self.index, lam, terms.b)
        return terms.x + sigma * terms.mx, terms.y + sigma * terms.my


@dataclass(frozen=True, slots=True, eq=False)
class PurgeTerms(Generic[AnyJet]):
    """The ``lambda``-free terms of a purge at some points (:meth:`PurgeMap.unswitched`).

    Attributes
    ----------
    x, y : Jet or PointJet
        The coordinates.
    b : list of Jet or PointJet
        The saturated obstacle functions of the stage's walls.
    gamma : Jet or PointJet
        The goal function.
    mx, my : Jet or PointJet
        ``T_L(q) - q``.
    """

    x: AnyJet
    y: AnyJet
    b: list[AnyJet]
    gamma: AnyJet
    mx: AnyJet
    my: AnyJet
