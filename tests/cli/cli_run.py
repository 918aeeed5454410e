"""Run the real ``motionlab`` command in a subprocess, as a user would."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "src"


def run(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    """``python -m motionlab ARGS`` in ``cwd`` with the environment inherited.

    The source tree is put first on ``PYTHONPATH`` so that a relative
    ``PYTHONPATH=src`` (or none, with an installed package) works from any
    working folder.
    """
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(SRC), env.get("PYTHONPATH")) if p)
    return subprocess.run(
        [sys.executable, "-m", "motionlab", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=60,
    )
