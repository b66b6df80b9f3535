"""The band search on e_a between the edge-contact and containment cliffs, and the polish along it.

See the package doc (:mod:`strainwave.design.optimise`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from strainwave.design.files import Design
from strainwave.design.optimise.candidates import (Outcome, band_fixable, convex_offset, from_offset_and_shift,
                                                   with_rack_values)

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


def band_search(design: Design, l_a: float, e_a: float, assess_fn, record, step: float = 0.025,
                limits: tuple = (-0.1, 0.5), resolution: float = 2e-4, refine: int = 0,
                centre: bool = False) -> Outcome | None:
    """Bisect e_a (in mm; l_a fixed, rho_a from tangency) for the band where every check passes.

    ``step``, ``limits`` and ``resolution`` are in modules. Returns the passing outcome, or None when
    the band is not found at this l_a (the last outcome is in the record). With ``refine`` > 0, up to
    that many further bisections look inside the band for a better score (``centre``: for the middle
    of the passing stretch found, away from both cliffs).
    """
    m = design.rack.module
    lo = hi = None          # e_a known to need "up" (lo) and "down" (hi)
    x = e_a
    going_up = True
    while True:
        o = assess_fn(from_offset_and_shift(design, l_a, x))
        # A rack that cannot be built lies beyond the band in the direction we were going.
        s = side(o) if o.built else ("down" if going_up else "up")
        if s == "pass":
            if refine and lo is not None:
                return _refine_in_band(design, l_a, lo, x, o, assess_fn, record, refine, centre)
            record("l_a, e_a", o, "all checks pass: stop")
            return o
        if s == "other":
            record("l_a, e_a", o, "E_A and E_D balanced, but " + o.failed_codes + " fails: next l_a")
            return None
        if s == "up":
            lo = x
        else:
            hi = x
        if lo is not None and hi is not None:
            if hi - lo < resolution * m:
                record("l_a, e_a", o, f"band narrower than {resolution} m_n at this l_a: next l_a")
                return None
            x_next = 0.5 * (lo + hi)
            action = f"bisect e_a in [{lo / m:.4f}, {hi / m:.4f}] m_n"
        else:
            going_up = s == "up"
            x_next = x + (step * m if going_up else -step * m)
            action = f"{'raise' if s == 'up' else 'lower'} e_a to {x_next / m:.4f} m_n"
            if not limits[0] * m <= x_next <= limits[1] * m:
                record("l_a, e_a", o, f"e_a would leave {limits[0]}-{limits[1]} m_n: next l_a")
                return None
        record("l_a, e_a", o, action)
        x = x_next


def _refine_in_band(design, l_a, lo, x, found, assess_fn, record, count, centre):
    """Bisect between the E_A-side bound ``lo`` and the passing e_a ``x`` for a better (or the middle)
    passing design: the meshing area grows towards the E_A side, and so does the risk of edge contact."""
    best, inner = found, x          # inner: the passing e_a nearest the E_A side found so far
    outer = x                       # the passing e_a furthest from it
    for _ in range(count):
        mid = 0.5 * (lo + inner)
        o = assess_fn(from_offset_and_shift(design, l_a, mid))
        if o.built and o.passed:
            inner = mid
            if not centre and o.score < best.score:
                best = o
            record("band", o, "passes: look closer to the E_A side")
        else:
            lo = mid
            record("band", o, "fails: back towards the band")
    if centre and inner != outer:
        o = assess_fn(from_offset_and_shift(design, l_a, 0.5 * (inner + outer)))
        if o.built and o.passed:
            best = o
        record("band", o, "middle of the passing stretch")
    record("band", best, "best in the band")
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
                                record, step=0.002, resolution=5e-5, refine=3) or o
            if o.passed and o.violation == 0 and o.score < best.score:
                best, improved = o, True
                record("polish", o, "move " + ", ".join(f"{n} {v:+.4g}" for n, v in moves.items()) + ": better, kept")
        if not improved:
            scale *= 0.5
    return best


