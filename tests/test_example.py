"""The paper's worked example ("90 type"): its published results, and their convergence."""

import math

import numpy as np
import pytest

from strainwave.design.pipeline import Accuracy, evaluate

KEY_MM = ["fs_tip_thickness_mm", "gap_addendum_outside_mm", "gap_dedendum_outside_mm", "min_clearance_mm",
          "max_clearance_in_meshing_zone_mm", "cs_root_radius_mm"]
KEY_DEG = ["meshing_start_deg", "meshing_start_smooth_deg"]


def test_published_figures(example):
    f = example.figures
    assert f["fs_tip_thickness_mm"] == pytest.approx(0.3205, abs=1e-4)     # paper: 0.3205 mm
    # Paper: about 62 deg. Conjugate contact ends where the FS tip corner's path leaves the CS flank at
    # the CS tip circle (62.5978 deg, the CS composition's corner stretch); the smooth FS addendum's
    # contact ends at its envelope fold, 57.903 deg (the "near 57.9 deg").
    assert f["meshing_start_deg"] == pytest.approx(62.5978, abs=1e-3)
    assert f["meshing_start_smooth_deg"] == pytest.approx(57.9030, abs=1e-3)
    assert f["meshing_area_percent"] == pytest.approx(100 * f["meshing_start_deg"] / 90, abs=1e-9)   # paper: 69 %
    assert f["interference"] is False                                      # paper: no interference
    # The zero-backlash envelope touches the FS tooth: its smallest clearance is zero to numerical precision.
    assert abs(f["min_clearance_mm"]) < 1e-6
    assert 1e-3 < f["max_clearance_in_meshing_zone_mm"] < 1e-2


def test_figures_the_paper_does_not_give(example):
    f = example.figures
    # Conjugate contact: two intervals, one near the major axis (FS addendum, involute and dedendum) and
    # one ending at the meshing start (FS addendum, then its tip corner). The tip land on the CS root
    # near the major axis is root contact, reported apart and not counted.
    (a1, b1), (a2, b2) = f["contact_intervals_deg"]
    assert a1 == pytest.approx(2.3267, abs=1e-3) and b1 == pytest.approx(6.4926, abs=1e-3)
    assert a2 == pytest.approx(38.415, abs=1e-3) and b2 == f["meshing_start_deg"]
    assert f["contact_interval_parts"][1] == ["FS addendum", "FS tip corner"]
    assert f["root_contact_intervals_deg"][0][0] == 0.0 and f["root_contact_intervals_deg"][0][1] < a1 + 0.1
    assert f["contact_percent"] == pytest.approx((b1 - a1 + b2 - a2) / 90 * 100, abs=1e-9)
    # An independent route, the clearance of the FS outline (sampled) against the CS wall: zero while
    # the tip corner forms the flank up to the meshing start, opening right after it (10 nm 0.001 deg
    # later, 5 um 0.5 deg later). (Before 57.9 deg the contact point is the addendum's, between the
    # clearance route's samples: it cannot see it to better than a few um there.)
    start = math.radians(f["meshing_start_deg"])
    before = example.tooth_clearance(start - np.radians([1e-3, 0.5, 4.0]))
    after = example.tooth_clearance(start + np.radians([1e-3, 0.5, 5.0, 20.0]))
    assert np.all(np.abs(before) < 1e-8) and np.all(after > 5e-6)
    # The 1 um near-contact band is much wider than conjugate contact (the flanks part quadratically).
    assert f["near_contact_tolerance_mm"] == 1e-3 and 40 < f["near_contact_percent"] < 50
    # The double-envelope gap is micrometre-level both ways, and moves by tenths of a micrometre for a
    # 0.1 % change of r or w_0 (docs/readings.md: ill-conditioned).
    assert 1e-4 < f["gap_addendum_outside_mm"] < 0.0036
    assert f["gap_addendum_outside_with_tip_corner_mm"] > f["gap_addendum_outside_mm"]
    sens = [g["gap_addendum_outside_mm"] for g in f["gap_sensitivity"].values()]
    assert len(sens) == 4 and max(abs(s - f["gap_addendum_outside_mm"]) for s in sens) > 1e-4
    # The FS tip corner forms the CS wall just above its tip circle: edge contact (the paper says none).
    assert f["edge_contact"] is True
    assert f["edge_contact_radial_extent_mm"] == pytest.approx(0.0529, abs=1e-4)


def test_checks_table_is_complete(example):
    names = [c.name for c in example.checks]
    for n in ("FS tip thickness", "meshing area", "E_A contains E_D", "double-envelope gap", "no interference",
              "no edge contact", "tip round R_a", "root round R_f"):
        assert n in names
    by = {c.name: c for c in example.checks}
    assert by["FS tip thickness"].passed and by["meshing area"].passed and by["no interference"].passed
    assert not by["no edge contact"].passed


