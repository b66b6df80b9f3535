"""The paper's worked example ("90 type"): its published results, and their convergence."""

import math

import numpy as np
import pytest

from strainwave.design.pipeline import Accuracy, evaluate

KEY_MM = ["fs_tip_thickness_mm", "gap_addendum_outside_mm", "gap_dedendum_outside_mm", "min_clearance_mm",
          "max_clearance_in_meshing_zone_mm", "cs_root_radius_mm"]
KEY_DEG = ["meshing_start_deg"]


def test_published_figures(example):
    f = example.figures
    assert f["fs_tip_thickness_mm"] == pytest.approx(0.3205, abs=1e-4)     # paper: 0.3205 mm
    assert f["meshing_start_deg"] == pytest.approx(62.6, abs=0.2)          # paper: about 62 deg
    assert f["meshing_area_percent"] == pytest.approx(69.6, abs=0.3)       # paper: 69 %
    assert f["interference"] is False                                      # paper: no interference
    # The zero-backlash envelope touches the FS tooth: its smallest clearance is zero to numerical precision.
    assert abs(f["min_clearance_mm"]) < 1e-6
    assert 1e-3 < f["max_clearance_in_meshing_zone_mm"] < 1e-2


def test_figures_the_paper_does_not_give(example):
    f = example.figures
    # Contact is not continuous over the meshing zone: two intervals, 0-13 deg and 34-62.7 deg.
    assert len(f["contact_intervals_deg"]) == 2
    # The meshing start is where the tooth's clearance leaves the contact tolerance, for good.
    tol = example.design.analysis.contact_tolerance
    start = math.radians(f["meshing_start_deg"])
    after = example.tooth_clearance(start + np.radians([1e-3, 0.5, 5.0, 20.0]))
    before = example.tooth_clearance(start - np.radians([1e-3, 0.5, 5.0, 20.0]))
    assert np.all(after > tol) and np.all(before <= tol)
    assert 40 < f["contact_percent"] < 50
    # The double-envelope gap is micrometre-level both ways, and moves by tenths of a micrometre for a
    # 0.1 % change of r or w_0 (docs/readings.md: ill-conditioned).
    assert 1e-4 < f["gap_addendum_outside_mm"] < 0.0036
    sens = [g["gap_addendum_outside_mm"] for g in f["gap_sensitivity"].values()]
    assert len(sens) == 4 and max(abs(s - f["gap_addendum_outside_mm"]) for s in sens) > 1e-4
    # The FS tip corner forms the CS wall just above its tip circle: edge contact (the paper says none).
    assert f["edge_contact"] is True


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
    # The issue asks for 1e-6 mm and 0.01 deg; measured 2.2e-7 mm and 8e-4 deg.
    for k in KEY_MM:
        assert abs(fine.figures[k] - example.figures[k]) <= 5e-7, k
    for k in KEY_DEG:
        assert abs(fine.figures[k] - example.figures[k]) <= 0.005, k
    assert abs(fine.figures["contact_percent"] - example.figures["contact_percent"]) <= 0.01 / 90 * 100 * 2
