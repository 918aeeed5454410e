"""Attractive/repulsive potential: exact value, gradient and Hessian.

The total potential (Choset et al. 2005, ch. 4.1; Khatib 1986) is

.. math::

    U(q) = U_{att}(q) + \\sum_i U_{rep,i}(q),

with the combined conic/quadratic attraction to the goal :math:`q_g`
(``d = |q - q_g|``)

.. math::

    U_{att} = \\tfrac12 \\zeta d^2 \\quad (d \\le d^*), \\qquad
    U_{att} = d^* \\zeta d - \\tfrac12 \\zeta d^{*2} \\quad (d > d^*),

which is continuous with a continuous gradient across the sphere
``d = d*`` (both sides give ``zeta d* (q - q_g)/d`` there), and, for each
obstacle ``i`` at exact distance ``D_i`` (from
:mod:`motionlab.geometry.distance`), the repulsion

.. math::

    U_{rep,i} = \\tfrac12 \\eta_i \\left(\\frac1{D_i} - \\frac1{Q^*_i}\\right)^2
    \\quad (D_i \\le Q^*_i), \\qquad 0 \\text{ otherwise}.

Derivatives use the chain rule on ``D_i``: with ``n = grad D`` (a unit vector
off the boundary) and the Hessian of the distance ``grad^2 D = (I - n n^T)/rho``
where ``rho`` is the distance to the closest boundary point's centre of
curvature (``|q - c|`` for a circle of centre ``c``, ``D`` itself when the
closest feature of a polygon is a vertex, ``inf`` on an edge: the distance to
a line has zero Hessian).

The world boundary is *not* a repulsor. The problem set's potential
(problem 3) is defined for obstacles only, and the boundary of a bounded world
is often within ``Q*`` of the goal, which would move the goal's minimum. The
descent planner instead caps each step by the clearance to every wall, the
boundary included, so it never leaves the world.

Where the potential is not twice differentiable the Hessian is ``nan`` and
``smooth`` is false: on the sphere ``d = d*``, on each shell ``D_i = Q*_i``,
and, for polygons within range, on the lines through a vertex normal to an
incident edge (where the closest feature changes between a vertex and an edge,
the distance is C^1 but not C^2) and on the medial axis in concave pockets
(several closest points: the distance is not even differentiable; the gradient
returned there is that of one of the closest points). Inside an obstacle the
value is ``inf`` and the derivatives are ``nan``.

References
----------
H. Choset, K. M. Lynch, S. Hutchinson, G. Kantor, W. Burgard, L. E. Kavraki,
S. Thrun, *Principles of Robot Motion*, MIT Press 2005, ch. 4 (4.1 the
attractive/repulsive potential, 4.2 gradient descent).

O. Khatib, "Real-time obstacle avoidance for manipulators and mobile robots",
*International Journal of Robotics Research* 5(1), 1986, 90-98,
doi:10.1177/027836498600500106.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.errors import MotionlabError, ParameterError
from motionlab.fields.result import FieldValue
from motionlab.geometry.distance import (
    polygon_edges,
    segment_parameter,
    segment_projection,
    signed_distance_and_closest,
)
from motionlab.geometry.shapes import Circle, Polygon, Shape, as_points
from motionlab.worlds import PotentialParams, World, check_world

__all__ = ["PotentialField", "potential"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


@dataclass(frozen=True, slots=True)
class PotentialField:
    """The potential of one world with resolved parameters (value, gradient, Hessian).

    Build it with :meth:`from_world`; evaluate it many times (descent,
    critical points and plots share one instance).

    Parameters
    ----------
    goal : (x, y)
    obstacles : tuple of Circle or Polygon
    zeta, d_star : float
        Attractive gain and the quadratic/conic switch distance.
    eta, q_star : tuple of float
        Repulsive gain and range, one per obstacle.
    tol : float
        Distance within which a point counts as on a non-smooth set.
    """

    goal: tuple[float, float]
    obstacles: tuple[Shape, ...]
    zeta: float
    d_star: float
    eta: tuple[float, ...]
    q_star: tuple[float, ...]
    tol: float

    @classmethod
    def from_world(
        cls,
        world: World,
        *,
        zeta: float | None = None,
        d_star: float | None = None,
        eta: float | Sequence[float] | None = None,
        q_star: float | Sequence[float] | None = None,
        tol: float | None = None,
    ) -> PotentialField:
        """Resolve parameters: keywords override ``world.potential``, which overrides defaults.

        Raises
        ------
        ParameterError
            For a non-positive or non-finite parameter, or a per-obstacle tuple
            of the wrong length; the message names the parameter.
        """
        world = check_world(world)
        if world.goal is None:
            raise ParameterError("goal: the potential needs a goal point in the world")
        base = world.potential or PotentialParams()
        chosen = {
            "zeta": base.zeta if zeta is None else zeta,
            "d_star": base.d_star if d_star is None else d_star,
            "eta": base.eta if eta is None else _as_param(eta),
            "q_star": base.q_star if q_star is None else _as_param(q_star),
        }
        n = len(world.obstacles)
        try:
            params = PotentialParams(**chosen)  # type: ignore[arg-type]
            etas = params.per_obstacle("eta", n)
            qs = params.per_obstacle("q_star", n)
        except MotionlabError as err:
            raise ParameterError(str(err)) from None
        return cls(
            goal=world.goal,
            obstacles=world.obstacles,
            zeta=params.zeta,
            d_star=params.d_star,
            eta=etas,
            q_star=qs,
            tol=1e-9 * world.scale if tol is None else float(tol),
        )

    def parameters(self) -> dict[str, float | list[float]]:
        """The resolved ``zeta``, ``d_star``, ``eta`` and ``q_star`` as JSON-ready values
        (per-obstacle lists), as results and reports show them."""
        return {
            "zeta": self.zeta,
            "d_star": self.d_star,
            "eta": list(self.eta),
            "q_star": list(self.q_star),
        }

    def _repr_svg_(self) -> str:
        """Contours and descent arrows over the obstacles, as SVG, for Jupyter."""
        from motionlab.plotting.notebook import field_svg

        world = World(self.obstacles, None, None, self.goal)
        return field_svg(self.value, self.gradient, world, "attractive/repulsive potential")

    @property
    def length_scale(self) -> float:
        """The shortest length over which the field's shape changes.

        The smallest of ``d*``, every ``Q*_i``, every circle radius and every
        polygon edge: the critical-point search ties its grid to it.
        """
        lengths = [self.d_star, *self.q_star]
        for shape in self.obstacles:
            if isinstance(shape, Circle):
                lengths.append(shape.radius)
            else:
                a, b = polygon_edges(shape)
                lengths.append(float(np.min(np.linalg.norm(b - a, axis=1))))
        return float(min(lengths))

    def value(self, points: ArrayLike) -> FloatArray:
        """``U`` at ``points`` ``(..., 2)``; ``inf`` inside an obstacle."""
        return self._evaluate(points, order=0)[0]

    def gradient(self, points: ArrayLike) -> FloatArray:
        """``grad U`` ``(..., 2)`` at ``points`` ``(..., 2)``."""
        return self._evaluate(points, order=1)[1]

    def value_and_gradient(self, points: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``U`` ``(...)`` and ``grad U`` ``(..., 2)`` in one pass."""
        out = self._evaluate(points, order=1)
        return out[0], out[1]

    def hessian(self, points: ArrayLike) -> FloatArray:
        """``grad^2 U`` ``(..., 2, 2)``; ``nan`` where ``U`` is not twice differentiable."""
        return self.evaluate(points).hessian

    def evaluate(self, points: ArrayLike, *, tol: float | None = None) -> FieldValue:
        """Value, gradient, Hessian and the smoothness flag at ``points`` ``(..., 2)``.

        Parameters
        ----------
        points : (..., 2) array_like
        tol : float, optional
            Points closer than this to a non-smooth set are flagged (default
            the field's ``tol``). A larger value asks "is the field smooth in a
            ``tol``-neighbourhood?" (finite-difference tests use that).

        Returns
        -------
        FieldValue
        """
        value, grad, hess, smooth, notes = self._evaluate(points, order=2, tol=tol)
        assert hess is not None and smooth is not None
        hess = np.where(smooth[..., None, None], hess, np.nan)
        return FieldValue(value, grad, hess, smooth, tuple(notes))

    def _evaluate(
        self, points: ArrayLike, *, order: int, tol: float | None = None
    ) -> tuple[FloatArray, FloatArray, FloatArray | None, BoolArray | None, list[str]]:
        tol = self.tol if tol is None else tol
        pts = as_points(points)
        shape = pts.shape[:-1]
        flat = pts.reshape(-1, 2)
        p = len(flat)
        eye = np.eye(2)
        notes: list[str] = []

        # Attraction (Choset et al. eq. 4.4): quadratic inside d*, conic outside.
        diff = flat - np.asarray(self.goal)
        d = np.hypot(diff[:, 0], diff[:, 1])
        near = d <= self.d_star
        zeta, ds = self.zeta, self.d_star
        value = np.where(near, 0.5 * zeta * d**2, ds * zeta * d - 0.5 * zeta * ds**2)
        safe_d = np.where(d > 0, d, 1.0)
        grad = np.where(near[:, None], zeta * diff, ds * zeta * diff / safe_d[:, None])
        hess = smooth = None
        if order >= 2:
            u = diff / safe_d[:, None]
            outer = np.einsum("pi,pj->pij", u, u)
            # The conic branch holds beyond d_star only: inside it a subnormal
            # offset from the goal would overflow 1 / d in the unused branch.
            far_d = np.where(near, 1.0, d)
            conic = ds * zeta * (eye - outer) / far_d[:, None, None]
            hess = np.where(near[:, None, None], zeta * eye, conic)
            smooth = np.ones(p, dtype=bool)
            on_sphere = np.abs(d - ds) <= tol
            if on_sphere.any():
                notes.append(f"on the d_star sphere |q - goal| = {ds:g}")
                smooth &= ~on_sphere

        # Repulsion (Choset et al. eq. 4.6), one term per obstacle from its exact distance.
        for i, region in enumerate(self.obstacles):
            q = self.q_star[i]
            # Only points in the obstacle's bounding box grown by Q* (+ tol) can be
            # repelled, inside it or on its shell: a few comparisons per point spare
            # the exact distance everywhere else (the grid cost grows with the number
            # of obstacles only through this test).
            x0, y0, x1, y1 = region.bounds()
            reach = q + tol
            cand = np.flatnonzero(
                (flat[:, 0] >= x0 - reach)
                & (flat[:, 0] <= x1 + reach)
                & (flat[:, 1] >= y0 - reach)
                & (flat[:, 1] <= y1 + reach)
            )
            if cand.size == 0:
                continue
            dist, closest = signed_distance_and_closest(region, flat[cand])
            inside = dist <= 0
            if inside.any():
                value[cand[inside]] = np.inf
                grad[cand[inside]] = np.nan
                if smooth is not None:
                    notes.append(f"inside obstacle {i}: the potential is infinite")
                    smooth[cand[inside]] = False
            if smooth is not None:
                shell = np.abs(dist - q) <= tol
                if shell.any():
                    notes.append(f"on the Q* shell of obstacle {i} (D = {q:g})")
                    smooth[cand[shell]] = False
            active = (dist < q) & ~inside
            if not active.any():
                continue
            idx = cand[active]
            dd = dist[active]
            n = (flat[idx] - closest[active]) / dd[:, None]
            eta = self.eta[i]
            slack = 1.0 / dd - 1.0 / q
            value[idx] += 0.5 * eta * slack**2
            f1 = -eta * slack / dd**2
            grad[idx] += f1[:, None] * n
            if hess is None or smooth is None:
                continue
            f2 = eta * (3.0 / dd - 2.0 / q) / dd**3
            nn = np.einsum("pi,pj->pij", n, n)
            if isinstance(region, Circle):
                rho = dd + region.radius
                curvature = np.ones(len(idx))
                kinks = np.zeros(len(idx), dtype=bool)
            else:
                vertex, kinks, medial = _polygon_features(region, flat[idx], tol)
                rho = dd
                curvature = vertex.astype(float)
                if medial.any():
                    notes.append(f"on the medial axis of obstacle {i} (several closest points)")
                if kinks.any():
                    notes.append(
                        f"on a vertex normal line of obstacle {i} (closest feature switches "
                        "between a vertex and an edge)"
                    )
                kinks = kinks | medial
            hess_d = curvature[:, None, None] * (eye - nn) / rho[:, None, None]
            hess[idx] += f2[:, None, None] * nn + f1[:, None, None] * hess_d
            smooth[idx] &= ~kinks

        out_hess = None if hess is None else hess.reshape(*shape, 2, 2)
        out_smooth = None if smooth is None else smooth.reshape(shape)
        return value.reshape(shape), grad.reshape(*shape, 2), out_hess, out_smooth, notes


