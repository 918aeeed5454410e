"""Every public name has a numpydoc docstring that documents what it takes and gives.

Public names are those in ``motionlab.__all__`` and each subpackage's
``__all__``. A function's docstring passes numpydoc's own validation of its
Parameters (every argument documented, none unknown) and has a Returns (or
Yields) section unless it returns ``None``; a class's Parameters and
Attributes sections together name every argument of its constructor (an
enumeration's Attributes name every member).
"""

from __future__ import annotations

import enum
import importlib
import inspect
from typing import Any

import pytest
from numpydoc.docscrape import ClassDoc
from numpydoc.validate import validate

from .test_exports import PACKAGES

# numpydoc's checks that say whether the arguments and the result are documented.
FUNCTION_CHECKS = {"GL08", "PR01", "PR02", "RT01", "YD01"}


def _public() -> dict[str, tuple[str, Any]]:
    """Each public function and class once, by its defining name."""
    out: dict[str, tuple[str, Any]] = {}
    for package in PACKAGES:
        module = importlib.import_module(package)
        for name in module.__all__:
            value = getattr(module, name)
            if inspect.isfunction(value) or inspect.isclass(value):
                out.setdefault(f"{value.__module__}.{value.__qualname__}", (package, value))
    return out


PUBLIC = _public()


def _returns_none(fn: Any) -> bool:
    return inspect.signature(fn).return_annotation in (None, "None")


def _problems(qualified: str, value: Any) -> list[str]:
    if inspect.isclass(value):
        doc = ClassDoc(value, config={"show_class_members": False})
        documented = {p.name for p in doc["Parameters"]} | {a.name for a in doc["Attributes"]}
        documented = {n.strip() for name in documented for n in name.split(",")}
        if not doc["Summary"]:
            return ["no summary line"]
        if issubclass(value, enum.Enum):
            wanted = set(value.__members__)
        elif issubclass(value, BaseException):
            wanted = set()  # a message, as every exception takes
        else:
            wanted = {
                p
                for p in inspect.signature(value).parameters
                if p not in ("self", "args", "kwargs")
            }
        missing = sorted(wanted - documented)
        return [f"not in Parameters or Attributes: {', '.join(missing)}"] if missing else []
    report = validate(qualified)
    return [
        f"{code} {message}"
        for code, message in report["errors"]
        if code in FUNCTION_CHECKS and not (code == "RT01" and _returns_none(value))
    ]


@pytest.mark.parametrize("qualified", sorted(PUBLIC))
def test_public_name_has_a_complete_numpydoc_docstring(qualified: str) -> None:
    package, value = PUBLIC[qualified]
    assert _problems(qualified, value) == [], f"{package}.{value.__name__}"


def test_every_subpackage_is_covered() -> None:
    # The parametrisation above is not empty and covers each package's names.
    assert len(PUBLIC) > 90
    assert {package for package, _ in PUBLIC.values()} == set(PACKAGES)
