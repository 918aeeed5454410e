"""Every picture: ``ax=None``, an optional file, a returned Figure, no planning inside; arcs
drawn as arcs; Jupyter's ``_repr_svg_`` on the data classes."""

from __future__ import annotations

import importlib
import inspect
import math
import pkgutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import shapely
from matplotlib.figure import Figure
from PIL import Image

import motionlab as ml
import motionlab.plotting
from motionlab.errors import ParameterError
from motionlab.plotting.bugs import plot_bug, plot_bug2_vector_field
from motionlab.plotting.world import path_points, plot_plan, plot_world, save_figure

from ..cli_run import environment


def plot_functions() -> list[tuple[str, object]]:
    out = []
    for info in pkgutil.iter_modules(motionlab.plotting.__path__):
        module = importlib.import_module(f"motionlab.plotting.{info.name}")
        for name, fn in inspect.getmembers(module, inspect.isfunction):
            if name.startswith("plot_") and fn.__module__ == module.__name__:
                out.append((f"{info.name}.{name}", fn))
    return out


@pytest.mark.parametrize("name, fn", plot_functions(), ids=[n for n, _ in plot_functions()])
def test_every_plot_function_takes_ax_and_an_optional_file(name: str, fn) -> None:
    params = inspect.signature(fn).parameters
    assert "ax" in params and params["ax"].default is None
    assert params["ax"].kind is inspect.Parameter.KEYWORD_ONLY
    files = [p for p in params.values() if p.name in ("path", "file")]
    assert len(files) == 1 and files[0].default is None, name


FORBIDDEN = [
    ("motionlab.planners.registry", "run_planner"),
    ("motionlab.planners.registry", "get_planner"),
    ("motionlab.planners.bug1", "bug1"),
    ("motionlab.planners.bug2", "bug2"),
    ("motionlab.planners.tangent_bug", "tangent_bug"),
    ("motionlab.planners.shortest", "shortest_path"),
    ("motionlab.planners.potential", "potential_descent"),
    ("motionlab.planners.navigation", "navigation_descent"),
    ("motionlab.fields.critical", "find_critical_points"),
    ("motionlab.fields.navigation", "navigation_critical_points"),
]


@pytest.fixture
def no_planning(monkeypatch):
    """Every planner and critical-point search raises while the test draws."""

    def refuse(*args, **kwargs):
        raise AssertionError("a plotting function planned or searched for critical points")

    def arm() -> None:
        for module, name in FORBIDDEN:
            monkeypatch.setattr(importlib.import_module(module), name, refuse)

    return arm


def test_pictures_take_results_and_never_plan(no_planning, tmp_path: Path, examples_dir) -> None:
    from motionlab.cspace.raster import cspace_map
    from motionlab.fields.navigation import navigation_critical_points
    from motionlab.plotting.cspace import plot_cspace, plot_torus
    from motionlab.plotting.navigation import plot_navigation_kappas, plot_navigation_plan

    world = ml.default_world()
    bug = ml.plan("bug2", world, turn="right")
    nav_world = ml.load_world(examples_dir / "problem4_2_1.yaml")
    nav = ml.plan("navigation", nav_world, kappa=2.0)
    points = navigation_critical_points(nav_world, 2.0).points
    arm_world = ml.load_world(examples_dir / "problem1_rr_arm.yaml")
    cmap = cspace_map(arm_world, resolution=48)
    no_planning()
    figures = [
        plot_plan(world, bug),
        plot_bug(world, bug, tmp_path / "bug.png"),
        plot_bug2_vector_field(world, bug),
        plot_world(world),
        plot_navigation_plan(nav_world, nav, critical_points=points),
        plot_navigation_kappas(nav_world, (2.0,), results=[nav], critical=[points]),
        plot_cspace(arm_world, cmap),
        plot_torus(cmap),
    ]
    assert all(isinstance(f, Figure) for f in figures)
    assert (tmp_path / "bug.png").stat().st_size > 1000


