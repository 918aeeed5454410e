"""Run the demo's sections and write a self-contained HTML report and ``results.json``."""

from __future__ import annotations

import gc
import html
import importlib
import json
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from motionlab._forking import fork_supported
from motionlab.errors import ParameterError
from motionlab.jsonable import to_jsonable
from motionlab.specs import check_whole

__all__ = [
    "Check",
    "DemoResult",
    "Figure",
    "Section",
    "SectionSpec",
    "is_demo_output",
    "run_demo",
]


@dataclass(frozen=True, slots=True)
class Check:
    """One computed value compared with what it should be.

    Parameters
    ----------
    name : str
        What is checked.
    expected : object
        What the value is compared with.
    computed : object
        motionlab's value.
    ok : bool
        Whether they agree within ``tolerance``.
    tolerance : float, optional
        The agreement allowed (``None``: exact).
    sheet : str, optional
        Where ``expected`` is the problem set's own answer, the sheet's words
        that state it; a check with ``sheet=None`` is motionlab's own
        expectation (a closed form, a re-check with an exact test, an
        invariant) that the sheet does not state, and the report lists it
        apart from the sheet's answers.
    """

    name: str
    expected: Any
    computed: Any
    ok: bool
    tolerance: float | None = None
    sheet: str | None = None

    @property
    def source(self) -> str:
        """``"problem set"`` when the sheet states ``expected``, else ``"motionlab"``."""
        return "problem set" if self.sheet is not None else "motionlab"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping."""
        return {
            "name": self.name,
            "source": self.source,
            "sheet": self.sheet,
            "expected": self.expected,
            "computed": self.computed,
            "ok": self.ok,
            "tolerance": self.tolerance,
        }


def close_check(
    name: str, expected: float, computed: float, tolerance: float, *, sheet: str | None = None
) -> Check:
    """A :class:`Check` passing when ``|computed - expected| <= tolerance``."""
    ok = math.isfinite(computed) and abs(computed - expected) <= tolerance
    return Check(name, expected, computed, ok, tolerance, sheet)


@dataclass(frozen=True, slots=True)
class Figure:
    """A figure file and its caption.

    Parameters
    ----------
    file : str
        The file name, relative to the output folder.
    caption : str
        The caption under it in the report.
    """

    file: str
    caption: str


@dataclass(frozen=True, slots=True)
class Section:
    """The outcome of one problem part: prose, numbers, checks and figures.

    Parameters
    ----------
    key : str
        The part's key (``"2b"``), as ``--only`` takes it.
    title : str
        Its heading.
    paragraphs : tuple of str
        The prose of the report.
    numbers : dict
        The computed figures, JSON-ready (``results.json``).
    checks : tuple of Check
        The values compared with the problem set or with exact references.
    figures : tuple of Figure
        The pictures drawn.
    elapsed_s : float
        Seconds the part took.
    cpu_s : float
        Seconds of CPU its process spent on it: on a machine other programs
        share, ``elapsed_s`` also counts their turns on the cores.
    """

    key: str
    title: str
    paragraphs: tuple[str, ...]
    numbers: dict[str, Any] = field(default_factory=dict)
    checks: tuple[Check, ...] = ()
    figures: tuple[Figure, ...] = ()
    elapsed_s: float = 0.0
    cpu_s: float = 0.0

    @property
    def ok(self) -> bool:
        """True when every check agrees with the problem set."""
        return all(c.ok for c in self.checks)


@dataclass(frozen=True, slots=True)
class SectionSpec:
    """A problem part: its key (``"3b"``), title, and the function computing it.

    ``cost`` is the part's rough share of the demo's time (any unit). With
    several worker processes the costly parts start first, so that no long
    part is left to run alone at the end; it changes nothing else.
    ``imports`` names the modules the part uses (its builder imports them
    when it runs): :func:`run_demo` imports them before the part starts,
    so that its time and its CPU time (``Section.elapsed_s``, ``cpu_s``)
    count the part's own work, not the first import of a library another
    part also uses.
    """

    key: str
    title: str
    build: Callable[[Path], Section]
    cost: float = 1.0
    imports: tuple[str, ...] = ()


@dataclass(frozen=True, slots=True)
class DemoResult:
    """All sections, where they were written, and whether every check passed.

    Parameters
    ----------
    out : pathlib.Path
        The folder holding ``index.html``, ``results.json`` and the figures.
    sections : tuple of Section
        In report order.
    """

    out: Path
    sections: tuple[Section, ...]

    @property
    def ok(self) -> bool:
        """True when every section's checks pass."""
        return all(s.ok for s in self.sections)


