"""The drive as built: closed forms of docs/asbuilt.md and the references' load-sharing oracle."""

import json
import math
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from strainwave.asbuilt.analysis import analyse, run_turn
from uncoupled import share
from strainwave.asbuilt.modify import modified_pair
from strainwave.cli.main import main
from strainwave.design.files import design_from_dict, load_design, paper_example
from strainwave.design.pipeline import evaluate
from strainwave.errors import DesignError


@pytest.fixture(scope="module")
def ideal():
    d = paper_example()
    return d, evaluate(d, sensitivity=False)


def _turn(ideal, steps=1, **changes):
    d, ev = ideal
    mod = {k: v for k, v in changes.items() if k in d.modification.__dataclass_fields__}
    err = {k: v for k, v in changes.items() if k in d.errors.__dataclass_fields__}
    d = replace(d, modification=replace(d.modification, **mod), errors=replace(d.errors, **err))
    pair = modified_pair(replace(ev, design=d))
    return run_turn(d, pair, d.drive.max_radial_deformation + d.errors.cam_amplitude, steps)


@pytest.mark.parametrize("steps", [1, 4])
def test_perfect_drive_has_no_transmission_error_and_no_backlash(ideal, steps):
    t = _turn(ideal, steps)
    # The ideal CS is the FS tooth's envelope; the closing angles are polished on the exact FS outline.
    assert np.max(np.abs(t.drive)) < 1e-9 and np.max(np.abs(t.reverse)) < 1e-9
    assert np.max(np.abs(t.backlash)) < 1e-9
    assert t.engaged_plus.min() > 10


def test_perfect_elliptical_cam_drive_meshes_in_its_exact_reading():
    # The CS is enveloped under the exact kinematics (arc length along the true ellipse); the as-built
    # solver poses the teeth in the same reading, so a perfect drive closes nowhere before delta = 0.
    # (In the small-displacement form the same drive showed 5e-5 rad of transmission error.)
    from strainwave.design.files import load_design
    d = load_design("examples/paper-90-elliptical-cam.toml")
    ev = evaluate(d, sensitivity=False)
    t = run_turn(d, modified_pair(ev), d.drive.max_radial_deformation, 1)
    assert ev.motion.kinematics == "exact"
    assert np.max(np.abs(t.drive)) < 1e-9 and np.max(np.abs(t.backlash)) < 1e-9


@pytest.mark.parametrize("which", ["cs_thickness_allowance", "fs_thickness_allowance"])
def test_uniform_thickness_allowance_gives_play_t_over_r(ideal, which):
    t_mm = 0.004
    t = _turn(ideal, **{which: t_mm})
    dr = ideal[0].drive
    radius = dr.cs_pitch_radius if which.startswith("cs") else dr.fs_pitch_radius
    # t / r on the pitch circle; the CS case is (t / r_G) / (1 - w/r) to first order: the FS material
    # slides through the generator's shape, its tooth turning by (1 - w/r) of the output's turn.
    tol = 0.01 if which.startswith("cs") else 0.002
    assert t.backlash.min() == pytest.approx(t_mm / radius, rel=tol)
    assert t.backlash.max() == pytest.approx(t_mm / radius, rel=tol)


def test_root_clearance_opens_the_major_axis_and_keeps_the_flanks(ideal):
    d, ev = ideal
    d2 = replace(d, modification=replace(d.modification, root_clearance=0.01))
    pair = modified_pair(replace(ev, design=d2))
    assert float(pair.wall.radius(0.0)) - float(ev.wall.radius(0.0)) == pytest.approx(0.01, abs=1e-12)
    theta = np.linspace(0.0, ev.cs_tip_theta, 400)
    below = ev.wall.radius(theta) < ev.figures["cs_root_radius_mm"] - (0.01 + 0.05) * d.drive.module
    assert np.count_nonzero(below) > 200            # the working flank, below the ramp: untouched
    assert np.max(np.abs(pair.wall.radius(theta[below]) - ev.wall.radius(theta[below]))) < 1e-9


