"""Shared test settings: a non-interactive plotting backend and hypothesis profiles."""

from __future__ import annotations

import os
import pathlib

import matplotlib
import pytest
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")
os.environ.setdefault("MPLBACKEND", "Agg")

# "dev" explores new random examples on every run; "ci" (chosen when CI is set,
# as on the CI machine) draws the same examples every time, so that a
# submission's CI result does not depend on luck. Run with
# HYPOTHESIS_PROFILE=deep for a longer search.
# Random worlds are drawn by rejection (a candidate that breaks a World rule is
# discarded with assume), so how much is filtered depends on the draw; that
# health check is about generation speed, not about what a test asserts.
_common = {
    "deadline": None,
    "suppress_health_check": [HealthCheck.too_slow, HealthCheck.filter_too_much],
}
settings.register_profile("dev", max_examples=60, **_common)
settings.register_profile("ci", max_examples=60, derandomize=True, **_common)
settings.register_profile("deep", max_examples=600, **_common)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "dev"))

ROOT = pathlib.Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def examples_dir() -> pathlib.Path:
    """The shipped ``examples/`` folder."""
    return ROOT / "examples"
