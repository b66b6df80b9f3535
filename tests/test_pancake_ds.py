"""The pancake drive's dynamic spline (DS, Z_D = Z_R) against the CS of the same drive (design.pancake).

The two splines mate with the same FS tooth and are placed on the same circles (r_G = 47.16 mm, r_aG =
46.872 mm), so every figure of the tooth and of those circles agrees; the motion differs (Z_R / Z_D =
1 against Z_R / Z_G), so every figure of the envelopes differs. On the DS the right flank forms its
wall at phi < 0, and every phi figure is folded into the quarter wave [0, 90 deg] as the CS's are.
"""

import math
from pathlib import Path

import numpy as np
import pytest

from strainwave.design.files import load_design
from strainwave.design.pancake import dynamic_spline_design
from strainwave.design.pipeline import evaluate
from strainwave.meshing.circular_spline import candidates
from strainwave.meshing import double_envelope

PANCAKE = Path(__file__).resolve().parent.parent / "examples" / "paper-90-pancake.toml"
R_TIP, R_REF = 47.16 - 0.288, 47.16      # r_aG = r_G - h_n / 2 and r_G, of the CS and of the DS


@pytest.fixture(scope="module")
def cs():
    return evaluate(load_design(PANCAKE))


@pytest.fixture(scope="module")
def ds():
    return evaluate(dynamic_spline_design(load_design(PANCAKE)))


def _rows(ev):
    return {r["source"]: r for r in ev.composition}


def test_the_tooth_and_the_circles_agree_and_the_envelopes_do_not(cs, ds):
    for key in ("fs_tip_thickness_mm", "fs_tip_radius_mm", "cs_tip_radius_mm", "undercut"):
        assert ds.figures[key] == cs.figures[key], key
    assert ds.design.drive.cs_pitch_radius == cs.design.drive.cs_pitch_radius == pytest.approx(R_REF, abs=1e-12)
    assert ds.figures["cs_tip_radius_mm"] == pytest.approx(R_TIP, abs=1e-12)
    assert ds.figures["meshing_start_deg"] == pytest.approx(28.186, abs=1e-3)
    assert cs.figures["meshing_start_deg"] == pytest.approx(62.598, abs=1e-3)


def test_cs_double_envelopes_are_compared_where_its_profile_is_in_the_addendum_zone(cs):
    # The CS's double envelopes, unchanged: E_A and E_D both of phi > 0, the outer of the two in
    # [r_aG, r_G] on every compared ray (docs/readings.md, "E_A and E_D").
    f, g = cs.figures, cs.gap
    outer = np.maximum(g.radius_a, g.radius_d)
    assert outer.min() >= R_TIP - 1e-9 and outer.max() <= R_REF + 1e-9
    assert f["gap_zone_radius_mm"] == pytest.approx([46.9233, 47.0747], abs=1e-4)
    assert f["gap_addendum_outside_mm"] == pytest.approx(0.573e-3, abs=1e-6)
    assert f["gap_dedendum_outside_mm"] == pytest.approx(1.308e-3, abs=1e-6)
    assert f["gap_addendum_outside_with_tip_corner_mm"] == pytest.approx(1.666e-3, abs=1e-6)


def test_ds_has_no_double_envelope_in_its_addendum_zone(ds):
    # Before, E_D was the FS dedendum's envelope at phi 61-78 deg, where the right flank is withdrawn
    # from the DS wall (it never comes up to r_aG): "E_A outside E_D by 656.8 um" on R 46.148-47.16
    # measured the distance between the two halves of the motion.
    f = ds.figures
    for key in ("gap_addendum_outside_mm", "gap_dedendum_outside_mm", "gap_addendum_outside_with_tip_corner_mm"):
        assert math.isnan(f[key]), key
    assert all(math.isnan(r) for r in f["gap_zone_radius_mm"])
    assert all(math.isnan(v) for run in f["gap_sensitivity"].values() for v in run.values())
    checks = {c.id: c for c in ds.checks}
    for key in ("ea_contains_ed", "double_envelope_gap"):
        assert checks[key].value is None and not checks[key].passed and "no double conjugacy" in checks[key].note
    cands = candidates(ds.branches)
    smooth = [c for c in cands if c.source in ("FS addendum", "FS dedendum")]
    withdrawn = [c for c in smooth if c.phi.min() > 0]
    meshing = [c for c in smooth if c.phi.max() < 0]
    assert withdrawn and meshing
    deepest = max(float(c.radius(c.theta).max()) for c in withdrawn)
    assert deepest == pytest.approx(46.766, abs=1e-3) and deepest < R_TIP
    kept = double_envelope.meshing_half(cands)
    assert [c for c in cands if c not in kept] == withdrawn
    # In the meshing half the FS addendum forms the DS wall above R 47.1356 (only its top 24 um in the
    # zone) and the FS dedendum below 46.9356, the involute between: E_A ends at theta 0.463 deg,
    # E_D begins at 0.539 deg, so no ray has both.
    add = max(c.theta_max for c in meshing if c.source == "FS addendum")
    ded = min(c.theta_min for c in meshing if c.source == "FS dedendum")
    assert math.degrees(add) == pytest.approx(0.4628, abs=1e-4) and math.degrees(ded) == pytest.approx(0.5387, abs=1e-4)
    rows = _rows(ds)
    assert rows["FS involute"]["r_min_mm"] == pytest.approx(46.9356, abs=1e-4)
    assert rows["FS involute"]["r_max_mm"] == pytest.approx(47.1356, abs=1e-4)
    assert rows["FS dedendum"]["r_min_mm"] == pytest.approx(R_TIP, abs=1e-9)