def test_load_sharing_reproduces_the_twin_oracle():
    # references 3b/3d: k_i = k0 max(0, cos 2 theta_i), L = R cos(alpha), no clearance.
    z, R, alpha, k0, T = 200, 20.0, math.radians(20.0), 6.85e4, 30e3
    theta = 2 * math.pi * np.arange(z) / z
    k = k0 * np.maximum(0.0, np.cos(2 * theta))
    s = share(np.zeros(z), np.full(z, R * math.cos(alpha)), k, T)
    assert s.stiffness == pytest.approx(1.5403e9, rel=1e-3)
    assert s.peak == pytest.approx(25.06, rel=2e-3)
    # The uniform estimate of the normal load, pi T / (R z cos alpha) (was compared as pi T / (R z), the
    # force along the pitch circle, "within 7 %": the 6.4 % was 1 / cos alpha).
    assert s.peak == pytest.approx(math.pi * T / (R * z * math.cos(alpha)), rel=2e-3)
    assert sum(s.force * R * math.cos(alpha)) == pytest.approx(T, rel=1e-12)


def test_load_sharing_with_clearances_loads_the_closest_first():
    s = share(np.array([0.0, 1e-5, 2e-5, np.nan]), np.full(4, 40.0), 1e5, 40 * 1e5 * 40 * 1e-5 * 0.5)
    assert s.loaded == 1 and s.turn == pytest.approx(0.5e-5)


def test_main_section_reproduces_the_plane_analysis(ideal):
    d, ev = ideal
    d = replace(d, face=replace(d.face, face_width=10.0, cup_length=40.0))
    result = analyse(d, torque_nm=0.0, sections=3, steps=1, ev=ev)
    main_sec = next(s for s in result.sections if s["main"])
    assert main_sec["z_mm"] == 45.0
    assert main_sec["min_clearance_um"] * 1e-3 == pytest.approx(ev.figures["min_clearance_mm"], abs=1e-9)
    # The as-built sections judge contact on the clearance (near contact): the plane analysis's own.
    assert main_sec["near_contact_end_deg"] == pytest.approx(ev.figures["near_contact_intervals_deg"][-1][1], abs=1e-9)
    rear, front = result.sections[0], result.sections[-1]
    assert rear["w0_mm"] < main_sec["w0_mm"] < front["w0_mm"]
    assert front["w0_mm"] / main_sec["w0_mm"] == pytest.approx(50.0 / 45.0, rel=1e-12)


def test_analyse_prints_and_writes_the_figures(tmp_path, capsys):
    path = tmp_path / "d.toml"
    text = open("examples/paper-90-as-built.toml").read()
    path.write_text(text)
    out = tmp_path / "a.json"
    folder = tmp_path / "figs"
    assert main(["analyse", str(path), "--steps", "1", "--sections", "3", "--json", str(out), "--out", str(folder)]) == 0
    assert (folder / "asbuilt_turn.csv").read_text().count("\n") == 262 + 1
    assert (folder / "asbuilt_transmission_error.svg").exists() and (folder / "asbuilt_load_per_tooth.png").exists()
    assert main(["analyse", str(path), "--steps", "1", "--out", str(folder)]) == 2       # no overwrite without --force
    f = json.loads(out.read_text())["figures"]
    for key in ("backlash_min_arcsec", "backlash_max_arcsec", "engaged_teeth_min", "engaged_teeth_max",
                "transmission_error_pp_arcsec", "lost_motion_arcsec"):
        assert key in f
    assert [s["z_mm"] for s in f["sections"]] == [40.0, 45.0, 50.0]
    assert f["root_clearance_um"] == pytest.approx(12.0, abs=1e-6)      # 10 um + the cam's 2 um short
    assert f["load"]["peak_tooth_load_n"] > f["load"]["uniform_estimate_normal_n"]
    assert "backlash (dead band)" in capsys.readouterr().out


@pytest.mark.parametrize("table, message", [
    ({"errors": {"runout": 0.1}}, "errors.runout"),
    ({"modification": {"root_clearance": -0.01}}, "modification.root_clearance"),
    ({"load": {"poisson_ratio": 0.7}}, "load.poisson_ratio"),
    ({"load": {"youngs_modulus": 2.06e5}}, r"load.youngs_modulus.*\[material\] youngs_modulus"),
])
def test_bad_asbuilt_input_names_the_key(table, message):
    data = __import__("tomllib").loads(open("examples/paper-90.toml").read())
    data.update(table)
    with pytest.raises(DesignError, match=message):
        design_from_dict(data)


