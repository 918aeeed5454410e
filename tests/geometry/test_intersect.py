"""Segment crossings, segments_enter and ray casts against shapely."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import assume, example, given
from hypothesis import strategies as st

from motionlab.geometry.distance import signed_distance
from motionlab.geometry.intersect import (
    _array_crossings,
    _round_crossings,
    first_entry,
    ray_cast,
    ray_cast_edges,
    round_segment_enters,
    segment_crossings,
    segment_enters,
    segments_enter,
    segments_enter_circles,
)
from motionlab.geometry.shapes import Circle, Outside, Polygon, Region, base_shape

from .geometry_strategies import circles, coordinate, graze_segments, point, regions

FAR = 100.0


def forbidden_geometry(region: Region, quad_segs: int = 2048, *, circumscribed: bool = False):
    """The region's forbidden set as shapely geometry.

    A disk becomes a fine polygon: inscribed (vertices on the circle) by
    default, or circumscribed (edges tangent to it), so that the two bracket
    the exact disk.
    """
    target = region.shape if isinstance(region, Outside) else region
    if isinstance(target, Circle):
        grow = 1.0 / np.cos(np.pi / (4 * quad_segs)) if circumscribed else 1.0
        geom = shapely.Point(target.center).buffer(target.radius * grow, quad_segs)
    else:
        geom = target.to_shapely()
    if isinstance(region, Outside):
        geom = shapely.box(-FAR, -FAR, FAR, FAR).difference(geom)
    return geom


def inside_length(region: Region, a, b) -> float:
    """Length of the segment inside the region, from its enter/leave crossings."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    crossings = segment_crossings(region, a, b)
    ts = [c.t for c in crossings]
    kinds = [c.kind for c in crossings]
    if signed_distance(region, a) < -1e-9:  # starts inside: no 'enter' first
        ts, kinds = [0.0, *ts], ["enter", *kinds]
    if kinds and kinds[-1] == "enter":
        ts, kinds = [*ts, 1.0], [*kinds, "leave"]
    assert kinds == ["enter", "leave"] * (len(kinds) // 2)
    return sum(ts[k + 1] - ts[k] for k in range(0, len(ts), 2)) * float(np.linalg.norm(b - a))


@given(regions, point, point)
def test_crossings_match_shapely_length(region: Region, a, b) -> None:
    line = shapely.LineString([a, b])
    # A polygonal disk cannot resolve grazing chords (a chord at depth d has
    # length ~ 2 sqrt(2 r d)), so the exact length must lie between the
    # lengths for the inscribed and the circumscribed polygon.
    lengths = [
        forbidden_geometry(region, circumscribed=c).intersection(line).length for c in (False, True)
    ]
    exact = inside_length(region, a, b)
    assert min(lengths) - 1e-9 <= exact <= max(lengths) + 1e-9


@given(regions, point, point)
def test_crossing_points_lie_on_the_boundary(region: Region, a, b) -> None:
    boundary = forbidden_geometry(region).boundary
    for c in segment_crossings(region, a, b):
        assert boundary.distance(shapely.Point(c.point)) < 1e-5
        p = np.asarray(a) + c.t * (np.asarray(b) - np.asarray(a))
        assert np.allclose(p, c.point)
    entry = first_entry(region, a, b)
    enters = [c for c in segment_crossings(region, a, b) if c.kind == "enter"]
    assert entry == (enters[0] if enters else None)


@given(
    st.lists(st.tuples(point, st.floats(0.1, 3.0)), min_size=0, max_size=6),
    st.lists(st.tuples(point, point), min_size=1, max_size=15),
    st.sampled_from([0.0, 1e-9, 1e-3]),
)
def test_segments_enter_circles_is_any_of_the_single_circle_tests(circles, segs, tol) -> None:
    a = np.array([s[0] for s in segs])
    b = np.array([s[1] for s in segs])
    centres = np.array([c for c, _ in circles]).reshape(-1, 2)
    radii = np.array([r for _, r in circles])
    # The reference: the scalar crossing construction, one circle at a time.
    expected = [
        any(segment_enters(Circle(c, r), p, q, tol=tol) for c, r in circles) for p, q in segs
    ]
    assert segments_enter_circles(centres, radii, a, b, tol=tol).tolist() == expected


@given(regions, st.lists(st.tuples(point, point), min_size=1, max_size=15))
def test_segments_enter_matches_scalar_and_shapely(region: Region, segs) -> None:
    a = np.array([s[0] for s in segs])
    b = np.array([s[1] for s in segs])
    fast = segments_enter(region, a, b)
    scalar = [segment_enters(region, p, q) for p, q in segs]
    assert fast.tolist() == scalar
    geom = forbidden_geometry(region)
    for k, (p, q) in enumerate(segs):
        length = geom.intersection(shapely.LineString([p, q])).length
        if length > 1e-4:  # clearly inside for shapely too
            assert fast[k]
        elif (
            p != q
            and not isinstance(region, (Circle, Outside))
            and not shapely.relate_pattern(shapely.LineString([p, q]), geom, "T********")
        ):
            # GEOS is exact for polygons: no interior-interior contact, no entry.
            assert not fast[k]


# Exactly representable corners and axis-parallel edges beside the random
# stars: a wedge with a reflex corner, an L, and a square with a hole.
GRAZE_REGIONS = (
    Polygon([(1, 1), (-2, -1), (0, 0), (1, 0)]),
    Outside(Polygon([(0, 0), (4, 0), (4, 1), (1, 1), (1, 4), (0, 4)])),
    Polygon([(0, 0), (2, 0), (2, 2), (0, 2)], [[(0.5, 0.5), (1.5, 0.5), (1.5, 1.5), (0.5, 1.5)]]),
    Circle((0.5, -0.25), 1.5),
    Outside(Circle((0, 0), 5)),
)


@st.composite
def grazing_batches(draw: st.DrawFn) -> tuple[Region, float, list]:
    region = draw(st.one_of(st.sampled_from(GRAZE_REGIONS), regions))
    tol = draw(st.sampled_from((1e-9, 1e-10, 1e-6)))
    segs = draw(st.lists(graze_segments(region, tol), min_size=1, max_size=12))
    return region, tol, segs


@given(grazing_batches())
# along the L's bottom edge, 8.9e-311 across: the capsule cover test divided
# by a subnormal rate (an overflow warning, an error in tests)
@example(
    (
        GRAZE_REGIONS[1],
        1e-9,
        [((0.0, 0.0), (0.0, 0.0)), ((0.0, 0.0), (8.900295434028e-311, -5e-10))],
    )
)
def test_segments_enter_and_segment_crossings_agree_on_grazes(batch) -> None:
    """One graze rule: the vectorised test and the crossings agree segment by segment.

    Segments tangent to circles or a hair off, through polygon corners, along
    edges, ending a hair inside: the cases where judging a piece by its
    middle alone went wrong. Independently of both, a segment sampled deeper
    than ``tol`` somewhere must enter.
    """
    region, tol, segs = batch
    a = np.array([s[0] for s in segs])
    b = np.array([s[1] for s in segs])
    fast = segments_enter(region, a, b, tol=tol)
    scalar = [segment_enters(region, p, q, tol=tol) for p, q in segs]
    assert fast.tolist() == scalar
    if isinstance(region, Circle):
        many = segments_enter_circles([region.center], [region.radius], a, b, tol=tol)
        assert many.tolist() == scalar
    t = np.linspace(0.0, 1.0, 2049)
    for k, (p, q) in enumerate(segs):
        pts = np.asarray(p) + t[:, None] * (np.asarray(q) - np.asarray(p))
        deepest = float(signed_distance(region, pts).min())
        # Rounding in the distance itself is a few ulps of the coordinates.
        slack = 1e-14 * (1.0 + float(np.abs(pts).max()))
        if deepest < -tol - slack:
            assert fast[k], (p, q)


ROUND_REGIONS = (
    Circle((0.5, -0.25), 1.5),
    Outside(Circle((0, 0), 5)),
    Circle((1e-3, 3.0), 0.2),
    Outside(Circle((-2.5, 1.25), 3.75)),
)
# Segment ends far off (a long m-line), tiny and subnormal (a point, or a
# direction whose square underflows).
far_or_tiny = st.one_of(
    point,
    st.tuples(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6)),
    st.tuples(st.sampled_from((0.0, 5e-324, -8.9e-311, 1e-160)), coordinate),
)


