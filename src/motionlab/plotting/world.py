"""Draw a world (boundary, numbered obstacles, start, goal) and a path on it.

Also the figure plumbing every ``plot_*`` function shares: figures are
:class:`matplotlib.figure.Figure` objects made without pyplot (no global
state, no display needed), drawn into the caller's axes when given, saved
when a file name is given, and returned.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from motionlab.errors import ParameterError
from motionlab.geometry.pieces import Arc
from motionlab.geometry.shapes import Circle, Polygon
from motionlab.planners.result import PlanResult
from motionlab.worlds import BoxBoundary, DiskBoundary, World

__all__ = [
    "M_LINE_COLOR",
    "OBSTACLE_COLORS",
    "draw_events",
    "draw_path",
    "draw_world",
    "few_ticks",
    "finish",
    "in_view",
    "new_axes",
    "new_figure",
    "panels",
    "path_points",
    "plain_log_labels",
    "plain_power",
    "plot_plan",
    "plot_world",
    "save_figure",
]

# Colour-blind-safe palette (Okabe & Ito); obstacle i keeps colour i everywhere,
# in the workspace and in C-space.
OBSTACLE_COLORS = (
    "#0072B2",
    "#E69F00",
    "#009E73",
    "#CC79A7",
    "#56B4E9",
    "#D55E00",
    "#F0E442",
    "#999999",
)

# Resolution of every saved raster picture.
SAVE_DPI = 110
# Room drawn round a figure saved as PNG, in inches (see save_figure): a
# whole number of pixels at SAVE_DPI, so the figure's own pixels are those of
# a plain drawing.
SAVE_MARGIN = 1.0

M_LINE_COLOR = "#7B2CBF"  # purple, as in the problem set's Bug 2 figure
CLOSEST_COLOR = "#E69F00"
# Marker, colour, label offset (points) and alignment per event kind: hits
# below left, leaves above right, so that a leave and the next hit close by
# stay readable.
_EVENT_STYLE = {
    "hit": ("X", "#000000", (-8, -14), "right"),
    "leave": ("D", M_LINE_COLOR, (6, 7), "left"),
}


def obstacle_color(index: int) -> str:
    """The colour of obstacle ``index``."""
    return OBSTACLE_COLORS[index % len(OBSTACLE_COLORS)]


def new_figure(figsize: tuple[float, float] = (7.0, 7.0)) -> Any:
    """A fresh :class:`matplotlib.figure.Figure`, not registered with pyplot."""
    from matplotlib.figure import Figure

    return Figure(figsize=figsize)


def new_axes(figsize: tuple[float, float] = (7.0, 7.0), ax: Any = None) -> tuple[Any, Any]:
    """``(figure, axes)``: ``ax`` and its figure when given, else a fresh pair."""
    if ax is not None:
        return ax.figure, ax
    fig = new_figure(figsize)
    return fig, fig.subplots()


def panels(
    ax: Any, specs: Sequence[tuple[int, int, int, dict[str, Any]]], figsize: tuple[float, float]
) -> tuple[Any, list[Any]]:
    """``(figure, axes)`` for a multi-panel picture.

    ``specs`` lists ``(rows, cols, index, subplot keywords)`` per panel. With
    ``ax`` (one Axes, or a sequence of them, one per panel, of the right
    projections) the panels are drawn there; otherwise a fresh figure is laid
    out from ``specs``.
    """
    if ax is None:
        fig = new_figure(figsize)
        return fig, [fig.add_subplot(r, c, i, **kw) for r, c, i, kw in specs]
    given = list(np.asarray(ax, dtype=object).ravel())
    if len(given) != len(specs):
        raise ParameterError(f"ax: this picture has {len(specs)} panel(s), got {len(given)} axes")
    return given[0].figure, given


def few_ticks(ax: Any, bins: int = 5) -> None:
    """At most ``bins + 1`` ticks on each axis of ``ax`` (2-D or 3-D), at round values.

    matplotlib's default puts up to 9 or 11 on a world's axes and 6 to 8 on
    each of a 3-D panel's three; every tick is a label, a tick line and a
    grid line to lay out and draw (about a quarter of a world picture's
    cost), and five or six say as much. Only the ticks inside the axis's
    view are made (:func:`in_view`).
    """
    from matplotlib.ticker import MaxNLocator

    locator = in_view(MaxNLocator)
    for axis in (ax.xaxis, ax.yaxis, getattr(ax, "zaxis", None)):
        if axis is not None:
            axis.set_major_locator(locator(bins))


@functools.cache
def in_view(locator: type) -> Any:
    """The matplotlib tick locator class ``locator``, giving only the ticks in the axis's view.

    ``MaxNLocator`` and ``LogLocator`` also return the round values just past
    each end of the view (on a world's axes from -10.5 to 10.5, -15 and 15
    beside -10 to 10; on a log axis a decade more each side); matplotlib makes
    a tick for each (two lines, a grid line and two labels: about a
    millisecond) and then leaves it undrawn. The subclass drops them first,
    comparing on the axis's scale (log or linear) with a slack far wider than
    the one matplotlib draws within. ``locator`` must compute its ticks with
    ``tick_values(vmin, vmax)`` of the view, as both do.
    """

    class InView(locator):
        def __call__(self) -> Any:
            # Set on an axis (set_major_locator), which gives it its view.
            assert self.axis is not None
            low, high = sorted(self.axis.get_view_interval())
            locs = np.asarray(self.tick_values(low, high), dtype=float)
            scale = self.axis.get_transform()
            with np.errstate(all="ignore"):
                at = scale.transform(locs)
                low, high = scale.transform(np.array([low, high]))
            slack = 1e-6 * (high - low)
            return locs[(at >= low - slack) & (at <= high + slack)]

    InView.__name__ = InView.__qualname__ = f"InView{locator.__name__}"
    return InView


# matplotlib's mathtext for a log axis's labels ("10^{-4}", "2\times10^{-1}").
_MATHTEXT_POWER = re.compile(r"\$\\mathdefault\{(-?(?:[0-9.]+\\times)?10\^\{-?[0-9]+\})\}\$")
_SUPERSCRIPTS = str.maketrans(
    "-0123456789", "\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077\u2078\u2079"
)


def plain_power(label: str) -> str:
    """A log axis label of matplotlib's (mathtext) in plain text: ``10⁻⁴``, ``2×10⁻¹``.

    Other labels are returned as they are.
    """
    match = _MATHTEXT_POWER.fullmatch(label)
    if match is None:
        return label
    mantissa, exponent = match.group(1).split("^")
    return mantissa.replace("\\times", "\u00d7") + exponent.strip("{}").translate(_SUPERSCRIPTS)


def plain_log_labels(ax: Any) -> None:
    """Write the labels of ``ax``'s logarithmic axes in plain text (:func:`plain_power`).

    matplotlib's log formatters choose the ticks to label and write them in
    mathtext, which parses and lays out every label on each drawing (about
    a quarter of a second for a log-log panel); Unicode superscripts print
    the same. Call it after setting the scales: each axis keeps the
    formatters its scale set, wrapped.
    """
    from matplotlib.ticker import Formatter

    class PlainPowers(Formatter):
        """``inner``'s labels through :func:`plain_power`."""

        def __init__(self, inner: Any) -> None:
            self.inner = inner

        def set_axis(self, axis: Any) -> None:
            super().set_axis(axis)
            self.inner.set_axis(axis)

        def set_locs(self, locs: Any) -> None:
            self.inner.set_locs(locs)

        def __call__(self, x: float, pos: int | None = None) -> str:
            return plain_power(self.inner(x, pos))

        def format_ticks(self, values: Any) -> list[str]:
            return [plain_power(label) for label in self.inner.format_ticks(values)]

        def format_data(self, value: float) -> str:
            return str(self.inner.format_data(value))

        def format_data_short(self, value: float) -> str:
            return str(self.inner.format_data_short(value))

        def get_offset(self) -> str:
            return str(self.inner.get_offset())

    for axis in (ax.xaxis, ax.yaxis):
        if axis.get_scale() == "log":
            axis.set_major_formatter(PlainPowers(axis.get_major_formatter()))
            axis.set_minor_formatter(PlainPowers(axis.get_minor_formatter()))