def test_refining_every_grid_changes_no_key_figure(example_design, example):
    fine = evaluate(example_design, Accuracy().refined(4), sensitivity=False)
    # Millimetre figures to 5e-7 mm; the conjugate contact figures to 1e-4 deg (measured ~1e-7).
    for k in KEY_MM:
        assert abs(fine.figures[k] - example.figures[k]) <= 5e-7, k
    for k in KEY_DEG:
        assert abs(fine.figures[k] - example.figures[k]) <= 1e-4, k
    ends = np.array(fine.figures["contact_intervals_deg"]) - np.array(example.figures["contact_intervals_deg"])
    assert np.max(np.abs(ends)) <= 1e-4


@pytest.mark.parametrize("accuracy", [Accuracy().shifted(-0.29), Accuracy().refined(2).shifted(0.37)],
                         ids=["shifted", "halved-and-shifted"])
def test_halving_and_shifting_every_grid_moves_no_contact_figure(example_design, example, accuracy):
    # Conjugate contact is decided on exact envelope points: its ends do not follow the grids.
    other = evaluate(example_design, accuracy, sensitivity=False)
    for k in KEY_DEG:
        assert abs(other.figures[k] - example.figures[k]) <= 1e-4, k
    for key in ("contact_intervals_deg", "root_contact_intervals_deg"):
        ends = np.array(other.figures[key]) - np.array(example.figures[key])
        assert np.max(np.abs(ends)) <= 1e-4, key
    assert [c.passed for c in other.checks] == [c.passed for c in example.checks]


def test_an_independent_route_finds_the_same_meshing_start(example_design, example):
    # The clearance route (sampled FS outline against the CS solid, no envelope points) with a 0.1 nm
    # band: its last near-contact end is the conjugate meshing start to 1e-3 deg (there the tip
    # corner, which that route samples exactly, leaves the CS flank at r_aG).
    from dataclasses import replace
    tight = replace(example_design, analysis=replace(example_design.analysis, near_contact_tolerance=1e-7))
    f = evaluate(tight, sensitivity=False).figures
    assert f["near_contact_intervals_deg"][-1][1] == pytest.approx(example.figures["meshing_start_deg"], abs=1e-3)


def test_the_summary_shows_the_sensitivity_of_the_value_the_gap_check_judges(example):
    """The double-envelope gap check judges E_A with the tip corner; the summary's sensitivity rows give
    it beside E_A and E_D (it was only in the JSON): 1.192-2.140 um over the four runs, the README's
    "1.19-2.14 um for a 0.1 % change"."""
    from strainwave.cli.main import summary
    text = summary(example)
    corner = [g["gap_addendum_outside_with_tip_corner_mm"] * 1e3 for g in example.figures["gap_sensitivity"].values()]
    assert min(corner) == pytest.approx(1.192, abs=5e-4) and max(corner) == pytest.approx(2.140, abs=5e-4)
    for key, g in example.figures["gap_sensitivity"].items():
        assert f"{key:28s}" in text and f"/ {g['gap_addendum_outside_with_tip_corner_mm'] * 1e3:7.3f} um" in text


def test_the_summary_gives_the_edge_contact_the_check_judges(example):
    """The summary gave the FS tip corner's stretch only as the composition row (46.8720-46.9244 mm at
    phi 57.90-62.60 deg, where the corner is the wall); the edge contact (its path on the wall within
    the conjugate tolerance, README: R 46.925 mm, phi 57.86-62.60 deg) has its own line."""
    from strainwave.cli.main import summary
    f = example.figures
    line = next(t for t in summary(example).splitlines() if t.startswith("  edge contact:"))
    assert f"({f['edge_contact_radial_extent_mm'] * 1e3:.3f} um)" in line and "R 46.9249 mm" in line
    assert "phi 57.858-62.598 deg" in line and "within 1e-06 mm" in line


def test_the_summary_checks_give_their_values_units(example):
    from strainwave.cli.main import summary
    text = summary(example)
    assert "[pass] FS tip thickness             0.320484 mm    >= 0.2 m_n" in text
    assert "[pass] meshing area                  69.5531 %     > 30 %" in text
    assert "[pass] no undercut                         0       generated FS profile" in text


def test_the_paper_range_of_l_holds_l_a_and_not_l_f(example):
    """0.70-0.75 m fits l_a (the example's 0.725 m) and not l_f (2.356 m, misprint 6): no warning on l_f,
    whose range does not apply; an l_a outside it is still warned of."""
    from strainwave.meshing.checks import recommended_ranges
    assert not [w for w in example.warnings if w.startswith("l_f")]
    derived = dict(example.tooth.derived, convex_center_offset_exact_mm=0.8 * example.design.drive.module)
    (la,) = [w for w in recommended_ranges(example.design, derived) if w.startswith("l_a / m")]
    assert "0.8 is outside the paper's recommended 0.7-0.75" in la


def test_the_rack_block_says_what_its_pairs_are(example):
    from strainwave.cli.main import summary
    text = summary(example)
    assert "  convex_tangent_point_mm            (0.259222, 0.079407)" in text
    assert "a height_*_mm is the part's (lowest, highest) y" in text
