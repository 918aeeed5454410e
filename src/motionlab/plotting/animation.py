"""Write animations (GIF) from a per-frame drawing callback.

Frames are rendered with Agg and written by Pillow with one shared palette
(taken from the last frame, which shows everything the animation draws), so
no frame pays for its own colour quantisation. When the caller names the
artists that change (``artists``), the rest of the figure is drawn once and
each frame only restores that background and draws those artists over it
(blitting); otherwise every frame is drawn in full.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

__all__ = ["frame_path_indices", "frame_title", "indexed_frames", "rgb_frame", "save_animation"]


def frame_path_indices(pts: Any, frames: int) -> Any:
    """The path vertex each of ``frames`` frames shows, evenly spaced by arc length.

    Frame ``k`` shows the last vertex of ``pts`` ``(n, 2)`` at or before the
    ``k``-th of ``frames`` equally spaced lengths from ``0`` to the path's
    whole length, so the robot moves at a steady speed however the path's
    steps vary.
    """
    import numpy as np

    from motionlab.geometry.polyline import cumulative_lengths

    s = cumulative_lengths(pts)
    targets = np.linspace(0.0, s[-1], frames)
    return np.clip(np.searchsorted(s, targets, side="right") - 1, 0, len(pts) - 1)


def frame_title(owner: Any, x: float, y: float, fixed: str, **style: Any) -> Any:
    """A title line of two texts at ``(x, y)`` of ``owner`` (an Axes or a Figure).

    ``fixed`` ends at ``x`` and is drawn once, with the background; the
    returned text starts there and is what each frame sets (and
    :func:`save_animation` redraws): every glyph a frame draws costs it
    about half a millisecond of text layout.
    """
    owner.text(x, y, fixed, ha="right", **style)
    return owner.text(x, y, "", ha="left", **style)


def rgb_frame(rgba: Any) -> Any:
    """A Pillow RGB image of an ``(rows, cols, 4)`` RGBA pixel buffer (its alpha dropped).

    Pillow reads the buffer in place and copies only the colour channels: a
    NumPy copy of the ``[..., :3]`` view, strided, and Pillow's copy of that
    cost about six times as much (5 ms a frame of 960 x 416).
    """
    from PIL import Image

    shape = memoryview(rgba).shape
    assert shape is not None
    rows, cols = shape[:2]
    return Image.frombuffer("RGBA", (cols, rows), rgba, "raw", "RGBA", 0, 1).convert("RGB")


def indexed_frames(images: Sequence[Any], palette: Any) -> list[Any]:
    """Each RGB frame of ``images`` mapped to ``palette``'s colours (no dithering).

    Without dithering each pixel maps to its nearest palette colour on its own, so a
    frame is the one before it with only the box of pixels that changed mapped
    again: the same images as mapping every frame whole, where an animation's frames
    differ by a moving robot, its trail's new stretch and a line of text.
    """
    from PIL import Image, ImageChops

    out: list[Any] = []
    for k, image in enumerate(images):
        if k == 0:
            out.append(image.quantize(palette=palette, dither=Image.Dither.NONE))
            continue
        frame = out[-1].copy()
        box = ImageChops.difference(image, images[k - 1]).getbbox()
        if box is not None:
            part = image.crop(box).quantize(palette=palette, dither=Image.Dither.NONE)
            frame.paste(part, box[:2])
        out.append(frame)
    return out


def save_animation(
    fig: Any,
    update: Callable[[int], Any],
    frames: int,
    path: str | Path,
    *,
    fps: int = 20,
    artists: Sequence[Any] | None = None,
) -> None:
    """Render ``frames`` frames of ``fig`` by calling ``update(k)`` and save a GIF.

    Parameters
    ----------
    fig : matplotlib Figure
    update : callable
        Called with the frame index; changes the figure's artists.
    frames : int
        Number of frames (keep GIFs small: 60-150 frames is plenty).
    path : str or Path
        Output ``.gif`` file.
    fps : int
        Frames per second.
    artists : sequence of matplotlib Artist, optional
        Every artist ``update`` changes; nothing else may change. Given, the
        static rest is drawn once (blitting).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    fig.set_dpi(80)
    canvas = FigureCanvasAgg(fig)
    moving = list(artists or ())
    for artist in moving:
        artist.set_animated(True)
    background = None
    if moving:
        canvas.draw()
        background = canvas.copy_from_bbox(fig.bbox)
    images = []
    for k in range(frames):
        update(k)
        if background is None:
            canvas.draw()
        else:
            canvas.restore_region(background)
            for artist in moving:
                fig.draw_artist(artist)
        images.append(rgb_frame(canvas.buffer_rgba()))
    if not images:
        return
    palette = images[-1].quantize(colors=255, method=Image.Quantize.FASTOCTREE)
    indexed = indexed_frames(images, palette)
    indexed[0].save(
        str(path),
        save_all=True,
        append_images=indexed[1:],
        duration=max(1, round(1000 / fps)),
        loop=0,
    )
