"""GIFs from a drawing callback: one frame per call, blitting draws what a full redraw draws."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.figure import Figure
from PIL import Image, ImageSequence

from motionlab.plotting.animation import (
    frame_path_indices,
    frame_title,
    indexed_frames,
    rgb_frame,
    save_animation,
)

from ..budget import examples


def moving_dot() -> tuple[Figure, object, object]:
    fig = Figure(figsize=(2, 2))
    ax = fig.add_subplot()
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 10)
    ax.plot([0, 10], [5, 5], color="grey")
    (dot,) = ax.plot([], [], "o", color="red", markersize=12)
    title = ax.set_title("")
    return fig, dot, title


def frames_of(path: Path) -> list[np.ndarray]:
    with Image.open(path) as gif:
        return [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(gif)]


@pytest.mark.parametrize("blit", [False, True])
def test_one_frame_per_update_at_the_asked_rate(tmp_path: Path, blit: bool) -> None:
    fig, dot, title = moving_dot()
    calls: list[int] = []

    def update(k: int) -> None:
        calls.append(k)
        dot.set_data([k + 1], [5])
        title.set_text(f"frame {k}")

    out = tmp_path / "dot.gif"
    save_animation(fig, update, 8, out, fps=10, artists=(dot, title) if blit else None)
    assert calls == list(range(8))
    frames = frames_of(out)
    assert len(frames) == 8
    with Image.open(out) as gif:
        assert gif.info["duration"] == 100
        assert gif.info["loop"] == 0
    # the dot moves: consecutive frames differ, and the red moves right
    reds = [np.flatnonzero(((f[..., 0] > 200) & (f[..., 1] < 80)).any(axis=0)) for f in frames]
    centres = [r.mean() for r in reds]
    assert all(b > a for a, b in itertools.pairwise(centres))


def test_blitting_draws_the_same_frames_as_full_redraws(tmp_path: Path) -> None:
    out = {}
    for blit in (False, True):
        fig, dot, title = moving_dot()

        def update(k: int, dot=dot, title=title) -> None:
            dot.set_data([2 * k + 1], [5])
            title.set_text(f"frame {k}")

        out[blit] = tmp_path / f"{blit}.gif"
        save_animation(fig, update, 4, out[blit], artists=(dot, title) if blit else None)
    for a, b in zip(frames_of(out[False]), frames_of(out[True]), strict=True):
        # antialiased edges may differ by a palette step; the picture must not
        assert np.mean(np.any(a != b, axis=-1)) < 0.01


def test_a_frame_is_the_figures_drawing_in_rgb(tmp_path: Path) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig, dot, title = moving_dot()
    dot.set_data([3], [5])
    title.set_text("frame")
    out = tmp_path / "one.gif"
    save_animation(fig, lambda k: None, 1, out)
    canvas = FigureCanvasAgg(fig)  # at the GIF's 80 dpi, set by save_animation
    canvas.draw()
    drawn = np.asarray(canvas.buffer_rgba())[..., :3].astype(int)
    (frame,) = frames_of(out)
    assert frame.shape == drawn.shape
    # the palette has 255 colours: antialiased edges may move by a step
    assert np.mean(np.abs(frame - drawn) > 8) < 0.01


def test_no_frames_write_no_file(tmp_path: Path) -> None:
    fig, dot, _ = moving_dot()
    out = tmp_path / "none.gif"
    save_animation(fig, lambda k: None, 0, out, artists=(dot,))
    assert not out.exists()


@settings(max_examples=examples(30), deadline=None)
@given(
    steps=st.lists(st.floats(1e-3, 10.0), min_size=1, max_size=30),
    frames=st.integers(2, 40),
)
def test_frame_path_indices_pick_the_last_vertex_at_or_before_each_equal_length(
    steps: list[float], frames: int
) -> None:
    # A path along x with the given step lengths: its arc length is x itself.
    xs = np.concatenate([[0.0], np.cumsum(steps)])
    pts = np.stack([xs, np.zeros_like(xs)], axis=1)
    idx = frame_path_indices(pts, frames)
    total = float(xs[-1])
    assert idx[0] == 0 and idx[-1] == len(pts) - 1
    for k, i in enumerate(idx.tolist()):
        target = total * k / (frames - 1)
        # The last vertex whose length is at most the target (to rounding).
        eps = 1e-12 * total
        assert xs[i] <= target + eps
        assert i == len(xs) - 1 or xs[i + 1] > target - eps


def test_frame_title_ends_its_fixed_part_where_the_changing_part_starts() -> None:
    from motionlab.plotting.world import new_figure

    fig = new_figure((4.0, 3.0))
    step = frame_title(fig, 0.5, 0.9, "fixed: ", va="top")
    fixed = next(t for t in fig.texts if t is not step)
    assert fixed.get_text() == "fixed: " and fixed.get_ha() == "right"
    assert step.get_text() == "" and step.get_ha() == "left"
    assert fixed.get_position() == step.get_position() == (0.5, 0.9)


def test_rgb_frame_is_the_buffers_colour_channels() -> None:
    # every alpha (not only opaque pixels): the colour channels are kept as they are
    rgba = np.random.default_rng(3).integers(0, 256, (7, 11, 4), dtype=np.uint8)
    image = rgb_frame(rgba)
    assert image.mode == "RGB" and image.size == (11, 7)
    np.testing.assert_array_equal(np.asarray(image), rgba[..., :3])


def test_rgb_frame_of_a_canvas_equals_its_pixels() -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig, dot, _ = moving_dot()
    dot.set_data([3], [5])
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    pixels = np.asarray(canvas.buffer_rgba())
    np.testing.assert_array_equal(np.asarray(rgb_frame(canvas.buffer_rgba())), pixels[..., :3])


def test_indexed_frames_are_every_frame_mapped_whole() -> None:
    """Frames that change in a box, stay the same, or change everywhere: the frames
    mapped box by box are the frames mapped whole, pixel for pixel and palette."""
    rng = np.random.default_rng(5)
    base = rng.integers(0, 256, (40, 60, 3), dtype=np.uint8)
    arrays = [base]
    for k in range(6):
        a = arrays[-1].copy()
        if k == 2:
            pass  # a frame like the one before
        elif k == 4:
            a = rng.integers(0, 256, a.shape, dtype=np.uint8)
        else:
            y, x = rng.integers(0, 30), rng.integers(0, 50)
            a[y : y + 7, x : x + 9] = rng.integers(0, 256, (7, 9, 3), dtype=np.uint8)
        arrays.append(a)
    images = [Image.fromarray(a) for a in arrays]
    palette = images[-1].quantize(colors=255, method=Image.Quantize.FASTOCTREE)
    whole = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
    for ours, theirs in zip(indexed_frames(images, palette), whole, strict=True):
        assert ours.mode == theirs.mode == "P"
        np.testing.assert_array_equal(np.asarray(ours), np.asarray(theirs))
        assert ours.getpalette() == theirs.getpalette()
