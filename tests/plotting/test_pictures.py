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


DPI = 110  # motionlab.plotting.world.SAVE_DPI
PAD = round(0.1 * DPI)  # savefig.pad_inches, in pixels
ROOM = 4.0  # inches drawn round the figure for the reference: more than any case reaches


def _rgba(path: Path) -> np.ndarray:
    with Image.open(path) as im:
        return np.asarray(im.convert("RGBA"))


def _ink(pixels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The rows and columns holding a pixel unlike the background (the corner's)."""
    drawn = (pixels != pixels[0, 0]).any(axis=2)
    return np.flatnonzero(drawn.any(axis=1)), np.flatnonzero(drawn.any(axis=0))


def _reference(fig: Figure, path: Path) -> tuple[np.ndarray, tuple[int, int]]:
    """The contract computed independently: matplotlib draws the whole figure with
    ROOM inches round it (a whole number of pixels); the crop is its drawn pixels'
    extent plus the padding. Returns the crop and its top-left pixel in that drawing."""
    from matplotlib.transforms import Bbox

    fig.draw_without_rendering()  # applies each Axes' aspect, as a plain draw does
    width, height = fig.get_size_inches()
    box = Bbox.from_extents(-ROOM, -ROOM, width + ROOM, height + ROOM)
    fig.savefig(path, dpi=DPI, bbox_inches=box)
    whole = _rgba(path)
    assert whole.shape[:2] == (round(box.height * DPI), round(box.width * DPI))
    rows, cols = _ink(whole)
    # The reference's room holds everything: no drawn pixel near its edge.
    assert rows[0] > PAD and cols[0] > PAD
    assert rows[-1] < whole.shape[0] - PAD and cols[-1] < whole.shape[1] - PAD
    top, left = rows[0] - PAD, cols[0] - PAD
    return whole[top : rows[-1] + 1 + PAD, left : cols[-1] + 1 + PAD], (top, left)


def _figure_with(case: str) -> Figure:
    fig = Figure(figsize=(5.0, 3.0))
    ax = fig.subplots()
    ax.plot([0, 1, 2], [0, 1, 0], label="a path")
    ax.set_title("title")
    if case == "inside":
        ax.legend(loc="upper center")
    elif case == "legend-below":  # hung well below the figure: past any drawn room
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.6))
    elif case == "legend-across":  # across the figure's lower edge
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1))
    elif case == "suptitle-above":
        fig.suptitle("a suptitle over the top", y=1.6)
    elif case == "suptitle-across":
        fig.suptitle("a suptitle over the top", y=1.04)
    elif case in ("colorbar-beside", "colorbar-far"):
        image = ax.imshow([[0.0, 1.0], [1.0, 0.0]], extent=(0, 2, 0, 1))
        cax = fig.add_axes((1.04 if case == "colorbar-beside" else 1.45, 0.1, 0.04, 0.8))
        fig.colorbar(image, cax=cax, label="value")
    elif case == "text-far":
        fig.text(0.5, -0.7, "a figure text well below")
    elif case == "annotation-far":
        ax.annotate(
            "a note",
            (2, 0),
            xytext=(40, -140),
            textcoords="offset points",
            annotation_clip=False,
        )
    elif case == "text-across":
        ax.text(1.02, 0.5, "a text across the right edge", transform=ax.transAxes)
    elif case == "offset-text":  # an offset text ("1e6") above the y axis
        ax.plot([0, 1, 2], [1e6, 1e6 + 1, 1e6 + 3])
        ax.set_title("title over an offset text", loc="left")
    elif case == "x-ticks-on-top":
        ax.xaxis.tick_top()
    elif case == "log-panels":  # two panels, titled, with mathtext tick labels
        fig.delaxes(ax)
        for k, panel in enumerate(fig.subplots(1, 2)):
            panel.loglog([1, 10, 100], [1, 1e-3, 1e-6])
            panel.set_title(f"panel {k}", fontsize=10)
    elif case == "surface":
        fig.delaxes(ax)
        ax3 = fig.add_subplot(projection="3d")
        grid = np.linspace(-1, 1, 12)
        x, y = np.meshgrid(grid, grid)
        ax3.plot_surface(x, y, x * y, cmap="viridis")
        ax3.set_title("a surface")
    return fig


