"""Design procedure: the paper's optimisation loop (its Fig. 2) and a global constrained optimiser.

Both work on the double-circular-arc rack of a design and leave the drive (Z_R, Z_G, m, r, w_0, h_n)
and the wave generator alone. Every candidate is built through the design-file dict
(:func:`~strainwave.design.suggest.design_to_dict` -> :func:`~strainwave.design.files.design_from_dict`), with
lengths rounded to 1 nm, so the design that was evaluated is exactly the one written to the file.
A candidate whose geometry cannot be built (DesignError, GeometryError, or a ValueError from the
envelope stage) is a failed candidate with its reason, never a crash.

Free variables. l_a is derived from tangency (``l_a = (rho_a - e_a sin a_0)/cos a_0 - S_a/2``), so it
is never a free variable itself: the paper loop moves (l_a, e_a) and derives rho_a from them
(``rho_a = (l_a + S_a/2) cos a_0 + e_a sin a_0``, rho_f following at a fixed rho_f/rho_a); the global
method moves the file's keys a_0, rho_a, rho_f/rho_a, e_a, e_f and keeps l_a inside its box by a
constraint.

What the searches learnt about the design space (paper-notes, "design space"): with the other
parameters fixed, raising e_a (or lowering l_a) moves the CS addendum from the FS addendum's
envelope E_A to the FS dedendum's E_D. On the E_A side the FS tip corner forms part of the CS wall
near its tip (edge contact); on the E_D side E_D sticks out of E_A (and further on the meshing
collapses to a few degrees). The designs that pass every check lie in the narrow band between,
where E_D is outside E_A by a fraction of a micrometre, so that the FS dedendum's envelope carries
the CS flank where the corner would otherwise touch. Both methods therefore bisect e_a for that band
(:func:`band_search`); the global method does so on its best candidates after the evolutionary search.
At the top of the band the meshing area is set by where the FS tip corner leaves the CS tip corner,
so it grows as the FS tip thins (about -0.7 % per mm of tip thickness on the paper's drive, e.g. by
a larger e_f or a smaller rho_f/rho_a), which R_f resists; the passing designs of the paper's drive
span only ~0.02 % of area (69.64-69.66 %) against contact measures of 45-64 %.

Default objective of the global method (:class:`Objective`): the meshing area first (weight 1000: a
thousandth of a percent of area is worth a percent of contact), the contact measure second, the
largest clearance while meshing and the E_A/E_D gap as tie-breakers.

Safeguards of the global method. During the search (never in the checks themselves) the rounds
must exceed 0.4 m by ``round_margin`` and the containment, gap and interference figures must sit
``limit_margin`` of their limits inside them; a candidate passing the bare checks but not a margin
is still kept as a fallback. After the search the best passing candidates are walked along the band
(:func:`polish`), and up to ``confirm`` of them, best first, are re-evaluated at the default
accuracy: the first that passes there is returned, so a failing design is written only when no
confirmed candidate passed (and a note says so).
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import NonlinearConstraint, differential_evolution

from strainwave.design.files import Design, design_from_dict
from strainwave.errors import DesignError, GeometryError
from strainwave.design.pipeline import Accuracy, evaluate
from strainwave.geometry.rack import DoubleArcRackParams, tangent_offsets
from strainwave.design.suggest import LENGTH_DIGITS, design_to_dict

#: Search accuracy: half the default grids (key figures agree to ~0.1 um / 0.01 deg on the designs
#: tried); every final design is confirmed at the default accuracy.
SEARCH_ACCURACY = Accuracy().refined(0.5)

#: Shares of the evaluation budget: the evolutionary stage stops at DE_SHARE of it, the band searches
#: at BAND_END of it; what is left walks along the band (:func:`polish`).
DE_SHARE = 0.7
BAND_END = 1.0

#: Check names in the order the pipeline reports them, with a short code for progress lines.
CHECK_CODES = {"FS tip thickness": "T", "meshing area": "M", "E_A contains E_D": "C",
               "double-envelope gap": "G", "no interference": "I", "no edge contact": "E",
               "tip round R_a": "Ra", "root round R_f": "Rf", "no undercut": "U"}


# ----------------------------------------------------------------------------------------- settings
@dataclass(frozen=True)
class Objective:
    """Weights of the scalar objective (minimised) of the global method.

    ``score = - contact * contact_percent/100 - area * meshing_area_percent/100
    + clearance * max_clearance_in_meshing_zone / (0.01 m) + gap * gap_addendum_outside / (0.01 m)``

    The default puts the meshing area (the paper's headline figure, which the working depth caps at
    about 70 %) first: weight 1000, a thousandth of a percent of area worth one percent of contact,
    because among passing designs the area spans only hundredths of a percent (module doc) and a
    weight comparable to the contact's left it to chance whether the area reached the example's; the largest
    clearance while meshing and the E_A/E_D gap only break ties (0.05 and 0.01 per 0.01 m): the gap is
    ill-conditioned (micrometres, moved by a 0.1 % change of r or w_0, paper-notes), and inside the
    passing band a larger weight on it trades away meshing area (the area grows towards the E_A side
    of the band, where the gap grows too).
    """

    contact: float = 1.0
    area: float = 1000.0
    clearance: float = 0.05
    gap: float = 0.01


@dataclass(frozen=True)
class Variable:
    """A free rack parameter of the global method: file key, paper symbol, box (in modules or deg)."""

    key: str
    symbol: str
    recommended: tuple      #: the paper's range (scaled by m, deg for a_0, by rho_a for rho_f)
    wide: tuple             #: a generous box for "--box wide"


def pressure_angle_range(ratio: float) -> tuple[float, float]:
    """The paper's a_0 range (deg) for a ratio; outside 50-150 the nearer range, one degree wider."""
    if 100 <= ratio <= 150:
        return (15.0, 17.0)
    if 50 <= ratio < 100:
        return (17.0, 20.0)
    return (14.0, 17.0) if ratio > 150 else (17.0, 21.0)


