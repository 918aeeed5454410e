"""One entry point per field capability: :func:`field` and :func:`critical_points`.

``field(kind, world, **params)`` builds the field of a world from its spec
(:data:`motionlab.fields.registry.FIELDS`): parameters are checked there,
override the world file's, and ``kappa='auto'`` is resolved exactly as
``plan('navigation', world, kappa='auto')`` resolves it (the smallest kappa,
to 0.1, whose descent from the start reaches the goal). The returned
:class:`Field` evaluates value, gradient and Hessian over ``(..., 2)``
arrays; :func:`critical_points` finds, classifies and (for sphere-world
navigation functions) checks every critical point against the Morse
relation.

References
----------
.. [1] O. Khatib, "Real-time obstacle avoidance for manipulators and mobile
   robots", Int. J. Robotics Research 5(1):90-98, 1986.
   doi:10.1177/027836498600500106
.. [2] E. Rimon and D. E. Koditschek, "Exact robot navigation using artificial
   potential functions", IEEE Trans. Robotics and Automation 8(5):501-518,
   1992. doi:10.1109/70.163777
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.errors import ParameterError
from motionlab.fields.registry import field_spec
from motionlab.fields.result import Box, FieldValue
from motionlab.worlds import World

if TYPE_CHECKING:
    from motionlab.fields.critical import CriticalPoint
    from motionlab.fields.navigation import MorseCount, NavigationFunction
    from motionlab.fields.potential import PotentialField
    from motionlab.fields.star.star_navigation import StarNavigationFunction

__all__ = [
    "CriticalPoints",
    "Field",
    "critical_points",
    "default_region",
    "field",
    "navigation_field",
    "potential_field",
]

FloatArray = NDArray[np.float64]


def default_region(world: World, margin: float = 0.0) -> Box:
    """The world's boundary box, else the box of start, goal and obstacles grown by ``margin``.

    Returns ``(xmin, ymin, xmax, ymax)``.
    """
    if world.boundary is not None:
        return world.boundary.shape.bounds()
    x0, y0, x1, y1 = world.bounds()
    return (x0 - margin, y0 - margin, x1 + margin, y1 + margin)


@dataclass(frozen=True, slots=True, eq=False)
class Field:
    """A scalar field of one world with resolved parameters.

    Build it with :func:`field`. Every method takes points ``(..., 2)``.

    Parameters
    ----------
    kind : {'potential', 'navigation'}
    world : World
    implementation : PotentialField, NavigationFunction or StarNavigationFunction
        The kernel that computes it.
    resolution : mapping
        How parameters were resolved beyond their values (for ``kappa='auto'``:
        the descents tried), JSON-ready.
    """

    kind: str
    world: World
    implementation: PotentialField | NavigationFunction | StarNavigationFunction
    resolution: Mapping[str, Any] = dataclass_field(default_factory=dict)

    @property
    def title(self) -> str:
        """A one-line name for pictures and text."""
        if self.kind == "navigation":
            return f"navigation function, kappa = {self.parameters()['kappa']:g}"
        return f"potential ({self.world.name or 'world'})"

    def value(self, points: ArrayLike) -> FloatArray:
        """The field, shape ``(...)``; inf (potential) or NaN (navigation) outside free space."""
        return np.asarray(self.implementation.value(points))

    def gradient(self, points: ArrayLike) -> FloatArray:
        """The analytic gradient, shape ``(..., 2)``."""
        return np.asarray(self.implementation.gradient(points))

    def hessian(self, points: ArrayLike) -> FloatArray:
        """The analytic Hessian, shape ``(..., 2, 2)``."""
        return np.asarray(self.implementation.hessian(points))

    def evaluate(self, points: ArrayLike) -> FieldValue:
        """Value, gradient and Hessian together, with where the field is smooth.

        Parameters
        ----------
        points : (..., 2) array_like

        Returns
        -------
        FieldValue
        """
        from motionlab.fields.potential import PotentialField

        if isinstance(self.implementation, PotentialField):
            return self.implementation.evaluate(points)
        nav = self.implementation
        value = np.asarray(nav.value(points))
        finite = np.isfinite(value)
        return FieldValue(
            value=value,
            gradient=np.asarray(nav.gradient(points)),
            hessian=np.asarray(nav.hessian(points)),
            smooth=np.asarray(finite),
            notes=() if bool(np.all(finite)) else ("outside the free space",),
        )

    @property
    def length_scale(self) -> float:
        """The shortest length over which the field's shape changes (critical-point grid basis)."""
        from motionlab.fields.potential import PotentialField

        if isinstance(self.implementation, PotentialField):
            return self.implementation.length_scale
        return float(self.implementation.length_scale())

    @property
    def region(self) -> Box:
        """The default region of a search or picture: the boundary's box, else the box of
        start, goal and obstacles grown by twice the largest repulsion range."""
        from motionlab.fields.potential import PotentialField

        margin = 0.0
        if isinstance(self.implementation, PotentialField):
            p = self.implementation
            margin = 2 * max(p.q_star, default=p.d_star)
        return default_region(self.world, margin)

    def _repr_svg_(self) -> str:
        """Jupyter display: the kernel's own picture of the field."""
        svg: str = self.implementation._repr_svg_()
        return svg

    def parameters(self) -> dict[str, Any]:
        """The resolved parameters (every option of the field's spec), JSON-ready."""
        from motionlab.fields.potential import PotentialField
        from motionlab.fields.star.star_navigation import StarNavigationFunction

        if isinstance(self.implementation, PotentialField):
            return dict(self.implementation.parameters())
        if isinstance(self.implementation, StarNavigationFunction):
            star = self.implementation.parameters()
            out: dict[str, Any] = {"kappa": float(star["kappa"]), "lam": float(star["lambda"])}
            out["certificate"] = star.get("certificate")
            return out
        return {"kappa": float(self.implementation.kappa), "lam": None}