def finish(fig: Any, path: str | Path | None) -> Any:
    """Save ``fig`` to ``path`` when one is given (format from the suffix); return ``fig``."""
    if path is not None:
        save_figure(fig, path)
    return fig


def _patch(shape: Circle | Polygon, **style: Any) -> Any:
    from matplotlib.patches import Circle as CirclePatch
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MplPath

    if isinstance(shape, Circle):
        return CirclePatch(shape.center, shape.radius, **style)
    vertices: list[Any] = []
    codes: list[Any] = []
    for ring in shape.rings:
        vertices.extend([*ring.tolist(), ring[0].tolist()])
        codes.extend([MplPath.MOVETO] + [MplPath.LINETO] * (len(ring) - 1) + [MplPath.CLOSEPOLY])
    return PathPatch(MplPath(vertices, codes), **style)


def _label_point(shape: Circle | Polygon) -> tuple[float, float]:
    if isinstance(shape, Circle):
        return shape.center
    import shapely

    from motionlab.geometry.prepared import shapely_polygon

    p = shapely.point_on_surface(shapely_polygon(shape))
    return (float(p.x), float(p.y))


def draw_world(world: World, ax: Any = None, *, numbers: bool = True, alpha: float = 0.55) -> Any:
    """Draw boundary, obstacles (numbered from 0), start and goal on ``ax``.

    Parameters
    ----------
    world : World
    ax : matplotlib Axes, optional
        Created when omitted.
    numbers : bool
        Write each obstacle's index on it.
    alpha : float
        Obstacle fill opacity.

    Returns
    -------
    matplotlib Axes
    """
    _, ax = new_axes(ax=ax)
    b = world.boundary
    if b is not None:
        style = {"fill": False, "edgecolor": "black", "linewidth": 1.5}
        ax.add_patch(_patch(b.shape, **style))
    for i, shape in enumerate(world.obstacles):
        color = obstacle_color(i)
        ax.add_patch(_patch(shape, facecolor=color, edgecolor="black", alpha=alpha, linewidth=1))
        if numbers:
            x, y = _label_point(shape)
            ax.text(
                x,
                y,
                str(i),
                ha="center",
                va="center",
                fontsize=11,
                fontweight="bold",
                color="white",
                bbox={"boxstyle": "circle", "fc": color, "ec": "none"},
            )
    marks = ((world.start, "start", "#009E73", 6), (world.goal, "goal", "#D55E00", -16))
    # The goal's label sits below its point, so the two never cover each other.
    for point, label, color, dy in marks:
        if point is not None:
            ax.plot(*point, marker="o", color=color, markersize=9, zorder=5)
            ax.annotate(
                label,
                point,
                xytext=(6, dy),
                textcoords="offset points",
                fontsize=11,
                color=color,
                fontweight="bold",
                zorder=6,
            )
    x0, y0, x1, y1 = world.bounds()
    span = max(x1 - x0, y1 - y0)
    # A world of one point (start = goal, nothing else) still gets a unit view.
    pad = 0.05 * span if span > 0 else 1.0
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    few_ticks(ax)
    if isinstance(b, (DiskBoundary, BoxBoundary)) or b is None:
        ax.grid(True, alpha=0.25)
    return ax


