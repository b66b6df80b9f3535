"""Conjugate contact's array helpers equal the one-curve-at-a-time computations they replace, bit for bit."""

import numpy as np

from strainwave.meshing.hermite import Hermite, HermiteSet
from strainwave.meshing.conjugate import _with_cuts


def test_cuts_merged_per_side_equal_each_sides_own_unique():
    rng = np.random.default_rng(7)
    sides = [np.unique(np.round(rng.uniform(0, 1, n), 3)) for n in (5, 1, 30, 12)]
    side = np.concatenate([np.full(k.size, g) for g, k in enumerate(sides)])
    extra_side = rng.integers(0, len(sides), 40)
    # Extra values: new ones, repeats of a side's cut, repeats among themselves.
    extra = np.where(rng.uniform(size=40) < 0.3, [rng.choice(sides[g]) for g in extra_side],
                     np.round(rng.uniform(0, 1, 40), 2))
    cuts, cut_side = _with_cuts(np.concatenate(sides), side, extra, extra_side)
    for g, k in enumerate(sides):
        np.testing.assert_array_equal(cuts[cut_side == g], np.unique(np.concatenate([k, extra[extra_side == g]])))
    assert np.all(np.diff(cut_side) >= 0)


def test_taylor_coefficients_equal_the_values_and_derivatives():
    rng = np.random.default_rng(3)
    members = [Hermite(np.sort(rng.uniform(-1, 1, n)), rng.normal(size=n), rng.normal(size=n)) for n in (2, 5, 17)]
    hs = HermiteSet(members)
    for g, h in enumerate(members):
        p = np.concatenate([h.x[:-1], rng.uniform(h.x[0], h.x[-1], 20)])
        expected = np.stack([h(p), h(p, 1), 0.5 * h(p, 2),
                             h.c[3, np.clip(np.searchsorted(h.x, p, side="right") - 1, 0, h.x.size - 2)]])
        np.testing.assert_array_equal(h.taylor(p), expected)
        np.testing.assert_array_equal(hs.taylor(p, np.full(p.size, g)), expected)
        # value_slope (the clearance's hot loop) is taylor's first two rows, bit for bit.
        np.testing.assert_array_equal(np.stack(h.value_slope(p)), expected[:2])
