"""``lazy_exports`` (``motionlab._lazy``) on a package of its own, made for the test.

(``tests/test_exports.py`` checks motionlab's own packages.)
"""

from __future__ import annotations

import sys
import textwrap
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import pytest

PACKAGE = "lazy_probe_package"


@pytest.fixture
def package(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[ModuleType]:
    root = tmp_path / PACKAGE
    root.mkdir()
    (root / "__init__.py").write_text(
        textwrap.dedent(
            f"""
            from motionlab._lazy import lazy_exports

            OWN = 1
            __getattr__, __dir__ = lazy_exports(
                {PACKAGE!r},
                {{"heavy": "heavy", "alias": "heavy:defined", "nested": "sub.deep:value"}},
                eager=["OWN"],
            )
            """
        )
    )
    (root / "heavy.py").write_text("heavy = 'the heavy value'\ndefined = object()\n")
    (root / "sub").mkdir()
    (root / "sub" / "__init__.py").write_text("")
    (root / "sub" / "deep.py").write_text("value = 42\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    import importlib

    module = importlib.import_module(PACKAGE)
    yield module
    for name in [m for m in sys.modules if m == PACKAGE or m.startswith(PACKAGE + ".")]:
        del sys.modules[name]


def test_nothing_is_imported_before_first_use(package: ModuleType) -> None:
    assert f"{PACKAGE}.heavy" not in sys.modules and f"{PACKAGE}.sub.deep" not in sys.modules
    assert package.nested == 42
    assert f"{PACKAGE}.sub.deep" in sys.modules and f"{PACKAGE}.heavy" not in sys.modules


def test_an_alias_reads_the_defining_name_and_is_kept(package: ModuleType) -> None:
    import importlib

    defined = importlib.import_module(f"{PACKAGE}.heavy").defined
    assert package.alias is defined
    assert vars(package)["alias"] is defined


def test_a_name_its_submodule_shares_becomes_the_submodule(package: ModuleType) -> None:
    # The first read gives the value; importing the submodule then binds the
    # package attribute to the module, and the lazy cache must not undo it.
    assert package.heavy == "the heavy value"
    assert isinstance(vars(package)["heavy"], ModuleType)


def test_unknown_names_raise_attribute_error_and_dir_lists_every_name(package: ModuleType) -> None:
    with pytest.raises(AttributeError, match=f"module '{PACKAGE}' has no attribute 'missing'"):
        package.missing  # noqa: B018
    assert not hasattr(package, "missing")
    assert dir(package) == ["OWN", "alias", "heavy", "nested"]