def test_runout_of_the_wave_generator_turns_with_the_wave(ideal):
    # Its offset is fixed in the generator's frame, so each contact zone sees the same offset all turn:
    # the transmission error keeps the tooth-mesh period (no once- or twice-per-turn harmonics).
    from strainwave.asbuilt.turn import harmonics
    t = _turn(ideal, wg_runout=0.005, wg_runout_phase=0.4)
    low = [h for h in harmonics(t.drive, 40) if h["order"] % ideal[0].drive.circular_spline_teeth]
    assert max((h["amplitude_rad"] for h in low), default=0.0) < 1e-12
    assert abs(t.drive.mean()) > 1e-6                 # but the whole curve moves


def test_cs_runout_first_order_model_agrees_with_exact_solves(ideal):
    from strainwave.asbuilt.offset_check import check_offsets
    d, ev = ideal
    d2 = replace(d, modification=replace(d.modification, root_clearance=0.01),
                 errors=replace(d.errors, cs_runout=0.002, cs_runout_phase=0.3))
    pair = modified_pair(replace(ev, design=d2))
    t = run_turn(d2, pair, d.drive.max_radial_deformation, 1)
    from strainwave.asbuilt.analysis import _gear
    chk = check_offsets(_gear(d2, pair, d.drive.max_radial_deformation), d2.drive, d2.errors, t, count=2)
    # First order: a static offset e slides the teeth at polar angle g by e sin(g - phase) along the
    # pitch circle; the first pair closes in whichever zone leads, so TE+ = -(e / r_G) max |sin| over a
    # contact zone of width Z: its p-p over the turn is (e / r_G)(1 - sin(Z / 2)) (docs/asbuilt.md).
    a, b = ev.figures["contact_intervals_deg"][-1]
    expected = 0.002 / d.drive.cs_pitch_radius * (1 - math.sin(math.radians(b - a) / 2))
    assert np.ptp(t.drive) == pytest.approx(expected, rel=0.1)       # the radial part of e adds ~6 %
    assert chk["te_rad"] < 0.1 * np.ptp(t.drive)       # 0.47 arcsec of 7: contacts switching near the root
    assert chk["jammed_teeth"] == 0


def test_design_summary_shows_the_major_axis_clearances(capsys):
    assert main(["design", "examples/paper-90-as-built.toml"]) == 0
    out = capsys.readouterr().out
    assert "root clearance 10.000 um, tip clearance 79.500 um" in out      # the design: no cam error


def test_overlap_under_errors_is_interference_and_the_suggested_allowance_clears_it():
    # The paper's CS is zero-backlash: 5 um of CS runout and a 2 um short cam wedge the rigid FS
    # (negative dead band). Thinning the CS by the suggested t = -min(backlash) r_G opens it again,
    # just (the CS allowance opens each tooth by slightly more than t / r_G: docs/asbuilt.md).
    from strainwave.asbuilt.turn_figures import turn_figures
    from strainwave.design.files import load_design
    d = load_design("examples/paper-90-as-built.toml")
    ev = evaluate(d, sensitivity=False)
    w0 = d.drive.max_radial_deformation + d.errors.cam_amplitude
    tol = d.analysis.interference_tolerance
    f = turn_figures(run_turn(d, modified_pair(ev), w0, 1), d.drive.cs_pitch_radius, tol)
    assert f["interference_as_built"] and f["backlash_min_arcsec"] < -30
    t = f["cs_thickness_allowance_to_clear_um"] * 1e-3
    d2 = replace(d, modification=replace(d.modification, cs_thickness_allowance=t))
    f2 = turn_figures(run_turn(d2, modified_pair(evaluate(d2, sensitivity=False)), w0, 1), d.drive.cs_pitch_radius, tol)
    assert not f2["interference_as_built"]
    assert 0 <= f2["backlash_min_arcsec"] < 0.02 * -f["backlash_min_arcsec"]


