"""Candidates of the design procedure: settings, the objective, the checks as violations, one evaluation.

See the package doc (:mod:`strainwave.design.optimise`) for the method.
"""

from __future__ import annotations

import math
import sys
import textwrap
import time
from dataclasses import dataclass

from strainwave.design.files import Design, design_from_dict
from strainwave.design.objective_weights import DEFAULT_WEIGHTS
from strainwave.design.pipeline import Accuracy, evaluate
from strainwave.design.suggest import ADDENDUM_CLEARANCE_MODULES, LENGTH_DIGITS, design_to_dict
from strainwave.errors import DesignError, GeometryError
from strainwave.geometry.rack import DoubleArcRackParams, full_round_root, full_round_tip, tangent_offsets

#: tried); every final design is confirmed at the default accuracy.
SEARCH_ACCURACY = Accuracy().refined(0.5)

#: Share of the search's evaluations at which the evolutionary stage stops; the band searches and
#: the walk along the band (:func:`polish`) get the rest.
DE_SHARE = 0.7

#: Check names in the order the pipeline reports them, with a short code for progress lines.
CHECK_CODES = {"FS tip thickness": "T", "meshing area": "M", "E_A contains E_D": "C",
               "double-envelope gap": "G", "no interference": "I", "no edge contact": "E",
               "tip round R_a": "Ra", "root round R_f": "Rf", "no undercut": "U"}


# ----------------------------------------------------------------------------------------- settings
@dataclass(frozen=True)
class Objective:
    """Weights of the scalar objective (minimised) of the global method.

    ``score = - area * meshing_area_smooth_percent/100 - contact * contact_percent/100
    - near_contact * near_contact_percent/100 + clearance * max_clearance_in_meshing_zone / (0.01 m)
    + gap * gap_addendum_outside_with_tip_corner / (0.01 m)``

    All figures are exact (docs/figures.md). Edge contact is a failing check, so the meshing start
    that counts is the smooth one (flank contact, no tip corner): it comes first (weight 100: a
    hundredth of a percent of area is worth a percent of conjugate contact), the conjugate contact
    share second, the near-contact share (the 1 um backlash view) third as a tie-breaker; the largest
    clearance while meshing breaks the last ties, and the ill-conditioned E_A/E_D gap has no weight
    by default.
    """

    area: float = DEFAULT_WEIGHTS["area"]
    contact: float = DEFAULT_WEIGHTS["contact"]
    near_contact: float = DEFAULT_WEIGHTS["near_contact"]
    clearance: float = DEFAULT_WEIGHTS["clearance"]
    gap: float = DEFAULT_WEIGHTS["gap"]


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
    require_robust: bool = True         #: the result must pass with each free parameter moved by its tolerance
    tolerance_length: float = 1e-3      #: manufacturing tolerance on rack lengths (mm)
    tolerance_angle_deg: float = 0.01   #: manufacturing tolerance on a_0 (deg)
    robustness_margins: bool = True     #: find each parameter's robustness margin for the result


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

    def over(value, limit, scale):
        # A figure that cannot be computed (NaN: e.g. no double envelope in the zone) fails its check:
        # it must not read as satisfied (max(0, nan) is 0).
        return max(0.0, value - limit) / scale if math.isfinite(value - limit) else UNDEFINED_VIOLATION

    edge = f["edge_contact_radial_extent_mm"]
    return {
        "FS tip thickness": over(0.2 * m, f["fs_tip_thickness_mm"], 0.2 * m),
        # "> 30 %" is strict; a tenth of a percent keeps the optimum off the boundary.
        "meshing area": over(30.1, f["meshing_area_percent"], 30.0),
        "E_A contains E_D": over(f["gap_dedendum_outside_mm"], inside * a.containment_tolerance, a.containment_tolerance),
        "double-envelope gap": over(f["gap_addendum_outside_with_tip_corner_mm"], inside * a.gap_limit_modules * m,
                                    a.gap_limit_modules * m),
        "no interference": over(-f["min_clearance_mm"], inside * a.interference_tolerance, a.interference_tolerance),
        # The corner's stretch of CS flank measured in 0.01 m, plus a floor so that any edge contact counts.
        "no edge contact": (edge / (0.01 * m) + 0.1) if f["edge_contact"] else 0.0,
        "tip round R_a": over(round_min, rk["tip_fillet_radius_mm"], 0.4 * m),
        "root round R_f": over(round_min, rk["root_fillet_radius_mm"], 0.4 * m),
        "no undercut": float(len(f["undercut"])),
    }


