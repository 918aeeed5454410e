"""Certify a component count: a conservative and an optimistic raster, both exact.

Sampling cell centres can open a passage that is narrower than a cell or
close one. Two further rasters bracket the truth:

* **conservative**: a cell is free only if the *whole* closed cell is free;
* **optimistic**: a cell is free if *some* point of it is free.

Both come from the same exact interval kernel, by a workspace argument
(the swept-volume bound of Schwarzer, Saha & Latombe 2005, "Adaptive dynamic
collision checking"). In a cell of side ``h = 2 pi / N`` every configuration
is within ``h / 2`` of the centre in each joint, so each point of link 1 at
distance ``t`` from the base moves by at most ``t h / 2 <= rho1 = l1 h / 2``
and each point of link 2 by at most ``rho2 = l1 h / 2 + l2 h`` (the elbow's
chord plus link 2's rotation by at most ``h``). Hence

* if the centre configuration is free with the links widened by ``rho1`` and
  ``rho2``, the whole cell is free (conservative raster = exact raster of the
  widened arm);
* if the centre configuration meets the obstacle *eroded* by ``rho2``, every
  configuration of the cell meets the obstacle (optimistic raster = exact
  raster against eroded obstacles). Circles erode exactly (``r - rho2``); a
  polygon's erosion is taken from GEOS (``shapely.buffer``) with the distance
  enlarged by ``1 / cos(pi / (4 q))`` so that its chords, which cut inside the
  true round arcs, stay inside the true erosion; a world boundary's forbidden
  outside is eroded by a mitred (hence larger) dilation of the free region.
  Using a subset of the true erosion only makes the raster more optimistic,
  which keeps it sound.

So conservative free ⊆ true free cells ⊆ optimistic free, and the sampled
(cell-centre) raster lies between the two as well. With 8-connectivity
every conservative component lies inside one true component, and every
true component inside one optimistic component.

The count is **certified** when the conservative, sampled and optimistic
rasters have the same number of components and every optimistic component
holds exactly one conservative and exactly one sampled component. What that
proves, and what it cannot:

* the ``k`` reported components are real and distinct: each holds a wholly
  free cell, and no two are joined in truth (they lie in different
  optimistic components); so the true count is at least ``k``;
* every true component in which the arm somewhere keeps a workspace
  clearance of more than ``2 rho2`` is one of them (the cell of such a
  configuration is wholly free by the margin argument);
* a further true component is possible only if the arm never gets farther
  than ``2 rho2`` from the obstacles in it (a sliver thinner than the
  margins) *and* its cells are optimistically joined to a counted one. No
  raster test can exclude it; :attr:`Certification.sliver_clearance`
  reports ``2 rho2``, which halves with each doubling of ``N``.

When the rasters disagree (a narrow passage open in the optimistic raster
and closed in the conservative one, an island seen by one and not the
other, or a sampled component that the others merge) nothing is certified:
a finer resolution is needed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motionlab.cspace.arm import require_arm
from motionlab.cspace.components import torus_components
from motionlab.cspace.raster import check_resolution, occupied_mask
from motionlab.cspace.torus import TWO_PI
from motionlab.errors import ParameterError
from motionlab.geometry.shapes import Circle, Outside, Polygon, Region
from motionlab.worlds import World

__all__ = ["Certification", "certify", "conservative_occupied", "eroded"]

_QUAD_SEGS = 16


@dataclass(frozen=True, slots=True)
class Certification:
    """Outcome of :func:`certify`.

    Attributes
    ----------
    resolution : int
    conservative_count, sampled_count, optimistic_count : int
        Torus components of the wholly-free, the cell-centre and the
        somewhere-free rasters.
    certified : bool
        See :func:`certify`.
    margins : (float, float)
        ``(rho1, rho2)``, the workspace margins used for links 1 and 2.
    """

    @property
    def sliver_clearance(self) -> float:
        """``2 rho2``: an uncounted component keeps the arm at most this far from obstacles."""
        return 2.0 * self.margins[1]

    resolution: int
    conservative_count: int
    sampled_count: int
    optimistic_count: int
    certified: bool
    margins: tuple[float, float]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping."""
        return {
            "certified": self.certified,
            "conservative_components": self.conservative_count,
            "sampled_components": self.sampled_count,
            "optimistic_components": self.optimistic_count,
            "margins": list(self.margins),
            "sliver_clearance": self.sliver_clearance,
        }