def variables(ratio: float) -> dict:
    """Every variable the global method can free (the default frees them all)."""
    return {
        "pressure_angle": Variable("pressure_angle_deg", "a_0", pressure_angle_range(ratio), (12.0, 24.0)),
        "convex_radius": Variable("convex_radius", "rho_a", (1.4, 1.6), (1.1, 2.0)),
        "concave_ratio": Variable("concave_radius", "rho_f/rho_a", (1.0, 1.05), (0.97, 1.12)),
        "convex_center_shift": Variable("convex_center_shift", "e_a", (0.1, 0.3), (-0.05, 0.45)),
        "concave_center_shift": Variable("concave_center_shift", "e_f", (0.1, 0.3), (-0.05, 0.45)),
    }


DEFAULT_FREE = ("pressure_angle", "convex_radius", "concave_ratio", "convex_center_shift", "concave_center_shift")
#: The paper's l_a range (m), a constraint of the global method in the recommended box.
CONVEX_OFFSET_RANGE = (0.70, 0.75)
CONVEX_OFFSET_WIDE = (0.45, 1.0)


@dataclass(frozen=True)
class Settings:
    """Everything the global method takes besides the design."""

    seed: int = 0
    max_evaluations: int = 2000
    free: tuple = DEFAULT_FREE
    box: str = "auto"                   #: "recommended" (the paper's ranges), "wide", or "auto": recommended
                                        #: with half the budget, then wide if nothing passed
    objective: Objective = Objective()
    robust: bool = False                #: rank the final candidates by their worst perturbed score
    perturbation: float = 0.002         #: relative size (in m, or deg for a_0 x 10) of the robustness steps
    round_margin: float = 0.02          #: rounds must exceed 0.4 m by this fraction during the search
    limit_margin: float = 0.1           #: containment, gap, interference figures this fraction inside
                                        #: their limits during the search
    pool: int = 6                       #: distinct candidates the band search starts from
    polish: int = 2                     #: best passing candidates walked along the band (:func:`polish`)
    confirm: int = 6                    #: passing candidates confirmed at the default accuracy
    accuracy: Accuracy = SEARCH_ACCURACY
    progress: bool = True