#: The violation of a check whose figure cannot be computed (NaN).
UNDEFINED_VIOLATION = 10.0


#: The checks a move of e_a (at fixed l_a) trades against each other (:func:`side`); a candidate
#: failing only these is worth a band search, one failing any other is not.
BAND_CHECKS = frozenset({"meshing area", "E_A contains E_D", "double-envelope gap", "no interference",
                         "no edge contact"})


def closeness(o: "Outcome") -> tuple:
    """Ranking key of candidates, nearest to passing first (the fallback when nothing passes): the
    largest single normalised violation (:func:`violations`), then how many checks fail, then the
    summed violation, then the score. By the largest violation rather than the sum, a root round
    3.5x too small (violation 0.72) ranks behind a design whose E_D stands 0.01 um too far out of
    E_A and whose gap is 0.2 um too large (0.2 and 0.04): every check of the latter is nearly met."""
    if not o.built:
        return (math.inf, math.inf, math.inf, math.inf)
    v = list(o.violations.values())
    return (max(v), sum(1 for x in v if x > 0), sum(v), o.score)


def band_fixable(o: "Outcome") -> bool:
    """Whether every check outside :data:`BAND_CHECKS` holds (with the search's margins)."""
    return o.built and all(v == 0 for k, v in o.violations.items() if k not in BAND_CHECKS)


def score_of(figures: dict, module: float, objective: Objective) -> float:
    """The global method's objective (minimised); see :class:`Objective`."""
    scale = 0.01 * module
    area = figures["meshing_area_smooth_percent"]
    if not math.isfinite(area):
        area = 0.0
    return (-objective.area * area / 100
            - objective.contact * figures["contact_percent"] / 100
            - objective.near_contact * figures["near_contact_percent"] / 100
            + objective.clearance * max(0.0, figures["max_clearance_in_meshing_zone_mm"]) / scale
            + objective.gap * figures["gap_addendum_outside_with_tip_corner_mm"] / scale)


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


#: Full round (in m) that the global method buys by lowering the rack addendum h_a (tip round) or e_f
#: (root round): the rule's 0.4 m and 5 %, so that a 1 um move of h_a (R_a moves by ~3 um per um of
#: h_a) keeps the rule.
ROUND_TARGET = 0.42


def addendum_for_tip_round(design: Design) -> Design:
    """``design`` with the rack addendum h_a lowered, where its full tip round R_a falls short of
    :data:`ROUND_TARGET`, to where R_a reaches it; never below h_n/2 + 0.2 m (the FS root
    clearance below the CS tip that ``suggest`` gives) and never raised.

    h_a shapes only the FS root: the double envelopes, the band and the meshing do not move with it
    (on the paper's drive at a_0 15 deg, l_a 0.70 m: E_D outside E_A 0.045-0.046 um and the corner
    0.006-0.007 um clear at h_a 1.0208, 1.0 and 0.98 m, while R_a goes 0.363, 0.432, 0.488 m). So
    where the band lies above the e_a at which the full round keeps 0.4 m (the paper's drive with
    the example's h_a = h_n/2 + 0.2208 m: docs/readings.md), a slightly lower addendum passes. From
    R_a = (rho_a^2 - l_a^2 - (h_a + e_a)^2) / (2 (rho_a - h_a - e_a)) (:func:`full_round_tip`):
    h_a = R - sqrt((rho_a - R)^2 - l_a^2) - e_a. Only for full rounds (the optimiser's candidates)."""
    r = design.rack
    if r.tip_fillet_radius is not None:
        return design
    m = r.module
    target = ROUND_TARGET * m
    l_a = tangent_offsets(r)[0]
    if full_round_tip(r.addendum, l_a, r.convex_center_shift, r.convex_radius) >= target:
        return design
    disc = (r.convex_radius - target) ** 2 - l_a ** 2
    if disc <= 0:
        return design
    floor = design.drive.working_depth / 2 + ADDENDUM_CLEARANCE_MODULES * m
    h_a = max(target - math.sqrt(disc) - r.convex_center_shift, floor)
    if h_a >= r.addendum:
        return design
    try:
        return with_rack_values(design, addendum=h_a)
    except DesignError:
        return design