def draw_path(
    result: PlanResult,
    ax: Any,
    *,
    color: str = "#D55E00",
    label: str | None = None,
    events: bool = True,
    world: World | None = None,
) -> Any:
    """Draw ``result``'s exact pieces and (optionally) its events on ``ax``.

    Arcs are drawn as arcs (:func:`path_points`: points on the circle every
    quarter degree), not as the chords of ``result.path``.

    Parameters
    ----------
    result : PlanResult
    ax : matplotlib Axes
    color : str
        The path's colour.
    label : str, optional
        The legend entry (default: planner, status and length).
    events : bool
        Mark the events with :func:`draw_events`.
    world : World, optional
        Not needed to draw the path (the pieces are exact); accepted so that
        callers can pass the world to every drawing function alike.

    Returns
    -------
    matplotlib Axes
        ``ax``.
    """
    path = path_points(result)
    text = label or f"{result.planner}: {result.status.value}, length {result.length:.4f}"
    if len(path):
        ax.plot(path[:, 0], path[:, 1], color=color, linewidth=2.2, label=text, zorder=4)
    if events:
        draw_events(result, ax)
    ax.legend(loc="upper left", fontsize=9, framealpha=0.9)
    return ax


def draw_events(result: PlanResult, ax: Any) -> Any:
    """Star the ``closest`` points (Bug1) and mark and number the ``hit`` and
    ``leave`` events of ``result`` on ``ax``.

    Leave labels sit above right and the goal's label below its point, so a
    leave just before the goal (Bug2's last leave, often) stays readable.
    """
    for event in result.events_of("closest"):
        ax.plot(*event.point, marker="*", color=CLOSEST_COLOR, markersize=13, zorder=7)
    counts: dict[str, int] = {}
    for event in result.events:
        if event.kind not in _EVENT_STYLE:
            continue
        counts[event.kind] = counts.get(event.kind, 0) + 1
        marker, color, offset, align = _EVENT_STYLE[event.kind]
        ax.plot(*event.point, marker=marker, color=color, markersize=9, zorder=7)
        ax.annotate(
            f"{event.kind} {counts[event.kind]}",
            event.point,
            xytext=offset,
            textcoords="offset points",
            ha=align,
            fontsize=9,
            color=color,
            zorder=8,
        )
    return ax


