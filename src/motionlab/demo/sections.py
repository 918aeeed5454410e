"""The problem set's parts as demo sections: each recomputes one answer from a shipped world.

One :class:`~motionlab.demo.report.SectionSpec` per part of the problem set
(COMS W4733 Homework 1), in its order. Each builder loads the example worlds
it needs from the package data (:func:`example_world`), calls the library,
draws its figures into the output folder (named by part: ``1a_...png``) and
returns a :class:`~motionlab.demo.report.Section` with the numbers and with
:class:`~motionlab.demo.report.Check` rows comparing motionlab's value with
the problem set's own answer where the sheet gives one. Nothing here computes
geometry or fields itself: every number comes from a library call.
"""

from __future__ import annotations

import functools
import math
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from motionlab.demo.report import Check, Figure, Section, SectionSpec, close_check
from motionlab.planners.registry import run_planner
from motionlab.planners.result import PlanResult, Status
from motionlab.worlds import World, load_world

__all__ = ["SECTIONS", "example_world", "prepare_drawing"]

# Resolution of the C-space raster (problem 1): fine enough that the
# component count is certified (see motionlab.cspace.certify).
CSPACE_RESOLUTION = 256
# Step budget of every descent in the demo (adaptive and fixed alike).
DESCENT_BUDGET = 5_000
# Frames of the descent GIF (evenly spaced in arc length, 6 a second): 16
# show the descent's course; each more costs the demo ~35 ms.
GIF_FRAMES = 16
GIF_FPS = 6
# Problem 2 beyond the sheet: grid cells along the longer side of the star-world
# pictures, and of the certificate's starting grid, whose boxes the det Dh check
# refines wherever its margin fails (problem 2 certifies from 40 cells to the
# planner's default 160 with the same lambda, kappa and critical points; 64 cells
# start it with 29 872 evaluations in all, 100 with 41 412).
STAR_RESOLUTION = 90
STAR_CERTIFICATE = 64
# Grid points along the longer side of problem 3's potential surface: its
# faces (about 10^4) are what the picture costs.
SURFACE_RESOLUTION = 100
# The problem set prints its answers to four decimals.
FOUR_DECIMALS = 5e-5


@functools.cache
def example_world(name: str) -> World:
    """A shipped example world by file stem (``"problem4_2_1"``), from the package data.

    The files under ``motionlab/data`` are copies of ``examples/`` (a test
    keeps them identical), so the demo runs from an installed package too.
    Each is read once per process (worlds are immutable): several parts use
    the same world, and reading one costs 5-25 ms.
    """
    resource = resources.files("motionlab").joinpath("data").joinpath(f"{name}.yaml")
    with resources.as_file(resource) as path:
        return load_world(path)


def _figure(out: Path, name: str, caption: str) -> tuple[Path, Figure]:
    return out / name, Figure(name, caption)


def _status_check(
    name: str, expected: Status, result: PlanResult, *, sheet: str | None = None
) -> Check:
    return Check(name, expected.value, result.status.value, result.status is expected, sheet=sheet)


# --------------------------------------------------------------------- problem 1


@functools.cache
def _cspace() -> tuple[World, Any]:
    """Problem 1's world and its C-space map, computed once for parts 1a, 1b and 1c."""
    from motionlab.cspace.raster import cspace_map

    world = example_world("problem1_rr_arm")
    return world, cspace_map(world, CSPACE_RESOLUTION)


def build_1a(out: Path) -> Section:
    """Which C-obstacle comes from which obstacle."""
    from motionlab.cspace.raster import cell_centers
    from motionlab.plotting.demo import plot_attribution

    world, cmap = _cspace()
    file, fig = _figure(
        out,
        "1a_cspace_attribution.png",
        "Left: the RR arm's workspace, obstacles numbered. Right: the exact C-space raster, "
        "each C-obstacle in the colour of the obstacle that makes it.",
    )
    plot_attribution(world, cmap, file)
    centres = cell_centers(cmap.resolution)
    columns = centres[cmap.mask(0).any(axis=1)]
    q1_range = [float(columns.min()), float(columns.max())]
    check = Check(
        "q1 where the triangle (obstacle 0) can be hit",
        "≈ [0, π]",
        q1_range,
        bool(columns.min() >= 0.0 and columns.max() <= math.pi),
        sheet="the triangle in the top right should only be an issue approximately when "
        "q_1 ∈ [0, π]",
    )
    return Section(
        "1a",
        "C-obstacles and the obstacles they come from",
        (
            "For every q1 column the q2 values in collision are computed in closed form (link 2 "
            "against each edge and circle, link 1 against whole columns), per obstacle, so each "
            "C-obstacle is attributed exactly. As the problem set reasons, the triangle in the "
            "upper right can only be met for q1 roughly in [0, π].",
        ),
        numbers={
            "resolution": cmap.resolution,
            "cells per obstacle": {
                str(w): int(m.sum()) for w, m in zip(cmap.walls, cmap.masks, strict=True)
            },
            "triangle q1 range": q1_range,
            "free fraction": cmap.free_fraction,
        },
        checks=(check,),
        figures=(fig,),
    )