@st.composite
def round_batches(draw: st.DrawFn) -> tuple[Region, float, tuple]:
    region = draw(st.one_of(st.sampled_from(ROUND_REGIONS), circles, circles.map(Outside)))
    tol = draw(st.sampled_from((1e-9, 1e-10, 1e-6, 0.0)))
    seg = draw(
        st.one_of(
            graze_segments(region, tol or 1e-9),
            st.tuples(far_or_tiny, far_or_tiny),
            # one end on the circle's boundary, the other anywhere
            st.tuples(st.floats(0, 2 * math.pi), far_or_tiny).map(
                lambda x: (
                    tuple(
                        np.asarray(base_shape(region).center)
                        + base_shape(region).radius * np.array([math.cos(x[0]), math.sin(x[0])])
                    ),
                    x[1],
                )
            ),
        )
    )
    return region, tol, seg


@given(round_batches())
@example((Circle((0, 0), 1), 1e-9, ((-2.0, 0.0), (-1 + 1.5e-9, 0.0))))
@example((Circle((0, 0), 1), 1e-9, ((0.0, 0.0), (8.900295434028e-311, -5e-10))))
@example((Outside(Circle((0, 0), 5)), 1e-9, ((0.0, 5.0), (0.0, 5.0))))
def test_round_crossings_are_the_vectorised_crossings(batch) -> None:
    """The scalar path for disks gives the vectorised path's crossings, float for float.

    ``segment_crossings`` answers a disk (or a disk world's outside) in float
    arithmetic; the vectorised cuts and graze rule (``_cuts``,
    ``_deep_pieces``) still answer polygons and every batch. Tangent, a hair
    off, ending a hair inside, from the boundary, long, tiny and subnormal
    segments: the same ``t``, kinds and points, bit for bit.
    """
    region, tol, (p, q) = batch
    pa, pb = (float(p[0]), float(p[1])), (float(q[0]), float(q[1]))
    fast = _round_crossings(region, pa, pb, tol)
    slow = _array_crossings(region, np.array(pa), np.array(pb), tol)
    assert fast == slow
    assert segment_crossings(region, pa, pb, tol=tol) == fast


