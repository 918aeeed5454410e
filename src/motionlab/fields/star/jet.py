"""Second-order jets: a value with its exact gradient and Hessian, carried through arithmetic.

The star-world navigation function is a deep composition (segment functions,
R-function conjunctions, switches, radial maps, the model sphere-world
function). Writing its Hessian out by hand invites sign slips; instead every
intermediate quantity is a :class:`Jet` and each operation applies the exact
rules of calculus (product rule, chain rule with ``f'`` and ``f''``),
vectorised over the points. This is forward-mode differentiation of the
formula itself: the derivatives are analytic, exact up to rounding, never
finite differences.

For a unary ``f``: ``v = f(a)``, ``g = f'(a) g_a``, ``H = f'(a) H_a + f''(a) g_a g_a^T``;
for a product: ``H = a H_b + b H_a + g_a g_b^T + g_b g_a^T``.

The components are kept as separate arrays of the points' shape (``gx, gy``;
``hxx, hxy, hyy``), which NumPy combines far faster than ``(..., 2, 2)``
blocks; ``second=False`` drops the Hessian where only the gradient is needed
(grids, line searches).

One point at a time (a descent's line search, Newton's method on ``h(q) = p``)
NumPy's cost per call outweighs the arithmetic: :class:`PointJet` is the same
first-order rules on Python floats, operation for operation, so the formulas
written once over jets (switches, radial maps, purges) run on either.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "AnyJet",
    "Jet",
    "PointJet",
    "compose",
    "compose_at",
    "coordinates",
    "point_coordinates",
    "stack_chunks",
]

FloatArray = NDArray[np.float64]
Scalar = float | FloatArray


@dataclass(slots=True, eq=False)
class Jet:
    """A scalar field at points ``(...)``: value, gradient and (optionally) Hessian components.

    Treated as immutable (no operation changes a jet in place); not declared
    frozen because a frozen dataclass's ``__init__`` sets each field through
    ``object.__setattr__``, and a deep composition makes hundreds of jets per
    evaluation.
    """

    v: FloatArray
    gx: FloatArray
    gy: FloatArray
    hxx: FloatArray | None = None
    hxy: FloatArray | None = None
    hyy: FloatArray | None = None

    @property
    def g(self) -> FloatArray:
        """The gradient, ``(..., 2)``."""
        return np.stack([self.gx, self.gy], axis=-1)

    @property
    def H(self) -> FloatArray:
        """The Hessian, ``(..., 2, 2)``."""
        assert self.hxx is not None and self.hxy is not None and self.hyy is not None
        row0 = np.stack([self.hxx, self.hxy], axis=-1)
        row1 = np.stack([self.hxy, self.hyy], axis=-1)
        return np.stack([row0, row1], axis=-2)

    def _unary(self, f0: FloatArray, f1: FloatArray, f2: FloatArray) -> Jet:
        gx, gy = f1 * self.gx, f1 * self.gy
        if self.hxx is None or self.hxy is None or self.hyy is None:
            return Jet(f0, gx, gy)
        return Jet(
            f0,
            gx,
            gy,
            f1 * self.hxx + f2 * self.gx * self.gx,
            f1 * self.hxy + f2 * self.gx * self.gy,
            f1 * self.hyy + f2 * self.gy * self.gy,
        )

    def _scaled(self, c: Scalar) -> Jet:
        if self.hxx is None or self.hxy is None or self.hyy is None:
            return Jet(self.v * c, self.gx * c, self.gy * c)
        return Jet(self.v * c, self.gx * c, self.gy * c, self.hxx * c, self.hxy * c, self.hyy * c)

    def __add__(self, other: Jet | float) -> Jet:
        if not isinstance(other, Jet):
            return Jet(self.v + other, self.gx, self.gy, self.hxx, self.hxy, self.hyy)
        if self.hxx is None or other.hxx is None:
            return Jet(self.v + other.v, self.gx + other.gx, self.gy + other.gy)
        assert self.hxy is not None and self.hyy is not None
        assert other.hxy is not None and other.hyy is not None
        return Jet(
            self.v + other.v,
            self.gx + other.gx,
            self.gy + other.gy,
            self.hxx + other.hxx,
            self.hxy + other.hxy,
            self.hyy + other.hyy,
        )

    __radd__ = __add__

    def __neg__(self) -> Jet:
        return self._scaled(-1.0)

    def __sub__(self, other: Jet | float) -> Jet:
        return self + (-other)

    def __rsub__(self, other: float) -> Jet:
        return (-self) + other

    def __mul__(self, other: Jet | float) -> Jet:
        if not isinstance(other, Jet):
            return self._scaled(other)
        a, b = self, other
        gx = a.v * b.gx + b.v * a.gx
        gy = a.v * b.gy + b.v * a.gy
        if a.hxx is None or b.hxx is None:
            return Jet(a.v * b.v, gx, gy)
        assert a.hxy is not None and a.hyy is not None
        assert b.hxy is not None and b.hyy is not None
        return Jet(
            a.v * b.v,
            gx,
            gy,
            a.v * b.hxx + b.v * a.hxx + 2.0 * a.gx * b.gx,
            a.v * b.hxy + b.v * a.hxy + a.gx * b.gy + a.gy * b.gx,
            a.v * b.hyy + b.v * a.hyy + 2.0 * a.gy * b.gy,
        )

    __rmul__ = __mul__

    def reciprocal(self) -> Jet:
        """``1 / a``."""
        inv = 1.0 / self.v
        return self._unary(inv, -(inv * inv), 2.0 * inv * inv * inv)

    def __truediv__(self, other: Jet | float) -> Jet:
        if isinstance(other, Jet):
            return self * other.reciprocal()
        return self._scaled(1.0 / other)

    def __rtruediv__(self, other: float) -> Jet:
        return self.reciprocal()._scaled(other)

    def square(self) -> Jet:
        """``a^2``."""
        return self._unary(self.v * self.v, 2.0 * self.v, np.full_like(self.v, 2.0))

    def sqrt(self) -> Jet:
        """``sqrt(a)`` (``a > 0`` for finite derivatives)."""
        s = np.sqrt(self.v)
        half = 0.5 / s
        return self._unary(s, half, -half / (2.0 * self.v))

    def take(self, k: int) -> Jet:
        """Component ``k`` of a jet over points ``(..., K)``."""

        def pick(a: FloatArray | None) -> FloatArray | None:
            return None if a is None else a[..., k]

        return Jet(
            self.v[..., k],
            self.gx[..., k],
            self.gy[..., k],
            pick(self.hxx),
            pick(self.hxy),
            pick(self.hyy),
        )

    def where(self, mask: NDArray[np.bool_], other: Jet) -> Jet:
        """``self`` where ``mask``, else ``other``."""

        def pick(a: FloatArray | None, b: FloatArray | None) -> FloatArray | None:
            return None if a is None or b is None else np.where(mask, a, b)

        return Jet(
            np.where(mask, self.v, other.v),
            np.where(mask, self.gx, other.gx),
            np.where(mask, self.gy, other.gy),
            pick(self.hxx, other.hxx),
            pick(self.hxy, other.hxy),
            pick(self.hyy, other.hyy),
        )


class PointJet:
    """A scalar field at one point: value and gradient as Python floats.

    :class:`Jet`'s first-order rules, each written with the same floating-point
    operations in the same order (so a formula gives the same numbers on either),
    without NumPy's per-call cost. Immutable by convention, like :class:`Jet`.
    """

    __slots__ = ("gx", "gy", "v")

    def __init__(self, v: float, gx: float, gy: float) -> None:
        self.v = v
        self.gx = gx
        self.gy = gy

    def _unary(self, f0: float, f1: float) -> PointJet:
        return PointJet(f0, f1 * self.gx, f1 * self.gy)

    def _scaled(self, c: float) -> PointJet:
        return PointJet(self.v * c, self.gx * c, self.gy * c)

    def __add__(self, other: PointJet | float) -> PointJet:
        if not isinstance(other, PointJet):
            return PointJet(self.v + other, self.gx, self.gy)
        return PointJet(self.v + other.v, self.gx + other.gx, self.gy + other.gy)

    __radd__ = __add__

    def __neg__(self) -> PointJet:
        return self._scaled(-1.0)

    def __sub__(self, other: PointJet | float) -> PointJet:
        return self + (-other)

    def __rsub__(self, other: float) -> PointJet:
        return (-self) + other

    def __mul__(self, other: PointJet | float) -> PointJet:
        if not isinstance(other, PointJet):
            return self._scaled(other)
        a, b = self, other
        return PointJet(a.v * b.v, a.v * b.gx + b.v * a.gx, a.v * b.gy + b.v * a.gy)

    __rmul__ = __mul__

    def reciprocal(self) -> PointJet:
        """``1 / a`` (``inf`` or NaN at 0, as NumPy gives)."""
        inv = 1.0 / self.v if self.v != 0.0 else math.copysign(math.inf, self.v)
        return self._unary(inv, -(inv * inv))

    def __truediv__(self, other: PointJet | float) -> PointJet:
        if isinstance(other, PointJet):
            return self * other.reciprocal()
        return self._scaled(1.0 / other)

    def __rtruediv__(self, other: float) -> PointJet:
        return self.reciprocal()._scaled(other)

    def square(self) -> PointJet:
        """``a^2``."""
        return self._unary(self.v * self.v, 2.0 * self.v)

    def sqrt(self) -> PointJet:
        """``sqrt(a)`` (NaN below 0)."""
        s = math.sqrt(self.v) if self.v >= 0.0 else math.nan
        half = 0.5 / s if s != 0.0 else math.inf
        return self._unary(s, half)


# A formula written once over jets runs on arrays of points or on one point.
AnyJet = TypeVar("AnyJet", Jet, PointJet)


def point_coordinates(x: float, y: float) -> tuple[PointJet, PointJet]:
    """The coordinate fields ``x`` and ``y`` at the one point ``(x, y)``."""
    return PointJet(float(x), 1.0, 0.0), PointJet(float(y), 0.0, 1.0)


def compose_at(
    outer: tuple[PointJet, PointJet], inner: tuple[PointJet, PointJet]
) -> tuple[PointJet, PointJet]:
    """:func:`compose` at one point, first order: ``D(G o F) = DG DF``."""
    fx, fy = inner
    gx_, gy_ = outer
    return (
        PointJet(gx_.v, gx_.gx * fx.gx + gx_.gy * fy.gx, gx_.gx * fx.gy + gx_.gy * fy.gy),
        PointJet(gy_.v, gy_.gx * fx.gx + gy_.gy * fy.gx, gy_.gx * fx.gy + gy_.gy * fy.gy),
    )


def _joined(parts: list[FloatArray | None], shape: tuple[int, ...]) -> FloatArray | None:
    if any(p is None for p in parts):
        return None
    return np.concatenate(parts).reshape(shape)  # type: ignore[arg-type]


def stack_chunks(chunks: list[Jet], shape: tuple[int, ...]) -> Jet:
    """One jet of points ``shape`` from jets over consecutive flat chunks of them."""
    return Jet(
        np.concatenate([c.v for c in chunks]).reshape(shape),
        np.concatenate([c.gx for c in chunks]).reshape(shape),
        np.concatenate([c.gy for c in chunks]).reshape(shape),
        _joined([c.hxx for c in chunks], shape),
        _joined([c.hxy for c in chunks], shape),
        _joined([c.hyy for c in chunks], shape),
    )


def coordinates(points: FloatArray, second: bool = True) -> tuple[Jet, Jet]:
    """The coordinate fields ``x`` and ``y`` at ``points (..., 2)``."""
    shape = points.shape[:-1]
    one, zero = np.ones(shape), np.zeros(shape)
    h = (zero, zero, zero) if second else (None, None, None)
    return (
        Jet(np.array(points[..., 0], dtype=float), one, zero, *h),
        Jet(np.array(points[..., 1], dtype=float), zero, one, *h),
    )


def compose(outer: tuple[Jet, Jet], inner: tuple[Jet, Jet]) -> tuple[Jet, Jet]:
    """The jets of ``G o F`` from ``G``'s jets at ``p = F(q)`` (w.r.t. ``p``) and ``F``'s
    (w.r.t. ``q``): ``D(G o F) = DG DF`` and
    ``Hess (G_k o F) = DF^T Hess G_k DF + sum_m (dG_k / dp_m) Hess F_m``."""
    fx, fy = inner
    out = []
    for g in outer:
        gx = g.gx * fx.gx + g.gy * fy.gx
        gy = g.gx * fx.gy + g.gy * fy.gy
        if g.hxx is None or fx.hxx is None or fy.hxx is None:
            out.append(Jet(g.v, gx, gy))
            continue
        assert g.hxy is not None and g.hyy is not None
        assert fx.hxy is not None and fx.hyy is not None
        assert fy.hxy is not None and fy.hyy is not None
        a, b, c, d = fx.gx, fx.gy, fy.gx, fy.gy  # DF = [[a, b], [c, d]]
        hxx = a * a * g.hxx + 2.0 * a * c * g.hxy + c * c * g.hyy
        hxy = a * b * g.hxx + (a * d + c * b) * g.hxy + c * d * g.hyy
        hyy = b * b * g.hxx + 2.0 * b * d * g.hxy + d * d * g.hyy
        out.append(
            Jet(
                g.v,
                gx,
                gy,
                hxx + g.gx * fx.hxx + g.gy * fy.hxx,
                hxy + g.gx * fx.hxy + g.gy * fy.hxy,
                hyy + g.gx * fx.hyy + g.gy * fy.hyy,
            )
        )
    return out[0], out[1]
