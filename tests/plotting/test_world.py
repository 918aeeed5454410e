"""What ``motionlab.plotting.world`` draws: the world's shapes, the exact path, the events.

(``tests/plotting/test_pictures.py`` holds the contracts every picture shares.)
"""

from __future__ import annotations

import math

import matplotlib.patches as mpatches
import numpy as np
import pytest

import motionlab as ml
from motionlab.geometry.pieces import Arc, Segment
from motionlab.planners.result import Event, PlanResult
from motionlab.plotting.world import draw_events, draw_path, draw_world, new_axes, path_points


def _obstacle_patches(ax: object) -> list[mpatches.Patch]:
    return [p for p in ax.patches if p.get_fill()]  # type: ignore[attr-defined]


def test_the_world_is_drawn_shape_for_shape_with_numbers_and_marks(examples_dir) -> None:
    world = ml.load_world(examples_dir / "problem2_polygons.yaml")
    _, ax = new_axes()
    draw_world(world, ax)
    filled = _obstacle_patches(ax)
    assert len(filled) == len(world.obstacles)
    for patch, polygon in zip(filled, world.obstacles, strict=True):
        assert isinstance(patch, mpatches.PathPatch)
        # the patch's outline is the polygon's own vertices
        outline = patch.get_path().vertices
        for vertex in polygon.vertices:
            assert np.min(np.hypot(*(outline - vertex).T)) < 1e-12
    assert sorted(t.get_text() for t in ax.texts) == ["0", "1", "2", "3", "goal", "start"]
    labels = {a.get_text(): a.xy for a in ax.texts if a.get_text() in ("start", "goal")}
    assert labels == {"start": world.start, "goal": world.goal}
    x0, y0, x1, y1 = world.bounds()
    pad = 0.05 * max(x1 - x0, y1 - y0)
    assert ax.get_xlim() == pytest.approx((x0 - pad, x1 + pad))
    assert ax.get_ylim() == pytest.approx((y0 - pad, y1 + pad))


def test_circles_are_circles_and_numbers_can_be_left_out() -> None:
    world = ml.default_world()
    _, ax = new_axes()
    draw_world(world, ax, numbers=False, alpha=0.3)
    filled = _obstacle_patches(ax)
    for patch, circle in zip(filled, world.obstacles, strict=True):
        assert isinstance(patch, mpatches.Circle)
        assert patch.center == pytest.approx(circle.center) and patch.radius == circle.radius
        assert patch.get_alpha() == 0.3
    assert not [t for t in ax.texts if t.get_text().isdigit()]
    boundary = [p for p in ax.patches if not p.get_fill()]
    assert len(boundary) == 1 and boundary[0].radius == 10  # type: ignore[attr-defined]


def test_path_points_lie_on_the_arcs_every_quarter_degree() -> None:
    arc = Arc((1.0, 1.0), 2.0, 0.0, math.pi / 2)
    result = PlanResult("bug1", "reached", [Segment((5.0, 1.0), (3.0, 1.0)), arc])
    points = path_points(result)
    np.testing.assert_array_equal(points[:2], [[5.0, 1.0], [3.0, 1.0]])
    on_arc = points[1:]
    np.testing.assert_allclose(np.hypot(*(on_arc - 1.0).T), 2.0, rtol=1e-15)
    assert len(on_arc) == 1 + math.ceil(90 / 0.25)
    np.testing.assert_allclose(on_arc[-1], (1.0, 3.0), atol=1e-15)
    assert path_points(PlanResult("bug1", "reached", [])).shape == (0, 2)


def test_the_drawn_path_is_the_exact_path_and_its_legend_says_the_result() -> None:
    result = ml.plan("bug2", ml.default_world(), turn="right")
    _, ax = new_axes()
    draw_path(result, ax)
    (line,) = [ln for ln in ax.lines if ln.get_label().startswith("bug2")]
    np.testing.assert_array_equal(line.get_xydata(), path_points(result))
    assert line.get_label() == f"bug2: reached, length {result.length:.4f}"


def test_events_are_marked_and_numbered_per_kind() -> None:
    events = [
        Event("hit", (0.0, 0.0), 0, 1.0),
        Event("leave", (1.0, 0.0), 0, 2.0),
        Event("hit", (2.0, 0.0), 1, 3.0),
        Event("closest", (1.5, 0.5), 0, 2.5),
    ]
    result = PlanResult("bug1", "reached", [Segment((-1, 0), (3, 0))], events=events)
    _, ax = new_axes()
    draw_events(result, ax)
    assert sorted(t.get_text() for t in ax.texts) == ["hit 1", "hit 2", "leave 1"]
    stars = [ln for ln in ax.lines if ln.get_marker() == "*"]
    assert len(stars) == 1 and tuple(stars[0].get_xydata()[0]) == (1.5, 0.5)


def test_few_ticks_keeps_three_to_five_evenly_spaced_ticks_per_3d_axis() -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3-D projection)

    from motionlab.plotting.world import few_ticks, new_figure

    fig = new_figure((4.0, 4.0))
    ax = fig.add_subplot(projection="3d")
    ax.set_xlim(-10.0, 10.0)
    ax.set_ylim(-7.3, 9.1)
    ax.set_zlim(0.0, 1.0)
    default = [len(a.get_majorticklocs()) for a in (ax.xaxis, ax.yaxis, ax.zaxis)]
    few_ticks(ax, 4)
    FigureCanvasAgg(fig).draw()
    for axis, lo_hi, before in zip(
        (ax.xaxis, ax.yaxis, ax.zaxis), ((-10, 10), (-7.3, 9.1), (0, 1)), default, strict=True
    ):
        ticks = [t for t in axis.get_majorticklocs() if lo_hi[0] <= t <= lo_hi[1]]
        assert 3 <= len(ticks) <= 5 < before + 1
        # Evenly spaced, at whole multiples of the step (round values).
        step = ticks[1] - ticks[0]
        assert np.allclose(np.diff(ticks), step)
        assert all(math.isclose(t / step, round(t / step), abs_tol=1e-9) for t in ticks)