def build_1b(out: Path) -> Section:
    """Free components on the torus, flat and 3-D, with the count certified."""
    from motionlab.cspace.certify import certify
    from motionlab.plotting.cspace import plot_torus
    from motionlab.plotting.demo import plot_components_flat

    world, cmap = _cspace()
    cert = certify(world, CSPACE_RESOLUTION)
    flat, fig_flat = _figure(
        out,
        "1b_components_flat.png",
        "The free space on the flat square [0, 2π)², one colour per component; both axes wrap.",
    )
    torus, fig_torus = _figure(
        out,
        "1b_components_torus.png",
        "The same components wrapped onto the torus (q1 round the ring, q2 round the tube), "
        "in the same colours, C-obstacles grey.",
    )
    plot_components_flat(cmap, flat)
    # Turn the torus so that the smallest component faces the camera: from
    # outside the ring if it lies on the tube's outer half (cos q2 > 0), else
    # across the hole.
    small = min(cmap.components, key=lambda c: c.cells)
    q1, q2 = small.representative
    azim = math.degrees(q1) + (0.0 if math.cos(q2) > 0 else 180.0)
    plot_torus(cmap, torus, components=True, azim=azim)
    count = len(cmap.components)
    return Section(
        "1b",
        "Connected components of the free space on the torus",
        (
            "Components are labelled with both axes wrapping, so regions touching opposite edges "
            "of the square join, as the problem set insists. The count is certified: a "
            "conservative raster (only wholly free cells) and an optimistic one (cells free "
            "somewhere) give the same components.",
        ),
        numbers={
            "components": count,
            "cells per component": [c.cells for c in cmap.components],
            "certification": cert.to_dict(),
        },
        checks=(
            Check(
                "free components on the torus",
                3,
                count,
                count == 3,
                sheet='there are three distinct "connected" components in the manipulator\'s '
                "free space",
            ),
            Check("component count certified", True, cert.certified, cert.certified),
        ),
        figures=(fig_flat, fig_torus),
    )


def build_1c(out: Path) -> Section:
    """A configuration per component, drawn in the workspace."""
    from motionlab.cspace.intervals import collides
    from motionlab.plotting.cspace import plot_cspace

    world, cmap = _cspace()
    file, fig = _figure(
        out,
        "1c_representatives.png",
        "One configuration per free component (★ in the right panel), drawn as the arm in the "
        "workspace in its component's colour.",
    )
    plot_cspace(world, cmap, file)
    reps = {f"C{c.id}": list(c.representative) for c in cmap.components}
    checks = tuple(
        Check(f"C{c.id} representative collision-free", True, not hit, not hit)
        for c in cmap.components
        for hit in (collides(world, c.representative)[0],)
    )
    return Section(
        "1c",
        "A configuration in each component",
        (
            "Each representative is the cell centre of its component with the most clearance on "
            "the torus, and is re-checked collision-free with the exact test.",
        ),
        numbers={"representatives (q1, q2)": reps},
        checks=checks,
        figures=(fig,),
    )


# --------------------------------------------------------------------- problem 2


def _bug_numbers(result: PlanResult) -> dict[str, Any]:
    return {
        "status": result.status.value,
        "length": result.length,
        "obstacles followed": [e.obstacle for e in result.events_of("hit")],
    }


def build_2a(out: Path) -> Section:
    """Bug1 and Bug2 with the m-line on the polygon world."""
    from motionlab.plotting.bugs import plot_bug

    world = example_world("problem2_polygons")
    one = run_planner("bug1", world, return_mode="reverse")
    two = run_planner("bug2", world)
    f1, fig1 = _figure(
        out,
        "2a_bug1.png",
        "Bug1: full circumnavigation of each obstacle hit, then back to the closest point "
        "(★), turning round at the hit point as the problem set's note assumes.",
    )
    f2, fig2 = _figure(
        out,
        "2a_bug2.png",
        "Bug2: follows each obstacle only until the m-line (purple, dotted) is met again "
        "closer to the goal.",
    )
    plot_bug(world, one, f1)
    plot_bug(world, two, f2)
    return Section(
        "2a",
        "Bug1 and Bug2",
        (
            "Both planners walk the exact polygon boundaries (edges and corners, no stepping), "
            "with the obstacle on the robot's right. Bug1 pays for its completeness with whole "
            "loops; Bug2 is shorter here but is led into the U-shaped obstacle's pocket.",
        ),
        numbers={"bug1": _bug_numbers(one), "bug2": _bug_numbers(two)},
        checks=(
            _status_check("Bug1 reaches the goal", Status.REACHED, one),
            _status_check("Bug2 reaches the goal", Status.REACHED, two),
        ),
        figures=(fig1, fig2),
    )


def build_2b(out: Path) -> Section:
    """Bug2 against zero-range Tangent Bug."""
    from motionlab.plotting.demo import PathPanel, plot_paths_grid

    world = example_world("problem2_polygons")
    two = run_planner("bug2", world)
    tangent = run_planner("tangent-bug", world, sensor_range=0.0)
    panels = [PathPanel(world, "Bug2", (two,), ("bug2",))]
    numbers: dict[str, Any] = {"bug2": _bug_numbers(two)}
    checks = [_status_check("Bug2 reaches the goal", Status.REACHED, two)]
    text = [
        "Bug2 leaves an obstacle only on the precomputed m-line, closer to the goal than its "
        "hit point; zero-range Tangent Bug keeps d_followed and d_reach while following and "
        "leaves as soon as d_reach < d_followed."
    ]
    panels.append(PathPanel(world, "Tangent Bug, sensor range 0", (tangent,), ("tangent",)))
    numbers["tangent bug, range 0"] = _bug_numbers(tangent)
    checks.append(_status_check("Tangent Bug (R = 0) reaches the goal", Status.REACHED, tangent))
    file, fig = _figure(
        out, "2b_bug2_vs_tangent0.png", "Bug2 (left) and zero-range Tangent Bug (right)."
    )
    plot_paths_grid(panels, file)
    return Section(
        "2b",
        "Bug2 versus Tangent Bug with zero sensor range",
        tuple(text),
        numbers=numbers,
        checks=tuple(checks),
        figures=(fig,),
    )