def select_sections(specs: Sequence[SectionSpec], only: str | None) -> list[SectionSpec]:
    """The sections named in ``only`` (comma-separated keys), or all of them when ``None``."""
    if only is None:
        return list(specs)
    wanted = [k.strip() for k in only.split(",") if k.strip()]
    known = {s.key for s in specs}
    if not wanted:
        raise ParameterError(
            f"only: no part named in {only!r} (allowed: {', '.join(s.key for s in specs)})"
        )
    for key in wanted:
        if key not in known:
            raise ParameterError(
                f"only: unknown part {key!r} (allowed: {', '.join(s.key for s in specs)})"
            )
    return [s for s in specs if s.key in wanted]


def _timed_build(spec: SectionSpec, out: Path) -> Section:
    """``spec.build(out)`` timed (``elapsed_s``, ``cpu_s``), its numbers as plain data.

    Plain data (:func:`~motionlab.jsonable.to_jsonable`: what ``results.json``
    holds) also crosses from a worker process, where the read-only mappings
    of a result's ``info`` do not.

    Python's cycle collector is paused while the part runs and run once at
    its end (in its time): a part builds figures whose artists refer to one
    another, and the collector, woken by every few hundred new objects,
    would otherwise walk them again and again while they are still in use
    (5-15 % of a part's CPU time).
    """
    started, cpu = time.perf_counter(), time.process_time()
    paused = gc.isenabled()
    gc.disable()
    try:
        section = spec.build(out)
    finally:
        if paused:
            gc.enable()
    gc.collect()
    return replace(
        section,
        numbers=to_jsonable(section.numbers),
        elapsed_s=time.perf_counter() - started,
        cpu_s=time.process_time() - cpu,
    )


def _fork_context() -> Any:
    """The ``fork`` multiprocessing context on Linux, else ``None``.

    Forked workers inherit the imported library and need not import it again.
    Elsewhere (:func:`motionlab._forking.fork_supported`: macOS, where system
    libraries may not survive a fork, and Windows, which cannot fork) the parts
    run in this process.
    """
    import multiprocessing

    return multiprocessing.get_context("fork") if fork_supported() else None


