"""The Hermite interpolants' one-take evaluation (a (5, intervals) table of left knots and coefficients)
against the per-coefficient formula it replaced, bit for bit."""

import numpy as np

from strainwave.meshing.hermite import Hermite, HermiteSet


def _reference(h, t, derivative, at=None):
    # The interval of each t (or of ``at``) as a search of all knots gives it (ties: the interval
    # starting at the knot; beyond the ends, the end intervals; NaN sorts last), each coefficient row
    # gathered on its own.
    k = np.clip(np.searchsorted(h.x, t if at is None else at, side="right") - 1, 0, h.x.size - 2)
    c0, c1, c2, c3 = (row.take(k) for row in h.c)
    dt = t - h.x.take(k)
    if derivative == 0:
        return c0 + dt * (c1 + dt * (c2 + dt * c3))
    if derivative == 1:
        return c1 + dt * (2 * c2 + 3 * dt * c3)
    return 2 * c2 + 6 * dt * c3


def _points(h, rng):
    mid = 0.5 * (h.x[:-1] + h.x[1:])
    beyond = [h.x[0] - 1.0, h.x[-1] + 1.0, -np.inf, np.inf, np.nan, -0.0]
    return np.concatenate([h.x, mid, beyond, rng.uniform(h.x[0] - 0.5, h.x[-1] + 0.5, 40)])


def test_each_point_uses_the_interval_searchsorted_finds_and_the_old_formula():
    rng = np.random.default_rng(5)
    curves = [Hermite(np.sort(rng.uniform(-1, 1, n)), rng.normal(size=n), rng.normal(size=n)) for n in (2, 3, 9, 40)]
    for h in curves:
        t = _points(h, rng)
        k = np.clip(np.searchsorted(h.x, t, side="right") - 1, 0, h.x.size - 2)
        np.testing.assert_array_equal(h._gather(t), np.vstack([h.x[:-1], h.c])[:, k])
        for derivative in (0, 1, 2):
            np.testing.assert_array_equal(h(t, derivative), _reference(h, t, derivative))
        value, slope = h.value_slope(t)
        np.testing.assert_array_equal(value, _reference(h, t, 0))
        np.testing.assert_array_equal(slope, _reference(h, t, 1))
        np.testing.assert_array_equal(h.taylor(t)[:2], np.stack([value, slope]))
        # A (rows, cols) t keeps its shape.
        np.testing.assert_array_equal(h(t[:40].reshape(8, 5)), _reference(h, t[:40], 0).reshape(8, 5))


def test_setting_x_and_c_rebuilds_the_table():
    # asbuilt/modify.py shifts a copy by assigning x and c after the original has been evaluated.
    rng = np.random.default_rng(6)
    h = Hermite(np.linspace(0.0, 1.0, 7), rng.normal(size=7), rng.normal(size=7))
    t = rng.uniform(-0.2, 1.7, 30)
    h(t)
    h.x, h.c = h.x + 0.5, 2.0 * h.c
    np.testing.assert_array_equal(h(t), _reference(h, t, 0))
    assert h(float(t[0])) == _reference(h, t[:1], 0)[0]


def test_a_set_evaluates_a_column_of_intervals_over_rows_of_points():
    # candidate_reach evaluates each pair's interval (a column of k) over its row of angles.
    rng = np.random.default_rng(7)
    members = [Hermite(np.sort(rng.uniform(-1, 1, n)), rng.normal(size=n), rng.normal(size=n)) for n in (2, 6, 11)]
    hs = HermiteSet(members)
    member = np.array([0, 2, 1, 2])
    rows = np.sort(rng.uniform(-1.2, 1.2, (4, 7)), axis=1)
    k = hs.interval(rows[:, 0], member)
    for derivative in (0, 1, 2):
        expected = [_reference(members[g], rows[i], derivative, at=rows[i, :1]) for i, g in enumerate(member)]
        np.testing.assert_array_equal(hs.evaluate(k[:, None], rows, derivative), expected)