def test_the_ideal_pair_has_zero_backlash_not_interference(capsys, tmp_path):
    # The zero-backlash envelope closes both flanks at once: its dead band is zero to picometres, on
    # either side of zero. Only an overlap beyond [analysis] interference_tolerance (the design check's
    # tolerance) is interference; the summary says which, with the tolerance.
    from strainwave.asbuilt.turn_figures import turn_figures
    d = paper_example()
    turn = run_turn(d, modified_pair(evaluate(d, sensitivity=False)), d.drive.max_radial_deformation, 1)
    f = turn_figures(turn, d.drive.cs_pitch_radius, d.analysis.interference_tolerance)
    assert not f["interference_as_built"] and f["interference_tolerance_um"] == pytest.approx(0.1)
    assert f["cs_thickness_allowance_to_clear_um"] < 1e-4 and abs(f["backlash_min_arcsec"]) < 1e-3
    # The same turn judged with no tolerance is interference exactly when its dead band dips below 0.
    assert turn_figures(turn, d.drive.cs_pitch_radius, 0.0)["interference_as_built"] == bool(turn.backlash.min() < 0)
    assert main(["analyse", "--json", str(tmp_path / "a.json")]) == 0
    out = capsys.readouterr().out
    overlap = json.loads((tmp_path / "a.json").read_text(encoding="utf-8"))["figures"]["cs_thickness_allowance_to_clear_um"]
    assert "INTERFERENCE" not in out
    assert ("zero backlash: the flanks overlap by" in out) == (overlap > 0)
    assert overlap == 0 or "within the interference tolerance 0.1 um" in out


def test_load_figures_are_stable_when_the_fs_sampling_is_refined():
    # The peak-loaded tooth and its stresses come from the exact curves (contact located on the exact
    # outline, FS curvature of the exact segment): halving the FS sample spacing leaves them in place.
    from strainwave.asbuilt.analysis import _load, _gear
    from strainwave.design.files import load_design
    d = load_design("examples/paper-90-as-built.toml")
    d = replace(d, errors=replace(d.errors, cs_runout=0.0, cam_amplitude=0.0),
                modification=replace(d.modification, cs_thickness_allowance=0.002))
    ev = evaluate(d, sensitivity=False)
    w0 = d.drive.max_radial_deformation
    out = []
    for spacing in (0.004, 0.002):
        pair = modified_pair(ev, spacing)
        turn = run_turn(d, pair, w0, 1)
        out.append(_load(d, pair, _gear(d, pair, w0), turn, 50.0, ev.fs))
    a, b = out
    assert a["peak_tooth_phi_deg"] == pytest.approx(b["peak_tooth_phi_deg"], abs=1e-6)
    assert a["peak_tooth_load_n"] == pytest.approx(b["peak_tooth_load_n"], rel=0.01)
    assert a["root_stress_mpa"] == pytest.approx(b["root_stress_mpa"], rel=0.01)
    key = "contact_stress_mpa" if "contact_stress_mpa" in a else "smooth_contact_stress_mpa"
    assert a[key] == pytest.approx(b[key], rel=0.02)
    assert 0 < a["peak_contact_rim_share_of_compliance"] < 0.2
    # Each contact's own stiffness: the tooth at phi 4.15 deg touches at two points closing together (FS
    # addendum and dedendum), whichever the sampling found first; both are springs, so the figures stay
    # (the one-point per-contact stiffness took either point's: 80.4 N peak, or another tooth's).
    assert a["peak_tooth_phi_deg"] == pytest.approx(4.153846, abs=1e-5) and a["peak_tooth_contacts_loaded"] == 2
    for key in ("loaded_contact_stiffness_min_n_per_mm", "loaded_contact_stiffness_max_n_per_mm",
                "mesh_stiffness_n_mm_per_rad"):
        assert a[key] == pytest.approx(b[key], rel=0.01)


def _example_with(tmp_path, text_changes=(), append=""):
    """A copy of the as-built example with ``text_changes`` (old, new) made and ``append`` added."""
    text = open("examples/paper-90-as-built.toml").read()
    for old, new in text_changes:
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "d.toml"
    path.write_text(text + append)
    return path


