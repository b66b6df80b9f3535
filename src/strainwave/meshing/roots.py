"""Safeguarded root solvers used by every exact figure (no equations of the paper; numerics only).

:func:`solve_bracketed` finds a root of a scalar function in each of many brackets at once: the
Anderson-Bjorck variant of regula falsi (superlinear on smooth functions, no derivative needed: the
four-force ring's d3w jumps at beta) with a bisection step whenever the last two steps failed to halve
the bracket, so the bracket shrinks by at least half every two evaluations whatever the function
(flat then linear, kinked, noisy). It returns a point of a bracket no wider than
``xtol * (1 + |x|)`` around a sign change, or raises :class:`ConvergenceError`; it never returns an
unconverged iterate.

:func:`maximise_bracketed` is a golden-section search for the largest value of a function that is
unimodal on each bracket; it is used to refine sampled extremes (smallest clearance, fold of an
envelope) to the exact one.
"""

from __future__ import annotations

import math

import numpy as np

from strainwave.errors import ConvergenceError

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


def shifted_grid(lo: float, hi: float, count: int, shift: float = 0.0) -> np.ndarray:
    """``count`` nodes from lo to hi, the interior ones moved by ``shift`` steps (|shift| < 1/2).

    Grid-independence tests move every grid this way: a figure that changes is a sampled figure.
    """
    grid = np.linspace(lo, hi, count)
    if shift and count > 2:
        grid[1:-1] += shift * (hi - lo) / (count - 1)
    return grid


def bisection_budget(width, xtol: float) -> int:
    """Iterations that guarantee convergence: at most two per halving (three allowed) from ``width`` down to ``xtol``, plus slack."""
    width = np.asarray(width)
    w = float(width.max()) if width.size else 0.0
    return 3 * max(1, int(math.ceil(math.log2(max(w, xtol) / xtol)))) + 10


