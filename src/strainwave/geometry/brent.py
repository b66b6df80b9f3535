"""Brent's bracketed root of a scalar function, in plain Python.

The same steps as SciPy's ``scipy.optimize.brentq`` (Brent 1973, "Algorithms for Minimization without
Derivatives", ch. 4, in SciPy's C form), so the roots agree with it to the last bit
(tests/test_startup.py). It lives here because importing ``scipy.optimize`` costs most of the command
line's start-up, and the design path needs nothing else from it.
"""

from __future__ import annotations

import math

#: Smallest relative tolerance that still means something in double precision (SciPy's floor too).
MIN_RTOL = 4 * 2.220446049250313e-16


def brent_root(f, a: float, b: float, xtol: float = 2e-12, rtol: float = MIN_RTOL, maxiter: int = 100) -> float:
    """A root of ``f`` in [a, b], where f(a) and f(b) differ in sign, to within xtol + rtol |x|.

    Raises ValueError when the bracket holds no sign change or the iteration does not converge in
    ``maxiter`` steps (never returns an unconverged iterate).
    """
    if xtol <= 0 or rtol < MIN_RTOL:
        raise ValueError(f"tolerances must satisfy xtol > 0 and rtol >= {MIN_RTOL:g}")
    x_pre, x_cur = float(a), float(b)
    f_pre, f_cur = float(f(x_pre)), float(f(x_cur))
    if f_pre == 0:
        return x_pre
    if f_cur == 0:
        return x_cur
    if math.copysign(1.0, f_pre) == math.copysign(1.0, f_cur):
        raise ValueError(f"f({a}) and f({b}) must have different signs")
    x_blk = f_blk = s_pre = s_cur = 0.0
    for _ in range(maxiter):
        if f_pre != 0 and f_cur != 0 and math.copysign(1.0, f_pre) != math.copysign(1.0, f_cur):
            x_blk, f_blk = x_pre, f_pre
            s_pre = s_cur = x_cur - x_pre
        if abs(f_blk) < abs(f_cur):
            # Keep the best estimate in x_cur.
            x_pre, x_cur, x_blk = x_cur, x_blk, x_cur
            f_pre, f_cur, f_blk = f_cur, f_blk, f_cur
        delta = (xtol + rtol * abs(x_cur)) / 2
        s_bis = (x_blk - x_cur) / 2
        if f_cur == 0 or abs(s_bis) < delta:
            return x_cur
        if abs(s_pre) > delta and abs(f_cur) < abs(f_pre):
            if x_pre == x_blk:
                s_try = -f_cur * (x_cur - x_pre) / (f_cur - f_pre)            # secant
            else:
                d_pre = (f_pre - f_cur) / (x_pre - x_cur)                     # inverse quadratic
                d_blk = (f_blk - f_cur) / (x_blk - x_cur)
                s_try = -f_cur * (f_blk * d_blk - f_pre * d_pre) / (d_blk * d_pre * (f_blk - f_pre))
            if 2 * abs(s_try) < min(abs(s_pre), 3 * abs(s_bis) - delta):
                s_pre, s_cur = s_cur, s_try
            else:
                s_pre = s_cur = s_bis
        else:
            s_pre = s_cur = s_bis
        x_pre, f_pre = x_cur, f_cur
        x_cur += s_cur if abs(s_cur) > delta else math.copysign(delta, s_bis)
        f_cur = float(f(x_cur))
    raise ValueError(f"Brent's method did not converge in {maxiter} iterations on [{a}, {b}]")
