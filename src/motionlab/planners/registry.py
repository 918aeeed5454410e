"""Every planner, declared once as a :class:`~motionlab.specs.PlannerSpec`, and the one
entry point that runs them by name.

The specs are the only list of what a planner accepts: the command line's
flags, bench's stored parameters, ``motionlab planners`` and the browser
playground are generated from them, and :func:`run_planner` resolves every
option through them, so a result's ``params`` holds every option (defaults
included) and ``elapsed_s`` is measured here, the same way for every planner.
Planner modules are imported only when a planner runs, so that one planner's
dependencies never slow down another's start-up.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from motionlab.errors import ParameterError
from motionlab.fields.registry import (
    KAPPA,
    LAMBDA,
    NAVIGATION_REFERENCE,
    POTENTIAL_OPTIONS,
    POTENTIAL_REFERENCE,
)
from motionlab.planners.result import PlanResult
from motionlab.specs import OptionSpec, PlannerSpec
from motionlab.worlds import World

__all__ = [
    "MAX_PATH_RESOLUTION",
    "PLANNERS",
    "WORKSPACE_PLANNERS",
    "get_planner",
    "planner_spec",
    "planner_specs_json",
    "run_planner",
]

# The torus path's graph has 8 edges per free cell: bounded so that it fits in memory.
MAX_PATH_RESOLUTION = 2048

BUG_REFERENCE = (
    "V. J. Lumelsky and A. A. Stepanov, Path-planning strategies for a point mobile "
    "automaton moving amidst unknown obstacles of arbitrary shape, Algorithmica 2, "
    "1987, doi:10.1007/BF01840369"
)


def _max_steps(default: int, unit: str) -> OptionSpec:
    return OptionSpec(
        "max_steps",
        "int",
        default,
        f"step budget, in {unit}s; the run ends with status max_steps when it is spent",
        minimum=1,
    )


def _turn() -> OptionSpec:
    return OptionSpec(
        "turn",
        "choice",
        "left",
        "turn direction at a hit (left: the obstacle on the robot's right)",
        choices=("left", "right"),
    )


def _tol(what: str) -> OptionSpec:
    return OptionSpec(
        "tol",
        "float",
        None,
        f"distance to the goal that counts as reached (default: 1e-6 x the world's size){what}",
        minimum=0.0,
        min_exclusive=True,
    )


_UNITS = {
    "bug1": "hit (the move to an obstacle, its circumnavigation and the return to the leave point)",
    "bug2": "segment (an m-line stretch and the boundary following after it)",
    "tangent-bug": "decision (a straight move, a slide, a boundary-following episode, an "
    "integration step or a further round of the contact leave search)",
    "potential": "descent iteration (one accepted step with its line search)",
    "navigation": "descent iteration (per descent; kappa 'auto' gives each trial descent "
    "this budget)",
    "shortest": "candidate graph edge checked for collision",
    "torus-path": "straight-motion check while shortening the grid path",
}


def _spec(name: str, module: str, function: str, summary: str, **rest: Any) -> PlannerSpec:
    options: tuple[OptionSpec, ...] = rest.pop("options")
    default_steps: int = rest.pop("max_steps")
    unit = _UNITS[name]
    return PlannerSpec(
        name,
        module,
        function,
        summary,
        (*options, _max_steps(default_steps, unit.split(" (")[0])),
        unit,
        rest.pop("reference"),
        **rest,
    )


PLANNERS: dict[str, PlannerSpec] = {
    spec.name: spec
    for spec in (
        _spec(
            "bug1",
            "motionlab.planners.bug1",
            "bug1",
            "Bug1: circle each obstacle met, leave at its point closest to the goal",
            options=(
                _turn(),
                OptionSpec(
                    "return_mode",
                    "choice",
                    "shorter",
                    "reach the leave point the shorter way round, or by turning back",
                    choices=("shorter", "reverse"),
                    flag="--bug1-return",
                ),
            ),
            max_steps=10_000,
            reference=BUG_REFERENCE + " (section 3, Bug1)",
            plot="bug",
        ),
        _spec(
            "bug2",
            "motionlab.planners.bug2",
            "bug2",
            "Bug2: follow the m-line; leave an obstacle where the m-line is met closer to the goal",
            options=(_turn(),),
            max_steps=10_000,
            reference=BUG_REFERENCE + " (section 4, Bug2)",
            plot="bug",
            extra_pictures=("vector-field",),
        ),
        _spec(
            "tangent-bug",
            "motionlab.planners.tangent_bug",
            "tangent_bug",
            "Tangent Bug: range sensor of radius R (0: contact only, inf: unlimited)",
            options=(
                OptionSpec(
                    "sensor_range",
                    "float",
                    float("inf"),
                    "sensor range R: 0 (contact only), a number, or inf",
                    minimum=0.0,
                    maximum=float("inf"),
                ),
                _turn(),
                OptionSpec(
                    "step",
                    "float",
                    None,
                    "integration step toward a moving range-circle endpoint, finite R only "
                    "(default: min(R, world size) / 128)",
                    minimum=0.0,
                    min_exclusive=True,
                ),
            ),
            max_steps=10_000,
            reference="I. Kamon, E. Rivlin and E. Rimon, TangentBug: a range-sensor-based "
            "navigation algorithm, IJRR 17(9), 1998, doi:10.1177/027836499801700903",
            plot="bug",
        ),
        _spec(
            "potential",
            "motionlab.planners.potential",
            "potential_descent",
            "gradient descent on the attractive/repulsive potential, adaptive steps",
            options=(
                *POTENTIAL_OPTIONS,
                _tol(""),
                OptionSpec(
                    "grad_tol",
                    "float",
                    None,
                    "gradient norm that counts as a critical point (default: 1e-9 zeta d*)",
                    minimum=0.0,
                    min_exclusive=True,
                ),
            ),
            max_steps=5000,
            reference=POTENTIAL_REFERENCE,
            plot="potential",
        ),
        _spec(
            "navigation",
            "motionlab.planners.navigation",
            "navigation_descent",
            "descent of the navigation function (sphere worlds; star worlds through a "
            "certified star-to-sphere map)",
            options=(KAPPA, _tol(""), LAMBDA),
            max_steps=20_000,
            reference=NAVIGATION_REFERENCE,
            plot="navigation",
            animation="navigation",
        ),
        _spec(
            "shortest",
            "motionlab.planners.shortest",
            "shortest_path",
            "the exact shortest path: Dijkstra over the tangent visibility graph",
            options=(),
            max_steps=200_000,
            reference="T. Lozano-Perez and M. A. Wesley, An algorithm for planning "
            "collision-free paths among polyhedral obstacles, Comm. ACM 22(10), 1979, "
            "doi:10.1145/359156.359164",
        ),
        _spec(
            "torus-path",
            "motionlab.cspace.path",
            "torus_path",
            "the RR arm's shortest free motion from arm.start to arm.goal on the C-space torus",
            options=(
                OptionSpec(
                    "resolution",
                    "int",
                    256,
                    "raster cells per axis (the path graph has 8 edges per free cell)",
                    minimum=4,
                    maximum=MAX_PATH_RESOLUTION,
                ),
                OptionSpec(
                    "shortcut",
                    "choice",
                    "optimal",
                    "shorten the grid path optimally over its vertices, or greedily (baseline)",
                    choices=("optimal", "greedy"),
                ),
            ),
            max_steps=10_000,
            reference="T. Lozano-Perez, Spatial planning: a configuration space approach, "
            "IEEE Trans. Computers C-32(2), 1983, doi:10.1109/TC.1983.1676196",
            plot="cspace",
            animation="arm",
            space="cspace",
        ),
    )
}

WORKSPACE_PLANNERS: tuple[str, ...] = tuple(
    name for name, spec in PLANNERS.items() if spec.space == "workspace"
)
"""The planners of a point robot from ``world.start`` to ``world.goal`` (bench runs these)."""


def planner_specs_json() -> list[dict[str, Any]]:
    """Every planner's spec as JSON-ready data: ``motionlab planners --json`` and the playground.

    Returns
    -------
    list of dict
        ``{name, summary, budget_unit, reference, space, pictures, options:
        [{name, flag, type, default, choices | min | max, help}]}`` per planner,
        in registry order; infinities as ``"inf"``.
    """
    from motionlab.jsonable import to_jsonable

    return [to_jsonable(spec.to_dict()) for spec in PLANNERS.values()]


def planner_spec(name: str) -> PlannerSpec:
    """The spec of planner ``name``, or :class:`ParameterError` listing the planners."""
    if not isinstance(name, str) or name not in PLANNERS:
        raise ParameterError(f"planner: unknown planner {name!r} (allowed: {', '.join(PLANNERS)})")
    return PLANNERS[name]


def get_planner(name: str) -> Callable[..., PlanResult]:
    """The planner function called ``name`` (imports its module).

    Parameters
    ----------
    name : str
        A key of :data:`PLANNERS`.

    Returns
    -------
    callable
        The planner function ``(world, **options) -> PlanResult``.

    Raises
    ------
    ParameterError
        For an unknown name, listing the planners.
    ImportError
        When the planner's module cannot be imported: a broken installation
        is reported as it is, not turned into "not available".
    """
    return planner_spec(name).load()


def run_planner(name: str, world: World, **options: Any) -> PlanResult:
    """Run planner ``name`` on ``world`` with keyword ``options``.

    Every option is checked against the planner's spec first; the result's
    ``params`` holds every option, resolved (defaults included, and what the
    planner itself resolved, such as an automatic kappa), ``elapsed_s`` the
    time of the call, and ``budget_unit`` what one of its ``steps`` is.

    Parameters
    ----------
    name : str
        A key of :data:`PLANNERS` (``motionlab planners`` lists them).
    world : World
        The world to plan in (a point robot from its start to its goal, or
        the arm's configurations for ``torus-path``).
    **options
        The planner's options by name, as its spec declares them.

    Returns
    -------
    PlanResult

    Raises
    ------
    ParameterError
        For an unknown planner or keyword, or a bad option value.
    ImportError
        When the planner's module cannot be imported (a broken installation).

    Examples
    --------
    >>> import motionlab as ml
    >>> round(ml.plan("bug2", ml.default_world(), turn="right").length, 6)
    20.798962
    """
    spec = planner_spec(name)
    if not isinstance(world, World):
        raise ParameterError(f"world: expected a motionlab World, got {type(world).__name__}")
    resolved = spec.resolve(options)
    planner = get_planner(name)
    began = time.perf_counter()
    result = planner(world, **resolved)
    elapsed = time.perf_counter() - began
    return result.stamped({**resolved, **result.params}, elapsed, spec.budget_unit)