# -------------------------------------------------------------------------------------- candidates
@dataclass(frozen=True)
class Outcome:
    """One evaluated candidate: its figures and checks, or why it could not be built."""

    design: Design
    figures: dict | None
    checks: tuple
    violation: float                  #: sum of normalised constraint violations (0 = feasible)
    violations: dict
    score: float                      #: objective (minimised); inf when not built
    reason: str = ""                  #: why it could not be built

    @property
    def built(self) -> bool:
        return self.figures is not None

    @property
    def passed(self) -> bool:
        return self.built and all(c.passed for c in self.checks)

    @property
    def failed_codes(self) -> str:
        if not self.built:
            return "not built"
        return ",".join(CHECK_CODES.get(c.name, c.name) for c in self.checks if not c.passed) or "all pass"


def violations(ev, round_margin: float = 0.0, limit_margin: float = 0.0) -> dict:
    """Each design check as a normalised violation >= 0 (0 where it holds), for the optimisers.

    ``round_margin`` and ``limit_margin`` are the search's safety margins: R_a, R_f must exceed 0.4 m
    by ``round_margin`` of it, and the containment, gap and interference figures must sit
    ``limit_margin`` of their limits inside them.
    """
    f, d, a = ev.figures, ev.design.drive, ev.design.analysis
    m = d.module
    rk = ev.rack.derived
    round_min = 0.4 * m * (1 + round_margin)
    inside = 1.0 - limit_margin
    edge = f["edge_contact_radial_extent_mm"]
    return {
        "FS tip thickness": max(0.0, 0.2 * m - f["fs_tip_thickness_mm"]) / (0.2 * m),
        # "> 30 %" is strict; a tenth of a percent keeps the optimum off the boundary.
        "meshing area": max(0.0, 30.1 - f["meshing_area_percent"]) / 30.0,
        "E_A contains E_D": max(0.0, f["gap_dedendum_outside_mm"] - inside * a.containment_tolerance)
        / a.containment_tolerance,
        "double-envelope gap": max(0.0, f["gap_addendum_outside_with_tip_corner_mm"] - inside * a.gap_limit_modules * m)
        / (a.gap_limit_modules * m),
        "no interference": max(0.0, -f["min_clearance_mm"] - inside * a.interference_tolerance)
        / a.interference_tolerance,
        # The corner's stretch of CS flank measured in 0.01 m, plus a floor so that any edge contact counts.
        "no edge contact": (edge / (0.01 * m) + 0.1) if f["edge_contact"] else 0.0,
        "tip round R_a": max(0.0, round_min - rk["tip_fillet_radius_mm"]) / (0.4 * m),
        "root round R_f": max(0.0, round_min - rk["root_fillet_radius_mm"]) / (0.4 * m),
        "no undercut": float(len(f["undercut"])),
    }


#: The checks a move of e_a (at fixed l_a) trades against each other (:func:`side`); a candidate
#: failing only these is worth a band search, one failing any other is not.
BAND_CHECKS = frozenset({"meshing area", "E_A contains E_D", "double-envelope gap", "no interference",
                         "no edge contact"})


def band_fixable(o: "Outcome") -> bool:
    """Whether every check outside :data:`BAND_CHECKS` holds (with the search's margins)."""
    return o.built and all(v == 0 for k, v in o.violations.items() if k not in BAND_CHECKS)


def score_of(figures: dict, module: float, objective: Objective) -> float:
    """The global method's objective (minimised); see :class:`Objective`."""
    scale = 0.01 * module
    return (-objective.contact * figures["contact_percent"] / 100
            - objective.area * figures["meshing_area_percent"] / 100
            + objective.clearance * max(0.0, figures["max_clearance_in_meshing_zone_mm"]) / scale
            + objective.gap * figures["gap_addendum_outside_mm"] / scale)


