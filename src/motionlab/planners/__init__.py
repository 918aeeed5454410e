"""Planners: Bug1, Bug2, Tangent Bug, gradient descent, exact shortest path."""

from __future__ import annotations

from motionlab.planners.result import Event, PlanResult, Status

__all__ = ["Event", "PlanResult", "Status"]