def test_a_worlds_axes_keep_at_most_six_ticks(examples_dir) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    world = ml.load_world(examples_dir / "problem2_polygons.yaml")
    fig, ax = new_axes()
    draw_world(world, ax)
    FigureCanvasAgg(fig).draw()
    for axis, (lo, hi) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
        ticks = [t for t in axis.get_majorticklocs() if lo <= t <= hi]
        assert 3 <= len(ticks) <= 6
        assert np.allclose(np.diff(ticks), ticks[1] - ticks[0])


@pytest.mark.parametrize("projection", [None, "3d"])
def test_few_ticks_makes_only_the_ticks_it_draws(projection) -> None:
    # matplotlib makes a tick (lines and labels) for every location the
    # locator gives and draws those in the view: the locator gives those only.
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.ticker import MaxNLocator
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3-D projection)

    from motionlab.plotting.world import few_ticks, new_figure

    fig = new_figure((4.0, 4.0))
    ax = fig.add_subplot(projection=projection)
    ax.set_xlim(-10.5, 10.5)
    ax.set_ylim(9.1, -7.3)  # inverted
    few_ticks(ax, 4)
    FigureCanvasAgg(fig).draw()
    for axis in (ax.xaxis, ax.yaxis):
        low, high = sorted(axis.get_view_interval())
        plain = MaxNLocator(4)
        plain.set_axis(axis)  # its steps may depend on the axis
        every = np.asarray(plain())
        inside = every[(every >= low) & (every <= high)]
        assert len(inside) < len(every)  # some round values lie past the view
        np.testing.assert_array_equal(axis.get_majorticklocs(), inside)
        assert len(axis.majorTicks) == len(inside)  # no tick made but not drawn
        drawn = [t.label1.get_text() for t in axis.majorTicks if t.label1.get_visible()]
        assert len(drawn) == len(inside) and all(drawn)


def test_in_view_log_locators_make_only_the_decades_and_subs_in_the_view() -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.ticker import LogLocator

    from motionlab.plotting.world import in_view, new_figure

    fig = new_figure((4.0, 4.0))
    ax = fig.subplots()
    ax.semilogy([1.0, 2.0], [3e-7, 40.0])
    ax.set_ylim(3e-7, 40.0)
    ax.yaxis.set_major_locator(in_view(LogLocator)())
    ax.yaxis.set_minor_locator(in_view(LogLocator)(subs=(2.0, 5.0)))
    FigureCanvasAgg(fig).draw()
    for locs, ticks, subs in (
        (ax.yaxis.get_majorticklocs(), ax.yaxis.majorTicks, (1.0,)),
        (ax.yaxis.get_minorticklocs(), ax.yaxis.minorTicks, (2.0, 5.0)),
    ):
        plain = LogLocator(subs=subs)
        plain.set_axis(ax.yaxis)
        every = np.asarray(plain())
        inside = every[(every >= 3e-7) & (every <= 40.0)]
        assert len(inside) < len(every)
        np.testing.assert_array_equal(locs, inside)
        assert len(ticks) == len(inside)


def _power_text(value: float) -> str:
    """``value`` as ``10⁻⁴`` or ``2×10⁻¹``, from the number itself."""
    superscripts = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
    exponent = math.floor(math.log10(value) + 1e-9)
    mantissa = value / 10.0**exponent
    power = "10" + str(exponent).translate(superscripts)
    return power if abs(mantissa - 1.0) < 1e-9 else f"{mantissa:g}×{power}"


@pytest.mark.parametrize("limits", [(1e-7, 1e2), (0.15, 0.9), (1.0, 5e3), (3e-3, 4e-2)], ids=str)
def test_plain_log_labels_say_what_matplotlibs_labels_say(limits) -> None:
    # The same ticks labelled (major and minor, as matplotlib's log formatters
    # choose), each label the tick's value in Unicode superscripts.
    from motionlab.plotting.world import new_figure, plain_log_labels

    def labels(plain: bool) -> list[tuple[float, str]]:
        fig = new_figure((5.0, 4.0))
        ax = fig.subplots()
        ax.loglog([limits[0], limits[1]], [limits[0], limits[1]])
        ax.set_xlim(*limits)
        ax.set_ylim(*limits)
        if plain:
            plain_log_labels(ax)
        fig.draw_without_rendering()
        return [
            (tick.get_loc(), tick.label1.get_text())
            for axis in (ax.xaxis, ax.yaxis)
            for ticks in (axis.get_major_ticks(), axis.get_minor_ticks())
            for tick in ticks
        ]

    mathtext, plain = labels(False), labels(True)
    assert [loc for loc, _ in plain] == [loc for loc, _ in mathtext]
    assert any(text for _, text in mathtext)
    for (loc, theirs), (_, ours) in zip(mathtext, plain, strict=True):
        assert ours == (_power_text(loc) if theirs else ""), (loc, theirs)
        assert "$" not in ours
