"""``motionlab serve`` as a user runs it: the URL, the page, Ctrl-C, bad flags."""

from __future__ import annotations

import json
import urllib.request
from pathlib import Path

from tests.cli_run import command, environment, run, serving

ROOT = Path(__file__).resolve().parents[2]


def test_serve_prints_the_url_serves_the_world_and_stops_on_ctrl_c() -> None:
    world = ROOT / "examples" / "problem2_polygons.yaml"
    with serving(command("serve", str(world), "--port", "0"), environment()) as server:
        with urllib.request.urlopen(server.url + "api/world", timeout=30) as response:
            served = json.loads(response.read())
        assert served["name"] == "problem 2: polygon obstacles"
        with urllib.request.urlopen(server.url, timeout=30) as response:
            assert "default-src 'none'" in response.headers["Content-Security-Policy"]
    assert server.process.returncode == 0
    err = server.stderr
    assert "Traceback" not in err
    assert err.strip().endswith("motionlab: playground stopped")


def test_serve_bad_flags_are_one_line() -> None:
    for args, expected in (
        (("--port", "70000"), "--port: must be from 0 to 65535"),
        (("--port", "http"), "--port: expected a number"),
        (("missing.yaml",), "missing.yaml: no such file"),
    ):
        result = run("serve", *args, timeout=60)
        assert result.returncode == 2
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and expected in lines[0], result.stderr


def test_serve_warns_off_loopback() -> None:
    # 192.0.2.1 (TEST-NET-1) is never this machine's: the warning comes first,
    # then binding fails with a one-line error, so nothing listens off loopback.
    result = run("serve", "--host", "192.0.2.1", "--port", "0", timeout=60)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert lines[0].startswith("motionlab: warning: --host 192.0.2.1 makes the playground")
    assert lines[1].startswith("motionlab: error: --host/--port: cannot listen on 192.0.2.1:0")


def test_serve_is_in_help() -> None:
    result = run("--help", timeout=60)
    assert "serve" in result.stdout
    result = run("serve", "--help", timeout=60)
    assert "--port" in result.stdout and "127.0.0.1" in result.stdout


def test_page_files_are_package_data() -> None:
    """Every file the page needs is matched by pyproject's package-data (so wheels ship it)."""
    import ast
    import fnmatch
    import re

    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    section = text.split("[tool.setuptools.package-data]", 1)[1]
    found = re.search(r"^motionlab\s*=\s*(\[.*?\])", section, re.MULTILINE)
    assert found is not None
    patterns = ast.literal_eval(found.group(1))
    static = ROOT / "src" / "motionlab" / "serve" / "static"
    files = sorted(p.relative_to(static.parents[1]).as_posix() for p in static.iterdir())
    assert {"serve/static/index.html", "serve/static/app.js", "serve/static/style.css"} <= set(
        files
    )
    for name in files:
        assert any(fnmatch.fnmatch(name, pattern) for pattern in patterns), name
