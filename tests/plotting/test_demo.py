"""The demo's composite pictures draw what they are given: the paths with their statuses and
lengths, the step lengths of each descent, the gradient to scale, the arm's reach, clipped
surfaces."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import motionlab as ml
from motionlab.geometry.polyline import segment_lengths
from motionlab.plotting.demo import (
    PathPanel,
    plot_attribution,
    plot_disk_surfaces,
    plot_gradient_at,
    plot_paths_grid,
    plot_step_lengths,
)


@pytest.fixture(scope="module")
def world() -> ml.World:
    return ml.default_world()


def test_a_grid_of_paths_names_each_with_its_status_and_length(world) -> None:
    bug2 = ml.plan("bug2", world)
    best = ml.plan("shortest", world)
    panels = [
        PathPanel(world, "both", (bug2, best), ("Bug2", "optimum")),
        PathPanel(world, "one", (best,), m_line=False),
        PathPanel(world, "empty", ()),
    ]
    fig = plot_paths_grid(panels, cols=2)
    axes = fig.axes
    assert [a.get_visible() for a in axes] == [True, True, True, False]
    assert [a.get_title() for a in axes[:3]] == ["both", "one", "empty"]
    texts = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert f"Bug2: reached, length {bug2.length:.4f}" in texts
    assert f"optimum: reached, length {best.length:.4f}" in texts
    assert any(
        t == f"shortest: reached, length {best.length:.4f}"
        for t in (x.get_text() for x in axes[1].get_legend().get_texts())
    )
    dashed = [ln for ln in axes[0].lines if ln.get_label().startswith("optimum")]
    assert dashed and dashed[0].get_linestyle() == "--"


def test_step_lengths_are_the_paths_segments(world) -> None:
    results = [ml.plan("potential", world), ml.plan("potential", world, max_steps=5)]
    fig = plot_step_lengths(world, results, ["adaptive", "five steps"])
    paths, steps = fig.axes[:2]
    for result, line in zip(results, steps.lines, strict=True):
        x, y = line.get_data()
        np.testing.assert_allclose(y, segment_lengths(np.asarray(result.path)))
        np.testing.assert_array_equal(x, np.arange(1, len(result.path)))
    labels = [t.get_text() for t in paths.get_legend().get_texts()]
    assert labels == [
        f"adaptive: {results[0].status.value}, {results[0].steps} steps",
        f"five steps: {results[1].status.value}, {results[1].steps} steps",
    ]


def test_an_unbounded_world_is_framed_round_its_paths_at_most_half_its_size_out() -> None:
    world = ml.World([ml.Circle((0.0, 0.0), 1.0)], start=(-3.0, 0.0), goal=(3.0, 0.0))
    x0, y0, x1, y1 = world.bounds()
    reach = 0.5 * max(x1 - x0, y1 - y0)
    for top, shown in ((2.5, 2.5), (40.0, y1 + reach)):
        run = ml.PlanResult("potential", "reached", [(-3.0, 0.0), (0.0, top), (3.0, 0.0)])
        fig = plot_step_lengths(world, [run], ["run"])
        height = shown - y0
        margin = 0.05 * max(height, x1 - x0)
        assert fig.axes[0].get_ylim() == pytest.approx((y0 - margin, shown + margin))


def test_the_gradient_arrow_is_drawn_to_scale(examples_dir: Path) -> None:
    field = ml.field("potential", ml.load_world(examples_dir / "problem3_potential.yaml"))
    at = field.evaluate([0.5, 0.0])
    region = (-1.0, -2.0, 5.0, 2.0)
    fig = plot_gradient_at(
        field.value, field.gradient, region, field.world, (0.5, 0.0), at.gradient, title="3b"
    )
    ax = fig.axes[0]
    # The view is the region (xmin, ymin, xmax, ymax), the point inside it.
    assert ax.get_xlim() == (-1.0, 5.0) and ax.get_ylim() == (-2.0, 2.0)
    arrow = ax.collections[-1]
    np.testing.assert_allclose([arrow.U[0], arrow.V[0]], at.gradient)
    assert arrow.scale == 1.0 and ax.get_title() == "3b"
    assert arrow.get_label() == f"∇U = ({at.gradient[0]:.4g}, {at.gradient[1]:.4g})"


def test_a_region_in_another_order_is_refused_by_name(examples_dir: Path) -> None:
    # (xmin, xmax, ymin, ymax) for (xmin, ymin, xmax, ymax) once drew a reversed,
    # nearly empty view of problem 3b; now it is refused.
    field = ml.field("potential", ml.load_world(examples_dir / "problem3_potential.yaml"))
    at = field.evaluate([0.5, 0.0])
    with pytest.raises(ml.ParameterError, match=r"region: need xmin < xmax and ymin < ymax"):
        plot_gradient_at(
            field.value, field.gradient, (-1.5, 3.5, -2.0, 2.0), field.world, (0.5, 0.0),
            at.gradient,
        )  # fmt: skip


def test_the_attribution_shows_the_arms_reach(examples_dir: Path) -> None:
    world = ml.load_world(examples_dir / "problem1_rr_arm.yaml")
    fig = plot_attribution(world, ml.cspace(world, resolution=32))
    reach = next(ln for ln in fig.axes[0].lines if ln.get_label() == "reach of the arm")
    x, y = reach.get_data()
    np.testing.assert_allclose(
        np.hypot(x - world.arm.base[0], y - world.arm.base[1]), sum(world.arm.links)
    )


def test_surfaces_are_clipped_at_their_ceiling() -> None:
    def bowl(p: np.ndarray) -> np.ndarray:
        r2 = np.sum(np.asarray(p) ** 2, axis=-1)
        return np.where(r2 > 80.0, np.inf, r2)

    fig = plot_disk_surfaces(
        [("bowl", bowl), ("flat", lambda p: np.zeros(np.shape(p)[:-1]))],
        (0.0, 0.0),
        10.0,
        clip=50.0,
    )
    bowl_ax, flat_ax = fig.axes
    assert bowl_ax.get_zlim() == (0.0, 50.0) and flat_ax.get_zlim() == (0.0, 50.0)
    assert [a.get_title() for a in fig.axes] == ["bowl", "flat"]


def _drawn_boxes(fig):  # type: ignore[no-untyped-def]
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return canvas.get_renderer()


@pytest.mark.parametrize("rows", [1, 2])
def test_legends_hung_below_fit_in_the_figure_clear_of_every_panel(world, rows) -> None:
    # The fixed layout leaves room for each hung legend inside the figure (so
    # saving draws once) and below its panel's tick labels and axis label,
    # overlapping no other panel, whatever the number of entries.
    bug2 = ml.plan("bug2", world)
    best = ml.plan("shortest", world)
    many = tuple(ml.plan("potential", world, max_steps=k) for k in (1, 2, 3, 4))
    panels = [
        PathPanel(world, "two", (bug2, best)),
        PathPanel(world, "five", (best, *many)),
        PathPanel(world, "one", (bug2,), m_line=False),
        PathPanel(world, "none", ()),
    ][: 2 * rows]
    fig = plot_paths_grid(panels, cols=2)
    renderer = _drawn_boxes(fig)
    figure_box = fig.bbox
    shown = [ax for ax in fig.axes if ax.get_visible()]
    for ax in shown:
        legend = ax.get_legend().get_window_extent(renderer)
        assert figure_box.x0 <= legend.x0 and legend.x1 <= figure_box.x1
        assert figure_box.y0 <= legend.y0 and legend.y1 <= figure_box.y1
        below = ax.xaxis.get_tightbbox(renderer)
        assert legend.y1 < below.y0
        for other in shown:
            if other is not ax:
                assert not legend.overlaps(other.get_tightbbox(renderer))
    assert fig.get_tightbbox(renderer).y0 >= 0


def test_the_step_lengths_legend_fits_below_the_paths_panel(world) -> None:
    results = [ml.plan("potential", world, max_steps=k) for k in (1, 2, 3, 4, 5, 6)]
    fig = plot_step_lengths(world, results, [f"run {k}" for k in range(6)])
    renderer = _drawn_boxes(fig)
    paths, steps = fig.axes[:2]
    legend = paths.get_legend().get_window_extent(renderer)
    assert fig.bbox.y0 <= legend.y0 and legend.y1 < paths.xaxis.get_tightbbox(renderer).y0
    assert not legend.overlaps(steps.get_tightbbox(renderer))
    content = fig.get_tightbbox(renderer)
    width, height = fig.get_size_inches()
    assert content.x0 >= 0 and content.y0 >= 0
    assert content.x1 <= width and content.y1 <= height
