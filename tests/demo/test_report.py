"""The demo's report machinery on made-up parts: selection, ordering across worker processes,
timing, ``results.json`` and an escaped, script-free ``index.html``."""

from __future__ import annotations

import json
import math
import os
import sys
import time
from pathlib import Path
from types import MappingProxyType

import numpy as np
import pytest

from motionlab.demo.report import (
    Check,
    Figure,
    Section,
    SectionSpec,
    close_check,
    is_demo_output,
    run_demo,
    select_sections,
)
from motionlab.errors import ParameterError

from .report_page import report_page


# Module-level builders: with several workers a part is sent to its process by name.
def build_quick(out: Path) -> Section:
    return Section(
        "q",
        "quick <part>",
        ("x < y & z",),
        numbers={"point": np.array([1.5, 2.0]), "count": np.int64(3)},
        checks=(close_check("one", 1.0, 1.0 + 1e-12, 1e-9, sheet="it is 1"),),
    )


def build_slow(out: Path) -> Section:
    (out / "slow.png").write_bytes(b"\x89PNG")
    total = sum(math.sqrt(k) for k in range(200_000))
    return Section(
        "s",
        "slow",
        ("a slow part",),
        numbers={"total": total},
        checks=(Check("own", 2, 2, True),),
        figures=(Figure("slow.png", 'a "quoted" caption'),),
    )


def build_failing(out: Path) -> Section:
    return Section("f", "failing", (), checks=(close_check("off", 1.0, 1.1, 1e-3),))


SPECS = (
    SectionSpec("q", "quick", build_quick, cost=1.0),
    SectionSpec("s", "slow", build_slow, cost=5.0),
    SectionSpec("f", "failing", build_failing, cost=1.0),
)


def test_selection_keeps_report_order_and_names_what_is_allowed() -> None:
    assert [s.key for s in select_sections(SPECS, None)] == ["q", "s", "f"]
    assert [s.key for s in select_sections(SPECS, " f, q ")] == ["q", "f"]
    with pytest.raises(ParameterError, match=r"^only: unknown part 'x' \(allowed: q, s, f\)$"):
        select_sections(SPECS, "q,x")
    with pytest.raises(ParameterError, match=r"^only: no part named in ' , ' \(allowed: q, s, f\)"):
        select_sections(SPECS, " , ")


def test_close_checks_and_their_source() -> None:
    assert close_check("a", 1.0, 1.5, 0.5).ok and close_check("a", 1.0, 0.5, 0.5).ok
    assert not close_check("a", 1.0, np.nextafter(1.5, 2.0), 0.5).ok
    assert not close_check("a", 1.0, math.nan, math.inf).ok
    assert not close_check("a", 1.0, math.inf, math.inf).ok
    sheet = close_check("a", 1.0, 1.0, 0.0, sheet="one")
    assert sheet.source == "problem set" and Check("b", 1, 1, True).source == "motionlab"
    assert sheet.to_dict() == {
        "name": "a",
        "source": "problem set",
        "sheet": "one",
        "expected": 1.0,
        "computed": 1.0,
        "ok": True,
        "tolerance": 0.0,
    }


@pytest.mark.parametrize("workers", [1, 2])
def test_parts_come_back_in_report_order_timed_and_written(tmp_path: Path, workers: int) -> None:
    calls: list[tuple[int, int, str]] = []
    result = run_demo(
        tmp_path, SPECS, progress=lambda d, t, k: calls.append((d, t, k)), workers=workers
    )
    assert [s.key for s in result.sections] == ["q", "s", "f"]
    assert all(s.elapsed_s > 0 for s in result.sections)
    # The slow part's CPU time (its sum of square roots), in its own process.
    assert result.sections[1].cpu_s > 0
    assert not result.ok and [s.ok for s in result.sections] == [True, True, False]
    assert calls[-1] == (3, 3, "done")
    assert [d for d, _, _ in calls] == sorted(d for d, _, _ in calls)

    data = json.loads((tmp_path / "results.json").read_text(encoding="utf-8"))
    assert data["ok"] is False and list(data["sections"]) == ["q", "s", "f"]
    assert data["sections"]["q"]["numbers"] == {"point": [1.5, 2.0], "count": 3}
    assert data["sections"]["s"]["figures"] == ["slow.png"]
    assert [d["cpu_s"] for d in data["sections"].values()] == [s.cpu_s for s in result.sections]
    assert data["sections"]["f"]["checks"][0]["ok"] is False
    assert is_demo_output(tmp_path)

    page = (tmp_path / "index.html").read_text(encoding="utf-8")
    assert report_page(tmp_path).scripts == 0
    assert report_page(tmp_path).sections == ["q", "s", "f"]
    assert "quick &lt;part&gt;" in page and "<part>" not in page
    assert "x &lt; y &amp; z" in page
    assert 'alt="a &quot;quoted&quot; caption"' in page
    assert "some numbers differ" in page