def assess(design: Design, accuracy: Accuracy = SEARCH_ACCURACY, objective: Objective = Objective(),
           round_margin: float = 0.0, limit_margin: float = 0.0) -> Outcome:
    """Evaluate one candidate (no sensitivity reruns); a design that cannot be built is a failed Outcome."""
    try:
        ev = evaluate(design, accuracy, sensitivity=False)
    except (DesignError, GeometryError, ValueError) as exc:
        return Outcome(design, None, (), math.inf, {}, math.inf, f"{type(exc).__name__}: {exc}")
    v = violations(ev, round_margin, limit_margin)
    figures = ev.figures
    score = score_of(figures, design.drive.module, objective)
    if not math.isfinite(score):
        return Outcome(design, None, (), math.inf, {}, math.inf, "non-finite figures")
    # The optimiser's margins are stricter than the checks; a design passing every check but a
    # margin still counts as passing (checks) but not as feasible for the search.
    return Outcome(design, figures, tuple(ev.checks), float(sum(v.values())), v, score)


def with_rack_values(design: Design, **values) -> Design:
    """A copy of ``design`` with rack file keys replaced, built through the design-file dict (nm lengths)."""
    data = design_to_dict(design)
    rack = data["rack"]
    for key, value in values.items():
        rack[key] = round(float(value), 9 if key.endswith("_deg") else LENGTH_DIGITS)
    # Offsets follow from tangency and rounds stay full: a moved arc must not fight stale values.
    for key in ("convex_center_offset", "concave_center_offset", "tip_fillet_radius", "root_fillet_radius"):
        rack.pop(key, None)
    return design_from_dict(data)


def convex_offset(design: Design) -> float:
    """l_a (mm) from tangency (:func:`strainwave.geometry.rack.tangent_offsets`)."""
    r = design.rack
    return tangent_offsets(r)[0]


def from_offset_and_shift(design: Design, l_a: float, e_a: float, e_f: float | None = None) -> Design:
    """The design whose convex arc has offset l_a and shift e_a (rho_a from tangency, rho_f/rho_a kept)."""
    r = design.rack
    rho_a = (l_a + math.pi * r.module / 4) * math.cos(r.pressure_angle) + e_a * math.sin(r.pressure_angle)
    ratio = r.concave_radius / r.convex_radius
    values = {"convex_radius": rho_a, "concave_radius": ratio * rho_a, "convex_center_shift": e_a}
    if e_f is not None:
        values["concave_center_shift"] = e_f
    return with_rack_values(design, **values)


def _require_arc_rack(design: Design) -> None:
    if not isinstance(design.rack, DoubleArcRackParams):
        raise DesignError("rack.type", "the optimiser works on the double-circular-arc rack only")


class Progress:
    """Progress lines on stderr: iteration, best so far, time used and left (when there is a budget)."""

    def __init__(self, enabled: bool, budget: int | None = None):
        self.enabled, self.budget, self.start = enabled, budget, time.perf_counter()

    def line(self, count: int, text: str) -> None:
        if not self.enabled:
            return
        used = time.perf_counter() - self.start
        left = ""
        if self.budget and count:
            left = f", ~{used / count * max(0, self.budget - count):.0f} s left"
        print(f"[{count:4d}{'/' + str(self.budget) if self.budget else ''} {used:5.1f} s{left}] {text}",
              file=sys.stderr, flush=True)