def _polygon_features(
    polygon: Polygon, pts: FloatArray, tol: float
) -> tuple[BoolArray, BoolArray, BoolArray]:
    """Which feature of ``polygon`` is closest to each of ``pts`` ``(P, 2)``.

    The distance kernel returns only the winning closest point; the Hessian
    also needs to know whether it is a vertex or inside an edge, and whether a
    second feature ties (which the kernel cannot say), so this pass measures
    every edge at once, ``(P, E)``.

    Returns
    -------
    vertex : (P,) bool
        The closest point is a vertex (the distance curves, radius ``D``).
    normal_line : (P,) bool
        Within ``tol`` of a line through a vertex normal to an incident edge.
    medial : (P,) bool
        A different boundary point is within ``tol`` as close (medial axis).
    """
    a, b = polygon_edges(polygon)
    length = np.linalg.norm(b - a, axis=1)
    t_raw = segment_parameter(pts[:, None, :], a[None], b[None])
    _, foot = segment_projection(pts[:, None, :], a[None], b[None])
    dist = np.linalg.norm(pts[:, None, :] - foot, axis=2)
    best = np.argmin(dist, axis=1)
    rows = np.arange(len(pts))
    dmin = dist[rows, best]
    tb = t_raw[rows, best]
    vertex = (tb <= 0) | (tb >= 1)
    tied = dist <= dmin[:, None] + tol
    # Distance from the normal lines at an edge's two ends, measured along the edge.
    along = np.minimum(np.abs(t_raw), np.abs(t_raw - 1.0)) * length[None]
    normal_line = np.any(tied & (along <= tol), axis=1)
    gap = np.linalg.norm(foot - foot[rows, best][:, None, :], axis=2)
    medial = np.any(tied & (gap > tol), axis=1)
    return vertex, normal_line, medial


