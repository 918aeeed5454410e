"""Second-order jets against mpmath's derivatives, and the chain rule against direct evaluation.

Every expression is written twice: once on jets, once as a plain mpmath
formula that ``mpmath.diff`` differentiates at 30 digits. The jets' gradient
and Hessian must match it to rounding.
"""

from __future__ import annotations

from collections.abc import Callable

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.fields.star.jet import Jet, compose, coordinates, stack_chunks

from ...budget import examples

JetExpr = Callable[[Jet, Jet], Jet]
MpExpr = Callable[[mp.mpf, mp.mpf], mp.mpf]

# Each pair is one formula: on jets, and in mpmath. Together they use every
# operation of Jet: +, -, *, / with jets and floats on both sides, negation,
# reciprocal, square and sqrt.
EXPRESSIONS: dict[str, tuple[JetExpr, MpExpr]] = {
    "product": (lambda x, y: x * y * 3.0 - y, lambda x, y: 3 * x * y - y),
    "quotient": (
        lambda x, y: (x + 2.0).square() / (y.square() + 1.0),
        lambda x, y: (x + 2) ** 2 / (y**2 + 1),
    ),
    "root": (
        lambda x, y: (x.square() + y.square() + 1.0).sqrt(),
        lambda x, y: mp.sqrt(x**2 + y**2 + 1),
    ),
    "reciprocal": (
        lambda x, y: 2.0 / (x.square() + 0.5) + (y.square() + 1.0).reciprocal() + (1.0 - y),
        lambda x, y: 2 / (x**2 + mp.mpf(0.5)) + 1 / (y**2 + 1) + 1 - y,
    ),
    "nested": (
        lambda x, y: -((x * y + 4.0).sqrt() * (x - y)) / (3.0 - x * 0.25),
        lambda x, y: -(mp.sqrt(x * y + 4) * (x - y)) / (3 - x / 4),
    ),
}

coordinate = st.floats(-1.5, 1.5, allow_nan=False)


def mp_jet(f: MpExpr, x: float, y: float) -> tuple[float, list[float], list[list[float]]]:
    """Value, gradient and Hessian of ``f`` at ``(x, y)`` by mpmath at 30 digits."""
    with mp.workdps(30):

        def d(i: int, j: int) -> float:
            return float(mp.diff(f, (mp.mpf(x), mp.mpf(y)), (i, j)))

        return (
            d(0, 0),
            [d(1, 0), d(0, 1)],
            [[d(2, 0), d(1, 1)], [d(1, 1), d(0, 2)]],
        )


@pytest.mark.parametrize("name", sorted(EXPRESSIONS))
@given(x=coordinate, y=coordinate)
@settings(max_examples=examples(25), deadline=None)
def test_jets_match_mpmath(name: str, x: float, y: float) -> None:
    jet_expr, mp_expr = EXPRESSIONS[name]
    xj, yj = coordinates(np.array([[x, y]]))
    jet = jet_expr(xj, yj)
    value, grad, hess = mp_jet(mp_expr, x, y)
    scale = 1.0 + abs(value) + np.abs(grad).max() + np.abs(hess).max()
    assert jet.v[0] == pytest.approx(value, abs=1e-13 * scale)
    np.testing.assert_allclose(jet.g[0], grad, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(jet.H[0], hess, rtol=0, atol=1e-11 * scale)


@pytest.mark.parametrize("name", sorted(EXPRESSIONS))
def test_first_order_jets_drop_only_the_hessian(name: str) -> None:
    points = np.random.default_rng(3).uniform(-1.5, 1.5, (4, 5, 2))
    jet_expr, _ = EXPRESSIONS[name]
    full = jet_expr(*coordinates(points, second=True))
    first = jet_expr(*coordinates(points, second=False))
    assert first.hxx is None and first.hxy is None and first.hyy is None
    for a, b in ((full.v, first.v), (full.gx, first.gx), (full.gy, first.gy)):
        np.testing.assert_array_equal(a, b)
    assert full.H.shape == (4, 5, 2, 2) and full.g.shape == (4, 5, 2)
    np.testing.assert_array_equal(full.H[..., 0, 1], full.H[..., 1, 0])


def test_mixing_first_and_second_order_jets_gives_first_order() -> None:
    points = np.array([[0.3, -0.2], [1.0, 0.5]])
    x2, y2 = coordinates(points, second=True)
    x1, _ = coordinates(points, second=False)
    for jet in (x2 + x1, x2 * x1, x1 * y2):
        assert jet.hxx is None
    np.testing.assert_array_equal((x2 * x1).gx, 2.0 * points[:, 0])


@given(x=coordinate, y=coordinate)
@settings(max_examples=examples(25), deadline=None)
def test_compose_is_the_chain_rule(x: float, y: float) -> None:
    """``compose(G at F(q), F at q)`` equals evaluating G's formula on F's jets directly."""

    def inner(u: Jet, v: Jet) -> tuple[Jet, Jet]:
        return (u * v + 0.5 * u, (u.square() + 2.0).sqrt() - v)

    def outer(u: Jet, v: Jet) -> tuple[Jet, Jet]:
        return ((u - v).square() / (v.square() + 1.0), u * v * v)

    q = np.array([[x, y]])
    f = inner(*coordinates(q))
    p = np.stack([f[0].v, f[1].v], axis=-1)
    composed = compose(outer(*coordinates(p)), f)
    direct = outer(*f)
    for c, d in zip(composed, direct, strict=True):
        np.testing.assert_allclose(c.v, d.v, rtol=1e-14)
        np.testing.assert_allclose(c.g, d.g, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(c.H, d.H, rtol=1e-11, atol=1e-11)


def test_compose_of_first_order_jets_has_no_hessian() -> None:
    q = np.array([[0.2, 0.1]])
    f = coordinates(q, second=False)
    g = coordinates(q, second=True)
    gx, gy = compose(g, f)
    assert gx.hxx is None and gy.hxx is None
    np.testing.assert_array_equal(gx.g, [[1.0, 0.0]])


def test_take_where_and_stack_chunks_keep_every_component() -> None:
    points = np.random.default_rng(7).uniform(-1, 1, (6, 3, 2))
    x, y = coordinates(points)
    jet = x * y + x.square()

    column = jet.take(1)
    np.testing.assert_array_equal(column.v, jet.v[:, 1])
    np.testing.assert_array_equal(column.H, jet.H[:, 1])

    mask = points[..., 0] > 0
    mixed = jet.where(mask, y)
    np.testing.assert_array_equal(mixed.v, np.where(mask, jet.v, points[..., 1]))
    np.testing.assert_array_equal(mixed.hxy, np.where(mask, 1.0, 0.0))
    assert jet.where(mask, coordinates(points, second=False)[0]).hxx is None

    flat = points.reshape(-1, 2)
    chunks = [(lambda u, v: u * v + u.square())(*coordinates(c)) for c in (flat[:7], flat[7:])]
    joined = stack_chunks(chunks, (6, 3))
    for name in ("v", "gx", "gy", "hxx", "hxy", "hyy"):
        np.testing.assert_array_equal(getattr(joined, name), getattr(jet, name))
    first = [Jet(c.v, c.gx, c.gy) for c in chunks]
    assert stack_chunks(first, (6, 3)).hxx is None