@given(round_batches())
@example((Circle((0, 0), 1), 1e-9, ((-2.0, 0.0), (-1 + 1.5e-9, 0.0))))
@example((Circle((0, 0), 1), 1e-9, ((-2.0, 1 - 0.5e-9), (2.0, 1 - 0.5e-9))))
@example((Outside(Circle((0, 0), 5)), 1e-9, ((0.0, 5.0), (0.0, 5.0 + 1.5e-9))))
def test_one_round_segment_enters_as_the_vectorised_test_says(batch) -> None:
    """``round_segment_enters`` is ``segments_enter`` of one segment, in floats, bit for bit."""
    region, tol, (p, q) = batch
    pa, pb = (float(p[0]), float(p[1])), (float(q[0]), float(q[1]))
    (vectorised,) = segments_enter(region, np.array([pa]), np.array([pb]), tol=tol)
    assert round_segment_enters(region, pa, pb, tol) == bool(vectorised)


def test_graze_rule_regressions() -> None:
    """Cases where the two tests disagreed (judging a piece by its middle only)."""
    tol = 1e-9
    square = Polygon([(0, 0), (2, 0), (2, 2), (0, 2)])
    circle = Circle((0, 0), 1)
    cases = [
        # ends 1.5 tol inside the circle: deepest at its end, not its middle
        (circle, (-2.0, 0.0), (-1 + 1.5e-9, 0.0), True),
        # ends 0.5 tol inside: a touch
        (circle, (-2.0, 0.0), (-1 + 0.5e-9, 0.0), False),
        # the wedge, then a hair above an edge (middle within tol of B -> A)
        (NOTCH, (-0.6, 1.35e-9), (5.0, -1.45e-9), True),
        # from a hair inside the left edge to 1.27e-9 inside, along it
        (
            square,
            (8.907350955128031e-10, 1.1228538412006),
            (1.266235445771463e-09, 2.710518843226951),
            True,
        ),
        (
            square,
            (-0.06459823495490147, 7.301689219834145e-10),
            (2.781788629580817, 1.3595074680849773e-09),
            True,
        ),
    ]
    for region, p, q, expected in cases:
        assert segment_enters(region, p, q, tol=tol) is expected
        assert segments_enter(region, [p], [q], tol=tol).tolist() == [expected]