def test_only_the_chosen_parts_run(tmp_path: Path) -> None:
    result = run_demo(tmp_path, SPECS, only="q")
    assert [s.key for s in result.sections] == ["q"] and result.ok
    assert "every number agrees" in (tmp_path / "index.html").read_text(encoding="utf-8")
    assert not (tmp_path / "slow.png").exists()


@pytest.mark.parametrize("workers", [0, -1, True, 1.5])
def test_a_bad_worker_count_is_refused(tmp_path: Path, workers: object) -> None:
    with pytest.raises(ParameterError, match=r"^workers: "):
        run_demo(tmp_path / "never", SPECS, workers=workers)  # type: ignore[arg-type]
    assert not (tmp_path / "never").exists()


@pytest.mark.parametrize(
    "content", [None, "", "not json", "[1, 2]", '{"motionlab": "1"}', b"\xff\xfe"]
)
def test_only_a_report_folder_is_a_demo_output(tmp_path: Path, content: object) -> None:
    if isinstance(content, str):
        (tmp_path / "results.json").write_text(content, encoding="utf-8")
    elif isinstance(content, bytes):
        (tmp_path / "results.json").write_bytes(content)
    assert not is_demo_output(tmp_path)
    (tmp_path / "results.json").write_text('{"motionlab": "1", "sections": {}}', encoding="utf-8")
    assert is_demo_output(tmp_path)


def _part_here(out: Path) -> Section:
    (out / "here.txt").write_text("here", encoding="utf-8")
    return Section("here", "a part", (), numbers={"pid": os.getpid(), "info": MappingProxyType({})})


def _part_there(out: Path) -> Section:
    return Section("there", "another part", (), numbers={"pid": os.getpid()})


def _part_failing(out: Path) -> Section:
    raise ParameterError("this part fails")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="workers are forked on Linux")
def test_parts_in_worker_processes_come_back_in_report_order(tmp_path: Path) -> None:
    specs = [
        SectionSpec("here", "a part", _part_here),
        # Costlier: started first (by this process), still reported second.
        SectionSpec("there", "another part", _part_there, cost=5.0),
    ]
    seen: list[tuple[int, int]] = []
    keys: list[str] = []

    def progress(done: int, total: int, key: str) -> None:
        seen.append((done, total))
        keys.append(key)

    result = run_demo(tmp_path, specs, workers=2, progress=progress)
    assert [s.key for s in result.sections] == ["here", "there"]
    # The progress names a part that runs: first the costlier, started first.
    assert keys[0] == "there" and keys[-1] == "done"
    # This process computes the first part, the forked worker the second.
    pids = [s.numbers["pid"] for s in result.sections]
    assert pids[1] == os.getpid() and pids[0] != os.getpid()
    # Numbers come back as plain data (results.json's), read-only mappings too.
    assert result.sections[0].numbers["info"] == {}
    assert (tmp_path / "here.txt").read_text(encoding="utf-8") == "here"
    assert seen[-1] == (2, 2) and all(t == 2 for _, t in seen)
    data = json.loads((tmp_path / "results.json").read_text(encoding="utf-8"))
    assert list(data["sections"]) == ["here", "there"]
    with pytest.raises(ParameterError, match="this part fails"):
        run_demo(tmp_path, [*specs, SectionSpec("bad", "fails", _part_failing)], workers=2)
    serial = run_demo(tmp_path, specs, workers=1)
    assert [s.numbers["pid"] for s in serial.sections] == [os.getpid(), os.getpid()]


def _part_waiting_for_the_short_ones(out: Path) -> Section:
    # Waits (bounded) until the three short parts are written: only a worker
    # taking each next part while this process is busy can write them.
    for _ in range(6000):
        if all((out / f"short{k}.txt").exists() for k in range(3)):
            break
        time.sleep(0.01)
    return Section("long", "a long part", (), numbers={"pid": os.getpid()})


def _part_short(out: Path, k: int) -> Section:
    (out / f"short{k}.txt").write_text(str(os.getpid()), encoding="utf-8")
    return Section(f"short{k}", "a short part", (), numbers={"pid": os.getpid()})


def _part_short0(out: Path) -> Section:
    return _part_short(out, 0)


def _part_short1(out: Path) -> Section:
    return _part_short(out, 1)


def _part_short2(out: Path) -> Section:
    return _part_short(out, 2)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="workers are forked on Linux")
