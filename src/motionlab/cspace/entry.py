"""The C-space entry point, :func:`cspace` (``motionlab.cspace``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from motionlab.errors import ParameterError

if TYPE_CHECKING:
    from motionlab.cspace.raster import CSpaceMap
    from motionlab.worlds import World

__all__ = ["cspace"]


def cspace(world: World, resolution: int = 256) -> CSpaceMap:
    """The C-space of ``world``'s RR arm: exact per-column intervals rastered, with
    per-obstacle masks, torus components and a representative of each.

    Parameters
    ----------
    world : World
        With an arm (world-file key ``arm:``).
    resolution : int
        ``N`` cells per axis, 4..8192; cell ``(i1, i2)`` is sampled at
        ``((i1 + 0.5) 2 pi / N, (i2 + 0.5) 2 pi / N)``.

    Returns
    -------
    CSpaceMap
        ``components``, ``masks``/``mask(wall)``, ``occupied``, ``labels``
        and the exact ``collides(q)``.

    References
    ----------
    .. [1] T. Lozano-Perez, "Spatial planning: a configuration space approach",
       IEEE Trans. Computers C-32(2):108-120, 1983. doi:10.1109/TC.1983.1676196
    """
    # Imported here: ``import motionlab`` loads this module (see motionlab/__init__.py).
    from motionlab.worlds.world import World

    if not isinstance(world, World):
        raise ParameterError(f"world: expected a motionlab World, got {type(world).__name__}")
    from motionlab.cspace.raster import cspace_map

    return cspace_map(world, resolution)