def describe(o: Outcome) -> str:
    """One line on a candidate: its rack and its key figures."""
    r = o.design.rack
    m = r.module
    rack = (f"a_0 {math.degrees(r.pressure_angle):.3f} rho_a {r.convex_radius / m:.4f}m rho_f/rho_a "
            f"{r.concave_radius / r.convex_radius:.4f} e_a {r.convex_center_shift / m:.4f}m "
            f"e_f {r.concave_center_shift / m:.4f}m l_a {convex_offset(o.design) / m:.4f}m")
    if not o.built:
        return f"{rack} | not built: {o.reason}"
    f = o.figures
    return (f"{rack} | area {f['meshing_area_percent']:.1f}% contact {f['contact_percent']:.1f}% "
            f"E_D out {f['gap_dedendum_outside_mm'] * 1e3:.2f}um E_A out {f['gap_addendum_outside_mm'] * 1e3:.2f}um "
            f"edge {f['edge_contact_radial_extent_mm'] * 1e3:.1f}um | fails: {o.failed_codes}")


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
                record("l_a, e_a", o, f"band narrower than {resolution} m at this l_a: next l_a")
                return None
            x_next = 0.5 * (lo + hi)
            action = f"bisect e_a in [{lo / m:.4f}, {hi / m:.4f}] m"
        else:
            going_up = s == "up"
            x_next = x + (step * m if going_up else -step * m)
            action = f"{'raise' if s == 'up' else 'lower'} e_a to {x_next / m:.4f} m"
            if not limits[0] * m <= x_next <= limits[1] * m:
                record("l_a, e_a", o, f"e_a would leave {limits[0]}-{limits[1]} m: next l_a")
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


# ------------------------------------------------------------------------------------- paper loop
@dataclass(frozen=True)
class Result:
    """The outcome of a method: the best design, its confirmation at the default accuracy, the history."""

    method: str
    start: Outcome
    best: Outcome
    confirmed: object           #: the full Evaluation of the best design at the default accuracy
    steps: tuple
    evaluations: int
    seconds: float
    margins: tuple = ()         #: (label, Outcome) of the perturbed best design, when asked for
    notes: tuple = ()


def paper_loop(design: Design, accuracy: Accuracy = SEARCH_ACCURACY, max_iterations: int = 200,
               progress: bool = True) -> Result:
    """The paper's loop (Fig. 2), literally, reporting every iteration.

    1. FS tip thickness >= 0.2 m? If not, lower e_f (0.01 m steps; a smaller e_f thickens the FS tip).
    2. Solve the CS: meshing area > 30 %, E_A contains E_D, gap <= its limit? If not, modify l_a and
       e_a: e_a is bisected at fixed l_a (:func:`band_search`); when the band is not found at that
       l_a, l_a moves by 0.0125 m, alternately below and above the start (0.55-0.90 m).
    3. Interference and edge contact: a failure sends the loop back to step 2 (an edge contact means
       E_A still forms the CS near its tip: raise e_a).
    The rounds and undercut checks are judged at the end like the rest; rho_a follows (l_a, e_a) by
    tangency and rho_f keeps its ratio to rho_a, so both stay near the paper's ranges.
    """
    _require_arc_rack(design)
    t0 = time.perf_counter()
    prog = Progress(progress, None)
    steps: list[Step] = []
    m = design.rack.module

    def record(stage, outcome, action):
        steps.append(Step(len(steps) + 1, stage, outcome, action))
        prog.line(len(steps), f"{stage}: {describe(outcome)} -> {action}")

    def run(d):
        return assess(d, accuracy)

    start = run(design)
    current = design
    o = start
    # Step 1: the FS tip thickness, by e_f.
    while o.built and o.violations["FS tip thickness"] > 0 and len(steps) < max_iterations:
        e_f = current.rack.concave_center_shift - 0.01 * m
        record("e_f", o, f"FS tip too thin: lower e_f to {e_f / m:.4f} m")
        current = with_rack_values(current, concave_center_shift=e_f)
        o = run(current)
    best = o
    if o.passed:
        record("check", o, "all checks pass: stop")
    else:
        l_start, e_start = convex_offset(current), current.rack.convex_center_shift
        offsets = [l_start] + [l_start + sign * k * 0.0125 * m for k in range(1, 30) for sign in (-1, 1)]
        for l_a in offsets:
            if not 0.55 * m <= l_a <= 0.90 * m or len(steps) >= max_iterations:
                continue
            found = band_search(current, l_a, e_start, run, record)
            if found is not None:
                best = found
                break
        else:
            best = min((s.outcome for s in steps), key=lambda x: (x.violation, x.score))
    confirmed = evaluate(best.design)
    return Result("paper", start, best, confirmed, tuple(steps), len(steps) + 1, time.perf_counter() - t0)