def test_json_dash_is_standard_output_with_the_summary_on_stderr(tmp_path, capsys, monkeypatch):
    # As for `strainwave design`: '-' is standard output (its only content), not a file named '-'.
    monkeypatch.chdir(tmp_path)
    assert main(["analyse", str(Path(__file__).parents[1] / "examples/paper-90.toml"), "--steps", "1",
                 "--json", "-", "--out", "figs"]) == 0
    out, err = capsys.readouterr()
    assert not (tmp_path / "-").exists()
    assert json.loads(out)["figures"]["wg_steps_per_cs_pitch"] == 1
    assert "backlash (dead band)" in err and "wrote figs" in err.replace("\\", "/")


def test_dynamic_spline_without_a_tooth_backlash_says_so_and_warns_nothing(capsys):
    # The dynamic spline's pairs touch each flank in its own zone: no tooth closes on both flanks, so
    # there is no tooth backlash; said in the summary (JSON null), with no RuntimeWarning.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert main(["analyse", "examples/paper-90-pancake.toml", "--spline", "dynamic", "--steps", "1"]) == 0
    out = capsys.readouterr().out
    assert "tooth backlash (both flanks of one tooth): not measured: no tooth closes on both" in out
    assert "nan" not in out.lower()


def test_ring_offsets_are_bounded_by_half_w0():
    data = __import__("tomllib").loads(open("examples/paper-90-as-built.toml").read())
    for errors, key in (({"cs_runout": 5.0}, "errors.cs_runout"),
                        ({"cs_runout": 0.05, "misalignment": 0.1, "wg_runout": 0.04}, "errors.misalignment")):
        data["errors"] = errors
        with pytest.raises(DesignError, match=rf"{key}: .*below w_0 / 2 = 0.18 mm") as err:
            design_from_dict(data)
        assert err.value.key == key
    data["errors"] = {"cs_runout": 0.05, "misalignment": 0.1}        # 0.15 mm together: inside
    design_from_dict(data)


def test_ring_offset_beyond_the_bound_is_one_line_and_exit_2(tmp_path, capsys):
    path = _example_with(tmp_path, [("cs_runout = 0.005 ", "cs_runout = 5.0 ")])
    assert main(["analyse", str(path)]) == 2
    out, err = capsys.readouterr()
    assert not out and err.count("\n") == 1 and "errors.cs_runout" in err


def test_options_and_keys_without_effect_say_so(tmp_path, capsys):
    assert main(["analyse", "examples/paper-90.toml", "--steps", "1", "--sections", "5", "--torque", "0"]) == 0
    out = capsys.readouterr().out
    assert "no [drive] face_width and cup_length (no coning); --sections 5 has no effect" in out
    assert "Load: none: --torque 0 asks for no load sharing" in out
    path = _example_with(tmp_path, [("root_clearance = 0.010 ", "tip_relief_height = 0.1\nroot_clearance = 0.010 ")])
    for command in (["analyse", str(path), "--steps", "1", "--torque", "0"], ["design", str(path)]):
        assert main(command) == 0
        assert "tip_relief_height = 0.1 mm has no effect: tip_relief is 0" in capsys.readouterr().out


def test_suggested_relief_does_not_depend_on_the_section_count():
    # The relief is the interference beyond the main section's: the main section is always solved,
    # so a section at the same z gets the same relief whatever the count (an even one missed it).
    from strainwave.design.files import load_design
    d = load_design("examples/paper-90-as-built.toml")
    ev = evaluate(d, sensitivity=False)
    rear, fit = {}, {}
    for n in (2, 3, 4):
        r = analyse(d, torque_nm=0.0, sections=n, steps=1, ev=ev)
        assert [s["z_mm"] for s in r.sections if s["main"]] == [45.0]
        assert len(r.sections) == (n if n % 2 else n + 1)
        rear[n] = r.sections[0]["suggested_relief_um"]
        fit[n] = r.figures["relief"]
    assert rear[2] == rear[3] == rear[4] == pytest.approx(38.962, abs=2e-3)
    assert fit[2] == fit[3]                  # the same two faces and main: the same fits