def solve_bracketed(func, lo, hi, f_lo, f_hi, xtol: float = 1e-13, iterations: int | None = None,
                    indexed: bool = False):
    """Roots of ``func`` in every bracket [lo, hi] (arrays, f_lo * f_hi <= 0) at once.

    ``func`` maps an array of abscissae (one per bracket) to the function values there; with
    ``indexed`` it is called as ``func(x, index)`` with only the brackets still open (their indices),
    which saves the work on converged ones. Converged when each bracket is no wider than
    ``xtol * (1 + |x|)`` or the function is exactly zero. Raises :class:`ConvergenceError` if a bracket
    holds no sign change, the function returns NaN, or the iteration budget (by default enough for
    pure bisection, see :func:`bisection_budget`) runs out.
    """
    a = np.array(lo, dtype=float, copy=True)
    b = np.array(hi, dtype=float, copy=True)
    fa = np.array(f_lo, dtype=float, copy=True)
    fb = np.array(f_hi, dtype=float, copy=True)
    if a.size == 0:
        return a
    if (np.isnan(fa) | np.isnan(fb)).any():
        raise ConvergenceError("solve_bracketed: NaN function value at a bracket end")
    if (np.sign(fa) * np.sign(fb) > 0).any():
        raise ConvergenceError("solve_bracketed: a bracket holds no sign change")
    # A root at a bracket end is kept there.
    out = np.where(fa == 0, a, b)
    if iterations is None:
        iterations = bisection_budget(np.abs(b - a), xtol)
    # The open brackets are kept packed (k: their indices); a bracket leaves them when it closes, with
    # its answer written to ``out``. Anderson-Bjorck moves on modified end values (GA, GB); the true
    # ones (FA, FB) keep the bracket.
    a, b, fa, fb = a.reshape(-1), b.reshape(-1), fa.reshape(-1), fb.reshape(-1)
    k = np.flatnonzero((fa != 0) & (fb != 0))
    A, B, FA, FB = a[k], b[k], fa[k], fb[k]
    GA, GB = FA.copy(), FB.copy()
    back1, back2 = np.abs(B - A), np.full(k.shape, np.inf)      # widths one and two steps ago
    shape = out.shape
    out = out.reshape(-1)
    for it in range(iterations + 1):
        width = np.abs(B - A)
        sum_ab = A + B
        closed = width <= xtol * (1.0 + np.abs(0.5 * sum_ab))
        if closed.any():
            # Converged: the bracket end with the smaller |f|.
            out[k[closed]] = np.where(np.abs(FA[closed]) < np.abs(FB[closed]), A[closed], B[closed])
            keep = ~closed
            k, A, B, FA, FB, GA, GB = k[keep], A[keep], B[keep], FA[keep], FB[keep], GA[keep], GB[keep]
            width, back1, back2, sum_ab = width[keep], back1[keep], back2[keep], sum_ab[keep]
        if not k.size:
            break
        if it == iterations:
            raise ConvergenceError(f"solve_bracketed: {k.size} brackets not converged after {iterations} "
                                   f"iterations (widest {float(width.max()):.3g})")
        # A zero denominator gives no finite secant step: that bracket is bisected below.
        with np.errstate(divide="ignore", invalid="ignore"):
            c = (A * GB - B * GA) / (GB - GA)
        # Bisect where the secant step is undefined or the last two steps did not halve the bracket.
        # A secant step closer than the tolerance to an end (or past it, by rounding) is moved to the
        # tolerance inside (as in Brent's method): next to the root it lands just across it and closes
        # the bracket instead of creeping up on one side.
        tol_x = 0.5 * xtol * (1.0 + np.abs(B))
        bisect = ~np.isfinite(c) | (width > 0.5 * back2) | (width <= 2 * tol_x)
        inside = np.minimum(np.maximum(c, np.minimum(A, B) + tol_x), np.maximum(A, B) - tol_x)
        c = np.where(bisect, 0.5 * sum_ab, inside)
        if indexed:
            fc = np.asarray(func(c, k), dtype=float)
        else:
            full = out.copy()
            full[k] = c
            fc = np.asarray(func(full.reshape(shape)), dtype=float).reshape(-1)[k]
        if np.isnan(fc).any():
            raise ConvergenceError("solve_bracketed: the function returned NaN inside a bracket")
        # The new bracket is (kept end, c). If c is on b's side, a is kept and its modified value is
        # shrunk by 1 - f(c)/f(b) (Anderson-Bjorck; Illinois would halve it); otherwise b is kept.
        keep_a = np.signbit(fc) == np.signbit(FB)
        m = 1.0 - fc / FB           # FB is never 0: a bracket whose f(c) is 0 leaves the open ones
        m = np.where((m > 0) & np.isfinite(m), m, 0.5)
        A, FA, GA = (np.where(keep_a, A, B), np.where(keep_a, FA, FB),
                     np.where(keep_a, np.where(bisect, GA, m * GA), GB))
        B, FB, GB = c, fc, fc
        back2, back1 = back1, width
        hit = fc == 0
        if hit.any():
            # An exact zero: that is the root.
            out[k[hit]] = c[hit]
            keep = ~hit
            k, A, B, FA, FB, GA, GB = k[keep], A[keep], B[keep], FA[keep], FB[keep], GA[keep], GB[keep]
            back1, back2 = back1[keep], back2[keep]
            if not k.size:
                break
    return out.reshape(shape)


def maximise_zoom(func, lo, hi, points: int = 17, rounds: int = 3, ftol: float | None = None,
                  floor=None, rise: float = 2.0) -> tuple[np.ndarray, np.ndarray]:
    """Largest ``func`` on each bracket [lo[i], hi[i]] by ``rounds`` of ``points`` samples, each round
    zooming in on the two cells around the bracket's best sample (a kinked or flat maximum is bracketed
    as well as a smooth one): (x, f(x)), one per bracket. ``func(x, rows)`` maps the samples of the
    brackets ``rows`` (indices), an array (len(rows), points), to their values at once, so several
    extremes share each call. The bracket shrinks by (points - 1) / 2 per round, so it cannot fail to
    finish.

    ``ftol``: a bracket whose best sample's neighbours (one, at a bracket end) lie within ``ftol``
    below it after a round is flat there and stops (its best sample is the answer: every x of those two cells reaches the
    maximum to within about ``ftol``, which is all the zoom could still resolve); the others zoom on
    exactly as without ``ftol``.

    ``floor`` (one per bracket): a bracket whose maximum cannot reach its floor stops after the round
    that shows it, and returns its best sample (below the floor): for a caller that wants only the
    maxima above it (the largest of several brackets, the floor the best found so far). Cannot reach:
    a curve smooth or kinked between samples passes its best sample by at most ``rise`` times the
    larger drop to a neighbour sample (a parabola by a quarter of it, a kink by half), and that reach
    lies below the floor. A NaN neighbour (the curve unknown there) reaches anything. The others zoom
    on exactly as without ``floor``.
    """
    lo, hi = np.atleast_1d(np.asarray(lo, dtype=float)), np.atleast_1d(np.asarray(hi, dtype=float))
    best_x, best_f = lo.copy(), np.full(lo.size, -math.inf)
    rows = np.arange(lo.size)
    for _ in range(rounds):
        x = np.linspace(lo, hi, points, axis=-1)
        f = np.asarray(func(x, rows), dtype=float).reshape(x.shape)
        at = np.arange(rows.size)
        k = np.argmax(np.where(np.isnan(f), -np.inf, f), axis=1)
        better = f[at, k] > best_f[rows]
        best_x[rows] = np.where(better, x[at, k], best_x[rows])
        best_f[rows] = np.where(better, f[at, k], best_f[rows])
        before, after = np.maximum(k - 1, 0), np.minimum(k + 1, points - 1)
        lo, hi = x[at, before], x[at, after]
        stop = np.zeros(rows.size, dtype=bool)
        if ftol is not None:
            # The neighbours (one at a bracket end) within ftol; a NaN one compares False: not flat.
            stop |= f[at, k] - np.minimum(f[at, before], f[at, after]) <= ftol
        if floor is not None:
            drop = np.maximum(f[at, k] - f[at, before], f[at, k] - f[at, after])
            stop |= f[at, k] + rise * drop < np.asarray(floor, dtype=float)[rows]
        if stop.any():
            rows, lo, hi = rows[~stop], lo[~stop], hi[~stop]
            if not rows.size:
                break
    return best_x, best_f


