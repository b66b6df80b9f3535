"""The band search on e_a between the edge-contact and containment cliffs, and the polish along it.

See the package doc (:mod:`strainwave.design.optimise`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from strainwave.design.files import Design
from strainwave.design.optimise.candidates import (CONVEX_OFFSET_RANGE, Outcome, band_fixable, convex_offset,
                                                   from_offset_and_shift, variables, with_rack_values)
from strainwave.errors import DesignError

# ------------------------------------------------------------------------------------ band search
def side(o: Outcome) -> str:
    """Which way e_a must move: "up" (E_A side: edge contact or E_A gap too large), "down" (E_D
    outside E_A, or meshing collapsed), "pass" (all checks), or "other" (in the band, other checks fail).
    Only for built candidates; :func:`band_search` turns back from one that cannot be built."""
    v = o.violations
    if o.passed:
        return "pass"
    if v["E_A contains E_D"] > 0 or v["meshing area"] > 0:
        return "down"
    if v["no edge contact"] > 0 or v["double-envelope gap"] > 0 or v["no interference"] > 0:
        return "up"
    return "other"


@dataclass(frozen=True)
class Step:
    """One iteration of a search, as reported."""

    iteration: int
    stage: str
    outcome: Outcome
    action: str


def band_resolution(design: Design) -> float:
    """How finely (mm of e_a) :func:`band_search` resolves the band: a tenth of the containment
    tolerance. E_D-outside grows by 0.3-0.5 um per um of e_a, so the band (E_D outside E_A by at most
    the tolerance, 5e-5 mm by default) is 0.02-0.15 um wide in e_a; this resolves the narrowest."""
    return design.analysis.containment_tolerance / 10


def _dedendum_outside(o: Outcome) -> float | None:
    """E_D outside E_A (mm) of a built candidate, None where it is not a finite number."""
    if not o.built:
        return None
    g = o.figures["gap_dedendum_outside_mm"]
    return g if math.isfinite(g) else None


def band_search(design: Design, l_a: float, e_a: float, assess_fn, record, step: float = 0.025,
                limits: tuple = (-0.1, 0.5), resolution: float | None = None, refine: int = 0,
                centre: bool = False) -> Outcome | None:
    """Find e_a (in mm; l_a fixed, rho_a from tangency) in the band where every check passes.

    ``step`` and ``limits`` are in modules, ``resolution`` in mm (default :func:`band_resolution`).
    e_a steps by ``step`` until the band is bracketed (:func:`side`: "up" below it, "down" above),
    then the bracket shrinks, alternately by regula falsi on E_D-outside (which grows linearly in
    e_a across the band: the step aims at E_D outside by half the containment tolerance) and by
    bisection (so that it halves at least every second step), until a passing e_a is found or the
    bracket is narrower than ``resolution``. Returns the passing outcome, or None when the band is
    not found at this l_a (the last outcome is in the record). With ``refine`` > 0, up to that
    many further evaluations find both ends of the passing stretch (:func:`_refine_in_band`); the
    result is then its middle (``centre``: furthest from both cliffs, what robustness asks for) or
    the best scoring passing e_a found.
    """
    m = design.rack.module
    resolution = band_resolution(design) if resolution is None else resolution
    target = 0.5 * design.analysis.containment_tolerance
    lo = hi = None          # outcomes at e_a known to need "up" (lo) and "down" (hi)
    x = e_a
    going_up = True
    secant = True
    while True:
        o = assess_fn(from_offset_and_shift(design, l_a, x))
        # A rack that cannot be built lies beyond the band in the direction we were going.
        s = side(o) if o.built else ("down" if going_up else "up")
        if s == "pass":
            if refine:
                return _refine_in_band(design, l_a, lo, o, hi, assess_fn, record, refine, centre, resolution)
            record("l_a, e_a", o, "all checks pass: stop")
            return o
        if s == "other":
            record("l_a, e_a", o, "E_A and E_D balanced, but " + o.failed_codes + " fails: next l_a")
            return None
        if s == "up":
            lo = (x, o)
        else:
            hi = (x, o)
        if lo is not None and hi is not None:
            if hi[0] - lo[0] < resolution:
                record("l_a, e_a", o, f"no passing e_a at this l_a to {resolution * 1e3:.3g} um: next l_a")
                return None
            x_next = _next_in_bracket(lo, hi, target, secant)
            secant = not secant
            action = f"narrow e_a in [{lo[0] / m:.6f}, {hi[0] / m:.6f}] m_n"
        else:
            going_up = s == "up"
            x_next = x + (step * m if going_up else -step * m)
            action = f"{'raise' if s == 'up' else 'lower'} e_a to {x_next / m:.4f} m_n"
            if not limits[0] * m <= x_next <= limits[1] * m:
                record("l_a, e_a", o, f"e_a would leave {limits[0]}-{limits[1]} m_n: next l_a")
                return None
        record("l_a, e_a", o, action)
        x = x_next


def _next_in_bracket(lo: tuple, hi: tuple, target: float, secant: bool) -> float:
    """The next e_a inside the bracket (lo, hi) of (e_a, outcome) pairs: regula falsi on E_D-outside
    towards ``target`` where both ends have a finite, increasing figure and ``secant``, else the
    midpoint; kept a tenth of the bracket inside either end."""
    (x0, o0), (x1, o1) = lo, hi
    g0, g1 = _dedendum_outside(o0), _dedendum_outside(o1)
    if secant and g0 is not None and g1 is not None and g1 > g0:
        x = x0 + (x1 - x0) * (target - g0) / (g1 - g0)
        return min(max(x, x0 + 0.1 * (x1 - x0)), x1 - 0.1 * (x1 - x0))
    return 0.5 * (x0 + x1)


def _refine_in_band(design, l_a, lo, found, hi, assess_fn, record, count, centre, resolution):
    """Both ends of the passing stretch of e_a around ``found``, then its middle.

    ``lo`` and ``hi`` are the nearest (e_a, outcome) known to fail below and above (None: not known
    yet; e_a then steps out from ``found`` by a doubling ``resolution``). Each evaluation narrows
    the wider of the two brackets (failing end, nearest passing e_a) by bisection; after ``count``
    evaluations, or when both are narrower than ``resolution``, the middle between the two bracket
    midpoints is evaluated. ``centre``: that middle is the result when it passes (the design furthest
    from both cliffs); otherwise the best scoring passing e_a found."""
    x = found.design.rack.convex_center_shift
    inner = outer = (x, found)      # lowest and highest passing (e_a, outcome) found
    best = found
    reach = {"lo": resolution, "hi": resolution}
    for _ in range(count):
        width_lo = inner[0] - lo[0] if lo is not None else math.inf
        width_hi = hi[0] - outer[0] if hi is not None else math.inf
        if max(width_lo, width_hi) < resolution:
            break
        end = "lo" if width_lo >= width_hi else "hi"
        if end == "lo":
            e = inner[0] - reach["lo"] if lo is None else 0.5 * (lo[0] + inner[0])
        else:
            e = outer[0] + reach["hi"] if hi is None else 0.5 * (outer[0] + hi[0])
        reach[end] *= 2
        o = assess_fn(from_offset_and_shift(design, l_a, e))
        if o.built and o.passed:
            if end == "lo":
                inner = (e, o)
            else:
                outer = (e, o)
            if o.score < best.score:
                best = o
            record("band", o, f"passes: look for the band's {'E_A' if end == 'lo' else 'E_D'}-side end")
        else:
            if end == "lo":
                lo = (e, o)
            else:
                hi = (e, o)
            record("band", o, "fails: back towards the band")
    if centre:
        low = inner[0] if lo is None else 0.5 * (lo[0] + inner[0])
        high = outer[0] if hi is None else 0.5 * (outer[0] + hi[0])
        mid = 0.5 * (low + high)
        o = assess_fn(from_offset_and_shift(design, l_a, mid)) if mid not in (inner[0], outer[0]) else None
        if o is not None and o.built and o.passed:
            best = o
            record("band", o, f"middle of the passing stretch ({(high - low) * 1e3:.3g} um of e_a)")
        else:
            # The middle failed (the stretch is not one interval at this resolution): the passing
            # e_a nearest it.
            best = min((inner, outer), key=lambda p: abs(p[0] - mid))[1]
    record("band", best, "chosen in the band")
    return best



POLISH_STEPS = {"pressure_angle": 0.1, "convex_offset": 0.005, "concave_ratio": 0.004, "concave_center_shift": 0.005}


def _moved(design: Design, moves: dict) -> Design:
    """``design`` with a_0, l_a, rho_f/rho_a, e_f moved by ``moves`` (units of POLISH_STEPS), e_a kept."""
    r, m = design.rack, design.rack.module
    values = {}
    if "pressure_angle" in moves:
        values["pressure_angle_deg"] = math.degrees(r.pressure_angle) + moves["pressure_angle"]
    if "concave_ratio" in moves:
        values["concave_radius"] = r.concave_radius + moves["concave_ratio"] * r.convex_radius
    if "concave_center_shift" in moves:
        values["concave_center_shift"] = r.concave_center_shift + moves["concave_center_shift"] * m
    d = with_rack_values(design, **values) if values else design
    return from_offset_and_shift(d, convex_offset(design) + moves.get("convex_offset", 0.0) * m,
                                 r.convex_center_shift)


def polish(found: Outcome, run, record, free: tuple, budget: int, count) -> Outcome:
    """Compass search along the passing band from a passing candidate, e_a re-solved at every move.

    The band is a thin shell in the rack parameters (E_D outside E_A by a fraction of a micrometre),
    so a move of the evolutionary stage almost always leaves it and that stage cannot walk along it.
    Here each free variable but e_a (l_a standing for rho_a, which follows by tangency) moves by +-its
    step, and e_f with rho_f/rho_a together: at the top of the band the meshing area is set by where
    the FS tip corner leaves the CS tip corner, so it grows as the FS tip thins, and the tip thins
    with a larger e_f or a smaller rho_f/rho_a, both of which shrink R_f; moving the two against
    each other thins the tip at about the same R_f. A move that leaves the band is brought back by a
    fine :func:`band_search` on e_a; it is kept when it passes with the search's margins and scores
    better. The steps halve when no move helps, down to 1/16, or until ``count()`` reaches ``budget``.
    """
    axes = [{n: s} for n in ("pressure_angle", "concave_ratio", "concave_center_shift") if n in free
            for s in (1, -1)]
    if "convex_radius" in free:
        axes += [{"convex_offset": 1}, {"convex_offset": -1}]
    if {"concave_ratio", "concave_center_shift"} <= set(free):
        axes += [{"concave_ratio": s, "concave_center_shift": t} for s in (1, -1) for t in (1, -1)]
    best, scale = found, 1.0
    while scale >= 1 / 16 and count() < budget:
        improved = False
        for axis in axes:
            if count() >= budget:
                return best
            moves = {n: s * scale * POLISH_STEPS[n] for n, s in axis.items()}
            o = run(_moved(best.design, moves))
            if not (o.passed and o.violation == 0) and band_fixable(o):
                o = band_search(o.design, convex_offset(o.design), o.design.rack.convex_center_shift, run,
                                record, step=0.002, refine=3) or o
            if o.passed and o.violation == 0 and o.score < best.score:
                best, improved = o, True
                record("polish", o, "move " + ", ".join(f"{n} {v:+.4g}" for n, v in moves.items()) + ": better, kept")
        if not improved:
            scale *= 0.5
    return best


#: Evaluations :func:`band_search` spends on the two ends of a passing stretch before taking its
#: middle: from a bracket of a few um to the band's resolution (a tenth of the containment tolerance)
#: on both sides.
BAND_REFINE = 16
#: Leading passing candidates centred in the band before confirmation (:func:`centred`).
CENTRED = 3


def centred(candidates: list, run, record) -> list:
    """Each passing candidate moved to the middle of its passing stretch of e_a (l_a fixed), the band's
    two ends found by :func:`band_search`'s refinement: the polish keeps moves that score better,
    which end at the band's E_A side, one cliff away from edge contact; the middle is the design
    furthest from both cliffs, the one that robustness asks for. Order and count are kept; a
    candidate whose middle does not pass stays as it is."""
    out = []
    for o in candidates:
        c = band_search(o.design, convex_offset(o.design), o.design.rack.convex_center_shift, run, record,
                        refine=BAND_REFINE, centre=True)
        out.append(c if c is not None and c.passed else o)
    return out


def seeds(design: Design) -> list[Design]:
    """Band-search starts that do not depend on the evolutionary stage: the start design's rack at the
    low end of the paper's a_0 range and of its l_a range (0.70 and 0.7125 m), rho_f/rho_a, e_a and e_f
    kept. The passing racks found on the paper's drive and the README's lie there (docs/readings.md,
    "Robustness": a smaller l_a and a_0 shorten edge contact at a given root round), and the
    evolutionary stage, chasing meshing area, ends on thin FS tips far from the band."""
    m = design.rack.module
    out = []
    for l_a in (CONVEX_OFFSET_RANGE[0], CONVEX_OFFSET_RANGE[0] + 0.0125):
        try:
            low = with_rack_values(design, pressure_angle_deg=variables(design.drive.ratio)["pressure_angle"].recommended[0])
            out.append(from_offset_and_shift(low, l_a * m, design.rack.convex_center_shift))
        except DesignError:
            pass
    return out
