"""The demo report's page as the tests read it, and the environment its runs need."""

from __future__ import annotations

from html.parser import HTMLParser
from pathlib import Path

# The whole report takes minutes on a busy machine: its runs have no time limit.
AGG = {"MPLBACKEND": "Agg"}


class ReportPage(HTMLParser):
    """Collects section ids, image sources and script tags of the report."""

    def __init__(self) -> None:
        super().__init__()
        self.sections: list[str] = []
        self.images: list[str] = []
        self.scripts = 0

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if tag == "section" and a.get("id"):
            self.sections.append(str(a["id"]))
        if tag == "img":
            self.images.append(str(a["src"]))
        if tag == "script":
            self.scripts += 1


def report_page(out: Path) -> ReportPage:
    """The parsed ``index.html`` of the report in ``out``."""
    page = ReportPage()
    page.feed((out / "index.html").read_text(encoding="utf-8"))
    return page
