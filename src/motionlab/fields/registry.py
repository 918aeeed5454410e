"""The field kinds, declared once as :class:`~motionlab.specs.FieldSpec` entries.

The options declared here are the only statement of what a field accepts:
the world file's ``potential:`` and ``navigation:`` fields, the ``field`` and
``plan`` commands' flags, :func:`motionlab.field` and the potential and
navigation planners all check their parameters with them. Importing this
module imports no field implementation.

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

from motionlab.errors import ParameterError
from motionlab.specs import FieldSpec, OptionSpec

__all__ = [
    "FIELDS",
    "KAPPA",
    "LAMBDA",
    "MAX_GAIN",
    "MAX_KAPPA",
    "MAX_RANGE",
    "MIN_PARAMETER",
    "NAVIGATION_REFERENCE",
    "POTENTIAL_OPTIONS",
    "POTENTIAL_REFERENCE",
    "field_spec",
]

# Ranges that keep the potential's arithmetic finite and its descent
# meaningful: gains and distances spread over at most 12 and 10 decades
# (zeta = 1e308 overflows the attraction; a Q* of 1e12 makes 1/Q* vanish
# next to 1/d, so the repulsion stops depending on it).
MIN_PARAMETER = 1e-6
MAX_GAIN = 1e6
MAX_RANGE = 1e4
# kappa <= 1e6 keeps kappa log gamma and its products finite (see
# motionlab.fields.navigation); kappa >= 1 keeps phi twice differentiable
# at the goal.
MAX_KAPPA = 1e6

POTENTIAL_REFERENCE = (
    "O. Khatib, Real-time obstacle avoidance for manipulators and mobile robots, "
    "IJRR 5(1), 1986, doi:10.1177/027836498600500106; H. Choset et al., "
    "Principles of Robot Motion, MIT Press 2005, ch. 4"
)
NAVIGATION_REFERENCE = (
    "E. Rimon and D. E. Koditschek, Exact robot navigation using artificial potential "
    "functions, IEEE Trans. Robotics and Automation 8(5), 1992, doi:10.1109/70.163777"
)


def _gain(name: str, help: str) -> OptionSpec:
    return OptionSpec(
        name,
        "float",
        None,
        help,
        minimum=MIN_PARAMETER,
        maximum=MAX_GAIN,
        per_obstacle=name == "eta",
        world_key=f"potential.{name}",
    )


def _distance(name: str, help: str) -> OptionSpec:
    return OptionSpec(
        name,
        "float",
        None,
        help,
        minimum=MIN_PARAMETER,
        maximum=MAX_RANGE,
        per_obstacle=name == "q_star",
        world_key=f"potential.{name}",
    )


POTENTIAL_OPTIONS: tuple[OptionSpec, ...] = (
    _gain("zeta", "attractive gain (default: the world's potential.zeta, else 1)"),
    _distance(
        "d_star", "quadratic/conic switch distance (default: the world's potential.d_star, else 1)"
    ),
    _gain("eta", "repulsive gain, every obstacle (default: the world's potential.eta, else 1)"),
    _distance(
        "q_star", "repulsion range, every obstacle (default: the world's potential.q_star, else 1)"
    ),
)

KAPPA = OptionSpec(
    "kappa",
    "float",
    None,
    "navigation function kappa, a number or 'auto' (the smallest kappa whose descent "
    "reaches the goal); default: the world's navigation.kappa, else 1",
    choices=("auto",),
    minimum=1.0,
    maximum=MAX_KAPPA,
    world_key="navigation.kappa",
)

LAMBDA = OptionSpec(
    "lam",
    "float",
    None,
    "lambda of the star-to-sphere map on a world of stars (box or polygon boundary, polygon "
    "obstacles), a number > 0 or 'auto' (grown until the certificate holds); default: the "
    "world's navigation.lam, else auto; a sphere world has no map and ignores it",
    choices=("auto",),
    minimum=0.0,
    min_exclusive=True,
    maximum=1e12,
    world_key="navigation.lam",
    flag="--lambda",
)

FIELDS: dict[str, FieldSpec] = {
    spec.name: spec
    for spec in (
        FieldSpec(
            "potential",
            "motionlab.fields.field",
            "potential_field",
            "attractive/repulsive potential: conic/quadratic attraction, repulsion per obstacle",
            POTENTIAL_OPTIONS,
            POTENTIAL_REFERENCE,
        ),
        FieldSpec(
            "navigation",
            "motionlab.fields.field",
            "navigation_field",
            "navigation function: phi = gamma / (gamma^kappa + beta)^(1/kappa) on a sphere "
            "world, phi_model o h_lambda on a world of stars and trees of stars",
            (KAPPA, LAMBDA),
            NAVIGATION_REFERENCE,
        ),
    )
}


def field_spec(kind: str) -> FieldSpec:
    """The spec of field ``kind``, or :class:`ParameterError` listing the kinds."""
    if kind not in FIELDS:
        raise ParameterError(f"kind: unknown field {kind!r} (allowed: {', '.join(FIELDS)})")
    return FIELDS[kind]
