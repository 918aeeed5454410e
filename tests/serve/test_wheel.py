"""The playground works from an installed wheel, not only from the source tree.

The wheel is built from a copy of the project (so the checkout gets no
``build/`` folder), unpacked as an installer would unpack it, and the real
``motionlab serve`` is started from it with the source tree off the path.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import urllib.request
import zipfile
from pathlib import Path

from tests.cli_run import serving

ROOT = Path(__file__).resolve().parents[2]


def _build_and_unpack(tmp_path: Path) -> Path:
    """The project's wheel, unpacked into a fresh ``site`` folder; returns that folder."""
    project = tmp_path / "project"
    project.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, project / name)
    shutil.copytree(ROOT / "src", project / "src", ignore=shutil.ignore_patterns("__pycache__"))
    wheels = tmp_path / "wheels"
    built = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheels), str(project)],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert built.returncode == 0, built.stderr
    (wheel,) = wheels.glob("motionlab-*.whl")
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as archive:
        archive.extractall(site)
    return site


def test_the_playground_serves_its_page_script_and_examples_from_a_wheel(tmp_path: Path) -> None:
    site = _build_and_unpack(tmp_path)
    env = {**os.environ, "PYTHONPATH": str(site)}
    where = subprocess.run(
        [sys.executable, "-c", "import motionlab; print(motionlab.__file__)"],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=120,
        check=True,
    )
    assert Path(where.stdout.strip()).is_relative_to(site), where.stdout
    argv = [sys.executable, "-m", "motionlab", "serve", "--port", "0"]
    with serving(argv, env, cwd=tmp_path) as server:
        shipped = site / "motionlab" / "serve" / "static"
        with urllib.request.urlopen(server.url, timeout=60) as response:
            assert response.read() == (shipped / "index.html").read_bytes()
        with urllib.request.urlopen(server.url + "static/app.js", timeout=60) as response:
            assert response.read() == (shipped / "app.js").read_bytes()
        with urllib.request.urlopen(server.url + "api/examples", timeout=60) as response:
            names = {e["name"] for e in json.loads(response.read())}
        data = {p.stem for p in (site / "motionlab" / "data").glob("*.yaml")}
        assert "problem2_polygons" in names and names == data
    assert server.process.returncode == 0, server.stderr