def path_points(result: PlanResult, max_angle: float = math.radians(0.25)) -> np.ndarray:
    """The exact pieces of ``result`` as points ``(K, 2)`` for drawing.

    Segments by their ends; arcs by points *on* the circle at most
    ``max_angle`` apart (the drawn line is the arc to well under a pixel).
    """
    if not result.pieces:
        return np.zeros((0, 2))
    parts = [np.asarray([result.pieces[0].start], dtype=float)]
    for piece in result.pieces:
        if isinstance(piece, Arc):
            n = max(1, math.ceil(abs(piece.sweep) / max_angle))
            parts.append(piece.point_at(np.linspace(0.0, piece.length, n + 1))[1:])
        else:
            parts.append(np.asarray([piece.end], dtype=float))
    return np.concatenate(parts)


def save_figure(fig: Any, path: str | Path) -> None:
    """Save ``fig`` to ``path`` (format from the suffix), cropped to what it draws.

    A PNG is drawn once, at :data:`SAVE_DPI`, with :data:`SAVE_MARGIN` inches
    of room round the figure, and cropped to the extent of its drawn pixels
    (those that differ from the background) plus ``savefig.pad_inches`` on
    each side. Everything ``savefig(bbox_inches="tight")`` would show is kept,
    content drawn past the figure included; matplotlib's tight box itself is
    not measured, which costs about a fifth of a drawing (every tick label of
    every axis laid out again).

    Content may reach past that room only when a drawn part of it lies in the
    room's outer band (as wide as the padding), or when an artist placed
    freely is measured there: a figure-level artist (suptitle, figure text or
    legend), an Axes' box (colorbars included), its titles, texts, legend
    (unless placed in the Axes) and every other artist not clipped to it.
    Only then is the tight box measured and the figure drawn again, with the
    room round that box. Spines, tick labels and axis labels follow their
    Axes' box and each other at matplotlib's pads (a few points, less than
    the padding), so what of them reaches past the room crosses that band.

    SVG and PDF files are ``savefig(bbox_inches="tight")``.

    Parameters
    ----------
    fig : matplotlib Figure
    path : str or Path
        PNG, SVG or PDF by the suffix.
    """
    path = Path(path)
    if path.suffix.lower() != ".png":
        fig.savefig(path, dpi=SAVE_DPI, bbox_inches="tight")
        return
    width, height = fig.get_size_inches()
    room = SAVE_MARGIN
    pixels, renderer = _drawn(fig, (-room, -room, width + room, height + room))
    if not _room_holds(fig, pixels, renderer):
        # The room round the tight box instead, on the figure's pixel grid
        # (whole pixels from its corner: the same pixels as a plain drawing).
        tight = _tight_box(fig)
        pixels, _ = _drawn(
            fig,
            (
                math.floor((tight.x0 - room) * SAVE_DPI) / SAVE_DPI,
                math.floor((tight.y0 - room) * SAVE_DPI) / SAVE_DPI,
                math.ceil((tight.x1 + room) * SAVE_DPI) / SAVE_DPI,
                math.ceil((tight.y1 + room) * SAVE_DPI) / SAVE_DPI,
            ),
        )
    _write_cropped_png(pixels, path)