def test_touches_are_not_entries() -> None:
    square = Polygon([(0, 0), (2, 0), (2, 2), (0, 2)])
    cases = [
        ((0, 0), (2, 0), False),  # along an edge
        ((-1, 0), (3, 0), False),  # along an edge, beyond both ends
        ((-1, 1), (1, 3), False),  # grazing the corner (0, 2)
        ((0, 0), (2, 2), True),  # the diagonal, vertex to vertex
        ((1, -1), (1, 3), True),
    ]
    for a, b, expected in cases:
        assert segment_enters(square, a, b) is expected
        assert segments_enter(square, [a], [b]).tolist() == [expected]
    circle = Circle((0, 0), 1)
    assert segments_enter(circle, [(-2, 1), (-2, 0.999)], [(2, 1), (2, 0.999)]).tolist() == [
        False,
        True,
    ]
    boundary = Outside(Polygon([(0, 0), (4, 0), (4, 1), (1, 1), (1, 4), (0, 4)]))
    # Across the L's reflex corner: the segment leaves the world.
    assert segments_enter(boundary, [(3, 0.5), (3, 0.5)], [(0.5, 3), (0.5, 0.5)]).tolist() == [
        True,
        False,
    ]


@given(regions, point, st.floats(0, 2 * math.pi), st.floats(0.5, 20.0))
def test_ray_cast_matches_shapely(region: Region, o, angle: float, max_range: float) -> None:
    # An origin on the boundary is itself a contact at distance 0 (the
    # documented convention, see min_t); shapely's polygonal disk cannot say so.
    assume(abs(float(signed_distance(region, o))) > 1e-6)
    direction = np.array([math.cos(angle), math.sin(angle)])
    got = float(ray_cast(region, o, direction, max_range))
    ray = shapely.LineString([o, np.asarray(o) + max_range * direction])
    hit = forbidden_geometry(region).boundary.intersection(ray)
    if hit.is_empty:
        assert got == math.inf
        return
    expected = float(shapely.distance(shapely.Point(o), hit))
    assert got == pytest.approx(expected, abs=1e-5)


def test_ray_cast_broadcasts_and_min_t() -> None:
    circle = Circle((5, 0), 1)
    origins = np.zeros((2, 3, 2))
    d = ray_cast(circle, origins, [1.0, 0.0])
    assert d.shape == (2, 3) and np.allclose(d, 4.0)
    assert float(ray_cast(circle, [0, 0], [1, 0], min_t=4.5)) == pytest.approx(6.0)
    assert float(ray_cast(circle, [0, 0], [1, 0], max_range=3.0)) == math.inf
    assert float(ray_cast(circle, [0, 0], [0, 1])) == math.inf
    # Standing on the boundary: a contact at 0 unless min_t skips it.
    assert float(ray_cast(circle, [4, 0], [-1, 0])) == 0.0
    assert float(ray_cast(circle, [4, 0], [1, 0], min_t=1e-9)) == pytest.approx(2.0)