def test_pictures_draw_into_the_given_axes(examples_dir) -> None:
    world = ml.default_world()
    result = ml.plan("bug2", world, turn="right")
    fig = Figure()
    left, right = fig.subplots(1, 2)
    assert plot_plan(world, result, ax=left) is fig
    assert plot_bug(world, result, ax=right) is fig
    assert left.lines and right.lines
    from motionlab.plotting.cspace import plot_cspace

    with pytest.raises(ParameterError, match="3 panel"):
        arm_world = ml.load_world(examples_dir / "problem1_rr_arm.yaml")
        plot_cspace(arm_world, None, ax=left)  # type: ignore[arg-type]


def test_paths_are_drawn_with_arcs_on_their_circles() -> None:
    """The drawn line of Bug2 round obstacle 2 lies on that circle (not on chords of it)."""
    world = ml.default_world()
    result = ml.plan("bug2", world, turn="right")
    fig = plot_plan(world, result)
    (line,) = [ln for ln in fig.axes[0].lines if str(ln.get_label()).startswith("bug2")]
    drawn = np.asarray(line.get_xydata())
    np.testing.assert_array_equal(drawn, path_points(result))
    arc = next(p for p in result.pieces if isinstance(p, ml.Arc))
    on_circle = np.abs(np.hypot(*(drawn - arc.center).T) - arc.radius) <= 1e-12 * arc.radius
    assert on_circle.sum() >= math.degrees(abs(arc.sweep)) * 4  # a point every 1/4 degree
    # Every drawn point lies on a piece: on the circle or on one of the two segments.
    segs = [p for p in result.pieces if isinstance(p, ml.Segment)]
    for p in drawn[~on_circle]:
        point = shapely.Point(p)
        assert any(shapely.LineString([s.start, s.end]).distance(point) <= 1e-9 for s in segs)


def test_matplotlib_is_imported_only_for_a_picture() -> None:
    code = (
        "import sys, motionlab as ml\n"
        "r = ml.plan('bug2', ml.default_world())\n"
        "assert 'matplotlib' not in sys.modules\n"
        "svg = r._repr_svg_()\n"
        "assert 'matplotlib' in sys.modules and '<svg' in svg\n"
        "import matplotlib.pyplot as plt\n"
        "assert plt.get_fignums() == []  # no figure left registered with pyplot\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=environment()
    )
    assert done.returncode == 0, done.stderr


def _tight_reference(fig: Figure, path: Path) -> np.ndarray:
    fig.savefig(path, dpi=110, bbox_inches="tight")
    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"), dtype=float)


@pytest.mark.parametrize("outside", [False, True], ids=["inside", "legend-below"])
def test_save_figure_is_savefig_tight_drawn_once(tmp_path: Path, outside: bool) -> None:
    # save_figure crops one drawing to the tight box; matplotlib draws twice
    # into it. Same picture: same size, same pixels up to the sub-pixel shift
    # of the crop; a legend hung below the figure is not cut off.
    fig = Figure(figsize=(5.0, 3.0))
    ax = fig.subplots()
    ax.plot([0, 1, 2], [0, 1, 0], label="a path")
    ax.set_title("title")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.6) if outside else None)
    reference = _tight_reference(fig, tmp_path / "reference.png")
    save_figure(fig, tmp_path / "once.png")
    with Image.open(tmp_path / "once.png") as im:
        # Opaque and drawn once: written without alpha.
        assert im.mode == ("RGBA" if outside else "RGB")
        ours = np.asarray(im.convert("RGB"), dtype=float)
    assert ours.shape == reference.shape
    assert np.abs(ours - reference).mean() < 3.0
    # Only the legend hung below makes the picture taller than the figure (3 in).
    assert (ours.shape[0] > 3 * 110) == outside
    # The figure is left as it was: its own canvas and resolution.
    assert fig.dpi == 100 and type(fig.canvas).__name__ == "FigureCanvasBase"