def test_a_free_worker_takes_the_next_part(tmp_path: Path) -> None:
    specs = [
        SectionSpec(f"short{k}", "short", build, cost=1.0)
        for k, build in enumerate((_part_short0, _part_short1, _part_short2))
    ]
    specs.append(SectionSpec("long", "long", _part_waiting_for_the_short_ones, cost=5.0))
    result = run_demo(tmp_path, specs, workers=2)
    pids = {s.key: s.numbers["pid"] for s in result.sections}
    assert pids["long"] == os.getpid()
    assert {pids[f"short{k}"] for k in range(3)} == {pids["short0"]} != {os.getpid()}
    assert [s.key for s in result.sections] == ["short0", "short1", "short2", "long"]


def _part_ending_its_process(out: Path) -> Section:
    os._exit(3)


def _part_waiting(out: Path) -> Section:
    time.sleep(0.2)
    return Section("wait", "waits", ())


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="workers are forked on Linux")
def test_a_worker_that_dies_is_an_error_not_a_hang(tmp_path: Path) -> None:
    specs = [
        SectionSpec("wait", "waits", _part_waiting, cost=5.0),
        SectionSpec("dies", "ends its process", _part_ending_its_process),
    ]
    with pytest.raises(RuntimeError, match=r"worker process ended \(exit codes \[3\]\)"):
        run_demo(tmp_path, specs, workers=2)


def test_a_failing_own_check_also_fails_the_demo(tmp_path: Path) -> None:
    from motionlab.demo.report import Check, Section, SectionSpec, run_demo

    def build(out: Path) -> Section:
        return Section("x", "own", (), checks=(Check("invariant", True, False, False),))

    result = run_demo(tmp_path, [SectionSpec("x", "own", build)])
    assert result.ok is False
    assert '<span class="bad">FAILS</span>' in (tmp_path / "index.html").read_text("utf-8")


def _part_reporting_modules(out: Path) -> Section:
    return Section(
        "m",
        "what a worker holds",
        (),
        numbers={
            "pid": os.getpid(),
            "imported": "colorsys" in sys.modules,
            "prepared": os.environ.get("MOTIONLAB_TEST_PREPARED"),
        },
    )


@pytest.mark.parametrize("workers", [1, 2])
def test_parts_imports_and_prepare_run_before_the_parts(
    tmp_path: Path, workers: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    # A module no test imports: imported, in the process computing the part
    # that names it, before the part runs; prepare runs once, in this
    # process, before the parts (side by side: before the workers are
    # forked, which inherit what it readied).
    monkeypatch.delitem(sys.modules, "colorsys", raising=False)
    prepared = tmp_path / "prepared"
    calls: list[int] = []

    def prepare() -> None:
        calls.append(os.getpid())
        with prepared.open("a", encoding="utf-8") as f:
            f.write(f"{os.getpid()}\n")
        if workers == 1:
            assert "colorsys" in sys.modules  # after every part's imports
        monkeypatch.setenv("MOTIONLAB_TEST_PREPARED", "yes")

    specs = [
        SectionSpec("m", "modules", _part_reporting_modules, imports=("colorsys",)),
        # Costlier: this process computes it; a forked worker computes "m".
        SectionSpec("q", "quick", build_quick, cost=2.0),
    ]
    result = run_demo(tmp_path, specs, workers=workers, prepare=prepare)
    assert calls == [os.getpid()]
    numbers = result.sections[0].numbers
    assert numbers["imported"] is True and numbers["prepared"] == "yes"
    pids = [int(line) for line in prepared.read_text(encoding="utf-8").split()]
    assert pids == [os.getpid()]
    if workers == 2 and sys.platform.startswith("linux"):
        assert numbers["pid"] != os.getpid()
        # The worker imported the part's module itself (this process's first
        # part does not name it): this process did not.
        assert "colorsys" not in sys.modules
    # Only the chosen parts' modules are imported.
    monkeypatch.delitem(sys.modules, "colorsys", raising=False)
    run_demo(tmp_path, specs, only="q", workers=workers)
    assert "colorsys" not in sys.modules


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="side by side only where fork is")
def test_what_every_first_part_imports_is_imported_before_the_fork(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Both processes' first parts name the module: this process imports it
    # once, before prepare and the fork, and the worker inherits it; a
    # module only the worker's part names is imported there alone.
    for name in ("colorsys", "wave"):
        monkeypatch.delitem(sys.modules, name, raising=False)
    seen: list[bool] = []

    def prepare() -> None:
        seen.append("colorsys" in sys.modules)

    specs = [
        SectionSpec("m", "modules", _part_reporting_modules, imports=("colorsys", "wave")),
        SectionSpec("q", "quick", build_quick, cost=2.0, imports=("colorsys",)),
    ]
    result = run_demo(tmp_path, specs, workers=2, prepare=prepare)
    assert seen == [True]
    assert result.sections[0].numbers["pid"] != os.getpid()
    assert "colorsys" in sys.modules and "wave" not in sys.modules