def run_demo(
    out: Path,
    specs: Sequence[SectionSpec],
    *,
    only: str | None = None,
    progress: Callable[[int, int, str], None] | None = None,
    workers: int = 1,
    prepare: Callable[[], None] | None = None,
) -> DemoResult:
    """Compute the chosen sections into ``out`` and write the report files.

    Parameters
    ----------
    out : Path
        Output folder (created if missing).
    specs : sequence of SectionSpec
        All known sections, in report order.
    only : str, optional
        Comma-separated section keys to compute.
    progress : callable, optional
        Called as ``progress(done, total, key)`` with ``done`` parts finished
        and ``key`` a part being computed.
    workers : int
        Processes computing parts side by side: this one and ``workers - 1``
        forked at the start, on Linux (:mod:`motionlab.demo.parallel`);
        elsewhere, and with ``1``, they are computed here, one after the
        other. Parts are independent: each loads its worlds and writes its
        own figures.
    prepare : callable, optional
        Work done once before the parts, such as readying a plotting
        library's fonts: with one process, after every chosen part's
        ``imports``; side by side, before the workers are forked (they
        inherit it), after the modules the first part of every process
        imports.

    Returns
    -------
    DemoResult
        The computed sections with their checks, in the order of ``specs``;
        ``ok`` when all hold.
    """
    chosen = select_sections(specs, only)
    workers = check_whole(workers, "workers", minimum=1)
    out.mkdir(parents=True, exist_ok=True)
    total = len(chosen)
    context = _fork_context() if min(workers, total) > 1 else None

    def build(spec: SectionSpec) -> Section:
        return _timed_build(spec, out)

    sections: list[Section]
    if context is None:
        for name in dict.fromkeys(m for spec in chosen for m in spec.imports):
            importlib.import_module(name)
        if prepare is not None:
            prepare()
        # What is imported now lives as long as the process: the collector
        # need not walk it again (gc.freeze).
        gc.freeze()
        sections = []
        for spec in chosen:
            if progress is not None:
                progress(len(sections), total, spec.key)
            sections.append(build(spec))
    else:
        from motionlab.demo.parallel import compute_side_by_side

        # Costly parts first (a stable sort keeps report order among equals).
        order = sorted(chosen, key=lambda s: -s.cost)
        done = compute_side_by_side(
            order,
            build,
            processes=min(workers, total),
            context=context,
            prepare=prepare,
            progress=progress,
        )
        sections = [done[spec.key] for spec in chosen]
    if progress is not None:
        progress(total, total, "done")
    result = DemoResult(out, tuple(sections))
    write_results_json(result)
    write_html(result)
    return result


def is_demo_output(folder: Path) -> bool:
    """Whether ``folder`` holds a report written by :func:`run_demo`.

    A report folder has a ``results.json`` naming the motionlab version that
    wrote it and its sections (see :func:`write_results_json`); running the
    demo again into such a folder replaces its files.

    Parameters
    ----------
    folder : Path
        The folder to look at.

    Returns
    -------
    bool
        ``True`` when ``folder/results.json`` is such a file.
    """
    try:
        data = json.loads((folder / "results.json").read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError):
        return False
    return isinstance(data, dict) and {"motionlab", "sections"} <= data.keys()


def write_results_json(result: DemoResult) -> None:
    """``results.json``: every number of the report, by section key."""
    from motionlab import __version__

    data = {
        "motionlab": __version__,
        "ok": result.ok,
        "sections": {
            s.key: {
                "title": s.title,
                "numbers": to_jsonable(s.numbers),
                "checks": [to_jsonable(c.to_dict()) for c in s.checks],
                "figures": [f.file for f in s.figures],
                "elapsed_s": s.elapsed_s,
                "cpu_s": s.cpu_s,
            }
            for s in result.sections
        },
    }
    text = json.dumps(to_jsonable(data), indent=2, allow_nan=False)
    (result.out / "results.json").write_text(text + "\n", encoding="utf-8")


_CSS = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       color: #222; line-height: 1.45; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 2px solid #0072B2; padding-bottom: 0.2em;
       margin-top: 2.2em; }
