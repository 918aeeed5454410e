"""How many examples each hypothesis test draws.

Tests that set their own ``max_examples`` (the slow ones) write
``@settings(max_examples=examples(N))``; ``HYPOTHESIS_PROFILE=deep`` multiplies
every such budget by ten, as the deep profile does for the default one.
"""

from __future__ import annotations

import os

SCALE = 10 if os.environ.get("HYPOTHESIS_PROFILE") == "deep" else 1


def examples(n: int) -> int:
    """The example budget ``n``, scaled for the active profile."""
    return n * SCALE


def count(n: int, thorough: int) -> int:
    """``n`` under the default and CI profiles, ``thorough`` under the deep one (for a
    count whose full size is fixed by what it reproduces, not a multiple of ``n``)."""
    return thorough if SCALE > 1 else n
