"""Lazy re-exports: a package lists its public names without importing them all.

``import motionlab`` must stay fast (the command line starts with it), so a
package such as :mod:`motionlab.planners` names its public functions in
``__all__`` and imports the module that defines one only when the name is
first used (PEP 562 module ``__getattr__``); the value is then kept in the
package, so later uses cost a plain attribute read (except a name its own
submodule shares, such as ``motionlab.planners.bug1``, which stays the module
once imported).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterable, Mapping
from importlib import import_module
from typing import Any

__all__ = ["lazy_exports"]


def lazy_exports(
    package: str, names: Mapping[str, str], *, eager: Iterable[str] = ()
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A module ``__getattr__`` and ``__dir__`` serving ``names`` from their modules.

    Parameters
    ----------
    package : str
        The package's full name (``"motionlab.planners"``).
    names : mapping of str to str
        Each public name to the submodule that defines it, relative to
        ``package`` (``"bug1": "bug1"``); ``"module:attribute"`` when the
        public name differs from the defining one (``"plan":
        "planners.registry:run_planner"``).
    eager : iterable of str
        Names the package defines itself, listed by ``dir`` too.

    Returns
    -------
    getattr, dir : callable
        To assign to the package's ``__getattr__`` and ``__dir__``.

    Examples
    --------
    >>> import motionlab
    >>> motionlab.plan.__name__
    'run_planner'
    """
    listed = sorted({*names, *eager})

    def __getattr__(name: str) -> Any:
        where = names.get(name)
        if where is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module, _, attribute = where.partition(":")
        value = getattr(import_module(f"{package}.{module}"), attribute or name)
        if name != module.rpartition(".")[2]:
            # Kept for later reads; not a name its own submodule has, whose
            # import binds the package attribute to the submodule.
            setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return listed

    return __getattr__, __dir__
