"""Piecewise cubic Hermite interpolants: one curve (:class:`Hermite`) and many evaluated at once (:class:`HermiteSet`).

The cubic on each knot interval is the standard Hermite form through the end values y_k, y_k+1 and
slopes dy_k, dy_k+1 (de Boor, *A Practical Guide to Splines*, ch. IV; the same interpolant as SciPy's
``CubicHermiteSpline``). Here with less overhead per call, because the CS wall and the conjugate-contact
candidates are evaluated piece by piece many times per design; a test checks the set against its
members bit for bit. Each interval's left knot and coefficients are one column of a (5, intervals)
table, so an evaluation gathers all five for every point with one take along the columns instead of
five (a take's fixed cost is about that of gathering a hundred points, and most calls have a few
hundred), and each gathered row is contiguous for the arithmetic (gathering (intervals, 4) rows
instead costs fewer instructions in the take but as many more in arithmetic on strided columns).
"""

from __future__ import annotations

from bisect import bisect_right

import numpy as np

class Hermite:
    """Piecewise cubic Hermite y(x) through knots ``x`` (increasing) with values ``y`` and slopes ``dy``.

    The same interpolant as SciPy's CubicHermiteSpline, evaluated with a little less overhead per call
    (the wall is evaluated piece by piece, many times per design). Outside the knots it extrapolates
    the end cubics.
    """

    __slots__ = ("_x", "_c", "_inner", "_table", "_lists")

    def __init__(self, x, y, dy):
        x = np.asarray(x, dtype=float)
        h = np.diff(x)
        y0, y1, d0, d1 = y[:-1], y[1:], dy[:-1], dy[1:]
        slope = (y1 - y0) / h
        self.x = x
        # y = c0 + c1 t + c2 t^2 + c3 t^3 with t = x - x_k on interval k.
        self.c = np.stack([y0, d0, (3 * slope - 2 * d0 - d1) / h, (d0 + d1 - 2 * slope) / h**2])

    # Setting x or c (as asbuilt/modify.py does for a shifted copy) drops what is derived from them.
    x = property(lambda self: self._x, lambda self, v: self._reset("_x", v))
    c = property(lambda self: self._c, lambda self, v: self._reset("_c", v))

    def _reset(self, name, value):
        object.__setattr__(self, name, value)
        self._inner = self._table = self._lists = None

    def _prepare(self):
        # Interior knots: searchsorted on them gives the interval index already clipped to [0, n - 2].
        self._inner = np.ascontiguousarray(self._x[1:-1])
        self._table = _table(self._x[:-1], self._c)

    @classmethod
    def joined(cls, parts) -> "Hermite":
        """One piecewise cubic made of ``parts``: (Hermite, a, b) stretches in increasing order of x.

        Each stretch keeps its own cubics, re-expanded about the new knots (a Taylor shift), so the
        result evaluates exactly as the parts do, with one search instead of one per part.
        """
        xs, cs = [], []
        for h, a, b in parts:
            inner = h.x[(h.x > a) & (h.x < b)]
            knots = np.concatenate([[a], inner])
            k = np.clip(np.searchsorted(h.x, knots, side="right") - 1, 0, h.x.size - 2)
            d = knots - h.x[k]
            c0, c1, c2, c3 = h.c[:, k]
            cs.append(np.stack([c0 + d * (c1 + d * (c2 + d * c3)), c1 + d * (2 * c2 + 3 * d * c3),
                                c2 + 3 * d * c3, c3]))
            xs.append(knots)
        out = cls.__new__(cls)
        out.x = np.concatenate(xs + [[parts[-1][2]]])
        out.c = np.concatenate(cs, axis=1)
        return out

    def _scalar(self, t: float, derivative: int):
        # The same arithmetic as the array path, on Python floats: a scalar call costs a bisection.
        if self._lists is None:
            if self._table is None:
                self._prepare()
            self._lists = (self._inner.tolist(), self._x.tolist(), *self._c.tolist())
        inner, x, c0, c1, c2, c3 = self._lists
        k = bisect_right(inner, t)
        dt = t - x[k]
        if derivative == 0:
            return np.float64(c0[k] + dt * (c1[k] + dt * (c2[k] + dt * c3[k])))
        if derivative == 1:
            return np.float64(c1[k] + dt * (2 * c2[k] + 3 * dt * c3[k]))
        return np.float64(2 * c2[k] + 6 * dt * c3[k])

    def __call__(self, t, derivative: int = 0):
        if isinstance(t, float) and t == t:
            return self._scalar(t, derivative)
        t = np.asarray(t, dtype=float)
        return _cubic(self._gather(t), t, derivative)

    def _gather(self, t: np.ndarray) -> np.ndarray:
        """(5, ...) left knot and c0..c3 of each t's piece: one search, one take."""
        if self._table is None:
            self._prepare()
        return self._table.take(self._inner.searchsorted(t, side="right"), axis=1)

    def taylor(self, p) -> np.ndarray:
        """(4, n) coefficients of the cubic about each p: y, y', y''/2 there and the piece's c3 (the
        piece starting at or after p), one search for all four (the values of ``h(p)``, ``h(p, 1)``...)."""
        p = np.asarray(p, dtype=float)
        return _taylor(self._gather(p), p)

    def value_slope(self, p) -> tuple[np.ndarray, np.ndarray]:
        """(y, y') at each p, one search for both: :meth:`taylor`'s first two rows, bit for bit."""
        p = np.asarray(p, dtype=float)
        piece = self._gather(p)
        return _cubic(piece, p, 0), _cubic(piece, p, 1)