def _drawn(fig: Any, box: tuple[float, float, float, float]) -> tuple[np.ndarray, Any]:
    """``fig`` drawn at :data:`SAVE_DPI` into ``box`` (inches, ``x0, y0, x1, y1``).

    Drawn once; twice when an offset text may raise a title
    (:func:`_titles_in_place`).

    Returns the ``(rows, cols, 4)`` RGBA pixels, top row first, and the
    renderer that drew them (it holds the text measures). Each Axes'
    aspect is applied first, as a plain draw does (saving into a box keeps
    the Axes where they are).
    """
    import io

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.transforms import Bbox

    for ax in fig.axes:
        if ax.get_axes_locator() is None:
            ax.apply_aspect()
    bbox = Bbox.from_extents(*box)
    before = fig.canvas
    canvas = FigureCanvasAgg(fig)
    try:
        placed = _titles_in_place(fig)
        try:
            fig.savefig(io.BytesIO(), format="rgba", dpi=SAVE_DPI, bbox_inches=bbox)
        finally:
            _restore_titles(placed)
        if placed and any(_offset_shown(ax) for ax in fig.axes if ax.name == "rectilinear"):
            # An offset text above a y axis may push a title up: draw again,
            # placing titles as matplotlib does.
            fig.savefig(io.BytesIO(), format="rgba", dpi=SAVE_DPI, bbox_inches=bbox)
        # The renderer that drew it: its size is matplotlib's rounding of the box's.
        return np.asarray(canvas.renderer.buffer_rgba()), canvas.renderer
    finally:
        fig.set_canvas(before)


def _titles_in_place(fig: Any) -> list[Any]:
    """Keep the titles of ``fig``'s 2-D Axes at their place for one drawing.

    On every drawing matplotlib raises an Axes' title over what is drawn
    above its top: the x tick labels when they are at the top, the y axis's
    offset text. To find the latter it lays out every y tick label again (a
    tenth of a drawing of 2-D panels). When every 2-D Axes has its x ticks
    and label at the bottom and none has child Axes or shares its title's
    alignment, only an offset text can move a title; :func:`_drawn` draws
    again if one is shown. The titles of these Axes are set at their place
    (1.0, the top) and left there. Returns each Axes whose placing was turned
    off with its setting (:func:`_restore_titles`).
    """
    flat = [ax for ax in fig.axes if ax.name == "rectilinear"]
    groups = getattr(fig, "_align_label_groups", {}).get("title")
    if groups is None or any(
        ax.child_axes
        or ax.xaxis.get_ticks_position() not in ("bottom", "default")
        or ax.xaxis.get_label_position() != "bottom"
        for ax in flat
    ):
        return []
    placed = []
    for ax in flat:
        # True or None: placed by matplotlib on every drawing (the default;
        # False once a title's y was given). matplotlib keeps it in a private
        # attribute: where it has another name, nothing is changed.
        auto = getattr(ax, "_autotitlepos", False)
        if auto in (True, None) and len(groups.get_siblings(ax)) == 1:
            for title in (ax.title, ax._left_title, ax._right_title):
                title.set_y(1.0)
            ax._autotitlepos = False
            placed.append((ax, auto))
    return placed


def _restore_titles(placed: list[Any]) -> None:
    """Place the titles of ``placed`` (``(Axes, setting)`` pairs) as before."""
    for ax, auto in placed:
        ax._autotitlepos = auto


