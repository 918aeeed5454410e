"""Output files that cannot be written: refused before any work, in one line, exit 2.

Every command checks every file it will write (``--plot``, ``--animate``,
``--save``, ``--torus``, ``--vector-field``, ``--db``, ``demo --out``) before
it loads or computes anything, so nothing is printed or written. CI runs as
root, where permissions do not stop a write: the read-only cases run the
command without root's permission overrides (``cli_run.unprivileged``), so
they check the same thing for every user.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from ..cli_run import assert_one_line_error, run

RR_ARM = "problem1_rr_arm.yaml"

# (command line before the flag, the flag, the file name's suffix)
OUTPUTS: list[tuple[tuple[str, ...], str, str]] = [
    (("plan", "--planner", "bug2"), "--plot", ".png"),
    (("plan", "--planner", "bug2"), "--animate", ".gif"),
    (("plan", "--planner", "bug2"), "--vector-field", ".png"),
    (("field", "--kind", "navigation"), "--plot", ".png"),
    (("cspace", RR_ARM), "--plot", ".png"),
    (("cspace", RR_ARM), "--torus", ".png"),
    (("cspace", RR_ARM, "--path"), "--animate", ".gif"),
    (("cspace", RR_ARM), "--save", ".npz"),
    (("bench", "--worlds", "1", "--planners", "shortest", "--no-progress"), "--db", ".sqlite"),
    (("bench", "report", "--db", "runs.sqlite"), "--plot", ".png"),
]
IDS = [f"{line[0]}-{'report-' if 'report' in line else ''}{flag[2:]}" for line, flag, _ in OUTPUTS]


@pytest.fixture(scope="module")
def bench_db(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real benchmark database, made once by the real command."""
    folder = tmp_path_factory.mktemp("bench")
    made = run(
        "bench", "--worlds", "1", "--planners", "shortest", "--no-progress",
        "--db", "runs.sqlite", cwd=folder,
    )  # fmt: skip
    assert made.returncode == 0, made.stderr
    return folder / "runs.sqlite"


def _setup(tmp_path: Path, line: tuple[str, ...], examples: Path, db: Path) -> tuple[str, ...]:
    """The command line with the example world's path; the database for ``bench report``."""
    if "report" in line:
        shutil.copyfile(db, tmp_path / "runs.sqlite")
    return tuple(str(examples / word) if word == RR_ARM else word for word in line)


def _listing(folder: Path) -> dict[str, int]:
    return {str(p.relative_to(folder)): p.stat().st_size for p in folder.rglob("*")}


@pytest.mark.parametrize(("line", "flag", "suffix"), OUTPUTS, ids=IDS)
def test_missing_folder(
    line: tuple[str, ...],
    flag: str,
    suffix: str,
    tmp_path: Path,
    examples_dir: Path,
    bench_db: Path,
) -> None:
    args = _setup(tmp_path, line, examples_dir, bench_db)
    before = _listing(tmp_path)
    target = f"missing/out{suffix}"
    proc = run(*args, flag, target, cwd=tmp_path)
    assert_one_line_error(proc, (flag, repr(target), "folder 'missing' does not exist"))
    assert _listing(tmp_path) == before


@pytest.mark.parametrize(("line", "flag", "suffix"), OUTPUTS, ids=IDS)
def test_parent_is_a_file(
    line: tuple[str, ...],
    flag: str,
    suffix: str,
    tmp_path: Path,
    examples_dir: Path,
    bench_db: Path,
) -> None:
    args = _setup(tmp_path, line, examples_dir, bench_db)
    (tmp_path / "notes.txt").write_text("a file, not a folder\n", encoding="utf-8")
    before = _listing(tmp_path)
    for target in (f"notes.txt/out{suffix}", f"notes.txt/deeper/out{suffix}"):
        proc = run(*args, flag, target, cwd=tmp_path)
        assert_one_line_error(proc, (flag, repr(target), "'notes.txt' is a file, not a folder"))
    assert _listing(tmp_path) == before


@pytest.mark.parametrize(("line", "flag", "suffix"), OUTPUTS, ids=IDS)
def test_read_only_folder_and_file(
    line: tuple[str, ...],
    flag: str,
    suffix: str,
    tmp_path: Path,
    examples_dir: Path,
    bench_db: Path,
) -> None:
    args = _setup(tmp_path, line, examples_dir, bench_db)
    locked = tmp_path / "locked"
    locked.mkdir()
    (tmp_path / f"old{suffix}").write_bytes(b"kept")
    (tmp_path / f"old{suffix}").chmod(0o444)
    locked.chmod(0o555)
    try:
        before = _listing(tmp_path)
        proc = run(*args, flag, f"locked/out{suffix}", cwd=tmp_path, as_unprivileged=True)
        assert_one_line_error(proc, (flag, "'locked/out", "folder 'locked' is not writable"))
        proc = run(*args, flag, f"old{suffix}", cwd=tmp_path, as_unprivileged=True)
        assert_one_line_error(proc, (flag, f"'old{suffix}'", "the file is not writable"))
        assert _listing(tmp_path) == before
    finally:
        locked.chmod(0o755)


def test_demo_out_cannot_be_made(tmp_path: Path) -> None:
    (tmp_path / "notes.txt").write_text("x\n", encoding="utf-8")
    for target in ("notes.txt/report", "notes.txt/a/b"):
        proc = run("demo", "--out", target, "--only", "3b", cwd=tmp_path)
        assert_one_line_error(proc, ("--out", repr(target), "'notes.txt' is a file, not a folder"))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def test_demo_out_in_a_read_only_folder(tmp_path: Path) -> None:
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o555)
    try:
        proc = run(
            "demo", "--out", "locked/new/report", "--only", "3b", cwd=tmp_path, as_unprivileged=True
        )
        assert_one_line_error(proc, ("--out", "folder 'locked' is not writable"))
        assert list(locked.iterdir()) == []
    finally:
        locked.chmod(0o755)


def test_demo_out_refuses_a_foreign_non_empty_folder(tmp_path: Path) -> None:
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "index.html").write_text("<p>my own page</p>\n", encoding="utf-8")
    proc = run("demo", "--out", "mine", "--only", "3b", cwd=tmp_path)
    assert_one_line_error(proc, ("--out", "'mine'", "not empty", "--force"))
    assert [p.name for p in mine.iterdir()] == ["index.html"]
    assert (mine / "index.html").read_text(encoding="utf-8") == "<p>my own page</p>\n"


def test_demo_out_replaces_an_earlier_report_and_force_writes_anywhere(tmp_path: Path) -> None:
    env = {"MPLBACKEND": "Agg"}
    first = run("demo", "--out", "report", "--only", "3b", cwd=tmp_path, env=env)
    assert first.returncode == 0, first.stderr
    again = run("demo", "--out", "report", "--only", "3b", cwd=tmp_path, env=env)
    assert again.returncode == 0, again.stderr
    data = json.loads((tmp_path / "report" / "results.json").read_text(encoding="utf-8"))
    assert list(data["sections"]) == ["3b"]

    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("kept\n", encoding="utf-8")
    forced = run("demo", "--out", "mine", "--only", "3b", "--force", cwd=tmp_path, env=env)
    assert forced.returncode == 0, forced.stderr
    assert (mine / "notes.txt").read_text(encoding="utf-8") == "kept\n"
    assert (mine / "results.json").is_file() and (mine / "index.html").is_file()