def build_2c(out: Path) -> Section:
    """Infinite-range Tangent Bug, beside the exact shortest path."""
    from motionlab.plotting.demo import PathPanel, plot_paths_grid

    world = example_world("problem2_polygons")
    best = run_planner("shortest", world)
    tangent = run_planner("tangent-bug", world, sensor_range=math.inf)
    numbers: dict[str, Any] = {"shortest path length": best.length}
    checks: list[Check] = []
    text = [
        "With an infinite range the robot moves from corner to corner, choosing the "
        "discontinuity point n minimising d(x, n) + d(n, q_goal), without following "
        "boundaries; the exact shortest path (tangent visibility graph) is drawn for comparison."
    ]
    results = (tangent, best)
    labels = ("tangent bug, R = ∞", "exact shortest path")
    numbers["tangent bug, range inf"] = _bug_numbers(tangent)
    numbers["tangent / shortest"] = tangent.length / best.length
    checks.append(_status_check("Tangent Bug (R = ∞) reaches the goal", Status.REACHED, tangent))
    file, fig = _figure(
        out,
        "2c_tangent_inf.png",
        "Infinite-range Tangent Bug (orange) and the exact shortest path (blue, dashed, drawn "
        "on top, so both show where they coincide).",
    )
    plot_paths_grid([PathPanel(world, "infinite sensor range", results, labels)], file)
    return Section(
        "2c",
        "Tangent Bug with infinite sensor range",
        tuple(text),
        numbers=numbers,
        checks=tuple(checks),
        figures=(fig,),
    )


# ------------------------------------------------- problem 2, beyond the sheet


def build_2nav(out: Path) -> Section:
    """Problem 2 with the potential field (stuck) and the star-world navigation function."""
    from motionlab.fields.star.star_navigation import star_morse_count, star_navigation_function
    from motionlab.geometry.distance import signed_distance
    from motionlab.planners.star_navigation import resolve_star_choices, star_navigation_descent
    from motionlab.plotting.demo import PathPanel, plot_paths_grid
    from motionlab.plotting.star import animate_star_navigation, plot_star_layers

    world = example_world("problem2_polygons")
    stuck = run_planner("potential", world, max_steps=DESCENT_BUDGET)
    # lambda and kappa as certified and shipped in the world file (no search), on
    # the certificate grid the navigation planner uses
    kappa, lam = resolve_star_choices(world, None, None)
    nav = star_navigation_function(world, lam=lam, kappa=kappa, resolution=STAR_CERTIFICATE)
    reached = star_navigation_descent(world, nav=nav)
    morse = star_morse_count(nav)
    cert = reached.info.get("certificate", {})
    stop = [float(v) for v in stuck.path[-1]]
    gaps = [
        float(signed_distance(world.wall(i), stuck.path[-1])) for i in range(len(world.obstacles))
    ]
    near = int(np.argmin(gaps))

    beside, fig_beside = _figure(
        out,
        "2nav_potential_vs_navigation.png",
        "Problem 2: the attractive/repulsive potential's descent (left) stops in a local "
        f"minimum in front of obstacle {near}; the navigation function's (right) reaches the goal.",
    )
    plot_paths_grid(
        [
            PathPanel(
                world,
                f"potential field: {stuck.status.value}",
                (stuck,),
                ("potential",),
                m_line=False,
            ),
            PathPanel(
                world,
                f"navigation function: {reached.status.value}",
                (reached,),
                ("navigation",),
                m_line=False,
            ),
        ],
        beside,
    )
    layers, fig_layers = _figure(
        out,
        "2nav_layers.png",
        "The construction's layers: the world with the U as a tree of two stars (pieces "
        "dashed, centres +, tree edge), the purged star world, the model sphere world; the "
        "same level sets of φ in each, and the descent mapped into each.",
    )
    plot_star_layers(nav, layers, result=reached, resolution=STAR_RESOLUTION)
    gif, fig_gif = _figure(
        out,
        "2nav_descent.gif",
        "The navigation descent on problem 2 (left) and its image under h in the model "
        "sphere world (right), animated.",
    )
    animate_star_navigation(
        nav,
        reached,
        gif,
        frames=GIF_FRAMES,
        fps=GIF_FPS,
        resolution=STAR_RESOLUTION,
    )
    numbers: dict[str, Any] = {
        "potential": {
            "status": stuck.status.value,
            "stopped at": stop,
            "nearest obstacle": near,
            "kind": stuck.info.get("critical_kind"),
        },
        "navigation": {
            "status": reached.status.value,
            "length": reached.length,
            "steps": reached.steps,
        },
        "lambda": nav.lam,
        "kappa": nav.kappa,
        "certificate": cert,
        "critical points": {
            "minima": morse.minima,
            "saddles": morse.saddles,
            "maxima": morse.maxima,
        },
    }
    checks = (
        _status_check("potential field descent stuck", Status.LOCAL_MINIMUM, stuck),
        Check(
            "the potential stops where the Hessian says minimum, not at the goal",
            "minimum",
            stuck.info.get("critical_kind"),
            stuck.info.get("critical_kind") == "minimum"
            and math.dist(stop, world.goal or stop) > 1.0,
        ),
        _status_check("navigation function descent reaches the goal", Status.REACHED, reached),
        Check(
            "λ certified (det Dh > 0, boundaries, critical points)",
            True,
            cert.get("holds"),
            cert.get("holds") is True,
        ),
        Check(
            "critical points: 1 minimum, 4 saddles, 0 maxima",
            [1, 4, 0],
            [morse.minima, morse.saddles, morse.maxima],
            (morse.minima, morse.saddles, morse.maxima) == (1, 4, 0),
        ),
        Check("Morse relation 1 − 4 + 0 = 1 − M holds", True, morse.holds, morse.holds),
    )
    return Section(
        "2nav",
        "Beyond the sheet: problem 2 with a navigation function",
        (
            "Beyond the sheet: the problem set navigates problem 2's polygons with Bug "
            "algorithms only. Its attractive/repulsive potential descends into a local minimum "
            f"in front of obstacle {near}. A navigation function for polygons (Rimon & "
            "Koditschek 1991, 1992) decomposes the U into a tree of two stars, purges the leaf "
            "into its root, maps the star world onto a sphere world by h_λ and composes the "
            f"sphere-world function: with λ = {nav.lam:g} and κ = {nav.kappa:g} "
            "(certified: det Dh > 0 on the free space, every boundary onto its model circle, "
            "the goal and one saddle per obstacle) its descent reaches the goal.",
        ),
        numbers=numbers,
        checks=checks,
        figures=(fig_beside, fig_layers, fig_gif),
    )