# ------------------------------------------------------------------------------------ global method
def _bounds(design: Design, settings: Settings) -> list[tuple[float, float]]:
    vs = variables(design.drive.ratio)
    return [getattr(vs[name], "recommended" if settings.box == "recommended" else "wide") for name in settings.free]


def _design_of(design: Design, free: tuple, x) -> Design:
    """The design for a vector x of the free variables (lengths in m, a_0 in deg, rho_f as rho_f/rho_a)."""
    m = design.rack.module
    r = design.rack
    values = dict(zip(free, x))
    rho_a = values.get("convex_radius", r.convex_radius / m) * m
    ratio = values.get("concave_ratio", r.concave_radius / r.convex_radius)
    out = {"convex_radius": rho_a, "concave_radius": ratio * rho_a}
    if "pressure_angle" in values:
        out["pressure_angle_deg"] = values["pressure_angle"]
    for name in ("convex_center_shift", "concave_center_shift"):
        if name in values:
            out[name] = values[name] * m
    return with_rack_values(design, **out)


def perturbations(design: Design, settings: Settings) -> list[tuple[str, Design]]:
    """The best design moved by +-``perturbation`` in each free variable (m for lengths, 10x deg for a_0)."""
    m = design.rack.module
    r = design.rack
    h = settings.perturbation
    out = []
    for name in settings.free:
        for sign in (-1, 1):
            if name == "pressure_angle":
                d = with_rack_values(design, pressure_angle_deg=math.degrees(r.pressure_angle) + sign * 10 * h)
                label = f"a_0 {sign * 10 * h:+.3g} deg"
            elif name == "concave_ratio":
                d = with_rack_values(design, concave_radius=r.concave_radius + sign * h * m)
                label = f"rho_f {sign * h:+.3g} m"
            else:
                d = with_rack_values(design, **{name: getattr(r, name) + sign * h * m})
                label = f"{variables(1)[name].symbol} {sign * h:+.3g} m"
            out.append((label, d))
    return out


#: First steps of :func:`polish` (a_0 in deg, l_a and e_f in m, rho_f/rho_a as is).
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


def optimise_global(design: Design, settings: Settings = Settings()) -> Result:
    """The global method (:func:`optimise_in_box`), started from the paper's loop.

    The paper's loop (:func:`paper_loop`, a few dozen evaluations beyond ``max_evaluations``) runs
    first; when it ends on a design that passes every check, that design starts the global search (it
    is a member of the first population) and is the answer should the search confirm nothing better. The search is chaotic on
    this design space (a small change of a setting can flip whether a drive's search finds the narrow
    passing band), so this keeps a passing answer whenever the deterministic loop finds one.
    ``box="auto"`` then tries the paper's box with half the budget and, if no candidate passed every
    check there, the wide box with the rest.
    """
    loop = paper_loop(design, settings.accuracy, progress=False)
    # The loop's few dozen evaluations come on top of the budget, so that where it finds nothing the
    # global search runs exactly as it would alone.
    seed = loop.best.design if loop.confirmed.passed else design
    found = _optimise_boxes(seed, settings)
    found = replace(found, start=loop.start, steps=loop.steps + found.steps,
                    evaluations=loop.evaluations + found.evaluations, seconds=loop.seconds + found.seconds)
    if found.confirmed.passed or not loop.confirmed.passed:
        return found
    note = "the global search confirmed no passing design; the paper's loop's result is kept"
    margins = tuple((label, assess(d, settings.accuracy, settings.objective))
                    for label, d in perturbations(loop.best.design, settings))
    return replace(found, best=loop.best, confirmed=loop.confirmed, margins=margins,
                   notes=found.notes + (note,))


