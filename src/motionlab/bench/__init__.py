"""Benchmarks of the planners over random worlds, stored in SQLite."""