# --------------------------------------------------------------------- problem 3

# The picture box of problem 3: the goal, the obstacle and the start (6, 0.5).
_P3_REGION = (-3.0, -4.0, 7.0, 4.0)


def _potential_field() -> tuple[World, Any]:
    from motionlab.fields.field import field

    world = example_world("problem3_potential")
    return world, field("potential", world)


def build_3a(out: Path) -> Section:
    """The potential surface."""
    from motionlab.plotting.fields import plot_field_surface

    _, field = _potential_field()
    file, fig = _figure(
        out,
        "3a_potential_surface.png",
        "U = U_att + U_rep over the plane, clipped so the repulsive peak at the obstacle "
        "shows as a plateau.",
    )
    plot_field_surface(
        field.value, _P3_REGION, file, title="problem 3: U(q)", resolution=SURFACE_RESOLUTION
    )
    return Section(
        "3a",
        "The attractive/repulsive potential",
        (
            "The conic/quadratic attraction to the goal (0, 0) (ζ = 1, d* = 1) plus the repulsion "
            "of the disk at (2, 0), radius 1 (η = 1, Q* = 1), from the exact distance to it.",
        ),
        numbers=field.parameters(),
        figures=(fig,),
    )


def build_3b(out: Path) -> Section:
    """Value and gradient at (0.5, 0)."""
    from motionlab.fields.potential import potential
    from motionlab.plotting.demo import plot_gradient_at

    world, field = _potential_field()
    q = (0.5, 0.0)
    at = potential(world, np.asarray(q))
    value = float(at.value)
    grad = [float(g) for g in at.gradient]
    file, fig = _figure(
        out,
        "3b_gradient.png",
        "Contours of U with unit descent arrows; the red arrow is ∇U(0.5, 0) to scale.",
    )
    # (xmin, ymin, xmax, ymax): the goal, the obstacle and the whole arrow
    # from (0.5, 0) to (5, 0), drawn to scale.
    plot_gradient_at(
        field.value,
        field.gradient,
        (-1.5, -2.0, 5.5, 2.0),
        world,
        q,
        grad,
        file,
        title="∇U at (0.5, 0)",
    )
    return Section(
        "3b",
        "Potential and gradient at (0.5, 0)",
        (
            "At q = (0.5, 0) the goal is 0.5 away (inside d*, so the quadratic branch) and the "
            "obstacle's boundary is 0.5 away (inside Q*): U = ½·0.5² + ½(1/0.5 − 1)² = 5/8. "
            "U rises toward the obstacle far faster than it falls toward the goal, so the "
            "gradient points along +x and the descent direction −∇U pushes the robot back, away "
            "from the obstacle.",
        ),
        numbers={"value": value, "gradient": grad, "hessian": at.hessian.tolist()},
        checks=(
            close_check(
                "U(0.5, 0)", 0.625, value, 1e-12, sheet="Final answer, the potential is 0.625"
            ),
            close_check("∂U/∂x at (0.5, 0)", 4.5, grad[0], 1e-12, sheet="The gradient is (4.5, 0)"),
            close_check("∂U/∂y at (0.5, 0)", 0.0, grad[1], 1e-12, sheet="The gradient is (4.5, 0)"),
        ),
        figures=(fig,),
    )


_P3C_SHEET = "The point where the gradient vector is zero is at approximately (3.6823, 0)"


def build_3c(out: Path) -> Section:
    """Every critical point; the one beyond the obstacle with its kind."""
    from motionlab.fields.field import critical_points
    from motionlab.plotting.fields import plot_field_contours

    world, field = _potential_field()
    points = list(critical_points(field, _P3_REGION))
    beyond = [p for p in points if p.point[0] > 3.0]
    goal = world.require_start_goal()[1]
    # The goal's minimum comes out of Newton's method within rounding of (0, 0).
    others = [p for p in points if math.dist(p.point, goal) > 1e-9 * world.scale]
    descents: list[PlanResult] = []
    text = [
        "Every critical point in the box, found from winding numbers of ∇U and gradient-norm "
        "minima, refined by Newton's method and classified by the Hessian. Besides the goal "
        "there is one on the axis behind the obstacle, where attraction and repulsion cancel."
    ]
    numbers: dict[str, Any] = {"critical points": [p.to_dict() for p in points]}
    for start in ((6.0, 0.5), (6.0, 0.0)):
        result = run_planner("potential", replace(world, start=start))
        descents.append(result)
        numbers[f"descent from {start}"] = {
            "status": result.status.value,
            "steps": result.steps,
            "stopped at": result.path[-1].tolist(),
        }
    end = descents[1].path[-1]
    text.append(
        f"Its kind is {beyond[0].kind if beyond else 'unknown'}: the potential descent "
        f"from (6, 0.5) is {descents[0].status.value} after {descents[0].steps} steps, "
        f"while from (6, 0), on the axis, it is {descents[1].status.value} after "
        f"{descents[1].steps} steps, stopped at ({end[0]:.4f}, {end[1]:.4f})."
    )
    file, fig = _figure(
        out,
        "3c_critical_points.png",
        "Contours of U with the critical points by kind (circle: minimum, cross: saddle).",
    )
    plot_field_contours(
        field.value,
        field.gradient,
        _P3_REGION,
        world,
        points,
        file,
        descents[0].path if descents else None,
        title="critical points of U",
    )
    checks = [Check("critical points besides the goal", 1, len(others), len(others) == 1)]
    if beyond:
        p = beyond[0]
        numbers["beyond the obstacle"] = p.to_dict()
        checks += [
            close_check("critical point x", 3.6823, p.point[0], FOUR_DECIMALS, sheet=_P3C_SHEET),
            close_check("critical point y", 0.0, p.point[1], FOUR_DECIMALS, sheet=_P3C_SHEET),
        ]
    else:
        checks.append(
            Check(
                "critical point beyond the obstacle", "(3.6823, 0)", "none", False, sheet=_P3C_SHEET
            )
        )
    return Section(
        "3c",
        "The critical point beyond the obstacle",
        tuple(text),
        numbers=numbers,
        checks=tuple(checks),
        figures=(fig,),
    )