def _offset_shown(ax: Any) -> bool:
    """Whether ``ax`` drew an offset text above its y axis (such as ``1e6``)."""
    text = ax.yaxis.offsetText
    return bool(ax.yaxis.get_visible() and text.get_visible() and text.get_text())


def _room_holds(fig: Any, pixels: np.ndarray, renderer: Any) -> bool:
    """Whether ``pixels`` (``fig`` drawn with :data:`SAVE_MARGIN` round it) hold all it draws.

    True when the band of padding width along its edges is all background
    (the corner's colour) and no freely placed artist (see :func:`save_figure`)
    reaches past the room, measured with ``renderer``, which drew them.
    """
    flat = pixels.view(np.uint32)[..., 0]
    corner = flat[0, 0]
    band = _pad_pixels()
    edges = (flat[:band], flat[-band:], flat[:, :band], flat[:, -band:])
    if any((edge != corner).any() for edge in edges):
        return False
    if fig.subfigs:
        return False
    before_dpi = fig.dpi
    try:
        fig.dpi = SAVE_DPI
        room = SAVE_MARGIN * SAVE_DPI
        width, height = fig.bbox.width, fig.bbox.height
        for extent in _placed_extents(fig, renderer):
            if not np.all(np.isfinite(extent.extents)) or extent.width == extent.height == 0:
                continue
            if (
                extent.x0 <= -room
                or extent.y0 <= -room
                or extent.x1 >= width + room
                or extent.y1 >= height + room
            ):
                return False
        return True
    finally:
        fig.dpi = before_dpi


def _placed_extents(fig: Any, renderer: Any) -> Any:
    """The display boxes of ``fig``'s freely placed artists (see :func:`save_figure`)."""
    from matplotlib.axes import Axes
    from matplotlib.axis import Axis
    from matplotlib.legend import Legend
    from matplotlib.spines import Spine
    from matplotlib.text import Text

    for artist in fig.get_children():
        if artist is not fig.patch and not isinstance(artist, Axes) and artist.get_visible():
            extent = artist.get_tightbbox(renderer)
            if extent is not None:
                yield extent
    pending = list(fig.axes)
    while pending:
        ax = pending.pop()
        if not ax.get_visible():
            continue
        pending.extend(ax.child_axes)
        yield ax.get_window_extent(renderer)
        # Its titles and texts (its axes' labels and offset texts are placed
        # in pixels of the drawing, which lay shifted by the room).
        for text in ax.get_children():
            if isinstance(text, Text) and text.get_visible() and text.get_text():
                # A 3-D text has no extent (None), as in matplotlib's tight
                # box; an annotation left undrawn neither.
                extent = text.get_tightbbox(renderer)
                if extent is not None:
                    yield extent
        for artist in ax.get_default_bbox_extra_artists():
            # A legend placed in its Axes (the default anchor) lies in its box.
            inside = isinstance(artist, Legend) and artist.get_bbox_to_anchor() is ax.bbox
            if not inside and not isinstance(artist, (Axes, Axis, Spine, Text)):
                extent = artist.get_tightbbox(renderer)
                if extent is not None:
                    yield extent


def _pad_pixels() -> int:
    """``savefig.pad_inches`` in whole pixels at :data:`SAVE_DPI` (at least 1)."""
    import matplotlib as mpl

    return max(1, round(float(mpl.rcParams["savefig.pad_inches"]) * SAVE_DPI))