nav a { margin-right: 0.8em; }
table { border-collapse: collapse; margin: 0.8em 0; }
td, th { border: 1px solid #ccc; padding: 0.3em 0.7em; text-align: left; vertical-align: top; }
th { background: #f3f6fa; }
caption { text-align: left; font-weight: bold; padding-bottom: 0.3em; }
.ok { color: #007a3d; font-weight: bold; } .bad { color: #b00020; font-weight: bold; }
figure { display: inline-block; margin: 0.5em 1em 0.5em 0; max-width: 100%; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #555; max-width: 520px; }
code { background: #f5f5f5; padding: 0 0.2em; }
"""


def _format(value: Any) -> str:
    """Readable text for a number, a point, a list or a mapping (floats to 6 digits)."""
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, dict):
        return "; ".join(f"{k}: {_format(v)}" for k, v in value.items())
    if isinstance(value, (list, tuple)):
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
            return "(" + ", ".join(_format(v) for v in value) + ")"
        return (
            "["
            + ", ".join(f"{{{_format(v)}}}" if isinstance(v, dict) else _format(v) for v in value)
            + "]"
        )
    return str(value)


def _mark(check: Check, word: str) -> str:
    return f'<span class="ok">{word}</span>' if check.ok else '<span class="bad">FAILS</span>'


def _section_html(section: Section) -> str:
    parts = [f'<section id="{html.escape(section.key)}">']
    parts.append(f"<h2>{html.escape(section.key)} — {html.escape(section.title)}</h2>")
    parts.extend(f"<p>{html.escape(p)}</p>" for p in section.paragraphs)
    sheet = [c for c in section.checks if c.sheet is not None]
    own = [c for c in section.checks if c.sheet is None]
    if sheet:
        parts.append(
            "<table><caption>Against the problem set's own answers</caption><tr>"
            "<th>quantity</th><th>the problem set says</th><th>its value</th>"
            "<th>motionlab</th><th></th></tr>"
        )
        for c in sheet:
            parts.append(
                f"<tr><td>{html.escape(c.name)}</td><td><q>{html.escape(str(c.sheet))}</q></td>"
                f"<td>{html.escape(_format(c.expected))}</td>"
                f"<td>{html.escape(_format(c.computed))}</td><td>{_mark(c, 'agrees')}</td></tr>"
            )
        parts.append("</table>")
    if own:
        parts.append(
            "<table><caption>motionlab's own checks (the problem set states no such number)"
            "</caption><tr><th>quantity</th><th>expected</th><th>motionlab</th><th></th></tr>"
        )
        for c in own:
            parts.append(
                f"<tr><td>{html.escape(c.name)}</td><td>{html.escape(_format(c.expected))}</td>"
                f"<td>{html.escape(_format(c.computed))}</td><td>{_mark(c, 'holds')}</td></tr>"
            )
        parts.append("</table>")
    if section.numbers:
        parts.append("<table><tr><th>number</th><th>value</th></tr>")
        for name, value in section.numbers.items():
            parts.append(
                f"<tr><td>{html.escape(str(name))}</td><td>{html.escape(_format(value))}</td></tr>"
            )
        parts.append("</table>")
    for fig in section.figures:
        src = html.escape(fig.file)
        parts.append(
            f'<figure><a href="{src}"><img src="{src}" alt="{html.escape(fig.caption)}"></a>'
            f"<figcaption>{html.escape(fig.caption)}</figcaption></figure>"
        )
    parts.append("</section>")
    return "\n".join(parts)


def write_html(result: DemoResult) -> None:
    """``index.html``: one section per problem part, images by relative path, no scripts."""
    from motionlab import __version__

    nav = " ".join(
        f'<a href="#{html.escape(s.key)}">{html.escape(s.key)}</a>' for s in result.sections
    )
    verdict = (
        '<span class="ok">every number agrees with the problem set, and every one of '
        "motionlab's own checks holds</span>"
        if result.ok
        else '<span class="bad">some numbers differ from the problem set or fail '
        "motionlab's own checks</span>"
    )
    body = "\n".join(_section_html(s) for s in result.sections)
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>motionlab demo: the problem set, recomputed</title>
<style>{_CSS}</style></head>
<body>
<h1>The problem set, recomputed by motionlab {html.escape(__version__)}</h1>
<p>Every answer of the worked solution sheet (COMS W4733 Homework 1), recomputed exactly from
the example worlds shipped in <code>examples/</code>, with every figure redrawn: {verdict}.
Each section first compares motionlab's numbers with the answers the sheet itself states,
quoting its words; then lists motionlab's own checks (closed forms, exact re-checks,
statuses the sheet only shows in pictures), which the sheet does not state; then every
number computed.</p>
<nav>{nav}</nav>
{body}
</body></html>
"""
    (result.out / "index.html").write_text(page, encoding="utf-8")