def _table(left, c) -> np.ndarray:
    """(5, intervals): each interval's left knot over its coefficients c0..c3, a column per interval."""
    table = np.empty((5, left.size))
    table[0] = left
    table[1:] = c
    return table


def _cubic(piece, t, derivative: int) -> np.ndarray:
    """The cubics of the gathered ``piece`` rows (left knot, c0..c3) at ``t``, or their derivative."""
    x0, c0, c1, c2, c3 = piece
    dt = t - x0
    if derivative == 0:
        return c0 + dt * (c1 + dt * (c2 + dt * c3))
    if derivative == 1:
        return c1 + dt * (2 * c2 + 3 * dt * c3)
    return 2 * c2 + 6 * dt * c3


def _taylor(piece, t) -> np.ndarray:
    x0, c0, c1, c2, c3 = piece
    dt = t - x0
    out = np.empty((4,) + dt.shape)
    out[0] = c0 + dt * (c1 + dt * (c2 + dt * c3))
    out[1] = c1 + dt * (2 * c2 + 3 * dt * c3)
    out[2] = 0.5 * (2 * c2 + 6 * dt * c3)
    out[3] = c3
    return out


class HermiteSet:
    """Several :class:`Hermite` curves evaluated at once: ``hs(t, member, derivative)`` is
    ``members[member](t, derivative)``.

    One search serves every member: t is located among all members' interior knots merged, and a
    table of how many of each member's knots lie below each merged one turns that into the interval
    of t in its own member, exactly as the member's own search would find it (the same interval, the
    same arithmetic, the same values).
    """

    def __init__(self, members):
        members = list(members)
        inner = [h.x[1:-1] for h in members]
        knots = np.concatenate(inner) if inner else np.empty(0)
        order = np.argsort(knots)      # ties (knots of different members) may come in any order
        self._knots = knots[order]
        owner = np.repeat(np.arange(len(members)), [k.size for k in inner])[order]
        sizes = np.array([h.x.size - 1 for h in members], dtype=np.intp)
        # _interval[g, j]: the first interval of member g plus its interior knots among the j smallest.
        interval = np.zeros((len(members), knots.size + 1), dtype=np.intp)
        interval[owner, np.arange(1, knots.size + 1)] = 1
        np.cumsum(interval, axis=1, out=interval)
        interval += np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.intp)[:, None]
        self._interval = interval.ravel()
        self._stride = knots.size + 1
        # The members' tables side by side (each row concatenated once: a table per member costs more).
        self._table = _table(np.concatenate([h.x[:-1] for h in members]),
                             np.concatenate([h.c for h in members], axis=1))

    def __call__(self, t, member, derivative: int = 0):
        t = np.asarray(t, dtype=float)
        return self.evaluate(self.interval(t, member), t, derivative)

    def interval(self, t, member) -> np.ndarray:
        """Index of the interval (among all members' intervals) that holds each t in its member."""
        return self._interval.take(np.asarray(member) * self._stride + self._knots.searchsorted(t, side="right"))

    def evaluate(self, k, t, derivative: int = 0):
        """The cubics of intervals ``k`` at ``t`` (broadcast: a column of k serves a row of t)."""
        return _cubic(self._table.take(k, axis=1), t, derivative)

    def taylor(self, t, member) -> np.ndarray:
        """:meth:`Hermite.taylor` of each t's member."""
        t = np.asarray(t, dtype=float)
        k = self.interval(t, member)
        return _taylor(self._table.take(k, axis=1), t)