# --------------------------------------------------------------------- problem 4.1

_P41_EXAMPLES = (
    "problem4_1_left_vs_right",
    "problem4_1_several_on_mline",
    "problem4_1_symmetric",
    "problem4_1_tangent_graze",
)


def build_4_1(out: Path) -> Section:
    """Four offline Bug2 examples, and the disk world's Bug2 turning right."""
    from motionlab.plotting.bugs import plot_bug
    from motionlab.plotting.demo import PathPanel, plot_paths_grid

    panels = []
    numbers: dict[str, Any] = {}
    runs: dict[str, tuple[PlanResult, PlanResult]] = {}
    for name in _P41_EXAMPLES:
        world = example_world(name)
        left, right = (
            run_planner("bug2", world, turn="left"),
            run_planner("bug2", world, turn="right"),
        )
        runs[name] = (left, right)
        panels.append(PathPanel(world, world.name or name, (left, right), ("left", "right")))
        numbers[name] = {"left": _bug_numbers(left), "right": _bug_numbers(right)}
    grid, fig_grid = _figure(
        out,
        "4.1_bug2_examples.png",
        "Four offline Bug2 runs, each turning left (orange, obstacle on the right) and right "
        "(blue, dashed); hits and leaves are marked for the left turn.",
    )
    plot_paths_grid(panels, grid)

    disk = example_world("problem4_disk_world")
    right = run_planner("bug2", disk, turn="right")
    disk_file, fig_disk = _figure(
        out,
        "4.1_bug2_disk_right.png",
        "The problem's disk world: Bug2 turning right goes under obstacle 2: "
        "a segment, an exact arc and a segment.",
    )
    plot_bug(disk, right, disk_file)
    hit, leave = right.events_of("hit")[0], right.events_of("leave")[0]
    # Closed forms for obstacle 2 (centre (4, 1), radius 4) cut by y = 0 at
    # x = 4 -+ sqrt(15): the run is 13 - sqrt(15), the arc under the centre
    # subtends pi - 2 asin(1/4), the last segment is 5 - sqrt(15). The sheet
    # gives no lengths for 4.1 (only pictures): these are motionlab's own.
    to_hit, from_leave = 13.0 - math.sqrt(15.0), 5.0 - math.sqrt(15.0)
    arc = 4.0 * (math.pi - 2.0 * math.asin(0.25))
    exact = 1e-9 * disk.scale
    first, last = hit.s, right.length - leave.s
    numbers["disk world, right"] = {
        **_bug_numbers(right),
        "to hit": first,
        "arc": leave.s - hit.s,
        "from leave": last,
    }

    sym_left, sym_right = runs["problem4_1_symmetric"]
    graze = runs["problem4_1_tangent_graze"][0]
    several = runs["problem4_1_several_on_mline"][0]
    hits = [e.obstacle for e in several.events_of("hit")]
    checks = (
        close_check("disk world right: start to hit = 13 − √15", to_hit, first, exact),
        close_check("disk world right: arc = 4(π − 2 asin ¼)", arc, leave.s - hit.s, exact),
        close_check("disk world right: leave to goal = 5 − √15", from_leave, last, exact),
        close_check(
            "disk world right: total = 18 − 2√15 + arc",
            to_hit + arc + from_leave,
            right.length,
            exact,
        ),
        close_check("symmetric: left = 12 + 3π", 12 + 3 * math.pi, sym_left.length, 1e-9),
        close_check("symmetric: right = 12 + 3π", 12 + 3 * math.pi, sym_right.length, 1e-9),
        close_check("tangent grazes: straight, length 18", 18.0, graze.length, 1e-9),
        Check("several on the m-line: obstacles hit in order", [0, 1, 2], hits, hits == [0, 1, 2]),
    )
    return Section(
        "4.1",
        "Offline Bug 2",
        (
            "Bug2 on four disk worlds, each run in both turn directions: a big obstacle where "
            "the direction decides the length, three obstacles across the m-line (three "
            "hit/leave pairs), a symmetric obstacle (both ways equal), and obstacles that only "
            "touch the m-line (tangency is a touch, not a hit). Lengths are exact sums of "
            "segments and arcs.",
        ),
        numbers=numbers,
        checks=checks,
        figures=(fig_grid, fig_disk),
    )


# --------------------------------------------------------------------- problem 4.2


