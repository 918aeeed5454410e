"""Certified component counts (motionlab.cspace.certify): conservative and optimistic
rasters bracket the sampled one, and a count is certified only when they agree."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from motionlab.cspace.certify import _one_each, certify, eroded
from motionlab.cspace.raster import cspace_map, wall_masks
from motionlab.geometry.distance import signed_distance
from motionlab.geometry.shapes import Circle, Outside, Polygon
from motionlab.worlds import World, load_world
from motionlab.worlds.world import RRArm

from ..budget import examples
from .reference import arm_worlds


def test_problem1_has_three_certified_components(examples_dir) -> None:  # type: ignore[no-untyped-def]
    world = load_world(examples_dir / "problem1_rr_arm.yaml")
    cmap = cspace_map(world, 128)
    assert len(cmap.components) == 3
    assert certify(world, 128).certified
    # The triangle (obstacle 0) only matters for q1 in [0, pi].
    cols = np.flatnonzero(cmap.mask(0).any(axis=1)) * 2 * np.pi / 128
    assert cols.min() >= 0 and cols.max() <= np.pi
    assert cmap.labels[cmap.cell_of(world.arm.start)] == cmap.labels[cmap.cell_of(world.arm.goal)]


@settings(max_examples=examples(10))
@given(arm_worlds())
def test_certification_brackets_the_sampled_raster(world: World) -> None:
    n = 32
    arm = world.arm
    assert arm is not None
    h = 2 * np.pi / n
    l1, l2 = arm.links
    wide = wall_masks(world, n, widths=(arm.width + l1 * h / 2, arm.width + l1 * h / 2 + l2 * h))
    sampled = wall_masks(world, n)
    thin = wall_masks(world, n, regions=[eroded(r, l1 * h / 2 + l2 * h) for _, r in world.walls])
    # conservative occupied ⊇ sampled occupied ⊇ optimistic occupied
    assert not (sampled & ~wide).any()
    assert not (thin & ~sampled).any()
    cert = certify(world, n)
    assert cert.certified == (cert.conservative_count == cert.optimistic_count and cert.certified)


def _lens_world(radius: float) -> World:
    # Link 2 sweeps past two circles side by side: seen from the elbow their
    # shadows overlap for some q1 and leave a thin free gap between them for
    # others, a second component (a lens round the torus in q1 + q2) whose
    # narrow necks close in the conservative raster at coarse resolutions.
    return World(
        obstacles=[Circle((2.0, 0.3), radius), Circle((2.0, -0.3), radius)],
        arm=RRArm((0, 0), (0.5, 2.5)),
    )


def test_certification_refuses_when_rasters_disagree() -> None:
    world = _lens_world(0.2)
    coarse = certify(world, 256)
    # Narrow necks of the gap close conservatively: more conservative pieces
    # than optimistic ones, so nothing is certified.
    assert coarse.conservative_count > coarse.optimistic_count
    assert not coarse.certified
    # At 128 the sampled raster shows the gap as a second component while the
    # conservative and optimistic rasters both see one; the count that would
    # be reported (2) is not the one both bounds agree on (1): not certified.
    mid = certify(world, 128)
    assert mid.conservative_count == mid.optimistic_count == 1 and mid.sampled_count == 2
    assert not mid.certified
    fine = certify(world, 512)
    assert fine.certified and fine.conservative_count == fine.optimistic_count == 2
    # What the certificate cannot see: components that keep the arm within 2 rho2.
    assert fine.sliver_clearance == pytest.approx(2 * (0.5 / 2 + 2.5) * 2 * np.pi / 512)
    # An island that only the optimistic raster sees is not certified either.
    island = certify(_lens_world(0.24), 256)
    assert (island.conservative_count, island.optimistic_count) == (1, 2)
    assert not island.certified


def test_eroded_boundary_keeps_closed_pockets() -> None:
    # A C-shaped room whose mouth is narrower than 2 rho: dilating the room
    # closes the mouth, and the enclosed pocket of the outside must stay
    # forbidden (a hole of the dilation), not vanish.
    room = Polygon(
        [(0, 0), (10, 0), (10, 10), (0, 10), (0, 5.1), (2, 5.1), (2, 8), (8, 8), (8, 2),
         (2, 2), (2, 4.9), (0, 4.9)]
    )  # fmt: skip
    parts = eroded(Outside(room), 0.3)
    assert isinstance(parts[0], Outside) and len(parts) == 2
    pocket = parts[1]
    assert isinstance(pocket, Polygon)
    centre, near_wall = np.array([5.0, 5.0]), np.array([2.1, 5.0])
    assert signed_distance(room, centre) > 0  # outside the room: forbidden
    assert signed_distance(pocket, centre) < 0  # and still forbidden after erosion
    assert signed_distance(pocket, near_wall) > 0  # within 0.3 of the room: eroded away
    # The pocket is the chamber shrunk by 0.3 (mitred, so exactly a square here).
    assert abs(pocket.to_shapely().area - 5.4**2) < 1e-9


@settings(max_examples=examples(200))
@given(
    st.integers(0, 4).flatmap(
        lambda count: st.tuples(
            st.just(count),
            arrays(np.int32, (5, 6), elements=st.integers(0, count)),
            arrays(np.int32, (5, 6), elements=st.integers(0, 3)),
        )
    )
)
def test_one_each_is_the_pairwise_definition(case: tuple[int, np.ndarray, np.ndarray]) -> None:
    # Each of the outer labels 1..count holds exactly one inner label, and each
    # inner label lies in exactly one outer label (0, outside every one, included).
    count, outer, inner = case
    pairs = {(i, o) for i, o in zip(inner.flat, outer.flat, strict=True) if i > 0}
    inner_once = all(sum(1 for p in pairs if p[0] == i) == 1 for i, _ in pairs)
    held_once = all(sum(1 for p in pairs if p[1] == k) == 1 for k in range(1, count + 1))
    assert _one_each(outer, inner, count) == (inner_once and held_once)