def _tight_box(fig: Any) -> Any:
    """matplotlib's tight box of ``fig`` (inches), measured on a drawing at :data:`SAVE_DPI`."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    before_canvas, before_dpi = fig.canvas, fig.dpi
    canvas = FigureCanvasAgg(fig)
    try:
        fig.dpi = SAVE_DPI
        canvas.draw()
        return fig.get_tightbbox(canvas.get_renderer()).frozen()
    finally:
        fig.dpi = before_dpi
        fig.set_canvas(before_canvas)


def _write_cropped_png(pixels: np.ndarray, path: Path) -> None:
    """Write the drawn part of ``pixels`` plus ``savefig.pad_inches`` round it as a PNG.

    The background is the corner's colour; the padding that reaches past
    ``pixels`` is background. A picture of background only is written whole.
    """
    flat = pixels.view(np.uint32)[..., 0]
    drawn = flat != flat[0, 0]
    rows, cols = np.flatnonzero(drawn.any(axis=1)), np.flatnonzero(drawn.any(axis=0))
    if len(rows):
        pad = _pad_pixels()
        top, bottom = rows[0] - pad, rows[-1] + 1 + pad
        left, right = cols[0] - pad, cols[-1] + 1 + pad
        r0, c0 = max(top, 0), max(left, 0)
        r1, c1 = min(bottom, pixels.shape[0]), min(right, pixels.shape[1])
        crop = np.empty((bottom - top, right - left, 4), dtype=np.uint8)
        if (r0, c0, r1, c1) != (top, left, bottom, right):
            crop[:] = pixels[0, 0]
        crop[r0 - top : r1 - top, c0 - left : c1 - left] = pixels[r0:r1, c0:c1]
    else:
        crop = pixels
    # An opaque picture is written without its alpha channel: a quarter
    # less to compress.
    _write_png(crop if crop[..., 3].min() < 255 else crop[..., :3], path, SAVE_DPI)


def _write_png(pixels: np.ndarray, path: Path, dpi: float) -> None:
    """Write ``pixels`` (``(rows, cols, 3 or 4)`` uint8, RGB or RGBA) as a PNG file.

    Each row is stored unfiltered (PNG filter type 0) and the whole is
    compressed by zlib at level 3. Pillow's encoder tries all five PNG
    filters on every row and keeps the best, which costs it more than the
    compression; a plot's flat colours and repeated edges compress as well
    without a filter (4.2's kappa figure: 467 instead of Pillow's 539 KiB,
    in a quarter of the time). The resolution is written as Pillow writes
    it (``pHYs``, pixels per metre).
    """
    import struct
    import zlib

    rows, cols, channels = pixels.shape
    raw = np.zeros((rows, 1 + cols * channels), dtype=np.uint8)  # a 0 (no filter) per row
    raw[:, 1:] = pixels.reshape(rows, cols * channels)

    def chunk(kind: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(kind + data)
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    per_metre = int(dpi / 0.0254 + 0.5)
    colour = {3: 2, 4: 6}[channels]  # PNG colour types: RGB, RGBA
    with open(path, "wb") as file:
        file.write(b"\x89PNG\r\n\x1a\n")
        file.write(chunk(b"IHDR", struct.pack(">IIBBBBB", cols, rows, 8, colour, 0, 0, 0)))
        file.write(chunk(b"pHYs", struct.pack(">IIB", per_metre, per_metre, 1)))
        file.write(chunk(b"IDAT", zlib.compress(raw.data, 3)))
        file.write(chunk(b"IEND", b""))


def plot_world(world: World, path: str | Path | None = None, *, ax: Any = None) -> Any:
    """Draw ``world``: boundary, numbered obstacles, start and goal.

    Parameters
    ----------
    world : World
    path : str or Path, optional
        Save the picture there (PNG, SVG or PDF by the suffix).
    ax : matplotlib Axes, optional
        Draw there instead of on a new figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_axes(ax=ax)
    draw_world(world, ax)
    ax.set_title(world.name or "motionlab")
    return finish(fig, path)


def plot_plan(
    world: World, result: PlanResult, path: str | Path | None = None, *, ax: Any = None
) -> Any:
    """Draw ``world`` with ``result``'s exact path and its events.

    Parameters
    ----------
    world : World
    result : PlanResult
    path : str or Path, optional
        Save the picture there (PNG, SVG or PDF by the suffix).
    ax : matplotlib Axes, optional
        Draw there instead of on a new figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_axes(ax=ax)
    draw_world(world, ax)
    draw_path(result, ax, world=world)
    ax.set_title(world.name or "motionlab")
    return finish(fig, path)