def build_4_2(out: Path) -> Section:
    """Navigation function: success, local minimum, escape, automatic kappa, surfaces, GIF."""
    from motionlab.fields.navigation import navigation_critical_points, navigation_function
    from motionlab.plotting.demo import plot_disk_surfaces
    from motionlab.plotting.navigation import (
        animate_navigation,
        plot_navigation_kappas,
        plot_navigation_plan,
    )
    from motionlab.worlds import DiskBoundary

    one, two = example_world("problem4_2_1"), example_world("problem4_2_2")
    ok1 = run_planner("navigation", one, kappa=1.0, max_steps=DESCENT_BUDGET)
    stuck = run_planner("navigation", two, kappa=1.0, max_steps=DESCENT_BUDGET)
    escape = run_planner("navigation", two, kappa=2.0, max_steps=DESCENT_BUDGET)
    auto = run_planner("navigation", two, kappa="auto", max_steps=DESCENT_BUDGET)
    k_auto = float(auto.params["kappa"])

    success, fig_success = _figure(
        out,
        "4.2_1_kappa1.png",
        "World 4.2-1 at κ = 1: level sets of φ (coloured by log(γ^κ/β)), descent arrows, the "
        "critical points (the goal, saddles) and the descent path, which reaches the goal.",
    )
    plot_navigation_plan(
        one, ok1, success, critical_points=navigation_critical_points(one, 1.0).points
    )
    descents, fig_descents = _figure(
        out,
        "4.2_2_kappas.png",
        "World 4.2-2, one column per κ (surface above, level sets and descent below): at "
        "κ = 1 the descent stops in a spurious minimum below obstacle 0; at κ = 2 and at the "
        f"automatic κ = {k_auto:g} it escapes to the goal.",
    )
    kappas = (1.0, 2.0, k_auto)
    plot_navigation_kappas(
        two,
        kappas,
        descents,
        results=(stuck, escape, auto),
        critical=[navigation_critical_points(two, k).points for k in kappas],
    )

    surface, fig_surface = _figure(
        out, "4.2_surface_k1.png", "The navigation function of world 4.2-1 at κ = 1."
    )
    assert isinstance(one.boundary, DiskBoundary) and isinstance(two.boundary, DiskBoundary)
    plot_disk_surfaces(
        [("4.2-1, φ at κ = 1", navigation_function(one, 1.0).value)],
        one.boundary.center,
        one.boundary.radius,
        surface,
    )
    kappas = (1.0, 2.0, 4.0)
    several, fig_several = _figure(
        out,
        "4.2_surfaces_kappa.png",
        "World 4.2-2 for κ = 1, 2, 4, each clipped at its own ceiling (obstacles drawn there), "
        "the thin layer at the outer boundary left out: a larger κ raises the field away from "
        "the goal and deepens the bowl round it, draining the spurious minimum.",
    )
    plot_disk_surfaces(
        [(f"4.2-2, κ = {k:g}", navigation_function(two, k).value) for k in kappas],
        two.boundary.center,
        two.boundary.radius,
        several,
    )
    gif, fig_gif = _figure(
        out, "4.2_descent.gif", "Replay of the κ = 2 descent on world 4.2-2 (animated GIF)."
    )
    animate_navigation(two, escape, gif, frames=GIF_FRAMES, fps=GIF_FPS)

    spurious = stuck.info.get("critical_point", {})
    numbers = {
        "4.2-1 kappa 1": {"status": ok1.status.value, "steps": ok1.steps, "length": ok1.length},
        "4.2-2 kappa 1": {
            "status": stuck.status.value,
            "steps": stuck.steps,
            "stopped at": spurious,
        },
        "4.2-2 kappa 2": {
            "status": escape.status.value,
            "steps": escape.steps,
            "length": escape.length,
        },
        "4.2-2 automatic kappa": {
            "kappa": k_auto,
            "status": auto.status.value,
            "steps": auto.steps,
            "search": auto.info.get("kappa_search"),
        },
        "kappas": [1.0, 1.0, 2.0, k_auto],
        "statuses": [r.status.value for r in (ok1, stuck, escape, auto)],
    }
    checks = (
        _status_check(
            "4.2-1, κ = 1 reaches the goal",
            Status.REACHED,
            ok1,
            sheet="Robot successfully navigates to the goal via a sensible trajectory; here, κ = 1",
        ),
        _status_check(
            "4.2-2, κ = 1 stuck in a local minimum",
            Status.LOCAL_MINIMUM,
            stuck,
            sheet="Robot gets stuck in a local minimum; here, κ = 1",
        ),
        Check(
            "4.2-2, κ = 1 stops where the Hessian says minimum",
            "minimum",
            spurious.get("kind"),
            spurious.get("kind") == "minimum",
        ),
        _status_check(
            "4.2-3, κ = 2 reaches the goal",
            Status.REACHED,
            escape,
            sheet="Robot navigates out of local minimum; here, κ = 2",
        ),
        Check("automatic κ reaches the goal, κ ≤ 2", "≤ 2", k_auto, bool(auto) and k_auto <= 2),
    )
    return Section(
        "4.2",
        "Sphere-world navigation function",
        (
            "φ = γ / (γ^κ + β)^(1/κ) (Rimon & Koditschek), descended with a normalised-gradient "
            "line search. At κ = 1 world 4.2-1 is navigated, but world 4.2-2 traps the robot in "
            "a spurious minimum below obstacle 0; κ = 2 removes it. The automatic choice finds "
            f"the smallest κ (to 0.1) whose descent reaches the goal: κ = {k_auto:g}.",
        ),
        numbers=numbers,
        checks=checks,
        figures=(fig_success, fig_descents, fig_surface, fig_several, fig_gif),
    )


# --------------------------------------------------------------------- problem 4.3


def _step_rows(world: World, runs: list[tuple[str, PlanResult]]) -> dict[str, Any]:
    goal = np.asarray(world.goal, dtype=float)
    return {
        label: {
            "status": r.status.value,
            "steps": r.steps,
            "reached": bool(r),
            "stop": r.info.get("stop", r.status.value),
            "final distance to goal": float(np.linalg.norm(r.path[-1] - goal)),
        }
        for label, r in runs
    }


