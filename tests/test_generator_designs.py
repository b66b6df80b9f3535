"""Every command with every wave generator (examples/paper-90-*.toml), and the generators' bad input."""

import json
import math
from pathlib import Path

import pytest
import tomllib
import tomlkit

import strainwave
from strainwave.cli.main import main
from strainwave.design.files import load_design
from strainwave.drive.generators import registry

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
FILES = {"four-force": "paper-90.toml", **{t: f"paper-90-{t}.toml" for t in registry() if t != "four-force"}}


def test_every_generator_has_an_example():
    for wg_type, name in FILES.items():
        assert load_design(EXAMPLES / name).wave_generator.type == wg_type


@pytest.mark.parametrize("wg_type", sorted(set(FILES) - {"four-force"}))
def test_design_runs_under_every_generator(wg_type, tmp_path, capsys):
    out = tmp_path / "d.json"
    assert main(["design", str(EXAMPLES / FILES[wg_type]), "--json", str(out)]) == 0
    text = capsys.readouterr().out
    g = json.loads(out.read_text())["figures"]["wave_generator"]
    assert g["type"] == wg_type
    assert abs(g["exact_curve_perimeter_error"]) < 1e-12
    assert g["kinematics"] == ("exact" if wg_type in ("elliptical-cam", "measured") else "paper")
    # sigma = E s max|dkappa| / 2, printed with where it is largest.
    assert g["max_rim_bending_stress_mpa"] == pytest.approx(
        g["youngs_modulus_mpa"] * g["rim_thickness_mm"] * g["max_curvature_change_per_mm"] / 2, rel=1e-12)
    assert "rim bending stress sigma = E s dkappa / 2: largest" in text
    if wg_type == "elliptical-cam":
        assert g["cam_semi_major_mm"] == pytest.approx(45.0 + 0.36 - 4.0, abs=1e-12)
        assert "cam a_c = 41.360000 mm, b_c = 40.638412 mm" in text
        assert g["neutral_semi_minor_mm"] - 45.0 == pytest.approx(g["minor_axis_deformation_mm"], abs=1e-9)
    if wg_type == "measured":
        assert g["fit_rms_mm"] <= 0.5e-3 * 1.001 and "radii are scaled by" in text


def test_report_plot_export_and_optimise_with_an_exact_generator(tmp_path, capsys):
    cam = str(EXAMPLES / FILES["elliptical-cam"])
    assert main(["report", cam, "-o", str(tmp_path / "r.html")]) == 0
    html = (tmp_path / "r.html").read_text()
    assert "elliptical cam a_c = 41.360000" in html
    assert main(["export", str(EXAMPLES / FILES["measured"]), "--format", "svg", "--part", "cs",
                 "--out", str(tmp_path / "cs.svg")]) == 0
    out = tmp_path / "opt.toml"
    assert main(["optimise", str(EXAMPLES / FILES["measured"]), "-o", str(out), "--max-evaluations", "20",
                 "--quiet"]) in (0, 3)          # 3: nothing passed every check in 20 evaluations
    assert load_design(out).wave_generator == load_design(EXAMPLES / FILES["measured"]).wave_generator


@pytest.mark.parametrize("wg_type", sorted(FILES))
def test_design_files_round_trip_under_every_generator(wg_type, tmp_path):
    from strainwave.design.suggest import write_design
    design = load_design(EXAMPLES / FILES[wg_type])
    assert load_design(write_design(design, tmp_path / "back.toml")) == design


def _write(tmp_path, example: str, change: dict, drop=()) -> Path:
    data = tomllib.loads((EXAMPLES / example).read_text())
    for section, values in change.items():
        if values is None:
            data.pop(section, None)
        else:
            data.setdefault(section, {}).update(values)
    for section, key in drop:
        data[section].pop(key)
    path = tmp_path / "bad.toml"
    path.write_text(tomlkit.dumps(data))
    return path


BAD = [
    ("paper-90.toml", {"wave_generator": {"type": "oval"}}, (), "wave_generator.type", "elliptical-cam"),
    ("paper-90.toml", {"wave_generator": {"type": "cosine"}}, (), "wave_generator.beta_deg", "belongs to \"four-force\""),
    ("paper-90-elliptical-cam.toml", {"wave_generator": {"beta_deg": 20.0}}, (), "wave_generator.beta_deg",
     "elliptical-cam"),
    ("paper-90-fourier.toml", {}, (("wave_generator", "coefficients"),), "wave_generator.coefficients", "missing"),
    ("paper-90-fourier.toml", {"drive": {"max_radial_deformation": 0.4}}, (), "drive.max_radial_deformation",
     "sets w_0"),
    ("paper-90-fourier.toml", {"wave_generator": {"coefficients": [0.1, -0.2]}}, (), "wave_generator.coefficients",
     "positive"),
    ("paper-90-fourier.toml", {"wave_generator": {"coefficients": [0.3, 0.0, -0.25]}}, (),
     "wave_generator.coefficients", "major axis"),
    ("paper-90-elliptical-cam.toml", {"wave_generator": {"offset": 44.8}}, (), "wave_generator.offset",
     "inextensible"),
    ("paper-90-elliptical-cam.toml", {"wave_generator": {"offset": -1.0}}, (), "wave_generator.offset", "positive"),
    ("paper-90-elliptical-cam.toml", {"analysis": {"normal": "linear"}}, (), "analysis.normal", "paper's reading"),
    ("paper-90.toml", {"analysis": {"kinematics": "linear"}}, (), "analysis.kinematics", "exact"),
    ("paper-90-measured.toml", {"wave_generator": {"file": "missing.csv"}}, (), "wave_generator.file", "not exist"),
    ("paper-90-cosine.toml", {"material": {"youngs_modulus": -1.0}}, (), "material.youngs_modulus", "positive"),
]


