"""The safeguarded solvers on functions that defeat plain regula falsi: flat then linear, kinked, noisy."""

import math

import numpy as np
import pytest

from strainwave.errors import ConvergenceError
from strainwave.meshing.roots import maximise_bracketed, maximise_zoom, solve_bracketed


def _solve(f, lo, hi, xtol=1e-12):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return solve_bracketed(f, lo, hi, f(lo), f(hi), xtol=xtol)


def flat_then_linear(x):
    # The issue's failure shape: a clearance flat at -1e-3 that turns linear at 0.7.
    return np.where(x < 0.7, -1e-3, -1e-3 + 5.0 * (x - 0.7))


def kinked(x):
    return np.where(x < 0.3, 1e3 * (x - 0.3) - 1e-9, 1e-6 * (x - 0.3) - 1e-9)


def noisy(x):
    # A root at 0.4 under deterministic noise of 1e-12 (rounding-like; the sign flips only near 0.4).
    return (x - 0.4) * 1e-3 + 1e-12 * np.sin(1e7 * x)


@pytest.mark.parametrize("f, root, tol", [
    (flat_then_linear, 0.7 + 1e-3 / 5.0, 1e-11),
    (kinked, 0.3 + 1e-9 / 1e-6, 1e-11),
    (noisy, 0.4, 2e-9),            # the noise moves the sign change by up to 1e-12 / 1e-3
    (lambda x: np.sign(x - 0.123456789), 0.123456789, 1e-11),   # a jump: only the bracket can find it
    (lambda x: (x - 0.25) ** 3, 0.25, 1e-11),                    # a triple root, flat at the root
])
def test_converges_to_the_stated_tolerance_on_hard_functions(f, root, tol):
    # Many brackets at once, the root at different places within them.
    lo = np.array([0.0, -1.0, root - 1e-6, 0.1 * root, root - 0.5])
    hi = np.array([1.0, 2.0, root + 1e-3, root + 1e-9, root + 0.5])
    x = _solve(f, lo, hi)
    assert np.all(np.abs(x - root) <= tol)


def test_the_issue_case_regula_falsi_stalled_on():
    # Anderson-Bjorck alone, 30 iterations, returned its last iterate near 0.63 on this kind of shape.
    x = _solve(lambda z: np.where(z < 0.62, -2e-5, -2e-5 + 0.03 * (z - 0.62)), [0.0], [1.0])
    assert x[0] == pytest.approx(0.62 + 2e-5 / 0.03, abs=1e-11)


def test_raises_instead_of_returning_an_unconverged_value():
    with pytest.raises(ConvergenceError):
        solve_bracketed(lambda z: np.exp(z) - 1.5, np.array([0.0]), np.array([1.0]), np.array([-0.5]),
                        np.array([math.e - 1.5]), xtol=1e-14, iterations=2)
    with pytest.raises(ConvergenceError):       # no sign change
        _solve(lambda z: z + 2.0, [0.0], [1.0])
    with pytest.raises(ConvergenceError):       # NaN inside the bracket
        _solve(lambda z: np.where(np.abs(z - 0.5) < 0.3, np.nan, z - 0.5), [0.0], [1.0])


def test_root_at_an_end_is_kept():
    x = _solve(lambda z: z - 1.0, [0.0, 1.0], [1.0, 2.0])
    assert np.all(x == 1.0)


def test_golden_section_finds_the_maximum_in_the_bracket_or_at_its_end():
    x, f = maximise_bracketed(lambda z: -np.abs(z - 0.3) - (z - 0.3) ** 2, np.array([0.0, 0.5]),
                              np.array([1.0, 0.9]))
    assert x[0] == pytest.approx(0.3, abs=1e-9) and f[0] == pytest.approx(0.0, abs=1e-9)
    assert x[1] == 0.5                          # monotone on [0.5, 0.9]: the end
    assert math.isfinite(f[1])


def test_zoom_over_several_brackets_is_each_bracket_zoomed_alone():
    # A smooth peak, a kinked one and one at a bracket end, zoomed together in one call per round.
    peaks = [lambda z: -(z - 0.3137) ** 2, lambda z: -np.abs(z - 1.2345), lambda z: z]
    lo, hi = np.array([0.0, 1.0, 2.0]), np.array([0.5, 1.5, 2.5])
    calls = []

    def together(z, rows):
        calls.append(z.shape)
        return np.stack([peaks[i](row) for i, row in zip(rows, z)])

    x, f = maximise_zoom(together, lo, hi)
    assert calls == [(3, 17)] * 3
    for i, peak in enumerate(peaks):
        xi, fi = maximise_zoom(lambda z, rows: peak(z[0]), lo[i], hi[i])
        assert (x[i], f[i]) == (xi[0], fi[0])
    # 17 samples, three rounds: the bracket is 0.5 / 512 wide at the end, around the peak.
    assert abs(x[0] - 0.3137) <= 0.5 / 512 and abs(x[1] - 1.2345) <= 0.5 / 512 and x[2] == 2.5