CASES = [
    "inside",
    "legend-below",
    "legend-across",
    "suptitle-above",
    "suptitle-across",
    "colorbar-beside",
    "colorbar-far",
    "text-far",
    "annotation-far",
    "text-across",
    "offset-text",
    "x-ticks-on-top",
    "log-panels",
    "surface",
]


@pytest.mark.parametrize("case", CASES)
def test_save_figure_is_the_drawn_pixels_extent_plus_the_padding(tmp_path: Path, case) -> None:
    # save_figure draws once, with room round the figure, and crops to what is
    # drawn; whatever reaches past the figure (legends, suptitles, colorbars,
    # texts) is kept, as in matplotlib's savefig(bbox_inches="tight").
    fig = _figure_with(case)
    reference, (top, left) = _reference(fig, tmp_path / "reference.png")
    save_figure(fig, tmp_path / "once.png")
    with Image.open(tmp_path / "once.png") as im:
        assert im.mode == "RGB"  # opaque: written without alpha
    ours = _rgba(tmp_path / "once.png")
    # Exactly the contract: the same pixels, the same size.
    assert ours.shape == reference.shape
    np.testing.assert_array_equal(ours, reference)
    # Content past the figure (5 x 3 in) makes the picture larger than it.
    # (The title raised over the offset text crosses the figure's top.)
    past = case not in ("inside", "x-ticks-on-top", "log-panels", "surface")
    assert (ours.shape[0] > 3 * DPI or ours.shape[1] > 5 * DPI) == past

    # Nothing that matplotlib's tight picture shows is cut off: every pixel
    # it draws lies in our crop (to the sub-pixel offset of its box).
    tight_box = fig.get_tightbbox().padded(0.1)
    fig.savefig(tmp_path / "tight.png", dpi=DPI, bbox_inches="tight")
    tight = _rgba(tmp_path / "tight.png")
    rows, cols = _ink(tight)
    height = fig.get_size_inches()[1]
    # The tight picture's top-left corner, in pixels of the reference drawing.
    tight_top = (ROOM + height - tight_box.y1) * DPI
    tight_left = (ROOM + tight_box.x0) * DPI
    assert tight_top + rows[0] >= top - 1 and tight_left + cols[0] >= left - 1
    assert tight_top + rows[-1] + 1 <= top + ours.shape[0] + 1
    assert tight_left + cols[-1] + 1 <= left + ours.shape[1] + 1
    # The figure is left as it was: its own canvas and resolution.
    assert fig.dpi == 100 and type(fig.canvas).__name__ == "FigureCanvasBase"


def test_save_figure_keeps_a_transparent_background(tmp_path: Path) -> None:
    fig = _figure_with("legend-below")
    fig.patch.set_alpha(0.0)
    reference, _ = _reference(fig, tmp_path / "reference.png")
    save_figure(fig, tmp_path / "once.png")
    with Image.open(tmp_path / "once.png") as im:
        assert im.mode == "RGBA"
    np.testing.assert_array_equal(_rgba(tmp_path / "once.png"), reference)
    assert reference[0, 0, 3] == 0


@pytest.mark.parametrize("channels", [3, 4])
def test_the_png_writer_stores_the_pixels_exactly_with_the_resolution(
    tmp_path: Path, channels: int
) -> None:
    from motionlab.plotting.world import SAVE_DPI, _write_png

    rng = np.random.default_rng(7)
    pixels = rng.integers(0, 256, size=(37, 53, channels), dtype=np.uint8)
    pixels[5:20, 10:40] = pixels[0, 0]  # flat runs as in a plot
    _write_png(pixels, tmp_path / "p.png", SAVE_DPI)
    with Image.open(tmp_path / "p.png") as im:
        im.load()  # decodes every row and checks each chunk's CRC
        assert im.mode == ("RGB" if channels == 3 else "RGBA")
        assert im.info["dpi"] == pytest.approx((SAVE_DPI, SAVE_DPI), abs=0.01)
        np.testing.assert_array_equal(np.asarray(im), pixels)