def _measured(runs: list[tuple[str, PlanResult]]) -> str:
    return "; ".join(
        f"{label}: {r.status.value} after {r.steps} steps"
        + (" (a step left free space)" if r.info.get("stop") == "collision" else "")
        for label, r in runs
    )


def build_4_3a(out: Path) -> Section:
    """Fixed versus adaptive steps, measured on the navigation function and the potential."""
    from motionlab.fields.navigation import navigation_function
    from motionlab.fields.potential import PotentialField
    from motionlab.planners.fixed_step import fixed_step_descent
    from motionlab.plotting.demo import plot_step_lengths

    world = example_world("problem4_2_1")
    nav = navigation_function(world, 1.0)
    adaptive = run_planner("navigation", world, kappa=1.0, max_steps=DESCENT_BUDGET)
    runs: list[tuple[str, PlanResult]] = [("adaptive line search", adaptive)]
    # The fixed steps evaluate one point at a time: the single-point kernels
    # (equal to the vectorised ones to rounding) spare NumPy's per-call cost.
    for alpha in (1e3, 1e5):
        fixed = fixed_step_descent(
            world,
            lambda q: np.array(nav.gradient_at(float(q[0]), float(q[1]))),
            step=alpha,
            max_steps=DESCENT_BUDGET,
            clearance=nav.clearance_at,
        )
        runs.append((f"fixed α = {alpha:g}", fixed))
    for h in (0.5, 0.05):
        fixed = fixed_step_descent(
            world,
            lambda q: np.array(nav.psi_gradient_at(float(q[0]), float(q[1]))),
            step=h,
            normalise=True,
            max_steps=DESCENT_BUDGET,
            clearance=nav.clearance_at,
        )
        runs.append((f"fixed length h = {h:g}", fixed))
    text = [
        "The navigation function's gradient is tiny far from the goal and steep near walls, "
        "so one constant step either crawls or overshoots, and a constant step length "
        "oscillates round the goal instead of settling within the tolerance "
        f"(1e-6 × the world's size). Measured on world 4.2-1 at κ = 1, budget "
        f"{DESCENT_BUDGET} steps: {_measured(runs)}.",
    ]
    file, fig = _figure(
        out,
        "4.3a_fixed_vs_adaptive.png",
        "World 4.2-1 at κ = 1: the paths of the adaptive descent and of fixed-step descents "
        "(left) and their step lengths (right, log-log).",
    )
    plot_step_lengths(world, [r for _, r in runs], [label for label, _ in runs], file)
    figures = [fig]
    numbers: dict[str, Any] = {
        "navigation, world 4.2-1, kappa 1": _step_rows(world, runs),
        "step budget": DESCENT_BUDGET,
    }
    # (adaptive run, the fixed-step runs it is compared with)
    groups: list[tuple[PlanResult, list[tuple[str, PlanResult]]]] = [(adaptive, runs[1:])]

    p_world = example_world("problem3_potential")
    p_adaptive = run_planner("potential", p_world, max_steps=DESCENT_BUDGET)
    field = PotentialField.from_world(p_world)
    p_runs: list[tuple[str, PlanResult]] = [("adaptive (potential descent)", p_adaptive)]
    for alpha in (0.05, 0.5, 2.5):
        fixed = fixed_step_descent(p_world, field.gradient, step=alpha, max_steps=DESCENT_BUDGET)
        p_runs.append((f"fixed α = {alpha:g}", fixed))
    numbers["potential, problem 3"] = _step_rows(p_world, p_runs)
    groups.append((p_adaptive, p_runs[1:]))
    text.append(f"The same on problem 3's potential: {_measured(p_runs)}.")
    p_file, p_fig = _figure(
        out,
        "4.3a_potential_fixed_vs_adaptive.png",
        "Problem 3's potential: the adaptive descent and fixed-step descents (left), their "
        "step lengths (right).",
    )
    plot_step_lengths(p_world, [r for _, r in p_runs], [lb for lb, _ in p_runs], p_file)
    figures.append(p_fig)
    text.append(
        "The adaptive descents grow the step in the open and shrink it where the flow bends or "
        "the goal is near, as problem 4.3 (a) recommends."
    )
    adaptive_runs = [a for a, _ in groups]
    fewest = all(a.steps < r.steps for a, group in groups for _, r in group if r)
    return Section(
        "4.3a",
        "Fixed versus adaptive step size",
        tuple(text),
        numbers=numbers,
        checks=(
            *(
                _status_check(f"adaptive {r.planner} descent reaches the goal", Status.REACHED, r)
                for r in adaptive_runs
            ),
            Check(
                "adaptive needs fewer steps than any fixed step that succeeds",
                "fewer",
                [r.steps for r in adaptive_runs],
                fewest,
            ),
        ),
        figures=tuple(figures),
    )


def build_4_3b(out: Path) -> Section:
    """The Bug2 vector field."""
    from motionlab.plotting.bugs import plot_bug2_vector_field

    figures = []
    for name, label in (("problem4_disk_world", "disk"), ("problem2_polygons", "polygons")):
        file, fig = _figure(
            out,
            f"4.3b_bug2_vector_field_{label}.png",
            f"Bug2's policy on the {label} world: purple arrows along the m-line toward the "
            "goal, orange arrows along each followed boundary from hit to leave.",
        )
        world = example_world(name)
        plot_bug2_vector_field(world, run_planner("bug2", world), file)
        figures.append(fig)
    return Section(
        "4.3b",
        "Bug2 as a vector field",
        (
            "As the problem set answers: on the m-line the arrows point from q_start toward "
            "q_goal; on an obstacle they follow its boundary (here with the obstacle on the "
            "robot's right) from the hit point to the leave point.",
        ),
        figures=tuple(figures),
    )


