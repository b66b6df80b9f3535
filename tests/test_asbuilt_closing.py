"""The drive as built: which closings the turn counts, its TE extremes, how often the turn repeats.

Closings past radial contacts (docs/asbuilt.md, "The fixed-CS solver"): the involute example is a
zero-root-clearance pair; next to the major axis the FS tip land lies on the CS root, a radial contact
(no lever about the CS axis). A CS thinned by t turns each CS wall by eps = t / (2 r_G) about the CS
centre, so every flank closes later by eps (to first order in w/r) whichever contact closes it, and
every tooth's backlash grows by t / r_G: the uniform-thinning identity, independent of the solver.
"""

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from strainwave.asbuilt.analysis import SCREEN_MM, _gear, run_turn
from strainwave.asbuilt.modify import modified_pair
from strainwave.asbuilt.pose import ideal_output, tooth_state
from strainwave.cli.main import main
from strainwave.design.files import load_design
from strainwave.design.pancake import dynamic_spline_design
from strainwave.design.pipeline import evaluate
from strainwave.drive.kinematics import to_cs
from strainwave.meshing.contact import solid_clearance

def test_the_dynamic_spline_turn_repeats_once_more_per_output_turn_than_the_cs_turn(capsys):
    """A pancake drive's output is its DS, turning with the FS: the generator turns Z_G / (Z_G - Z_R) =
    131 times against it per output turn, not the ratio 130 (its turns against the fixed CS). The
    second route: the CS stage's own kinematics (solver.ideal_output, CS fixed) turned into the DS's
    frame, which turns with the FS."""
    d = load_design("examples/paper-90-pancake.toml")
    ds = dynamic_spline_design(d)
    psi = 2 * math.pi * d.drive.ratio                       # generator turns (CS fixed) for one output turn
    output = float(ideal_output(psi, d.drive))
    assert output == pytest.approx(-2 * math.pi, rel=1e-12)
    against_ds = (psi - output) / (2 * math.pi)            # the DS (the output) turns with the FS
    assert against_ds == pytest.approx(131.0, rel=1e-12)
    assert ds.drive.wg_turns_against_mating_spline_per_output_turn == pytest.approx(against_ds, rel=1e-12)
    assert d.drive.wg_turns_against_mating_spline_per_output_turn == pytest.approx(psi / (2 * math.pi), rel=1e-12) == 130.0
    assert main(["analyse", "examples/paper-90-pancake.toml", "--spline", "dynamic", "--steps", "1",
                 "--torque", "0"]) == 0
    assert "turn against the DS (1 step per DS pitch; it repeats 131 times per output turn)" in capsys.readouterr().out


ARCSEC = math.degrees(1.0) * 3600
THINNING = 0.001                  # mm: the CS tooth 1 um thinner ([errors] cs_thickness = -0.001)


@pytest.fixture(scope="module")
def involute():
    d = load_design(Path(__file__).resolve().parents[1] / "examples" / "paper-90-involute.toml")
    ev = evaluate(d, sensitivity=False)
    turns = {}
    for e in (0.0, -THINNING):
        d2 = replace(d, errors=replace(d.errors, cs_thickness=e))
        turns[e] = run_turn(d2, modified_pair(replace(ev, design=d2)), d.drive.max_radial_deformation, 4)
    return d, ev, turns[0.0], turns[-THINNING]


def test_uniform_thinning_opens_every_tooth_and_the_smallest_by_t_over_r_g(involute):
    """Before, the smallest tooth backlash went 2.90 -> 11.25 arcsec: the teeth at phi = +-0.69 deg,
    whose first contact under the thinned CS is the radial one of the FS tip on the CS root, were
    dropped unsolved, and the next smallest tooth stood in. Now every tooth grows by t / r_G
    (4.374 arcsec; measured 4.398-4.407, the 0.8 % of w/r above it), the smallest too."""
    d, _, ideal, thin = involute
    opens = THINNING / d.drive.cs_pitch_radius * ARCSEC
    both = np.isfinite(ideal.tooth_backlash) & np.isfinite(thin.tooth_backlash)
    growth = (thin.tooth_backlash - ideal.tooth_backlash)[both] * ARCSEC
    assert growth.min() == pytest.approx(opens, rel=0.01)
    assert growth.max() == pytest.approx(opens, rel=0.01)
    smallest = (np.nanmin(thin.tooth_backlash) - np.nanmin(ideal.tooth_backlash)) * ARCSEC
    assert smallest == pytest.approx(opens, rel=0.01)


def test_thinning_leaves_no_flank_unsolved_but_past_the_screen(involute):
    """A flank that closes on the unthinned pair closes on the thinned one too, unless the thinning
    opened it past the screen (SCREEN_MM at the ideal position: one flank of each position at
    phi = +-17.3 deg, 30.04 um open). Before, four flanks a side next to the major axis were lost
    (nearest point radial: the FS tip land 0.02-2.4 um over the CS root)."""
    _, _, ideal, thin = involute
    a, b = ideal.table, thin.table
    for before, after, open_by in ((a.plus, b.plus, b.clearance_plus), (a.minus, b.minus, b.clearance_minus)):
        lost = np.isfinite(before) & ~np.isfinite(after)
        assert np.all(open_by[lost] > SCREEN_MM)


