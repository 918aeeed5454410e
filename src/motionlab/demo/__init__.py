"""``motionlab demo``: the whole problem set recomputed and drawn, as a report.

Each problem part is a section (:mod:`motionlab.demo.sections`); the report
writer (:mod:`motionlab.demo.report`) turns the sections' numbers, checks and
figures into ``index.html`` and ``results.json``.
"""

from __future__ import annotations

from motionlab.demo.report import Check, DemoResult, Figure, Section, run_demo

__all__ = ["Check", "DemoResult", "Figure", "Section", "run_demo"]