def test_zoom_stops_where_flat_and_zooms_on_elsewhere():
    # A plateau (flat to 1e-14 with noise), a smooth peak and a slope up to a bracket end: with ftol
    # only the flat bracket stops after the first round; the others zoom on exactly as without it.
    rng = np.random.default_rng(3)
    noise = rng.uniform(-1e-14, 1e-14, 10_000)
    peaks = [lambda z: noise[(np.abs(z) * 1e4).astype(int) % noise.size],
             lambda z: -(z - 1.3137) ** 2,
             lambda z: z * 1e-3]
    lo, hi = np.array([0.0, 1.0, 2.0]), np.array([0.5, 1.5, 2.5])
    calls = []

    def together(z, rows):
        calls.append(tuple(rows))
        return np.stack([peaks[i](row) for i, row in zip(rows, z)])

    x, f = maximise_zoom(together, lo, hi, ftol=1e-12)
    assert calls == [(0, 1, 2), (1, 2), (1, 2)]
    assert f[0] == max(peaks[0](np.linspace(0.0, 0.5, 17)))         # the plateau's best first sample
    for i in (1, 2):
        xs, fs = maximise_zoom(lambda z, rows: peaks[i](z[0]), lo[i], hi[i])
        assert (x[i], f[i]) == (xs[0], fs[0])
    assert x[2] == 2.5



def test_maximise_zoom_stops_a_bracket_that_cannot_reach_its_floor():
    """With floors, a bracket whose best sample plus RISE times its drop to a neighbour lies below its
    floor stops after that round and returns its best sample; a bracket that can reach its floor zooms
    on exactly as without floors, and a NaN neighbour (the curve unknown there) stops nothing."""
    peaks = [lambda z: -(z - 0.2) ** 2,                 # peak 0 at 0.2: below a floor of 0.01
             lambda z: 0.02 - (z - 1.3137) ** 2,        # peak 0.02: above it
             lambda z: np.where(z < 2.3, np.nan, -(z - 2.31) ** 2)]     # below it, NaN beside its first best
    lo, hi = np.array([0.0, 1.0, 2.0]), np.array([0.5, 1.5, 2.5])
    calls = []

    def together(z, rows):
        calls.append(tuple(int(r) for r in rows))
        return np.stack([peaks[i](row) for i, row in zip(rows, z)])

    x, f = maximise_zoom(together, lo, hi, floor=np.full(3, 0.01), rise=2.0)
    # Bracket 0 after round 1: best -1.6e-4 (0.1875), drop 1.76e-3 to 0.15625: reach 3.4e-3 < 0.01. Bracket
    # 2: its best's neighbour 2.28125 is NaN in round 1, none is in round 2.
    assert calls == [(0, 1, 2), (1, 2), (1,)]
    assert f[0] == peaks[0](np.linspace(0.0, 0.5, 17)).max() < 0.01
    xs, fs = maximise_zoom(lambda z, rows: peaks[1](z[0]), lo[1], hi[1])
    assert (x[1], f[1]) == (xs[0], fs[0])
    xs, fs = maximise_zoom(lambda z, rows: peaks[2](z[0]), lo[2], hi[2], rounds=2)
    assert (x[2], f[2]) == (xs[0], fs[0]) and f[2] < 0.01
    # A floor of -inf stops nothing.
    assert maximise_zoom(together, lo, hi, floor=np.full(3, -np.inf))[1].tolist() == \
        maximise_zoom(together, lo, hi)[1].tolist()


def test_maximise_bracketed_on_floats_takes_a_one_element_arrays_iterates():
    """Scalar brackets run the golden-section search on Python floats (corner_wall_distance's): the
    same x and f, bit for bit, as the same bracket given as a one-element array, a NaN value included."""
    rng = np.random.default_rng(3)
    for _ in range(200):
        centre, width = rng.uniform(-2, 2), rng.uniform(1e-6, 1.0)

        def f(x, centre=centre):
            # The same arithmetic on a float and on an array (a float's ** 2 is pow, an array's x * x).
            d = x - centre
            return -d * d + 0.1 * np.cos(7 * x)

        a, b = centre - rng.uniform(0, width), centre + rng.uniform(0, width)
        x, v = maximise_bracketed(f, a, b, xtol=1e-13)
        xs, vs = maximise_bracketed(f, np.array([a]), np.array([b]), xtol=1e-13)
        assert isinstance(x, float) and (x, v) == (float(xs[0]), float(vs[0]))

    def with_nan(x):
        return math.nan if x > 0.5 else -(x - 0.3) * (x - 0.3)

    assert maximise_bracketed(with_nan, 0.0, 1.0) == tuple(
        float(r[0]) for r in maximise_bracketed(np.vectorize(with_nan), np.array([0.0]), np.array([1.0])))