def potential_field(
    world: World,
    *,
    zeta: float | None = None,
    d_star: float | None = None,
    eta: float | tuple[float, ...] | None = None,
    q_star: float | tuple[float, ...] | None = None,
) -> Field:
    """The attractive/repulsive potential of ``world`` (Khatib 1986; Choset et al. ch. 4).

    Keywords override the world file's ``potential:``; unset ones come from
    it, else 1.
    """
    from motionlab.fields.potential import PotentialField

    implementation = PotentialField.from_world(
        world, zeta=zeta, d_star=d_star, eta=eta, q_star=q_star
    )
    return Field("potential", world, implementation)


def navigation_field(
    world: World, *, kappa: float | str | None = None, lam: float | str | None = None
) -> Field:
    """The navigation function of ``world`` (Rimon & Koditschek 1992).

    On a sphere world: the sphere-world function; ``kappa`` a number from 1
    to 1e6, ``'auto'``, or None for the world's ``navigation.kappa``
    (``auto`` there too), else 1. ``'auto'`` is resolved by
    :func:`motionlab.planners.navigation.resolve_kappa_choice`, the rule
    ``plan('navigation', ...)`` uses; ``lam`` is ignored. On any other world
    of stars and trees of stars: ``phi_model o h_lambda``
    (:func:`motionlab.fields.star.star_navigation.star_navigation_function`),
    ``kappa`` and ``lam`` None meaning the world's ``navigation`` values, else
    ``'auto'`` (lambda grown until the certificate holds), exactly as
    ``plan('navigation', ...)`` builds it.
    """
    from motionlab.planners.navigation import is_sphere_world, resolve_kappa_choice

    if not is_sphere_world(world):
        from motionlab.fields.star.star_navigation import star_navigation_function
        from motionlab.planners.star_navigation import resolve_star_choices

        k, lam_choice = resolve_star_choices(world, kappa, lam)
        star = star_navigation_function(world, lam=lam_choice, kappa=k)
        return Field("navigation", world, star, {"lambda_search": list(star.trials)})
    from motionlab.fields.navigation import navigation_function

    navigation_function(world, 1.0)  # the sphere-world check before any search
    k, info = resolve_kappa_choice(world, kappa)
    return Field("navigation", world, navigation_function(world, k), info)


