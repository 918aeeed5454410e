"""Subpackages re-export their public names, lazily, each from its defining module."""

from __future__ import annotations

import importlib
import inspect
import subprocess
import sys

import pytest

from .cli_run import environment

PACKAGES = [
    "motionlab",
    "motionlab.worlds",
    "motionlab.geometry",
    "motionlab.planners",
    "motionlab.fields",
    "motionlab.cspace",
    "motionlab.bench",
    "motionlab.plotting",
    "motionlab.demo",
]


@pytest.mark.parametrize("name", PACKAGES)
def test_every_public_name_resolves(name: str) -> None:
    package = importlib.import_module(name)
    for public in package.__all__:
        value = getattr(package, public)
        if isinstance(value, type) or inspect.isfunction(value):
            # Defined in the package itself, not re-exported from a foreign library.
            assert value.__module__.startswith("motionlab"), (name, public)
    assert set(package.__all__) <= set(dir(package))
    with pytest.raises(AttributeError, match="no attribute"):
        package.no_such_name  # noqa: B018


def test_importing_motionlab_does_not_import_every_planner() -> None:
    code = (
        "import sys, motionlab, motionlab.planners, motionlab.fields, motionlab.cspace;"
        "print(sorted(m for m in sys.modules if m.startswith(('motionlab.planners.', "
        "'motionlab.cspace.', 'motionlab.fields.'))))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=environment(), check=True
    ).stdout
    for heavy in ("tangent_bug", "shortest", "raster", "critical"):
        assert heavy not in out, out


def test_importing_motionlab_imports_no_numerical_library() -> None:
    # ``import motionlab`` (every command's start) binds its names lazily: NumPy,
    # YAML, shapely, SciPy and matplotlib load only when a name that needs them
    # is first used. ``ml.cspace`` stays the entry point after its subpackage's
    # modules are imported (which rebinds a package attribute of that name).
    code = (
        "import sys, motionlab as ml;"
        "print(' '.join(sorted({m.split('.')[0] for m in sys.modules})));"
        "import motionlab.cspace.raster;"
        "print(callable(ml.cspace), ml.plan is ml.run_planner, ml.World.__module__)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=environment(), check=True
    ).stdout.splitlines()
    loaded = set(out[0].split())
    assert "motionlab" in loaded
    for library in ("numpy", "yaml", "shapely", "scipy", "matplotlib"):
        assert library not in loaded, library
    assert out[1] == "True True motionlab.worlds.world"


def test_a_name_its_submodule_shares_is_not_rebound_by_the_lazy_cache() -> None:
    import types

    import motionlab.planners as planners

    planners.bug1  # noqa: B018 - resolve the lazy name first
    import motionlab.planners.bug1 as module

    assert isinstance(module, types.ModuleType) and callable(module.bug1)
    # A name of its own is kept in the package after its first use.
    run = planners.run_planner
    assert vars(planners)["run_planner"] is run