def test_ds_edge_contact_is_folded_into_the_quarter_wave(cs, ds):
    # The DS's tip corner forms its wall at phi -16.33..-0.19 deg; its meshing part (below the root
    # zone) from |phi| 4.579 deg, where root contact ends and meshing contact begins, to 16.400 deg,
    # 0.07 deg past the smooth flank's first contact at 16.329 (the corner stays within the 1 nm
    # conjugate tolerance there, as on the CS: 57.858-62.598 deg against 57.903). It read [[0.0, -4.579]].
    f = ds.figures
    [[lo, hi]] = f["edge_contact_phi_deg"]
    assert (lo, hi) == (pytest.approx(4.5793, abs=1e-4), pytest.approx(16.3996, abs=1e-4))
    assert lo == pytest.approx(f["contact_intervals_deg"][0][0], abs=1e-9)
    assert lo == pytest.approx(f["root_contact_intervals_deg"][0][1], abs=1e-4)
    smooth_start = f["contact_smooth_intervals_deg"][0][0]
    assert smooth_start == pytest.approx(16.3289, abs=1e-4) and smooth_start < hi
    corner = _rows(ds)["FS tip corner"]
    assert -corner["phi_min_deg"] == pytest.approx(16.33, abs=0.01) and corner["phi_max_deg"] < 0
    [[cs_lo, cs_hi]] = cs.figures["edge_contact_phi_deg"]
    assert (cs_lo, cs_hi) == (pytest.approx(57.8575, abs=1e-4), pytest.approx(62.5978, abs=1e-4))
    assert cs_hi == pytest.approx(cs.figures["meshing_start_deg"], abs=1e-9)
    assert f["edge_contact_radial_extent_mm"] == pytest.approx(0.04569, abs=1e-5)


def test_a_cs_flank_meshes_in_one_half_and_keeps_every_branch(cs):
    cands = candidates(cs.branches)
    smooth = [c for c in cands if c.source in ("FS addendum", "FS dedendum")]
    assert smooth and all(c.phi.min() > 0 for c in smooth)
    assert double_envelope.meshing_half(cands) == cands


def test_ds_checks_name_the_dynamic_spline(cs, ds):
    # The DS is evaluated as the CS (design.pancake); its checks' text says which spline it judges.
    ds_checks, cs_checks = ({c.id: c for c in ev.checks} for ev in (ds, cs))
    assert "forms no DS flank" in ds_checks["no_edge_contact"].rule
    assert "forms no CS flank" in cs_checks["no_edge_contact"].rule
    assert "the DS addendum zone" in ds_checks["double_envelope_gap"].note


def test_export_of_the_ds_names_its_files_and_lines_after_the_ds(tmp_path):
    """--spline dynamic writes ds.* and ds-cutter.* (beside a CS export's cs.* and cutter.*, not over
    them) and its cutter lines speak of the DS."""
    import subprocess
    import sys
    out = tmp_path / "parts"
    run = [sys.executable, "-m", "strainwave", "export", str(PANCAKE), "--format", "svg", "--out", str(out)]
    cs = subprocess.run(run + ["--part", "cs"], capture_output=True, text=True)
    ds = subprocess.run(run + ["--part", "cs", "--spline", "dynamic"], capture_output=True, text=True)
    assert cs.returncode == 0 and ds.returncode == 0, cs.stderr + ds.stderr
    assert sorted(p.name for p in out.iterdir()) == ["cs.svg", "ds.svg"]
    cutter = subprocess.run(run + ["--part", "cutter", "--spline", "dynamic"], capture_output=True, text=True)
    assert cutter.returncode == 0, cutter.stderr
    assert (out / "ds-cutter.svg").is_file()
    assert "DS cutter: 60 teeth" in cutter.stdout and "DS regenerated from the cutter" in cutter.stdout
    assert "+ where the regenerated DS has less material, - more" in cutter.stdout
    assert "CS" not in cutter.stdout


def test_ds_outlines_name_the_ds(ds):
    """The DS drawing's wall segments, tip land and the cutter's title say DS (they said CS)."""
    from strainwave.outputs import exports as X
    outline = X.cs_outline(ds)
    names = {p.segment.name for p in outline.pieces}
    assert names and all(n.startswith("DS ") for n in names), names
    d = ds.design.drive
    cutter = X.shaper_cutter(ds.wall, ds.cs_tip_theta, d.circular_spline_teeth, d.module, X.CutterOptions(teeth=60))
    cutter = X.shaper_cutter(ds.wall, ds.cs_tip_theta, d.circular_spline_teeth, d.module, X.CutterOptions(teeth=60),
                             d.mating_spline)
    outline = X.cutter_outline(cutter)
    assert outline.title.startswith("DS shaper cutter, 60 teeth")
    # Its segments are named from the DS wall they envelope ("cutter (DS wall (FS addendum))").
    sources = {p.segment.name for p in outline.pieces if "(" in p.segment.name}
    assert sources and not any("CS" in name for name in sources), sources