def eroded(region: Region, rho: float) -> list[Region]:
    """Regions whose union lies inside ``{x : dist(x, outside region) >= rho}``."""
    import shapely

    from motionlab.errors import WorldError

    if isinstance(region, Circle):
        return [Circle(region.center, region.radius - rho)] if region.radius > rho else []
    if isinstance(region, Outside):
        if isinstance(region.shape, Circle):
            return [Outside(Circle(region.shape.center, region.shape.radius + rho))]
        grown = shapely.buffer(region.shape.to_shapely(), rho, join_style="mitre", mitre_limit=10)
        # Dilating the free polygon can close a pocket of the outside into a
        # hole; the hole stays forbidden, so it is kept as a polygon obstacle.
        return [
            Outside(Polygon(np.asarray(grown.exterior.coords)[:-1])),
            *(Polygon(np.asarray(ring.coords)[:-1]) for ring in grown.interiors),
        ]
    enlarged = rho / math.cos(math.pi / (4 * _QUAD_SEGS))
    shrunk = shapely.buffer(region.to_shapely(), -enlarged, quad_segs=_QUAD_SEGS)
    out: list[Region] = []
    for part in getattr(shrunk, "geoms", [shrunk]):
        if part.is_empty or part.area <= 0:
            continue
        try:
            holes = [np.asarray(r.coords)[:-1] for r in part.interiors]
            out.append(Polygon(np.asarray(part.exterior.coords)[:-1], holes))
        except WorldError:
            # A degenerate sliver: leaving it out shrinks the eroded set,
            # which keeps the optimistic raster sound.
            continue
    return out


def conservative_occupied(world: World, resolution: int) -> NDArray[np.bool_]:
    """``(N, N)`` bool: cells that are *not* wholly free (the widened-arm raster)."""
    arm = require_arm(world)
    h = TWO_PI / check_resolution(resolution)
    l1, l2 = arm.links
    widths = (arm.width + l1 * h / 2, arm.width + l1 * h / 2 + l2 * h)
    return occupied_mask(world, resolution, widths=widths)


def _one_each(outer: NDArray[np.int32], inner: NDArray[np.int32], count: int) -> bool:
    """Whether each of ``count`` outer labels holds exactly one inner label (inner ⊆ outer)."""
    cells = inner > 0
    # The distinct (inner, outer) pairs as one sorted integer each (a 1-D
    # unique: a row-wise unique of (K, 2) pairs sorts about 30 times slower).
    base = np.int64(count) + 1
    keys = np.unique(inner[cells].astype(np.int64) * base + outer[cells])
    inner_of, outer_of = np.divmod(keys, base)
    held = np.bincount(outer_of, minlength=count + 1)[1:]
    # Sorted keys sort inner_of: each inner label in one pair only.
    return bool((held == 1).all() and np.all(np.diff(inner_of) > 0))


def certify(
    world: World, resolution: int = 256, *, sampled: NDArray[np.bool_] | None = None
) -> Certification:
    """Compare the conservative, sampled and optimistic rasters' torus components.

    Parameters
    ----------
    world : World
        With an arm.
    resolution : int
    sampled : (N, N) bool ndarray, optional
        The cell-centre raster's occupied cells
        (:attr:`~motionlab.cspace.raster.CSpaceMap.occupied`), whose
        components are the ones reported; computed when not given.

    Returns
    -------
    Certification
        ``certified`` when the three counts are equal and every optimistic
        component holds exactly one conservative and exactly one sampled
        component. See the module docstring for what that proves.
    """
    arm = require_arm(world)
    n = check_resolution(resolution)
    h = TWO_PI / n
    l1, l2 = arm.links
    rho1, rho2 = l1 * h / 2, l1 * h / 2 + l2 * h
    wide = conservative_occupied(world, n)
    eroded_walls = [eroded(r, rho2) for _, r in world.walls]
    thin = occupied_mask(world, n, regions=eroded_walls)
    if sampled is None:
        sampled = occupied_mask(world, n)
    elif np.shape(sampled) != (n, n):
        raise ParameterError(f"sampled: expected shape ({n}, {n}), got {np.shape(sampled)}")
    cons_labels, cons_count = torus_components(~wide)
    samp_labels, samp_count = torus_components(~sampled)
    opt_labels, opt_count = torus_components(~thin)
    certified = (
        cons_count == samp_count == opt_count
        and _one_each(opt_labels, cons_labels, opt_count)
        and _one_each(opt_labels, samp_labels, opt_count)
    )
    return Certification(n, cons_count, samp_count, opt_count, bool(certified), (rho1, rho2))