def with_root_round(design: Design) -> Design:
    """``design`` with e_f lowered, where its full root round R_f falls short of :data:`ROUND_TARGET`,
    to where R_f reaches it (l_f from tangency): the evolutionary stage's best candidates on the
    paper's drive buy meshing area with a thin FS tip, i.e. a large e_f and a root round far below
    0.4 m, and no move of e_a (the band search) mends that. R_f falls monotonically with e_f here
    (:func:`full_round_root` with l_f = (rho_f - e_f sin a_0)/cos a_0 + S_a/2); solved by bisection
    on the closed form to 1e-9 mm, within 0.3 m below the current e_f."""
    r = design.rack
    if r.root_fillet_radius is not None:
        return design
    m = r.module
    target = ROUND_TARGET * m
    ca, sa = math.cos(r.pressure_angle), math.sin(r.pressure_angle)
    half_pitch = math.pi * m / 2

    def root_round(e_f: float) -> float:
        l_f = (r.concave_radius - e_f * sa) / ca + math.pi * m / 4
        return full_round_root(r.dedendum, l_f, e_f, r.concave_radius, half_pitch)
    hi = r.concave_center_shift
    if root_round(hi) >= target:
        return design
    lo = hi - 0.3 * m
    if not root_round(lo) >= target:
        return design
    while hi - lo > 1e-9:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if root_round(mid) >= target else (lo, mid)
    try:
        return with_rack_values(design, concave_center_shift=lo)
    except DesignError:
        return design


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
    """Progress lines on stderr: evaluations spent (of the budget), time used and left, a text; lines
    wrapped at :data:`LINE_WIDTH` characters."""

    def __init__(self, enabled: bool, budget: int | None = None, counted: int = 0):
        """``counted``: evaluations already spent when this stage starts (its time rate excludes them)."""
        self.enabled, self.budget, self.counted, self.start = enabled, budget, counted, time.perf_counter()

    def line(self, count: int, text: str) -> None:
        if not self.enabled:
            return
        used = time.perf_counter() - self.start
        left = ""
        if self.budget and count > self.counted:
            left = f", ~{used / (count - self.counted) * max(0, self.budget - count):.0f} s left"
        head = f"[{count:4d}{'/' + str(self.budget) if self.budget else ''} {used:5.1f} s{left}] "
        print(textwrap.fill(head + text, LINE_WIDTH, subsequent_indent=" " * 8, break_on_hyphens=False),
              file=sys.stderr, flush=True)


#: Longest line the optimiser prints (progress lines and the command's report).
LINE_WIDTH = 100


def describe(o: Outcome) -> str:
    """One line on a candidate: its rack (lengths in modules, "m_n") and its key figures."""
    r = o.design.rack
    m = r.module
    rack = (f"a_0 {math.degrees(r.pressure_angle):.3f} deg, rho_a {r.convex_radius / m:.4f} m_n, rho_f/rho_a "
            f"{r.concave_radius / r.convex_radius:.4f}, e_a {r.convex_center_shift / m:.4f} m_n, "
            f"e_f {r.concave_center_shift / m:.4f} m_n, l_a {convex_offset(o.design) / m:.4f} m_n")
    if not o.built:
        return f"{rack} | not built: {o.reason}"
    f = o.figures
    return (f"{rack} | area {f['meshing_area_percent']:.1f}% (smooth {f['meshing_area_smooth_percent']:.1f}%) "
            f"contact {f['contact_percent']:.1f}% E_D out {f['gap_dedendum_outside_mm'] * 1e3:.2f} um "
            f"E_A out {f['gap_addendum_outside_mm'] * 1e3:.2f} um "
            f"edge {f['edge_contact_radial_extent_mm'] * 1e3:.1f} um | fails: {o.failed_codes}")