@pytest.mark.parametrize("example, change, drop, key, word", BAD)
def test_bad_generator_input_names_the_key_and_exits_2(tmp_path, capsys, example, change, drop, key, word):
    assert main(["design", str(_write(tmp_path, example, change, drop))]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and key in err and word in err, err


def _curve_file(tmp_path, rows) -> Path:
    (tmp_path / "curve.csv").write_text("angle_deg,radius_mm\n" + "".join(f"{a},{r}\n" for a, r in rows))
    return _write(tmp_path, "paper-90-measured.toml", {"wave_generator": {"file": "curve.csv"}})


@pytest.mark.parametrize("rows, word", [
    ([(a, 45 + 0.36 * math.cos(math.radians(2 * a))) for a in range(0, 181, 5)], "not a closed curve"),
    ([(a, 45.2) for a in range(0, 360, 10)][::-1], "star-shaped"),
    ([(0, 45.36), (360, 45.3)] + [(a, 45.2) for a in range(10, 350, 10)], "increase"),
    ([(a, 45 + 0.36 * math.cos(math.radians(2 * a))) for a in range(0, 361, 10)][:-1] + [(360, 45.0)], "not closed"),
    ([(a, 45.0 - 0.36 * math.cos(math.radians(2 * a))) for a in range(0, 360, 10)], "major axis"),
    ([(0, 45.0), (10, "x")], "line 3"),
])
def test_bad_measured_curves_are_refused(tmp_path, capsys, rows, word):
    assert main(["design", str(_curve_file(tmp_path, rows))]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "wave_generator.file" in err and word in err, err


def test_pancake_drive_has_a_dynamic_spline_checked_as_the_cs(tmp_path, capsys):
    from strainwave.design.pancake import dynamic_spline_design
    from strainwave.design.pipeline import evaluate
    from strainwave.meshing.swept_boundary import swept_wall
    import numpy as np
    path = EXAMPLES / "paper-90-pancake.toml"
    out = tmp_path / "p.json"
    assert main(["design", str(path), "--json", str(out)]) == 0
    text = capsys.readouterr().out
    result = json.loads(out.read_text())
    assert "dynamic spline (Z_D = Z_R = 260)" in text and text.count("\nChecks (m_n: the module") == 2
    ds = result["dynamic_spline"]
    assert [c["name"] for c in ds["checks"]] == [c["name"] for c in result["checks"]]
    # The DS wall is the envelope under the ratio-1 motion: the brute-force swept boundary agrees.
    ev = evaluate(dynamic_spline_design(load_design(path)), sensitivity=False)
    assert ev.motion.circular_spline_teeth == ev.motion.flexspline_teeth == 260
    assert ev.figures["cs_tip_radius_mm"] == pytest.approx(47.16 - 0.288, abs=1e-12)
    theta = np.linspace(0.0, ev.cs_tip_theta, 40)
    assert np.max(np.abs(ev.wall.radius(theta) - swept_wall(ev.fs, ev.motion, theta))) < 2e-8
    assert main(["export", str(path), "--spline", "dynamic", "--format", "csv", "--part", "cs",
                 "--out", str(tmp_path / "ds")]) == 0
    capsys.readouterr()
    header = [ln for ln in (tmp_path / "ds" / "ds.csv").read_text(encoding="utf-8").splitlines() if ln.startswith("#")]
    assert "# part: cs (dynamic spline, 260 teeth)" in header and any("360/Z_D" in ln for ln in header)
    assert main(["design", str(path), "--spline", "dynamic"]) == 0
    assert "Z_D = 260 (the dynamic spline; the CS has Z_G = 262)" in capsys.readouterr().out


def test_a_dynamic_spline_needs_a_pancake_drive(capsys):
    assert main(["design", str(EXAMPLES / "paper-90.toml"), "--spline", "dynamic"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--spline" in err[0] and "drive.dynamic_spline" in err[0]


def test_cs_under_the_exact_reading_agrees_with_the_brute_force_sweep():
    # The envelope under the exact motion (its analytic rates) against the swept boundary, which
    # uses the motion's positions only.
    import numpy as np
    from strainwave.design.pipeline import evaluate
    from strainwave.meshing.swept_boundary import swept_wall
    ev = evaluate(load_design(EXAMPLES / FILES["elliptical-cam"]), sensitivity=False)
    assert ev.motion.kinematics == "exact"
    theta = np.linspace(0.0, ev.cs_tip_theta, 40)
    assert np.max(np.abs(ev.wall.radius(theta) - swept_wall(ev.fs, ev.motion, theta))) < 2e-8


@pytest.mark.parametrize("kinematics, meshes_late, meshes_early", [("paper", 0.3610, 0.3615),
                                                                   ("exact", 0.3590, 0.3600)])
def test_paper_drive_meshing_start_is_a_knife_edge_in_w0(kinematics, meshes_late, meshes_early):
    # docs/readings.md: the example's meshing start drops from about 62 deg to the near-major-axis
    # interval when w0 crosses a cliff (0.36127 mm, paper reading; 0.35929 mm, exact reading), the
    # two readings moving it by 2 um, less than w0^2/r = 2.9 um. A real property of the drive, not of
    # the reading.
    from strainwave.design.pipeline import evaluate
    starts = []
    for w0 in (meshes_late, meshes_early):
        spec = strainwave.load(EXAMPLES / "paper-90.toml").with_values(
            {"analysis.kinematics": kinematics, "drive.max_radial_deformation": w0}).spec
        starts.append(evaluate(spec, sensitivity=False).figures["meshing_start_deg"])
    assert starts[0] > 62.0 and starts[1] < 8.0


def test_sensitivity_window_keeps_an_inner_envelope_far_below_the_zone(monkeypatch):
    # The S-tooth's E_D stands 66 um outside E_A on the compared rays, its inner envelope reaching
    # 0.35 mm below r_aG: the window of the sensitivity runs must reach down to it (it was cut at
    # r_aG - 0.05 mm, and runs came out NaN). Against runs over the whole phi range, both on 4x grids
    # (a wider range spreads the default grid thinner): the same figures to 0.1 nm. (The pancake's
    # dynamic spline, the case this was found on, compared envelopes of the half of the motion in
    # which its flank does not mesh; it has no double envelope now: tests/test_pancake_ds.py.)
    import math
    from strainwave.design import pipeline
    design = load_design(EXAMPLES / "paper-90-s-tooth.toml")
    fine = pipeline.Accuracy().refined(4)
    base = pipeline.evaluate(design)
    assert base.figures["gap_zone_radius_mm"][0] < design.drive.cs_tip_radius - 0.3
    assert all(math.isfinite(v) for g in base.figures["gap_sensitivity"].values() for v in g.values())
    windowed = pipeline.evaluate(design, fine).figures["gap_sensitivity"]
    monkeypatch.setattr(pipeline, "gap_window", lambda *a, **k: (-math.pi / 2, math.pi / 2))
    whole = pipeline.evaluate(design, fine).figures["gap_sensitivity"]
    for run, figures in whole.items():
        for key, value in figures.items():
            assert windowed[run][key] == pytest.approx(value, abs=1e-7), (run, key)
    assert windowed["neutral_radius+0.1%"]["gap_dedendum_outside_mm"] > 0.06


def test_sensitivity_envelopes_on_each_groups_window_are_points_of_the_one_window():
    # The sensitivity runs trace E_A and E_D each on its own stretch of the one phi grid over both
    # (on the example 19-73 and -5-39 deg of -5-73): every point is one that grid gives, bit for bit.
    from strainwave.design import envelope_runs, pipeline
    design = load_design(EXAMPLES / "paper-90.toml")
    ev = pipeline.evaluate(design, sensitivity=False)
    window = envelope_runs.gap_window(ev.branches, ev.gap_with_tip_corner, design.drive.cs_pitch_radius)
    assert window["FS addendum"] == window["FS tip corner"] != window["FS dedendum"]
    joint = (min(lo for lo, _ in window.values()), max(hi for _, hi in window.values()))
    accuracy, pair = pipeline.Accuracy().refined(0.5), [(ev.fs, ev.motion)]
    parts = envelope_runs.envelopes_of(pair, accuracy, envelope_runs.GAP_SOURCES, window)[0]
    whole = envelope_runs.envelopes_of(pair, accuracy, envelope_runs.GAP_SOURCES, joint)[0]

    def points(branches, source):
        return {(p, x, y) for b in branches if b.source == source for p, (x, y) in zip(b.phi.tolist(), b.point.tolist())}

    for source in envelope_runs.GAP_SOURCES:
        assert points(parts, source) <= points(whole, source), source
    assert sum(b.phi.size for b in parts) < 0.7 * sum(b.phi.size for b in whole)