def _optimise_boxes(design: Design, settings: Settings) -> Result:
    """``box="auto"``: the paper's box with half the budget, then the wide box if nothing passed."""
    if settings.box != "auto":
        return optimise_in_box(design, settings)
    half = replace(settings, box="recommended", max_evaluations=settings.max_evaluations // 2)
    first = optimise_in_box(design, half)
    if first.confirmed.passed:
        return first
    second = optimise_in_box(design, replace(settings, box="wide",
                                             max_evaluations=settings.max_evaluations - first.evaluations))
    notes = ("nothing passed every check in the paper's box; searched the wide box",) + second.notes
    return replace(second, start=first.start, steps=first.steps + second.steps,
                   evaluations=first.evaluations + second.evaluations,
                   seconds=first.seconds + second.seconds, notes=notes)


def optimise_in_box(design: Design, settings: Settings) -> Result:
    """Seeded differential evolution (SciPy) with every design check as a constraint, then a band search.

    1. ``differential_evolution`` over the free variables in the box (``settings.box``), seeded, its
       initial population a Latin hypercube plus the start design; the checks are one
       NonlinearConstraint (feasible candidates beat infeasible ones, infeasible ones are ranked by
       their summed normalised violation, :func:`violations`); l_a's range is a further constraint.
       It gets DE_SHARE of ``max_evaluations``.
    2. The best few distinct candidates (by violation, then score) are moved into the E_A/E_D band
       by :func:`band_search` on e_a (the stage ends at the budget).
    3. The ``polish`` best passing candidates are walked along the band (:func:`polish`) with what
       is left of the budget.
    4. ``settings.robust``: the passing candidates are ranked by the worst score over the
       perturbations (:func:`perturbations`), a perturbation that fails a check counting as a
       violation; the final design's margins are reported either way.
    5. Up to ``confirm`` passing candidates (those keeping the search's margins first, each group by
       score) are re-evaluated at the default accuracy; the first that passes there is the result.
    """
    _require_arc_rack(design)
    t0 = time.perf_counter()
    prog = Progress(settings.progress, settings.max_evaluations)
    cache: dict = {}
    steps: list[Step] = []
    m = design.rack.module
    lo_la, hi_la = CONVEX_OFFSET_RANGE if settings.box == "recommended" else CONVEX_OFFSET_WIDE
    best_holder = {}

    def run(d: Design) -> Outcome:
        key = design_to_dict(d)["rack"].__repr__()
        if key not in cache:
            cache[key] = assess(d, settings.accuracy, settings.objective, settings.round_margin,
                                settings.limit_margin)
            o = cache[key]
            b = best_holder.get("best")
            if b is None or (o.violation, o.score) < (b.violation, b.score):
                best_holder["best"] = o
            b = best_holder["best"]
            if settings.progress and (len(cache) % 25 == 0 or b is o):
                prog.line(len(cache), f"best: score {b.score:.4f}, violation {b.violation:.3g}; {describe(b)}")
        return cache[key]

    def record(stage, outcome, action):
        steps.append(Step(len(steps) + 1, stage, outcome, action))

    start = run(design)
    record("start", start, "start design")
    bounds = _bounds(design, settings)
    free = tuple(settings.free)

    def outcome_of(x) -> Outcome:
        return run(_design_of(design, free, x))

    def constraint(x) -> np.ndarray:
        o = outcome_of(x)
        if not o.built:
            return np.array([1e3, 0.0])
        l_a = convex_offset(o.design) / m
        la_violation = max(0.0, lo_la - l_a, l_a - hi_la) / 0.05
        return np.array([o.violation, la_violation])

    def objective(x) -> float:
        return outcome_of(x).score

    dim = len(free)
    popsize = max(5, min(12, settings.max_evaluations // (20 * dim)))
    pop = popsize * dim
    generations = max(1, int(DE_SHARE * settings.max_evaluations) // pop - 1)
    rng = np.random.default_rng(settings.seed)
    lows, highs = np.array([b[0] for b in bounds]), np.array([b[1] for b in bounds])
    # Latin hypercube rows (one per stratum per dimension), the start design as the first member.
    init = (np.stack([rng.permutation(pop) for _ in range(dim)], 1) + rng.random((pop, dim))) / pop
    init = lows + init * (highs - lows)
    x_start = _vector_of(design, free)
    init[0] = np.clip(x_start, lows, highs)
    budget_stop = {"hit": False}

    def callback(*_args, **_kw):
        # Stop at the evaluation budget (DE counts whole generations).
        if len(cache) >= DE_SHARE * settings.max_evaluations:
            budget_stop["hit"] = True
            return True
        return False

    if generations > 0 and settings.max_evaluations > 3 * pop:
        differential_evolution(
            objective, bounds, constraints=(NonlinearConstraint(constraint, -np.inf, 0.0),),
            seed=settings.seed, popsize=popsize, maxiter=generations, init=init, polish=False,
            tol=0.0, atol=0.0, mutation=(0.5, 0.9), recombination=0.8, updating="deferred",
            callback=callback)

    # Stage 2: the band search on the best distinct candidates that only a move of e_a separates from
    # passing (a candidate failing a round or the tip thickness stays failing at every e_a).
    ranked = sorted((o for o in cache.values() if o.built), key=lambda o: (o.violation, o.score))
    pool: list[Outcome] = []
    for o in ranked:
        if len(pool) >= settings.pool:
            break
        if all(abs(o.design.rack.pressure_angle - p.design.rack.pressure_angle) > 1e-4
               or abs(o.design.rack.concave_center_shift - p.design.rack.concave_center_shift) > 1e-3 * m
               for p in pool):
            pool.append(o)
    for o in pool:
        if len(cache) >= BAND_END * settings.max_evaluations:
            break
        if o.violation == 0:
            continue
        band_search(o.design, convex_offset(o.design), o.design.rack.convex_center_shift, run, record,
                    refine=6, centre=settings.robust)
    passing = sorted((o for o in cache.values() if o.passed and o.violation == 0), key=lambda o: o.score)
    # Stage 3: walk along the band from the best few passing candidates with what is left.
    for k, o in enumerate(passing[:settings.polish]):
        share = len(cache) + (settings.max_evaluations - len(cache)) // (settings.polish - k)
        polish(o, run, record, free, share, lambda: len(cache))
    # Every candidate seen that passes with the search's margins, best score first (the band searches'
    # finds are in the cache too), then those passing only the bare checks.
    passing = sorted((o for o in cache.values() if o.passed), key=lambda o: (o.violation > 0, o.score))
    notes = []
    if passing and passing[0].violation > 0:
        notes.append("no candidate kept the search's margins; the best passing the bare checks are confirmed")
    if settings.robust and passing:
        def worst(o):
            outs = [run(d) for _, d in perturbations(o.design, settings)]
            return max(p.violation for p in outs), max(p.score for p in outs)
        passing = sorted(passing[:5], key=worst) + passing[5:]
        notes.append("robust: the 5 top passing designs ranked by their worst perturbed (violation, score)")
    # Stage 4: confirm the leading candidates at the default accuracy; the first that passes wins.
    best = next((o for o in passing[:settings.confirm] if evaluate(o.design, sensitivity=False).passed), None)
    if best is None:
        best = min((o for o in cache.values() if o.built), key=lambda o: (o.violation, o.score), default=start)
        notes.append(f"no candidate passed every check at the default accuracy ({min(len(passing), settings.confirm)}"
                     " confirmed); the least violating one is written")
    margins = tuple((label, run(d)) for label, d in perturbations(best.design, settings))
    # The full evaluation (with the gap's sensitivity) of the winner; its checks are those confirmed.
    confirmed = evaluate(best.design)
    if budget_stop["hit"]:
        notes.append("the evolutionary stage stopped at its share of the evaluation budget")
    prog.line(len(cache), f"done: {describe(best)}")
    return Result("global", start, best, confirmed, tuple(steps), len(cache), time.perf_counter() - t0,
                  margins, tuple(notes))


def _vector_of(design: Design, free: tuple) -> np.ndarray:
    r = design.rack
    m = r.module
    values = {"pressure_angle": math.degrees(r.pressure_angle), "convex_radius": r.convex_radius / m,
              "concave_ratio": r.concave_radius / r.convex_radius,
              "convex_center_shift": r.convex_center_shift / m, "concave_center_shift": r.concave_center_shift / m}
    return np.array([values[name] for name in free])