def _dense(segment, spacing):
    """Points of an exact FS segment about ``spacing`` (mm) apart."""
    coarse = segment.point(np.linspace(segment.u_start, segment.u_end, 200))
    count = int(np.sum(np.linalg.norm(np.diff(coarse, axis=0), axis=1)) / spacing) + 2
    return segment.point(np.linspace(segment.u_start, segment.u_end, count))


@pytest.mark.parametrize("position, contact", [(1, "the FS tip corner, climbing the CS root round"),
                                               (2, "the involute flank")])
def test_a_flank_past_a_radial_touch_closes_where_a_scan_of_its_flank_closes(involute, position, contact):
    """Brute force: the thinned right flank's clearance over its exact outline off the tip land (the
    tip land is the radial contact here), 0.2 um apart, scanned in 0.01 arcsec steps from the ideal
    position and bisected at its first sign change, closes where the solver says, 2.2 arcsec after
    the unthinned closing (eps = t / (2 r_G) = 2.187 arcsec; 0.8 % more for w/r). Before, the
    position was left open (no closing)."""
    d, ev, ideal, thin = involute
    d2 = replace(d, errors=replace(d.errors, cs_thickness=-THINNING))
    pair = modified_pair(replace(ev, design=d2))
    gear = _gear(d2, pair, d.drive.max_radial_deformation)
    t = thin.table
    row = slice(position, position + 1)
    psi, body = t.body[row] - t.phi[row], t.body[row]
    flank = np.concatenate([_dense(seg, 2e-4) for seg in pair.fs.flank])

    def clearance(delta_arcsec):
        state = tooth_state(gear, body + delta_arcsec / ARCSEC, psi, np.zeros((1, 2)), False).per_point()
        return float(np.min(solid_clearance(pair.wall, pair.tip_theta, pair.half_pitch, to_cs(flank[None], state))))

    grid = np.arange(0.0, 20.0, 0.01)
    k = next(i for i, x in enumerate(grid) if clearance(x) <= 0)
    lo, hi = grid[k - 1], grid[k]
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if clearance(mid) > 0 else (lo, mid)
    assert np.isfinite(t.plus[position]), contact
    assert t.plus[position] * ARCSEC == pytest.approx(hi, abs=1e-3), contact
    eps = THINNING / (2 * d.drive.cs_pitch_radius) * ARCSEC
    assert (t.plus[position] - ideal.table.plus[position]) * ARCSEC == pytest.approx(eps, rel=0.012)


def test_the_radial_bound_is_stated_beside_the_tooth_backlash(capsys):
    """The lever bound that decides which contacts close a flank (RADIAL_LEVER_FRACTION r_G) is an
    engineering setting behind the smallest tooth backlash: it is in the JSON and on its line."""
    from strainwave.asbuilt.turn import RADIAL_LEVER_FRACTION
    from strainwave.cli.main import main
    assert main(["analyse", "examples/paper-90-involute.toml", "--torque", "0", "--sections", "1", "--steps", "1",
                 "--json", "-"]) == 0
    captured = capsys.readouterr()
    figures = json.loads(captured.out)["figures"]
    assert figures["radial_lever_limit_mm_per_rad"] == pytest.approx(RADIAL_LEVER_FRACTION * 47.16, rel=1e-12)
    line = next(ln for ln in captured.err.splitlines() if "smallest tooth backlash" in ln)
    assert "lever under 9.43 mm/rad = 0.2 r_G are radial" in line


@pytest.mark.parametrize("root, slope", [(1e-5, 1e7), (0.009, 1.0), (-0.0095, 1.0), (3e-13, 1.0)])
def test_the_closing_search_brackets_every_root_within_the_search_limit(root, slope):
    """The closing search (solver._bracketed) from a clearance over a poor slope estimate: a root at
    1e-5 rad with a slope estimate 1e7 times too steep (its first step 3.8e-11 rad: 14 doublings of
    it reach 7.5e-7 rad, and the root read open), a root just inside SEARCH_LIMIT on either side (the
    first step, 1.2 times the linear estimate, passed the limit and was never evaluated), and a root
    nearer than the smallest first step. Each is found to 1e-13 rad; a root past the limit is open."""
    from strainwave.asbuilt.solver import SEARCH_LIMIT, _bracketed

    def clearance(x, _sel):
        # Nonlinear, so a secant step misjudges it: falls 38 mm/rad near the root, opens slowly far from it.
        return np.sign(root) * (38.0 * (root - x) + 1e3 * (root - x) ** 3)

    a = np.zeros(1)
    got = _bracketed(clearance, a, clearance(a, None), np.array([np.sign(root) * slope * 38.0]), np.arange(1))
    assert got[0] == pytest.approx(root, abs=1e-13)
    beyond = 1.01 * SEARCH_LIMIT

    def far(x, _sel):
        return 38.0 * (beyond - x)

    assert np.isnan(_bracketed(far, a, far(a, None), np.array([38.0]), np.arange(1))[0])
