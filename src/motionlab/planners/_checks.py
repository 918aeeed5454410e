"""Validation of the keyword options shared by several planners."""

from __future__ import annotations

from motionlab.errors import ParameterError

__all__ = ["check_choice", "check_max_steps"]


def check_max_steps(max_steps: object) -> int:
    """``max_steps`` as an int >= 1, or :class:`ParameterError` naming it."""
    if isinstance(max_steps, bool) or not isinstance(max_steps, int) or max_steps < 1:
        raise ParameterError(f"max_steps: expected a whole number >= 1, got {max_steps!r}")
    return max_steps


def check_choice(name: str, value: object, allowed: tuple[str, ...]) -> str:
    """``value`` if it is one of ``allowed``, else :class:`ParameterError` listing them."""
    if not isinstance(value, str) or value not in allowed:
        choices = ", ".join(repr(a) for a in allowed)
        raise ParameterError(f"{name}: expected one of {choices}, got {value!r}")
    return value
