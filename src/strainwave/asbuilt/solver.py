"""The fixed-CS solver: where each FS tooth's flanks close on the CS as the output turns.

The tooth's pose at a generator angle psi and output turn is :mod:`strainwave.asbuilt.pose`'s (frames
and symbols there and in docs/asbuilt.md). Turning the output by delta from the ideal turn theta_0
(the FS material sliding through the generator's shape, so phi changes too) closes the tooth's right
flank on the CS at delta+ > 0 and its left flank at delta- < 0; the *closing angles* are found by a
bracketed root solve of the flank's clearance (:func:`strainwave.meshing.contact.solid_clearance`,
parabola-sharpened) to 1e-13 rad, over the FS samples whose clearance has a lever arm about the CS
axis (:func:`strainwave.asbuilt.carrying.carrying_points`: a radial contact, the FS tip on the CS
root, carries no torque and stops no turn).

The left flank is solved as the right flank of the mirrored configuration, where it closes at
-delta- > 0.
"""

from __future__ import annotations

import math

import numpy as np

from strainwave.asbuilt.pose import Gear, tooth_state
from strainwave.drive.kinematics import to_cs
from strainwave.errors import ConvergenceError, GeometryError
from strainwave.meshing.contact import solid_clearance
from strainwave.meshing.roots import solve_bracketed

#: Largest output turn (rad) searched for a flank to close; beyond it the tooth is "open".
SEARCH_LIMIT = 0.01
#: Clearance (mm) at which a secant step counts as closed, and the most secant steps tried.
CONVERGED_MM = 1e-11
SECANT_STEPS = 6
#: Pairs are evaluated in chunks of about this many FS points at a time (memory).
CHUNK_POINTS = 1_500_000
#: Smallest first step (rad) of the search (:func:`_bracketed`): a clearance already nil, or tiny against
#: its slope estimate, still moves the search off its start.
SEARCH_FIRST_STEP = 1e-12
#: Doublings of the search's step that carry it from SEARCH_FIRST_STEP to SEARCH_LIMIT from any start
#: within it: every closing within SEARCH_LIMIT is bracketed; one beyond it is open (NaN).
SEARCH_DOUBLINGS = math.ceil(math.log2(2 * SEARCH_LIMIT / SEARCH_FIRST_STEP)) + 1


def sample_clearances(gear: Gear, body, psi, offset, mirror: bool, delta, window=None):
    """Clearance (mm) of every FS sample of each flank (n, k), output turned by ``delta``, with the
    samples' indices (n, k): all of them, or those of ``window``."""
    s = gear.pair.samples
    sign = -1.0 if mirror else 1.0
    state = tooth_state(gear, body + sign * delta, psi, offset, mirror).per_point()
    p = gear.pair
    if window is None:
        # Every sample: the outline broadcast over the pairs (no gathered copy of it per pair).
        points, idx = s.points[None, :, :], np.broadcast_to(np.arange(len(s.points)), (len(delta), len(s.points)))
    else:
        points, idx = np.take(s.points, window, axis=0), window
    return solid_clearance(p.wall, p.tip_theta, p.half_pitch, to_cs(points, state)), idx


def flank_clearance(gear: Gear, body, psi, offset, mirror: bool, delta, window=None, carrying=None):
    """Clearance (mm) of the right flank (left if ``mirror``) with the output turned by ``delta``.

    Returns (clearance, index of the closest FS sample). ``window``, an (n, k) array of sample
    indices per pair, limits the samples looked at (all when None); ``carrying`` (n, m) bool
    (:func:`strainwave.asbuilt.carrying.carrying_points`) leaves the other samples out: a pair with
    none in its window has an infinite clearance.
    """
    s = gear.pair.samples
    gap, idx = sample_clearances(gear, body, psi, offset, mirror, delta, window)
    if carrying is not None:
        gap = np.where(np.take_along_axis(carrying, idx, axis=1), gap, np.inf)
    k = np.argmin(gap, axis=1)
    rows = np.arange(len(delta))
    best = gap[rows, k]
    # A parabola through the closest sample and its neighbours on the same FS part (the contact
    # point lies between samples): the continuous minimum to O(spacing^4).
    n = gap.shape[1]
    km, kp = np.clip(k - 1, 0, n - 1), np.clip(k + 1, 0, n - 1)
    part = s.part[idx[rows, k]]
    same = (km != k) & (kp != k) & (s.part[idx[rows, km]] == part) & (s.part[idx[rows, kp]] == part)
    g0, g2 = gap[rows, km], gap[rows, kp]
    # Only between samples that count (a neighbour left out has no clearance to fit).
    same &= np.isfinite(g0) & np.isfinite(g2)
    g0, g2, mid = (np.where(same, g, 0.0) for g in (g0, g2, best))
    curv = g0 - 2 * mid + g2
    ok = same & (curv > 0)
    sharp = mid - (g2 - g0) ** 2 / (8 * np.where(ok, curv, 1.0))
    return np.where(ok, np.minimum(best, sharp), best), idx[rows, k]


