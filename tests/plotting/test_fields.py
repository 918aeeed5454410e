"""Field pictures: the clip that keeps repulsive peaks from flattening the rest; layouts."""

from __future__ import annotations

import numpy as np
from PIL import Image

from motionlab.fields.critical import find_critical_points
from motionlab.fields.potential import PotentialField
from motionlab.plotting.fields import FieldPanel, default_clip, plot_fields_side_by_side
from motionlab.worlds import load_world


def test_clip_cuts_the_peaks_and_keeps_the_bowl() -> None:
    xs, ys = np.meshgrid(np.linspace(-5, 5, 101), np.linspace(-5, 5, 101))
    bowl = 0.5 * (xs**2 + ys**2)
    spiky = bowl.copy()
    spiky[45:55, 45:55] = 1e6  # a repulsive peak on 1 % of the box
    spiky[50, 50] = np.inf  # and the inside of an obstacle
    clip = default_clip(spiky)
    border = np.concatenate([bowl[0], bowl[-1], bowl[:, 0], bowl[:, -1]])
    assert clip < 1e6
    assert clip >= np.percentile(border, 90)
    assert clip <= bowl.max()


def test_side_by_side_has_one_panel_per_field(examples_dir, tmp_path) -> None:
    world = load_world(examples_dir / "problem3_potential.yaml")
    box = (-2.0, -3.0, 8.0, 3.0)
    panels = []
    for eta in (0.5, 2.0):
        field = PotentialField.from_world(world, eta=eta)
        cps = find_critical_points(
            field.value,
            field.gradient,
            field.hessian,
            box,
            lambda p: world.clearance(p) > 0,
            field.length_scale,
        )
        assert [c.kind for c in cps] == ["minimum", "saddle"]
        panels.append(FieldPanel(f"eta={eta}", field.value, field.gradient, cps))
    target = tmp_path / "side.png"
    plot_fields_side_by_side(panels, box, world, target)
    with Image.open(target) as image:
        width, height = image.size
    assert width > 1.8 * height  # two panels of aspect ~1 side by side


def test_surface_marks_each_critical_point_once_in_its_kinds_collection() -> None:
    from matplotlib.colors import to_rgb
    from matplotlib.markers import MarkerStyle
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3-D projection)

    from motionlab.fields.critical import CriticalPoint
    from motionlab.plotting.fields import KIND_STYLE, draw_field_surface
    from motionlab.plotting.world import new_figure

    points = [
        CriticalPoint((1.0, 2.0), "saddle", 0.5, (-1.0, 1.0)),
        CriticalPoint((0.0, 0.0), "minimum", 0.0, (1.0, 1.0)),
        CriticalPoint((-2.0, 1.5), "saddle", 9.0, (-1.0, 1.0)),  # above the ceiling
        CriticalPoint((3.0, -1.0), "saddle", 0.25, (-1.0, 1.0)),
    ]
    ax = new_figure().add_subplot(projection="3d")
    ceiling = draw_field_surface(
        lambda p: np.sum(np.asarray(p) ** 2, axis=-1),
        (-4.0, -4.0, 4.0, 4.0),
        ax,
        clip=2.0,
        critical_points=points,
        resolution=20,
    )
    assert ceiling == 2.0
    marks = ax.collections[1:]  # after the surface
    assert len(marks) == 2  # one per kind present, in KIND_STYLE's order
    for mark, kind in zip(marks, ("minimum", "saddle"), strict=True):
        here = [cp for cp in points if cp.kind == kind]
        xs, ys, zs = mark._offsets3d
        np.testing.assert_array_equal(xs, [cp.point[0] for cp in here])
        np.testing.assert_array_equal(ys, [cp.point[1] for cp in here])
        np.testing.assert_array_equal(zs, [min(cp.value, ceiling) for cp in here])
        marker, color = KIND_STYLE[kind]
        np.testing.assert_allclose(mark.get_facecolor()[0][:3], to_rgb(color))
        style = MarkerStyle(marker)
        (path,) = mark.get_paths()  # the kind's marker
        np.testing.assert_allclose(
            path.vertices, style.get_path().transformed(style.get_transform()).vertices
        )


def test_contours_draw_the_level_sets_of_matplotlibs_default_algorithm(monkeypatch) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    import motionlab.plotting.fields as fields
    from motionlab.plotting.world import new_figure

    def value(p: np.ndarray) -> np.ndarray:
        x, y = np.asarray(p)[..., 0], np.asarray(p)[..., 1]
        bowl = (x - 1.0) ** 2 + 2.0 * y**2 + np.sin(3.0 * x)
        return np.where(np.hypot(x + 1.5, y) < 1.0, np.nan, bowl)  # a hole: masked edges

    def gradient(p: np.ndarray) -> np.ndarray:
        x, y = np.asarray(p)[..., 0], np.asarray(p)[..., 1]
        return np.stack([2.0 * (x - 1.0) + 3.0 * np.cos(3.0 * x), 4.0 * y], axis=-1)

    drawn = {}
    for algorithm in (fields.CONTOUR_ALGORITHM, "mpl2014"):
        monkeypatch.setattr(fields, "CONTOUR_ALGORITHM", algorithm)
        fig = new_figure((4.0, 4.0))
        ax = fig.subplots()
        fields.draw_field_contours(value, gradient, (-4.0, -4.0, 4.0, 4.0), None, ax)
        canvas = FigureCanvasAgg(fig)
        canvas.draw()
        drawn[algorithm] = np.asarray(canvas.buffer_rgba())[..., :3].astype(int)
        (filled, lines) = [c for c in ax.collections if hasattr(c, "levels")]
        assert filled.filled and not lines.filled
    chosen, default = drawn.values()
    # the same levels filled and traced: only antialiased edge pixels differ
    assert np.mean(np.any(chosen != default, axis=-1)) < 0.005