def test_numerically_zero_prints_without_a_minus_sign(capsys):
    from strainwave.text import fixed
    assert fixed(-4e-6) == "0.000" and fixed(-0.0) == "0.000" and fixed(-0.0005, 3) == "-0.001"
    assert fixed(float("nan")) == "n/a" and fixed(None, 2, 5) == "  n/a"
    assert main(["analyse", "examples/paper-90.toml", "--steps", "1"]) == 0
    out = capsys.readouterr().out
    assert "backlash (dead band)        0.000 .. 0.000" in out and "lost motion (mean band)     0.000" in out
    assert "-0.000" not in out


def test_report_section_prints_zero_without_a_minus_sign():
    from strainwave.outputs.asbuilt_report import asbuilt_section
    d = paper_example()
    d = replace(d, face=replace(d.face, face_width=10.0, cup_length=40.0))
    html = asbuilt_section(evaluate(d, sensitivity=False))
    assert "0.000 .. 0.000 arcsec" in html and "-0.000" not in html


def test_docs_state_the_suggested_allowance_and_its_dead_band():
    # docs/asbuilt.md: the example at 2 steps suggests 16.19 um; that allowance leaves +0.545 .. +35.504.
    from strainwave.asbuilt.turn_figures import turn_figures
    from strainwave.design.files import load_design
    d = load_design("examples/paper-90-as-built.toml")
    w0 = d.drive.max_radial_deformation + d.errors.cam_amplitude
    r, tol = d.drive.cs_pitch_radius, d.analysis.interference_tolerance
    f = turn_figures(run_turn(d, modified_pair(evaluate(d, sensitivity=False)), w0, 2), r, tol)
    assert f"{f['cs_thickness_allowance_to_clear_um']:.2f}" == "16.19"
    d2 = replace(d, modification=replace(d.modification, cs_thickness_allowance=0.01619))
    f2 = turn_figures(run_turn(d2, modified_pair(evaluate(d2, sensitivity=False)), w0, 2), r, tol)
    band = f"+{f2['backlash_min_arcsec']:.3f} .. +{f2['backlash_max_arcsec']:.3f}"
    docs = " ".join(open("docs/asbuilt.md").read().split())
    assert band == "+0.545 .. +35.504" and f"16.19 um CS allowance (suggested alike at 2 and 4 steps) {band}" in docs