def contact_neighbourhood(gear: Gear, body, psi, offset, mirror: bool, delta, window, rounds: int = 5,
                          count: int = 33, carrying=None, zoom: int = 9):
    """Tooth-frame points (n, count, 2) of the exact FS outline around each flank's closest point, with
    that point's FS part (index into fs.flank + (fs.tip_land,)) and parameter.

    Between the closest sample's neighbours (on its own FS part, ``window`` as in
    :func:`flank_clearance`) the outline is evaluated exactly (``gear.pair.fs``) by ``rounds`` of
    ``zoom``-point zooms, each narrowing the bracket (zoom - 1) / 2-fold (9: fourfold, 5 rounds to
    about 1 nm); the points returned span
    twice the last bracket around the best one, so that the clearance near ``delta`` is their
    smallest: smooth and kinked minima alike (the FS touching a crease of the CS wall, where two
    envelopes cross) come out to the curve's own accuracy, not a parabola's. ``carrying`` (as in
    :func:`flank_clearance`) leaves the radial samples out, of the closest and of the zoom.
    """
    s, p = gear.pair.samples, gear.pair
    segments = p.fs.flank + (p.fs.tip_land,)
    sign = -1.0 if mirror else 1.0
    gap = sample_clearances(gear, body, psi, offset, mirror, delta, window)[0]
    rows = np.arange(len(delta))
    if carrying is None:
        carrying = np.ones((len(delta), len(s.points)), dtype=bool)
    gap = np.where(np.take_along_axis(carrying, window, axis=1), gap, np.inf)
    k = window[rows, np.argmin(gap, axis=1)]
    last = len(s.points) - 1
    km, kp = np.clip(k - 1, 0, last), np.clip(k + 1, 0, last)
    before = np.where((s.part[km] == s.part[k]) & carrying[rows, km], s.u[km], s.u[k])
    after = np.where((s.part[kp] == s.part[k]) & carrying[rows, kp], s.u[kp], s.u[k])
    # A segment's parameter may run either way along the outline.
    lo, hi = np.minimum(before, after), np.maximum(before, after)
    out = np.empty((len(delta), count, 2))
    centres = np.empty(len(delta))
    for part in np.unique(s.part[k]):
        sel = np.nonzero(s.part[k] == part)[0]
        seg = segments[part]
        a, b = lo[sel], hi[sel]
        st = tooth_state(gear, body[sel] + sign * delta[sel], psi[sel], offset[sel], mirror).per_point()
        for _ in range(rounds):
            u = a[:, None] + (b - a)[:, None] * np.linspace(0.0, 1.0, zoom)[None, :]
            g = solid_clearance(p.wall, p.tip_theta, p.half_pitch, to_cs(seg.point(u), st))
            centre = u[np.arange(sel.size), np.argmin(g, axis=1)]
            step = (b - a) / (zoom - 1)
            a, b = np.maximum(centre - step, lo[sel]), np.minimum(centre + step, hi[sel])
        half = b - a
        u = np.clip(centre[:, None] + half[:, None] * np.linspace(-1.0, 1.0, count)[None, :],
                    lo[sel, None], hi[sel, None])
        out[sel] = seg.point(u)
        centres[sel] = centre
    return out, s.part[k], centres


def local_clearance(gear: Gear, body, psi, offset, mirror: bool, delta, points):
    """Smallest clearance (mm) of tooth-frame ``points`` (n, m, 2) of each flank, output turned by ``delta``."""
    p = gear.pair
    sign = -1.0 if mirror else 1.0
    state = tooth_state(gear, body + sign * delta, psi, offset, mirror).per_point()
    return np.min(solid_clearance(p.wall, p.tip_theta, p.half_pitch, to_cs(points, state)), axis=1)