def field(kind: str, world: World, **params: Any) -> Field:
    """The field ``kind`` of ``world``, with ``params`` checked against its spec.

    Parameters
    ----------
    kind : {'potential', 'navigation'}
    world : World
    **params
        The spec's options (``motionlab.fields.registry.FIELDS[kind].options``).

    Returns
    -------
    Field

    Raises
    ------
    ParameterError
        For an unknown kind or keyword, or a value out of its range.
    WorldError
        For a world the field is not defined on (a navigation function needs
        a bounded world of stars and trees of stars; a sphere world takes the
        sphere-world function).

    Examples
    --------
    >>> import motionlab as ml
    >>> world = ml.load_world("examples/problem3_potential.yaml")  # doctest: +SKIP
    >>> float(ml.field("potential", world).evaluate([0.5, 0]).value)  # doctest: +SKIP
    0.625
    """
    spec = field_spec(kind)
    if not isinstance(world, World):
        raise ParameterError(f"world: expected a motionlab World, got {type(world).__name__}")
    resolved = spec.resolve(params)
    built: Field = spec.load()(world, **resolved)
    return built


@dataclass(frozen=True, slots=True)
class CriticalPoints:
    """Every critical point of a field in a region, classified.

    Parameters
    ----------
    points : tuple of CriticalPoint
        Sorted by value (the navigation function's goal first).
    region : (xmin, ymin, xmax, ymax)
    morse : MorseCount or None
        For a navigation function (a Morse function on a sphere world): the
        counts by kind and whether ``minima - saddles + maxima = 1 - n``
        holds. None where the relation does not apply (the potential is not
        smooth on medial axes and need not be Morse).
    """

    points: tuple[CriticalPoint, ...]
    region: Box
    morse: MorseCount | None = None

    def __iter__(self) -> Any:
        return iter(self.points)

    def __len__(self) -> int:
        return len(self.points)

    def of_kind(self, kind: str) -> tuple[CriticalPoint, ...]:
        """The points of one kind (``'minimum'``, ``'saddle'`` or ``'maximum'``)."""
        return tuple(p for p in self.points if p.kind == kind)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready ``critical_points`` and ``region``, with the Morse check's keys if any."""
        out: dict[str, Any] = {
            "critical_points": [p.to_dict() for p in self.points],
            "region": list(self.region),
        }
        if self.morse is not None:
            report = self.morse.to_dict()
            del report["critical_points"]
            out.update(report)
        return out


def critical_points(fld: Field, region: Box | None = None) -> CriticalPoints:
    """Every critical point of ``fld`` in ``region`` (default :attr:`Field.region`), classified.

    The potential is searched on its free space (clearance > 0) with the
    generic search of :mod:`motionlab.fields.critical`; the navigation function
    through ``psi = log(gamma^kappa / beta)``, whose gradient neither
    underflows nor vanishes at the goal, with the Morse relation checked.

    Parameters
    ----------
    fld : Field
        From :func:`field`.
    region : (xmin, ymin, xmax, ymax), optional

    Returns
    -------
    CriticalPoints
    """
    if not isinstance(fld, Field):
        raise ParameterError(f"field: expected a motionlab Field, got {type(fld).__name__}")
    from motionlab.specs import check_box

    box = fld.region if region is None else check_box(region, "region")
    from motionlab.fields.navigation import NavigationFunction, navigation_critical_points

    if isinstance(fld.implementation, NavigationFunction):
        morse = navigation_critical_points(fld.world, fld.implementation.kappa, region=box)
        return CriticalPoints(tuple(morse.points), box, morse)
    from motionlab.fields.star.star_navigation import StarNavigationFunction, star_morse_count

    if isinstance(fld.implementation, StarNavigationFunction):
        morse = star_morse_count(fld.implementation, box)
        return CriticalPoints(tuple(morse.points), box, morse)
    from motionlab.fields.critical import find_critical_points

    world = fld.world

    def free(pts: FloatArray) -> NDArray[np.bool_]:
        return np.asarray(world.clearance(pts) > 0)

    found = find_critical_points(fld.value, fld.gradient, fld.hessian, box, free, fld.length_scale)
    return CriticalPoints(tuple(found), box)