def test_help_gives_the_ranges_and_a_negative_lost_motion_is_called_an_overlap(capsys):
    with pytest.raises(SystemExit):
        main(["analyse", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "1 to 41 (default 3)" in text and "1 to 64 (default 4)" in text and "0 to 1e7 N m" in text
    assert main(["analyse", "examples/paper-90-as-built.toml", "--steps", "1", "--torque", "0"]) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.strip().startswith("lost motion"))
    assert line.split()[4].startswith("-") and "a mean overlap (the drive preloaded), not a play" in line


def test_sections_figure_has_a_title_and_labelled_axes():
    from strainwave.outputs.asbuilt_plots import sections
    from strainwave.design.files import load_design
    d = load_design("examples/paper-90-as-built.toml")
    ax = sections(analyse(d, torque_nm=0.0, sections=3, steps=1)).axes[0]
    assert ax.get_title() and ax.get_ylabel() == "clearance / radial relief (um)"
    assert ax.get_xlabel() == "axial position z from the diaphragm (mm)"


def test_an_overlap_with_no_errors_given_is_not_blamed_on_errors(capsys):
    """The measured curve is not mirror-symmetric: its reverse flanks overlap by 0.2 um with no errors
    at all, and the summary said "the rigid drive cannot take these errors"."""
    from strainwave.cli.main import main
    measured = Path(__file__).resolve().parents[1] / "examples" / "paper-90-measured.toml"
    assert main(["analyse", str(measured), "--steps", "1", "--sections", "1"]) == 0
    out = capsys.readouterr().out
    assert "cannot take this pair as designed, with no errors given," in out and "these errors" not in out


def test_report_section_carries_the_load_models_notes():
    # The as-built example at 500 N m: two teeth touch at a third point the sharing leaves out.
    from strainwave.design.files import load_design
    from strainwave.outputs.asbuilt_report import asbuilt_section
    d = load_design("examples/paper-90-as-built.toml")
    html = asbuilt_section(evaluate(replace(d, load=replace(d.load, torque_nm=500.0)), sensitivity=False))
    assert "the CS tooth is rigid here" in html and "third point that would close under the load" in html


def test_the_turns_heading_counts_its_steps_in_words():
    from strainwave.asbuilt.analysis import analyse
    from strainwave.cli.analyse import summary
    from strainwave.design.files import load_design
    d = load_design("examples/paper-90-as-built.toml")
    out = summary(analyse(d, torque_nm=0.0, sections=0, steps=1))
    assert "(1 step per CS pitch;" in out and "1 steps" not in out


def test_analyse_json_records_where_it_came_from_and_the_designs_warnings(tmp_path, capsys):
    """analyse --json has the provenance design --json has (version, input file and its SHA-256, the
    command) and the design's warnings, which the summary prints too: a Young's modulus typed in GPa
    warns in design and scales every stiffness of analyse, which said nothing of it."""
    import hashlib
    text = (Path(__file__).resolve().parent.parent / "examples" / "paper-90-as-built.toml").read_text()
    path = tmp_path / "gpa.toml"
    path.write_text(text.replace("youngs_modulus = 206000.0 ", "youngs_modulus = 206.0 "))
    assert "youngs_modulus = 206.0 " in path.read_text()
    out = tmp_path / "a.json"
    argv = ["analyse", str(path), "--steps", "1", "--sections", "1", "--torque", "0", "--json", str(out)]
    assert main(argv) == 0
    summary = capsys.readouterr().out
    data = json.loads(out.read_text())
    assert data["input"]["sha256"] == hashlib.sha256(path.read_bytes()).hexdigest()
    assert data["command"] == ["strainwave", *argv] and data["strainwave_version"]
    (gpa,) = [w for w in data["warnings"] if w.startswith("material.youngs_modulus")]
    assert "E = 206 MPa" in gpa and f"  - {gpa}" in summary


def test_the_te_line_says_how_many_extremes_were_refined():
    """The TE p-p line said "extremes refined between the samples" with every extreme not refined on
    the next line: it counts them (all refined, some, none), and says which lie at a jump of the TE
    (refined: the TE's limit there)."""
    import copy
    from strainwave.cli.analyse import turn_lines
    d = load_design("examples/paper-90-as-built.toml")
    f = analyse(d, torque_nm=0.0, sections=1, steps=1).figures

    def lines(unzoomed, jumps=(None,) * 4):
        g = copy.deepcopy(f)
        for e, left, jump in zip(g["transmission_error_extremes"] + g["transmission_error_reverse_extremes"],
                                 unzoomed, jumps):
            e["refined"], e["unzoomed_bracket_wg_deg"], e["jump_wg_deg"] = left is None, left, jump
        return turn_lines(g, d)

    def line(unzoomed):
        return next(t for t in lines(unzoomed) if "transmission error p-p" in t)

    assert "extremes refined between the samples (sampled" in line([None] * 4)
    assert "3 of the 4 extremes refined between the samples (below)" in line([None, 12.0, None, None])
    assert "no extreme refined for sure (below)" in line([1.0, 2.0, 3.0, 4.0])
    assert any(t.startswith("    not refined (smallest drive, its first bracket left unzoomed at WG 12.00 deg)")
               for t in lines([None, 12.0, None, None]))
    at_jump = lines([None] * 4, (None, 69.675, None, None))
    assert any(t.startswith("    at a jump of the TE (smallest drive at WG 69.67 deg): the TE's limit") for t in at_jump)
    assert not any("not refined" in t for t in at_jump)


def test_a_flat_te_has_no_harmonics_listed():
    """An ideal drive's TE is flat: the summary says so rather than list four amplitudes of 0.0000."""
    from strainwave.cli.analyse import turn_lines
    d = load_design("examples/paper-90-as-built.toml")
    f = analyse(d, torque_nm=0.0, sections=1, steps=1).figures
    flat = dict(f, transmission_error_harmonics=[dict(h, amplitude_arcsec=1e-9) for h in f["transmission_error_harmonics"]])
    assert "  TE harmonics: none of 5e-05 arcsec or more (the TE is flat over the turn)" in turn_lines(flat, d)
    assert any(t.startswith("  TE harmonics (order per WG turn: amplitude) 2: 11.") for t in turn_lines(f, d))