def pair_chunks(n_pairs: int, n_points: int):
    """Slices of ``n_pairs`` tooth positions, each evaluating about CHUNK_POINTS FS points at once."""
    step = max(1, CHUNK_POINTS // max(n_points, 1))
    for a in range(0, n_pairs, step):
        yield slice(a, min(a + step, n_pairs))


def closing_angles(gear: Gear, body, psi, offset, mirror: bool, start, slope, window=None, carrying=None,
                   within=None):
    """Closing angle (rad, > 0 on the flank's closing side) of every pair, NaN where it stays open.

    ``start`` is a first guess (within SEARCH_LIMIT) and ``slope`` an estimate of -d(clearance)/d(delta)
    (mm/rad, the lever arm of the contact normal: :func:`strainwave.asbuilt.levers.search_slope`). The
    closing is the sign change of the clearance nearest the guess on the side the flank closes (ahead
    where it is open there, behind where it overlaps: :func:`_closings`). ``window`` (sample indices per
    pair) speeds the search; the result is then checked on every sample, and pairs whose closest sample
    lies outside the window, or that stay open in it, are solved again from their guess on all of them.
    ``carrying`` (:func:`strainwave.asbuilt.carrying.carrying_points`) leaves the radial samples out; a
    pair with none never closes (NaN). ``within`` (no ``window``; :func:`reach_window`) holds every
    carrying sample: the solve evaluates only those and finds what it finds on all of them.
    Returns (delta, index of the closest sample).
    """
    n = len(body)
    out = np.full(n, np.nan)
    closest = np.zeros(n, dtype=int)
    search = window if window is not None else within
    width = len(gear.pair.samples.points) if search is None else search.shape[1]
    for sl in pair_chunks(n, width):
        b, p, o = body[sl], psi[sl], offset[sl]
        w = None if search is None else search[sl]
        c = None if carrying is None else carrying[sl]

        def f(x, sel=slice(None)):
            return flank_clearance(gear, b[sel], p[sel], o[sel], mirror, x, None if w is None else w[sel],
                                   None if c is None else c[sel])[0]

        out[sl] = _closings(f, start[sl], slope[sl])
    ok = np.nonzero(np.isfinite(out))[0]
    g = np.full(n, np.nan)
    for sl in pair_chunks(ok.size, len(gear.pair.samples.points)):
        sel = ok[sl]
        g[sel], closest[sel] = flank_clearance(gear, body[sel], psi[sel], offset[sel], mirror, out[sel],
                                               carrying=None if carrying is None else carrying[sel])
    if window is not None:
        # A pair left open in its window may close on a sample outside it: the sample nearest at the
        # guess need not be the one that closes (a cup's rear section, 4 um open at phi 13.85 deg,
        # closes 24+ samples away at 1.03e-4 rad); and one closed in it may overlap on a sample outside
        # it, closing earlier. Those pairs are solved again from their guess as on every sample, over
        # the run of their carrying samples (most stay open: 708 of 752 on the as-built example).
        has_samples = np.ones(n, dtype=bool) if carrying is None else carrying.any(axis=1)
        redo = np.nonzero((~np.isfinite(out) & has_samples) | (np.abs(g) > 1e-9))[0]
        if redo.size:
            sub = None if carrying is None else carrying[redo]
            out[redo], closest[redo] = closing_angles(gear, body[redo], psi[redo], offset[redo], mirror, start[redo],
                                                      slope[redo], carrying=sub, within=reach_window(gear, sub))
        return out, closest
    redo = np.nonzero(np.abs(g) > 1e-9)[0]
    if redo.size:
        # The clearance jumps at the root (a kink of the CS at its tip corner, the closest FS point
        # changing): the solve converged on the jump; bisect to the sign change itself, from there.
        keep = None if carrying is None else carrying[redo]

        def f_all(x, i):
            return flank_clearance(gear, body[redo][i], psi[redo][i], offset[redo][i], mirror, x,
                                   carrying=None if keep is None else keep[i])[0]

        out[redo] = _bracketed(f_all, out[redo], g[redo], slope[redo], np.arange(redo.size), bisect=True)
        closest[redo] = flank_clearance(gear, body[redo], psi[redo], offset[redo], mirror, out[redo],
                                        carrying=keep)[1]
        if np.any(~np.isfinite(out[redo])):
            raise GeometryError("the closing-angle solve found no sign change of the clearance within "
                                f"{SEARCH_LIMIT} rad where a root had been found")
    return out, closest


def _closings(f, start, slope):
    """The closing nearest ``start`` of each pair on the side it closes, of the clearance ``f(x, sel)``.

    Secant steps from the guess (the first by the clearance over ``slope``) settle most pairs to
    CONVERGED_MM. Every turn they visit is kept: the closing taken is the first sign change from the
    guess among them, on the flank's closing side and within SEARCH_LIMIT (a secant step may cross an
    opening and settle on a later closing, and the last two turns need not be the bracket: a front
    section's flank at phi -13.85 deg, overlapping at its last turn, was sought on from there and read
    open). A converged turn stands where no visited turn before it holds the sign change; a sign change
    seen is solved in its bracket; the rest are bracketed by :func:`_bracketed` from the farthest turn
    short of the closing.
    """
    x0 = start.copy()
    f0 = f(x0)
    # A pair with no carrying sample has no clearance to close: it stays open (NaN).
    f0 = np.where(np.isfinite(f0), f0, np.nan)
    first = (x0.copy(), f0.copy())
    x1 = x0 + f0 / slope
    f1 = f0.copy()
    some = np.nonzero(np.isfinite(f0))[0]
    f1[some] = f(x1[some], some)
    seen_x, seen_f = [x0.copy(), x1.copy()], [f0.copy(), f1.copy()]
    # The flank closes where its clearance falls as the output turns on: ahead of the guess if it is
    # open there, behind it if it overlaps. A secant step to the other side has left the closing
    # (on a clearance flat at the guess: a radial touch before a contact climbs a root round).
    def astray(x):
        return ~np.isfinite(x) | (np.abs(x) > SEARCH_LIMIT) | ((x - first[0]) * first[1] < 0)

    for _ in range(SECANT_STEPS):
        live = np.nonzero((np.abs(f1) > CONVERGED_MM) & (f1 != f0) & ~astray(x1))[0]
        if not live.size:
            break
        x2 = x1[live] - f1[live] * (x1[live] - x0[live]) / (f1[live] - f0[live])
        x0[live], f0[live] = x1[live], f1[live]
        x1[live] = x2
        f1[live] = f(x2, live)
        seen_x.append(x1.copy())
        seen_f.append(f1.copy())
    # The visited turns (steps, pairs), those astray dropped, ordered by how far each lies from the guess.
    xs, fs = np.array(seen_x), np.array(seen_f)
    gone = astray(xs) | ~np.isfinite(fs)
    gone[0] = ~np.isfinite(first[1])
    ahead = np.where(gone, np.inf, np.abs(xs - first[0]))
    crossed = ~gone & (np.signbit(fs) != np.signbit(first[1]))
    cross_at = np.min(np.where(crossed, ahead, np.inf), axis=0)
    short = ~gone & ~crossed & (ahead < cross_at)
    i_open = np.argmax(np.where(short, ahead, -1.0), axis=0)
    i_shut = np.argmin(np.where(crossed, ahead, np.inf), axis=0)
    out = np.full(start.size, np.nan)
    converged = (np.abs(f1) <= CONVERGED_MM) & ~astray(x1) & (np.abs(x1 - first[0]) <= cross_at)
    out[converged] = x1[converged]
    live = np.isfinite(first[1]) & ~converged
    seen = np.nonzero(live & np.isfinite(cross_at))[0]
    if seen.size:
        out[seen] = _solve(f, xs[i_open[seen], seen], fs[i_open[seen], seen], xs[i_shut[seen], seen],
                           fs[i_shut[seen], seen], seen)
    rest = np.nonzero(live & ~np.isfinite(cross_at))[0]
    if rest.size:
        out[rest] = _bracketed(f, xs[i_open[rest], rest], fs[i_open[rest], rest], slope[rest], rest)
    return out


def reach_window(gear: Gear, carrying=None) -> np.ndarray | None:
    """(n, k) sample indices, a run of consecutive samples per pair: its carrying samples (the only
    ones whose clearance the solve takes: the others are infinite) from the first to the last, with
    their neighbours (the parabola through the closest sample and its neighbours, as on all samples).
    The solve over them finds what it finds on every sample. None (every sample) without ``carrying``;
    a pair with no carrying sample keeps one (it stays open: its clearance is infinite anyway).
    """
    if carrying is None:
        return None
    last = len(gear.pair.samples.points) - 1
    some = carrying.any(axis=1)
    lo = np.maximum(np.where(some, np.argmax(carrying, axis=1), 0) - 1, 0)
    hi = np.minimum(np.where(some, last - np.argmax(carrying[:, ::-1], axis=1), 0) + 1, last)
    width = int(np.max(hi - lo)) + 1
    # Runs of one width, shifted inside the outline where they would pass its ends (no repeated samples).
    first = np.clip(lo, 0, last + 1 - width)
    return first[:, None] + np.arange(width)[None, :]


def _bracketed(f, a, fa, slope, sel, bisect: bool = False):
    """Bracket each root from (a, f(a)) by widening steps, then close it (NaN where the clearance keeps
    its sign up to the output turn SEARCH_LIMIT: the step doubles from the clearance over the slope
    estimate, at least SEARCH_FIRST_STEP, and its last end is SEARCH_LIMIT itself, so every root within
    it is bracketed, however poor the estimate).

    ``bisect`` closes the bracket by bisection to 1e-13 rad (for a clearance that jumps at its root).
    """
    out = np.full(a.size, np.nan)
    a = a.copy()
    fa = f(a, sel) if fa is None else fa.copy()
    step = fa / slope
    step = np.where(np.abs(step) < SEARCH_FIRST_STEP, np.where(step < 0, -SEARCH_FIRST_STEP, SEARCH_FIRST_STEP), step)
    c = np.clip(a + 1.2 * step, -SEARCH_LIMIT, SEARCH_LIMIT)
    fc = f(c, sel)
    todo = np.nonzero((np.signbit(fa) == np.signbit(fc)) & (np.abs(c) < SEARCH_LIMIT))[0]
    for _ in range(SEARCH_DOUBLINGS):
        if not todo.size:
            break
        step[todo] *= 2.0
        a[todo], fa[todo] = c[todo], fc[todo]
        c[todo] = np.clip(a[todo] + step[todo], -SEARCH_LIMIT, SEARCH_LIMIT)
        fc[todo] = f(c[todo], sel[todo])
        todo = todo[(np.signbit(fa[todo]) == np.signbit(fc[todo])) & (np.abs(c[todo]) < SEARCH_LIMIT)]
    if todo.size:
        # SEARCH_DOUBLINGS reach SEARCH_LIMIT from SEARCH_FIRST_STEP: this cannot happen, and an open
        # pair must not read as "open".
        raise ConvergenceError(f"closing search: {todo.size} pairs neither bracketed nor at the search limit "
                               f"after {SEARCH_DOUBLINGS} doublings")
    ok = np.nonzero(np.signbit(fa) != np.signbit(fc))[0]        # c is within SEARCH_LIMIT (clipped)
    if ok.size:
        out[ok] = _solve(f, a[ok], fa[ok], c[ok], fc[ok], sel[ok], bisect)
    return out


def _solve(f, a, fa, c, fc, sel, bisect: bool = False):
    """The root of ``f(x, sel)`` between a and c (either order), whose clearances fa and fc differ in
    sign: to 1e-14 rad, or with ``bisect`` by bisection to 1e-13 rad, its closed end (a jump at it)."""
    lo, hi = np.minimum(a, c), np.maximum(a, c)
    flo, fhi = np.where(a < c, fa, fc), np.where(a < c, fc, fa)
    if not bisect:
        # Only the brackets still open are evaluated (indexed): a pair whose clearance jumps at its root
        # takes 50+ steps to close while its neighbours closed in a few.
        return solve_bracketed(lambda x, i: f(x, sel[i]), lo, hi, flo, fhi, iterations=100, xtol=1e-14,
                               indexed=True)
    for _ in range(200):        # 40 halvings take the search limit's 0.01 rad to 1e-13
        if np.all(hi - lo <= 1e-13):
            break
        mid = 0.5 * (lo + hi)
        fm = f(mid, sel)
        left = np.signbit(fm) == np.signbit(flo)
        lo, flo = np.where(left, mid, lo), np.where(left, fm, flo)
        hi = np.where(left, hi, mid)
    else:
        raise ConvergenceError(f"closing search: bisection left {int(np.sum(hi - lo > 1e-13))} brackets "
                               "wider than 1e-13 rad")
    return np.where(flo > 0, hi, lo)      # the closed end of the bracket