def test_subnormal_coordinates_do_not_overflow() -> None:
    # Dividing by a subnormal determinant overflows to inf; the kernels must
    # treat that as "no crossing there" without a floating-point warning.
    square = Polygon([[0, 0], [1, 0], [1, 1], [0, 1]])
    assert segment_crossings(square, (2e-308, -1), (2e-308, 2)) == []
    assert ray_cast(square, [[2e-308, -1]], [[1e-308, 1]]).tolist() == [1.0]
    assert segments_enter(square, np.array([[2e-308, -1]]), np.array([[0.5, 2]])).tolist() == [True]


# A wedge between C -> D and C -> B, then the edge B -> A with the material above it.
NOTCH = Polygon([(1, 1), (-2, -1), (0, 0), (1, 0)])


def test_a_segment_through_a_wedge_then_a_hair_above_an_edge_enters() -> None:
    # Enters through C -> D near x = -0.5, runs up to 0.12 deep through the
    # wedge, then passes B 1.05e-9 above it (just beyond the tolerance, so B
    # is no break point) and leaves through D -> A 0.55e-9 above A: the piece
    # between the two crossings has its middle within the tolerance of B -> A.
    tol = 1e-9
    a = np.array([-0.6, 1.35e-9])
    b = np.array([5.0, -1.45e-9])
    y_at = lambda x: 1.05e-9 - 5e-10 * x  # noqa: E731
    assert y_at(0.0) > tol and 0 < y_at(0.25) < tol
    crossing = first_entry(NOTCH, a, b, tol=tol)
    assert crossing is not None
    # on C -> D: y = (2 / 3) (x + 0.5)
    assert crossing.point[0] == pytest.approx(-0.5, abs=1e-8)
    assert segment_enters(NOTCH, a, b, tol=tol)
    # the same with shapely: the segment cuts the wedge 0.1 deep
    cut = shapely.LineString([a, b]).intersection(shapely.Polygon(NOTCH.vertices))
    assert cut.length > 0.4


def test_a_segment_a_hair_above_the_edge_alone_grazes() -> None:
    # within the tolerance of B -> A all along: a touch, not an entry
    tol = 1e-9
    a, b = np.array([0.1, 0.5e-9]), np.array([0.9, 0.9e-9])
    assert first_entry(NOTCH, a, b, tol=tol) is None
    assert not segment_enters(NOTCH, a, b, tol=tol)


@pytest.mark.parametrize("max_range", [math.inf, 1.5, 0.5])
def test_ray_cast_names_the_edge_it_hits(max_range: float) -> None:
    # a 200-gon: each hit point lies on the edge named, found against shapely's exterior
    theta = 2 * math.pi * np.arange(200) / 200
    polygon = Polygon(np.c_[2 * np.cos(theta), 1.3 * np.sin(theta)])
    origin = np.array([-2.2, 0.3])
    phi = np.linspace(-1.2, 1.2, 301)
    v = np.c_[np.cos(phi), np.sin(phi)]
    t, edge = ray_cast_edges(polygon, np.broadcast_to(origin, v.shape), v, max_range)
    np.testing.assert_array_equal(
        t, ray_cast(polygon, np.broadcast_to(origin, v.shape), v, max_range)
    )
    exterior = shapely.Polygon(polygon.vertices).exterior
    hits = np.isfinite(t)
    assert hits.any() and (edge[~hits] == -1).all()
    assert (t[hits] <= max_range).all()
    vertices = np.asarray(polygon.vertices)
    for k in np.flatnonzero(hits).tolist():
        p = origin + t[k] * v[k]
        assert exterior.distance(shapely.Point(p)) <= 1e-12
        a, b = vertices[edge[k]], vertices[(edge[k] + 1) % len(vertices)]
        side = shapely.LineString([a, b])
        assert side.distance(shapely.Point(p)) <= 1e-12
