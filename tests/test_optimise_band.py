"""The optimiser's band walk and fallback ranking on a cheap surrogate (issue 8 item 6).

The surrogate stands in for the pipeline: E_D-outside grows linearly in e_a (0.3 um per um above
where E_D emerges, as measured on the paper's drive), the FS tip corner touches the CS flank until
E_D stands out by ``need``, and containment fails above the tolerance; so the band is known exactly.
"""

import math
from dataclasses import dataclass

import pytest

from strainwave.design.files import paper_example
from strainwave.design.optimise import CHECK_CODES, Outcome, band_search, convex_offset
from strainwave.design.optimise.candidates import closeness

PAPER = paper_example()
M = PAPER.rack.module
TOL = PAPER.analysis.containment_tolerance          # 5e-5 mm


@dataclass(frozen=True)
class Check:
    name: str
    passed: bool


def surrogate(emerge: float, need: float, slope: float = 0.3, calls: list | None = None):
    """An assess function: E_D outside E_A = slope (e_a - emerge) (0 below), edge contact below ``need``."""
    def assess_fn(design):
        if calls is not None:
            calls.append(design.rack.convex_center_shift)
        g = max(0.0, slope * (design.rack.convex_center_shift - emerge))
        v = dict.fromkeys(CHECK_CODES, 0.0)
        v["E_A contains E_D"] = max(0.0, g - TOL) / TOL
        v["no edge contact"] = 1.0 if g < need else 0.0
        checks = tuple(Check(name, v[name] == 0) for name in CHECK_CODES)
        figures = {"gap_dedendum_outside_mm": g}
        return Outcome(design, figures, checks, sum(v.values()), v, -g)
    return assess_fn


@pytest.mark.parametrize("need", [0.5 * TOL, 0.8 * TOL, 0.1 * TOL])
def test_band_search_lands_in_the_middle_of_a_narrow_band(need):
    # The band in e_a: [emerge + need/slope, emerge + TOL/slope]; at need = 0.8 TOL it is 0.033 um
    # wide, narrower than the old fixed resolution (2e-4 m = 0.072 um), which could not find it.
    e0 = PAPER.rack.convex_center_shift
    emerge = e0 + 0.0123
    low, high = emerge + need / 0.3, emerge + TOL / 0.3
    calls = []
    found = band_search(PAPER, convex_offset(PAPER), e0, surrogate(emerge, need, calls=calls), lambda *a: None,
                        refine=16, centre=True)
    assert found is not None and found.passed
    e = found.design.rack.convex_center_shift
    # In the middle to within the band's resolution (a tenth of the containment tolerance in e_a,
    # 5 nm) plus the file's 1 nm rounding of lengths.
    assert abs(e - 0.5 * (low + high)) <= TOL / 10 + 2e-6
    assert len(calls) <= 40


def test_band_search_reports_a_missing_band():
    # Edge contact ends only after containment fails: no passing e_a; the search must say so.
    e0 = PAPER.rack.convex_center_shift
    found = band_search(PAPER, convex_offset(PAPER), e0, surrogate(e0 + 0.01, 1.2 * TOL), lambda *a: None,
                        refine=16, centre=True)
    assert found is None


def test_fallback_prefers_the_design_nearest_to_passing():
    # A root round 3.5x too small (0.72) against a design failing containment, the gap and the tip
    # round by less (0.2, 0.04, 0.5; sum 0.74): the summed violations rank the first ahead, the
    # closeness key (largest single violation first) the second.
    def outcome(**v):
        full = dict.fromkeys(CHECK_CODES, 0.0)
        full.update(v)
        return Outcome(PAPER, {}, (), sum(full.values()), full, 0.0)
    round_far = outcome(**{"root round R_f": 0.72})
    two_near = outcome(**{"E_A contains E_D": 0.2, "double-envelope gap": 0.04, "tip round R_a": 0.5})
    assert round_far.violation < two_near.violation
    assert closeness(two_near) < closeness(round_far)
    assert min([round_far, two_near], key=closeness) is two_near
    assert closeness(Outcome(PAPER, None, (), math.inf, {}, math.inf)) > closeness(round_far)


def test_rounds_are_bought_with_h_a_and_e_f_without_moving_the_band():
    # The paper's drive at a_0 15 deg, l_a 0.70 m, rho_f/rho_a 1.0238, e_f 0.1306 m: E_D stands out
    # of E_A by 0.045 um (in the band) but the full tip round is 0.353 m < 0.4 m with the example's
    # h_a = h_n/2 + 0.2208 m. Lowering h_a to its floor h_n/2 + 0.2 m mends R_a (0.424 m) and leaves
    # the double envelopes where they were.
    from strainwave.design.optimise import SEARCH_ACCURACY, from_offset_and_shift, with_rack_values
    from strainwave.design.optimise.candidates import ROUND_TARGET, addendum_for_tip_round, with_root_round
    from strainwave.design.pipeline import evaluate
    from strainwave.geometry.rack import build_rack
    d = with_rack_values(PAPER, pressure_angle_deg=15.0, concave_center_shift=0.1306 * M,
                         convex_radius=PAPER.rack.convex_radius, concave_radius=1.0238 * PAPER.rack.convex_radius)
    d = from_offset_and_shift(d, 0.70 * M, 0.2355 * M)
    mended = addendum_for_tip_round(d)
    tip = build_rack(mended.rack).derived["tip_fillet_radius_mm"] / M
    assert build_rack(d.rack).derived["tip_fillet_radius_mm"] / M < 0.4 < tip
    assert mended.rack.addendum == pytest.approx(PAPER.drive.working_depth / 2 + 0.2 * M, abs=1e-6)
    before, after = (evaluate(x, SEARCH_ACCURACY, sensitivity=False).figures for x in (d, mended))
    for key in ("gap_dedendum_outside_mm", "gap_addendum_outside_mm", "tip_corner_clearance_mm"):
        assert after[key] == pytest.approx(before[key], abs=2e-6)      # 2 nm
    # A root round far too small (e_f 0.2381 m: R_f 0.137 m) is mended by e_f to the target.
    thin = with_rack_values(d, concave_center_shift=0.2381 * M)
    fixed = with_root_round(thin)
    assert build_rack(thin.rack).derived["root_fillet_radius_mm"] / M < 0.2
    assert build_rack(fixed.rack).derived["root_fillet_radius_mm"] / M == pytest.approx(ROUND_TARGET, abs=1e-5)
    assert fixed.rack.concave_center_shift < thin.rack.concave_center_shift
    assert with_root_round(fixed) is fixed and addendum_for_tip_round(mended) is mended


def test_a_margin_below_the_search_floor_says_how_far_down_it_failed():
    # A fake judge failing once e_a has moved by more than 5 nm up: halving from 1 um to 1/64 um
    # (15.6 nm) still fails, so the margin is 0 and the summary names the smallest move tried.
    from strainwave.design.optimise.robustness import Tolerances, robustness
    e0 = PAPER.rack.convex_center_shift

    def judge(d):
        return "E_A contains E_D" if d.rack.convex_center_shift - e0 > 5e-6 else ""
    rob = robustness(PAPER, ("convex_center_shift",), Tolerances(), failing=judge)
    up = [m for m in rob.margins if m.sign > 0][0]
    assert up.margin == 0 and up.smallest_failing == pytest.approx(1e-3 / 64)
    assert rob.summary().endswith("e_a +, which fails already at 0.0156 um, inside its tolerance of 1 um (E_A contains E_D)")
