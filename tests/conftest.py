"""Shared test settings: a non-interactive plotting backend and hypothesis profiles."""

from __future__ import annotations

import os
import pathlib

import matplotlib
import pytest
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")
os.environ.setdefault("MPLBACKEND", "Agg")

settings.register_profile(
    "ci", max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile("ci")

ROOT = pathlib.Path(__file__).resolve().parents[1]


@pytest.fixture
def examples_dir() -> pathlib.Path:
    """The shipped ``examples/`` folder."""
    return ROOT / "examples"
