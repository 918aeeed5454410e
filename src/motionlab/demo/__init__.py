"""``motionlab demo``: the whole problem set recomputed and drawn, as a report.

Each problem part is a section (:mod:`motionlab.demo.sections`); the report
writer (:mod:`motionlab.demo.report`) turns the sections' numbers, checks and
figures into ``index.html`` and ``results.json``.

Modules are imported when a name is first used.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from motionlab._lazy import lazy_exports

_NAMES = {
    "Check": "report",
    "DemoResult": "report",
    "Figure": "report",
    "Section": "report",
    "run_demo": "report",
}

__getattr__, __dir__ = lazy_exports(__name__, _NAMES)
__all__ = ["Check", "DemoResult", "Figure", "Section", "run_demo"]

if TYPE_CHECKING:
    from motionlab.demo.report import Check, DemoResult, Figure, Section, run_demo