def _pick(condition, x, y):
    return x if condition else y


def maximise_bracketed(func, lo, hi, xtol: float = 1e-12, iterations: int | None = None):
    """Golden-section search for the largest ``func`` on every bracket [lo, hi] at once: (x, f(x)).

    ``func`` must be unimodal on each bracket (it is used between the neighbours of a best sample).
    Converges when each bracket is no wider than ``xtol * (1 + |x|)``; the budget is fixed by the
    golden ratio, so it cannot fail to converge. The best of the bracket ends and the last interior
    points is returned, so a maximum at an end is found too.

    Scalar ``lo`` and ``hi`` give one search on Python floats (``func`` then takes and returns a
    scalar) and return floats: the same iterates as a one-element array's, without NumPy's cost per
    call on each of the few dozen steps.
    """
    scalar = np.ndim(lo) == 0 and np.ndim(hi) == 0
    where, every = (_pick, bool) if scalar else (np.where, np.all)
    value = float if scalar else (lambda v: np.asarray(v, dtype=float))
    if scalar:
        a, b = float(lo), float(hi)
    else:
        a, b = np.array(lo, dtype=float, copy=True), np.array(hi, dtype=float, copy=True)
    if iterations is None:
        w = float(np.max(abs(b - a))) if np.size(a) else 0.0
        iterations = max(1, int(math.ceil(math.log(max(w, xtol) / xtol) / -math.log(_GOLDEN)))) + 2
    x1 = b - _GOLDEN * (b - a)
    x2 = a + _GOLDEN * (b - a)
    f1, f2 = value(func(x1)), value(func(x2))
    for _ in range(iterations):
        if every(abs(b - a) <= xtol * (1.0 + abs(a))):
            break
        left = f1 >= f2                     # the maximum lies in [a, x2]: x1 becomes the new x2
        a = where(left, a, x1)
        b = where(left, x2, b)
        x_new = where(left, b - _GOLDEN * (b - a), a + _GOLDEN * (b - a))
        f_new = value(func(x_new))
        x1, x2, f1, f2 = (where(left, x_new, x2), where(left, x1, x_new),
                          where(left, f_new, f2), where(left, f1, f_new))
    if scalar:
        # The first of the largest, a NaN counted as -inf (as np.argmax below).
        xs = (float(lo), float(hi), x1, x2)
        fs = (value(func(xs[0])), value(func(xs[1])), f1, f2)
        k = max(range(4), key=lambda i: -math.inf if math.isnan(fs[i]) else fs[i])
        return xs[k], fs[k]
    xs = np.stack([np.asarray(lo, float), np.asarray(hi, float), x1, x2])
    fs = np.stack([np.asarray(func(xs[0]), float), np.asarray(func(xs[1]), float), f1, f2])
    k = np.argmax(np.where(np.isnan(fs), -np.inf, fs), axis=0)
    cols = np.arange(xs.shape[1])
    return xs[k, cols], fs[k, cols]