def _as_param(value: float | Sequence[float]) -> float | tuple[float, ...]:
    if isinstance(value, (list, tuple)):
        return tuple(value)
    return value  # type: ignore[return-value]


def potential(
    world: World,
    points: ArrayLike,
    *,
    zeta: float | None = None,
    d_star: float | None = None,
    eta: float | Sequence[float] | None = None,
    q_star: float | Sequence[float] | None = None,
) -> FieldValue:
    """Value, gradient and Hessian of the world's potential at ``points`` ``(..., 2)``.

    Parameters
    ----------
    world : World
        Its goal, obstacles and ``potential`` block are used.
    points : (..., 2) array_like
    zeta, d_star, eta, q_star : optional
        Override ``world.potential`` (``eta`` and ``q_star`` may be one number
        or one per obstacle).

    Returns
    -------
    FieldValue

    Examples
    --------
    Problem 3 of the problem set:

    >>> from motionlab.geometry.shapes import Circle
    >>> from motionlab.worlds import PotentialParams, World
    >>> w = World(obstacles=[Circle((2, 0), 1)], goal=(0, 0), potential=PotentialParams())
    >>> f = potential(w, [0.5, 0.0])
    >>> float(f.value), f.gradient.tolist()
    (0.625, [4.5, 0.0])
    """
    field = PotentialField.from_world(world, zeta=zeta, d_star=d_star, eta=eta, q_star=q_star)
    return field.evaluate(points)