def prepare_drawing() -> None:
    """Ready drawing once: matplotlib's fonts and its first drawing, Pillow's formats.

    :func:`~motionlab.demo.report.run_demo` calls it (its ``prepare``) before
    the parts run, so that worker processes forked after it inherit the
    loaded fonts and Pillow's image formats instead of each loading them
    again. No figure of the demo sets text in mathtext (log axes are labelled
    in Unicode superscripts), so its parser (about 0.15 s to build) is not
    built.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    from motionlab.plotting.world import new_figure

    fig = new_figure((1.0, 1.0))
    fig.text(0.5, 0.5, "κ x²")
    FigureCanvasAgg(fig).draw()
    # Pillow imports its image formats on the first save.
    Image.preinit()


# The modules a part uses (see SectionSpec.imports): every part draws
# pictures of worlds (their shapes through shapely), some draw 3-D surfaces;
# the C-space's components and the critical-point search use SciPy.
_PICTURES = (
    "matplotlib.backends.backend_agg",
    "PIL.Image",
    "shapely",
    "motionlab.geometry.prepared",
)
_SURFACES = (*_PICTURES, "mpl_toolkits.mplot3d")
_COMPONENTS = (
    "cspace.components",
    "plotting.cspace",
    "scipy.ndimage",
    "scipy.sparse.csgraph",
    "scipy.spatial",
)
_FIELDS = ("fields.field", "fields.navigation", "fields.potential", "fields.star.star_navigation")


# Libraries a part may name besides motionlab's modules (contourpy: matplotlib's
# contour and contourf import it on their first call).
_OTHERS = {"contourpy", "scipy", "shapely"}


def _uses(*modules: str, pictures: tuple[str, ...] = _PICTURES) -> tuple[str, ...]:
    """``pictures`` and ``modules``, motionlab's by their names inside it."""
    return (
        *pictures,
        *(m if m.split(".")[0] in _OTHERS else f"motionlab.{m}" for m in modules),
    )


# ``cost``: each part's seconds of CPU (``cpu_s``), measured one after the
# other in one process after run_demo's imports (only their order matters:
# with two workers the costly parts start first, so that neither is left
# with a long part at the end).
SECTIONS: tuple[SectionSpec, ...] = (
    SectionSpec(
        "1a",
        "C-obstacles and the obstacles they come from",
        build_1a,
        cost=0.5,
        imports=_uses("cspace.raster", "plotting.demo", *_COMPONENTS),
    ),
    SectionSpec(
        "1b",
        "Free components on the torus",
        build_1b,
        cost=0.9,
        imports=_uses(
            "cspace.certify",
            "cspace.raster",
            "plotting.demo",
            *_COMPONENTS,
            pictures=_SURFACES,
        ),
    ),
    SectionSpec(
        "1c",
        "A configuration in each component",
        build_1c,
        cost=0.8,
        imports=_uses("cspace.intervals", "cspace.raster", *_COMPONENTS),
    ),
    SectionSpec(
        "2a",
        "Bug1 and Bug2",
        build_2a,
        cost=1.0,
        imports=_uses("planners.bug1", "planners.bug2", "plotting.bugs"),
    ),
    SectionSpec(
        "2b",
        "Bug2 versus zero-range Tangent Bug",
        build_2b,
        cost=0.8,
        imports=_uses("planners.bug2", "planners.tangent_bug", "plotting.demo"),
    ),
    SectionSpec(
        "2c",
        "Infinite-range Tangent Bug",
        build_2c,
        cost=0.5,
        imports=_uses("planners.shortest", "planners.tangent_bug", "plotting.demo"),
    ),
    # 2nav: building and certifying the star-world function ~1.9 s, the descent ~0.4 s,
    # pictures ~2.2 s (alone in one process at load 3: 3.6-5.0 s, median 4.0)
    SectionSpec(
        "2nav",
        "Beyond the sheet: problem 2 with a navigation function",
        build_2nav,
        cost=4.0,
        imports=_uses(
            "fields.star.star_navigation",
            "geometry.distance",
            "planners.potential",
            "planners.star_navigation",
            "plotting.demo",
            "plotting.star",
            "shapely.ops",
            "contourpy",
        ),
    ),
    SectionSpec(
        "3a",
        "The potential surface",
        build_3a,
        cost=0.4,
        imports=_uses(*_FIELDS, "plotting.fields", pictures=_SURFACES),
    ),
    SectionSpec(
        "3b",
        "Potential and gradient at (0.5, 0)",
        build_3b,
        cost=0.8,
        imports=_uses(*_FIELDS, "fields.critical", "plotting.demo", "plotting.fields"),
    ),
    SectionSpec(
        "3c",
        "The critical point beyond the obstacle",
        build_3c,
        cost=0.7,
        imports=_uses(*_FIELDS, "fields.critical", "planners.potential", "plotting.fields"),
    ),
    SectionSpec(
        "4.1",
        "Offline Bug 2",
        build_4_1,
        cost=2.0,
        imports=_uses("planners.bug2", "plotting.bugs", "plotting.demo"),
    ),
    SectionSpec(
        "4.2",
        "Sphere-world navigation function",
        build_4_2,
        cost=5.9,
        imports=_uses(
            "fields.navigation",
            "planners.navigation",
            "plotting.demo",
            "plotting.navigation",
            "worlds",
            pictures=_SURFACES,
        ),
    ),
    SectionSpec(
        "4.3a",
        "Fixed versus adaptive step size",
        build_4_3a,
        cost=3.3,
        imports=_uses(
            "fields.navigation",
            "fields.potential",
            "planners.fixed_step",
            "planners.navigation",
            "planners.potential",
            "plotting.demo",
        ),
    ),
    SectionSpec(
        "4.3b",
        "Bug2 as a vector field",
        build_4_3b,
        cost=0.9,
        imports=_uses("planners.bug2", "plotting.bugs"),
    ),
)
