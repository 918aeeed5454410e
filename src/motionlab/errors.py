"""The package's exceptions.

Every error motionlab raises on purpose is a :class:`MotionlabError`; the
command line turns it into one line on stderr and exit code 2. Messages name
the field, the bad value and what is allowed.
"""

from __future__ import annotations

__all__ = ["MotionlabError", "ParameterError", "WorldError"]


class MotionlabError(Exception):
    """Base class of every error raised by motionlab on bad input."""


class WorldError(MotionlabError):
    """A world (file, dictionary or constructor call) breaks a rule."""


class ParameterError(MotionlabError):
    """A planner, field or command parameter is out of its allowed range."""
