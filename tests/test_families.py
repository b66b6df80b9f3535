"""Tooth families: the FS-defined common-tangent tooth against Liu et al.'s Table 2, bad geometry
named by key, and every family through the design file round trip."""

import json
import math
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
import tomlkit

from strainwave.design.files import design_from_dict, load_design
from strainwave.design.pipeline import build_tooth, evaluate
from strainwave.design.suggest import design_to_dict
from strainwave.geometry.families import FAMILIES

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
LIU = EXAMPLES / "liu-2025-common-tangent.toml"


def test_common_tangent_reproduces_liu_table_2():
    shape = build_tooth(load_design(LIU))
    d = shape.derived
    # Liu et al. 2025 Table 2, as recomputed by two independent implementations (references 2.4).
    for key, value, tol in (("pressure_angle_deg", 16.4479, 1e-4), ("arc_angle_alpha_deg", 40.8893, 1e-4),
                            ("arc_angle_beta_deg", 38.5078, 1e-4), ("h1_mm", 0.126478, 1e-6),
                            ("l1_mm", 0.292285, 1e-6), ("l2_mm", 0.424159, 1e-6), ("l3_mm", 0.726331, 1e-6),
                            ("pitch_line_thickness_mm", 0.673413, 1e-6)):
        assert d[key] == pytest.approx(value, abs=tol), key
    assert d["point_A_mm"][0] == pytest.approx(0.18614, abs=1e-5)
    assert d["point_D_mm"][0] == pytest.approx(0.50120, abs=1e-5)
    # The outline is what the numbers say: A on the tip line, D on the root line, arc lengths l1..l3.
    yp = d["pitch_line_mm"]
    assert d["point_A_mm"][1] == pytest.approx(yp + 0.29316387, abs=1e-12)
    assert d["point_D_mm"][1] == pytest.approx(yp - 0.35425825, abs=1e-12)
    fs = shape.fs
    lengths = {s.name: abs(s.u_end - s.u_start) * getattr(s, "radius", 1.0) for s in fs.flank}
    assert lengths["FS flank line"] == pytest.approx(d["l2_mm"] - d["l1_mm"], abs=1e-12)
    assert lengths["FS dedendum"] == pytest.approx(d["l3_mm"] - d["l2_mm"], abs=1e-12)
    # Cut at the tip circle r2 + h_a, a hair below A (x_A^2 / (2 r_aR) = 0.7 um in radius).
    assert lengths["FS addendum"] == pytest.approx(d["l1_mm"], abs=1.5e-3)
    assert lengths["FS addendum"] < d["l1_mm"]


def test_common_tangent_outline_is_tangent_continuous():
    fs = build_tooth(load_design(LIU)).fs
    for a, b in zip(fs.flank[1:], fs.flank[2:]):      # the root land meets CD at a corner (Liu's D)
        pa, na = a.point_normal(np.array([a.u_end]))
        pb, nb = b.point_normal(np.array([b.u_start]))
        assert np.allclose(pa, pb, atol=1e-12) and np.allclose(na, nb, atol=1e-12)


BAD = [
    ("convex_radius = 0.4\n", "flexspline_tooth.convex_radius", "tip line"),
    ("concave_radius = 0.45\n", "flexspline_tooth.concave_radius", "root line"),
    ("concave_center_offset = -0.6\n", "flexspline_tooth.concave_center_offset", "common tangent"),
    ("addendum = 0.02\n", "flexspline_tooth.addendum", "tip line"),
    ("dedendum = 0.03\n", "flexspline_tooth.dedendum", "root line"),
    ("pressure_angle_deg = 20.0\n", "flexspline_tooth.pressure_angle_deg", "unknown key"),
    ("type = \"involute\"\n", "flexspline_tooth.type", "double-circular-arc-common-tangent"),
]


def _bad_liu(tmp_path, change):
    data = tomllib.loads(LIU.read_text())
    data["flexspline_tooth"].update(tomllib.loads(change))
    path = tmp_path / "bad.toml"
    path.write_text(tomlkit.dumps(data))
    return path


@pytest.mark.parametrize("change, key, word", BAD)
def test_bad_common_tangent_names_the_key(tmp_path, change, key, word, capsys):
    from strainwave.cli.main import main
    assert main(["design", str(_bad_liu(tmp_path, change))]) == 2
    err = capsys.readouterr().err
    assert key in err and word in err, err
    assert len(err.strip().splitlines()) == 1


def test_bad_common_tangent_from_the_shell_is_one_line_and_exit_2(tmp_path):
    change, key, word = BAD[0]
    proc = subprocess.run([sys.executable, "-m", "strainwave.cli.main", "design", str(_bad_liu(tmp_path, change))],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert key in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


def test_rack_and_flexspline_tooth_are_exclusive():
    data = tomllib.loads(LIU.read_text())
    data["rack"] = tomllib.loads((EXAMPLES / "paper-90.toml").read_text())["rack"]
    with pytest.raises(ValueError, match="exactly one of"):
        design_from_dict(data)


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.stem)
def test_every_example_round_trips_and_builds(path):
    design = load_design(path)
    back = design_from_dict(design_to_dict(design), path.stem, path.parent)
    assert back.tooth == design.tooth and back.drive == design.drive
    shape = build_tooth(design)
    assert shape.fs.tip_thickness > 0
    assert (shape.rack is None) == (design.family.section == "flexspline_tooth")


def test_registry_knows_every_family_module():
    names = {p.stem for p in (Path(__file__).resolve().parents[1] / "src/strainwave/geometry/families").glob("*.py")}
    assert len(FAMILIES) == len(names - {"__init__", "base"})
    assert all(f.section in ("rack", "flexspline_tooth") for f in FAMILIES.values())


def test_s_tooth_at_kappa_one_is_yaos_cycloid():
    from strainwave.geometry.families.s_tooth import build_s_rack
    design = load_design(EXAMPLES / "paper-90-s-tooth.toml")
    m = design.drive.module
    rack = build_s_rack(design.tooth)
    assert design.tooth.shape_factor == 1.0
    add, ded = rack.segment("S addendum"), rack.segment("S dedendum")
    t = np.linspace(add.u_start, add.u_end, 201)
    # Yao et al., Actuators 2025, Eq. 11: x = m (t - sin t)/4, y = m (1 + cos t)/2.
    assert np.allclose(add.point(t), np.stack([m * (t - np.sin(t)) / 4, m * (1 + np.cos(t)) / 2], -1), atol=1e-15)
    # The dedendum is the addendum's point mirror about the pitch point (pi m/4, 0).
    assert np.allclose(ded.point(t) + add.point(t), [math.pi * m / 2, 0.0], atol=1e-15)
    # Normals are unit, out of the tooth, and perpendicular to the chord of close points.
    n = add.normal(t)
    chord = add.point(t + 1e-7) - add.point(t - 1e-7)
    assert np.allclose(np.einsum("ij,ij->i", n, chord) / np.linalg.norm(chord, axis=1), 0.0, atol=1e-6)
    assert np.all(n[:, 0] > 0)


def test_s_tooth_rack_is_tangent_continuous_with_rounds_on_the_lands():
    from strainwave.geometry.families.s_tooth import build_s_rack
    design = load_design(EXAMPLES / "paper-90-s-tooth.toml")
    rack = build_s_rack(design.tooth.__class__(0.36, 0.9, 0.25, 0.25, 0.02, 0.025))
    segs = rack.segments
    for a, b in zip(segs, segs[1:]):
        pa, na = a.point_normal(np.array([a.u_end]))
        pb, nb = b.point_normal(np.array([b.u_start]))
        assert np.allclose(pa, pb, atol=1e-12) and np.allclose(na, nb, atol=1e-9), (a.name, b.name)
    assert rack.segment("tip land").point(0.0)[1] == pytest.approx(0.25)
    assert rack.segment("root land").point(0.0)[1] == pytest.approx(-0.25)


@pytest.fixture(scope="module")
def liu():
    return evaluate(load_design(LIU), sensitivity=False)


def test_cs_formed_by_a_circular_arc_is_the_centre_path_offset(liu):
    # Oracle: the envelope of a circle of radius r1 about O1 is O1's path offset by r1 (references 2.5).
    from strainwave.meshing.envelope import corner_path
    arc = liu.fs.part("FS addendum")
    pieces = [p for p in liu.wall.pieces if p.source == "FS addendum"]
    assert pieces
    phi = np.linspace(-0.2, 0.2, 4001)
    path = corner_path(arc.center, ((1.0, 0.0), (1.0, 0.0)), liu.motion, phi)
    normal = np.stack([path.tangent[:, 1], -path.tangent[:, 0]], -1)
    normal *= np.sign(np.einsum("ij,ij->i", normal, path.point))[:, None]     # outwards, into the CS
    offset = path.point + arc.radius * normal
    theta = np.arctan2(offset[:, 0], offset[:, 1])
    checked = 0
    for p in pieces:
        inside = (theta > p.theta_start + 1e-6) & (theta < p.theta_end - 1e-6)
        R = np.hypot(offset[inside, 0], offset[inside, 1])
        assert np.max(np.abs(liu.wall.radius(theta[inside]) - R), initial=0.0) < 1e-7   # wall interpolation
        checked += inside.sum()
    assert checked > 50


def test_imported_cs_round_trip_gives_the_same_figures(example, tmp_path):
    from strainwave.design.pipeline import evaluate
    from strainwave.outputs.exports_csv import write_profiles
    write_profiles(example, tmp_path)
    data = tomllib.loads((EXAMPLES / "paper-90.toml").read_text())
    data["circular_spline"] = {"type": "imported", "file": "cs.csv"}
    ev = evaluate(design_from_dict(data, "imported", tmp_path), sensitivity=False)
    a, b = example.figures, ev.figures
    for key in ("min_clearance_mm", "max_clearance_in_meshing_zone_mm", "cs_root_radius_mm"):
        assert b[key] == pytest.approx(a[key], abs=1e-6), key
    # Conjugate contact against a given wall: the FS's envelope points on it within the conjugate
    # tolerance. The imported wall is a Hermite fit (about 2 nm off the enveloped one), which shifts where
    # the envelope reaches it within 1e-6 mm: the meshing start (a fold end) stays within 1e-7 deg, the
    # start of the addendum's contact near 38.4 deg (where the envelope meets the wall tangentially,
    # the FS leaving it quadratically) within 0.02 deg.
    assert b["edge_contact_radial_extent_mm"] == pytest.approx(a["edge_contact_radial_extent_mm"], abs=1e-6)
    for key in ("meshing_start_deg", "meshing_start_smooth_deg"):
        assert b[key] == pytest.approx(a[key], abs=1e-7), key
    assert len(b["contact_intervals_deg"]) == len(a["contact_intervals_deg"]) == 2
    assert np.allclose(b["contact_intervals_deg"], a["contact_intervals_deg"], atol=0.02)
    assert np.allclose(b["root_contact_intervals_deg"], a["root_contact_intervals_deg"], atol=1e-3)
    for key in ("near_contact_percent", "cs_tip_half_space_deg"):
        assert b[key] == pytest.approx(a[key], abs=1e-4), key
    assert b["interference"] == a["interference"] and b["edge_contact"] == a["edge_contact"]
    assert 0 < b["cs_import_fit_error_estimate_mm"] < 1e-4
    assert [c.note for c in ev.checks if c.name == "double-envelope gap"] == ["not applicable: the CS is imported, not enveloped"]


def test_bad_imported_cs_names_the_key(tmp_path):
    data = tomllib.loads((EXAMPLES / "paper-90.toml").read_text())
    data["circular_spline"] = {"type": "imported", "file": "missing.csv"}
    with pytest.raises(ValueError, match="circular_spline.file: the profile file .* does not exist"):
        design_from_dict(data, "x", tmp_path)
    (tmp_path / "bad.csv").write_text("x_mm,y_mm\n0,1\n1,x\n")
    data["circular_spline"]["file"] = "bad.csv"
    with pytest.raises(ValueError, match="circular_spline.file: .*line 3: not a number"):
        design_from_dict(data, "x", tmp_path)


def test_compare_marks_the_best_and_writes_html_and_json(tmp_path, capsys):
    from strainwave.cli.main import main
    out, js = tmp_path / "c.html", tmp_path / "c.json"
    files = [str(EXAMPLES / "paper-90.toml"), str(EXAMPLES / "paper-90-common-tangent.toml")]
    assert main(["compare", *files, "-o", str(out), "--json", str(js)]) == 0
    text = capsys.readouterr().out
    assert "paper-90-common-tangent" in text and "* best in the row" in text
    data = json.loads(js.read_text())
    area = next(r for r in data["table"] if r["label"] == "meshing area")
    assert area["best"] == [0] and area["values"][0] > area["values"][1]
    page = out.read_text()
    assert page.count("<svg") == 2 and "<script" not in page and "http" not in page.split("<svg", 1)[0]
    assert main(["compare", *files, "-o", str(out)]) == 2          # no overwrite without --force


def test_compare_marks_checks_that_do_not_apply(capsys):
    from strainwave.cli.main import main
    files = [str(EXAMPLES / "paper-90.toml"), str(EXAMPLES / "paper-90-involute.toml")]
    assert main(["compare", *files, "--markdown"]) == 0
    row = next(ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("| check: E_A contains E_D"))
    assert row.split("|")[2:4] == [" FAIL ", " n/a "]      # the involute has no double envelope


def _strict_json(text):
    def refuse(token):
        raise ValueError(f"not JSON: {token}")
    return json.loads(text, parse_constant=refuse)


def test_compare_json_is_strict(tmp_path, capsys):
    from strainwave.cli.main import main
    js = tmp_path / "c.json"
    files = [str(EXAMPLES / "paper-90.toml"), str(EXAMPLES / "paper-90-involute.toml")]
    assert main(["compare", *files, "--json", str(js)]) == 0
    data = _strict_json(js.read_text(encoding="utf-8"))         # the involute's n/a E_A/E_D: null, not NaN
    row = next(r for r in data["table"] if r["label"] == "E_A outside E_D")
    assert row["values"][0] > 0 and row["values"][1] is None
    assert data["evaluations"][1]["figures"]["gap_addendum_outside_mm"] is None


def test_compare_json_records_where_each_design_came_from(tmp_path, capsys):
    import hashlib
    from strainwave.cli.main import main
    js = tmp_path / "c.json"
    files = [str(EXAMPLES / "paper-90.toml"), str(EXAMPLES / "paper-90-s-tooth.toml")]
    assert main(["compare", *files, "--json", str(js)]) == 0
    data = json.loads(js.read_text(encoding="utf-8"))
    for f, ev in zip(files, data["evaluations"]):             # what design --json records
        assert ev["input"] == {"path": f, "sha256": hashlib.sha256(Path(f).read_bytes()).hexdigest(),
                               "hashed": "file bytes"}
        assert ev["command"] == ["strainwave", "compare", *files, "--json", str(js)]


def test_compare_json_dash_writes_standard_output_and_the_table_to_stderr(tmp_path, capsys, monkeypatch):
    from strainwave.cli.main import main
    monkeypatch.chdir(tmp_path)
    files = [str(EXAMPLES / "paper-90.toml"), str(EXAMPLES / "paper-90-involute.toml")]
    assert main(["compare", *files, "--json", "-", "-o", "c.html"]) == 0
    out, err = capsys.readouterr()
    assert _strict_json(out)["designs"] == ["paper-90", "paper-90-involute"]   # nothing but the JSON
    assert "checks passed" in err and "wrote c.html" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.html"]           # no file named '-'


def test_compare_counts_passes_of_the_checks_that_apply(tmp_path, capsys):
    from strainwave.cli.main import main
    out, js = tmp_path / "c.html", tmp_path / "c.json"
    files = [str(EXAMPLES / "paper-90-s-tooth-curve.toml"), str(EXAMPLES / "paper-90-common-tangent.toml")]
    assert main(["compare", *files, "-o", str(out), "--json", str(js)]) == 0
    row = next(ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("checks passed"))
    # Neither passes every check, so neither is marked (the larger count, 4 of 6, was; test_compare_checks.py).
    assert row.split()[2:] == ["1", "of", "4", "(5", "n/a)", "4", "of", "6", "(3", "n/a)"]
    cells = ["1 of 4 (5 n/a)", "4 of 6 (3 n/a)"]
    assert next(r for r in _strict_json(js.read_text())["table"] if r["label"] == "checks passed")["values"] == cells
    page = out.read_text()
    assert "<td class=''>1 of 4 (5 n/a)</td><td class=''>4 of 6 (3 n/a)</td>" in page


def test_compare_marks_no_best_within_the_figures_accuracy():
    from types import SimpleNamespace
    from strainwave.outputs.compare import table

    def ev(**figures):
        return SimpleNamespace(figures={"contact_intervals_deg": [], **figures}, checks=[], passed=True,
                               design=SimpleNamespace(drive=SimpleNamespace(mating_spline="CS")))

    def best(label, *evs):
        return next(r for r in table(evs) if r["label"] == label)["best"]

    smallest = "smallest clearance (negative: penetration)"
    # The paper's rack and the involute: -3.7e-12 against -6e-11 mm is noise, not a best.
    assert best(smallest, ev(min_clearance_mm=-3.74e-12), ev(min_clearance_mm=-5.99e-11)) == []
    assert best(smallest, ev(min_clearance_mm=0.0), ev(min_clearance_mm=-2e-6)) == [0]
    # Within 1e-6 mm of the best ties with it; 3.4 um does not.
    largest = "largest clearance while meshing"
    assert best(largest, *(ev(max_clearance_in_meshing_zone_mm=v) for v in (3.4e-3, 0.0, 2.8e-7))) == [1, 2]
    assert best("meshing start", ev(meshing_start_deg=62.59781), ev(meshing_start_deg=62.59785)) == []  # 4e-5 deg
    assert best("meshing start", ev(meshing_start_deg=62.5978), ev(meshing_start_deg=62.5797)) == [0]


def test_checks_that_do_not_apply_read_n_a_in_the_summary_json_and_report(tmp_path, capsys):
    # The S-tooth has no double-circular-arc addendum and dedendum: the two double-envelope checks do
    # not apply. They are held as passed (every check that applies) but never shown as a pass.
    import json
    from strainwave.cli.main import main
    path = str(EXAMPLES / "paper-90-s-tooth.toml")
    assert main(["design", path, "--json", str(tmp_path / "r.json")]) == 0
    out = capsys.readouterr().out
    checks = {c["id"]: c for c in json.loads((tmp_path / "r.json").read_text(encoding="utf-8"))["checks"]}
    for ident in ("ea_contains_ed", "double_envelope_gap"):
        c = checks[ident]
        assert c["applicable"] is False and c["passed"] is True and c["rule"] == "n/a" and c["value"] is None
        line = next(ln for ln in out.splitlines() if c["name"] in ln and ln.lstrip().startswith("["))
        assert line.lstrip().startswith("[n/a ]") and "not applicable" in line
    assert all(c["applicable"] for k, c in checks.items() if k not in ("ea_contains_ed", "double_envelope_gap"))
    assert main(["report", path, "-o", str(tmp_path / "r.html")]) == 0
    assert (tmp_path / "r.html").read_text(encoding="utf-8").count("<td class='na'>n/a</td>") == 2


def test_optimise_works_on_a_family_other_than_the_dca_rack(tmp_path):
    from strainwave.design.family_optimise import optimise_family
    from strainwave.design.budget import Budget
    from strainwave.design.optimise.robustness import Tolerances
    design = load_design(EXAMPLES / "paper-90-involute.toml")
    budget = Budget(16)
    result = optimise_family(design, seed=1, max_evaluations=16, budget=budget, tolerances=Tolerances(2e-3, 0.02))
    assert result.evaluations == budget.used <= 16 and result.best.score <= result.start.score
    # The same robustness report as the rack optimiser's: each free parameter moved both ways by its
    # tolerance (kept from the search's budget), in its own unit.
    moves = {(mg.parameter, mg.sign): mg for mg in result.robustness.margins}
    assert set(moves) == {(k, s) for k in ("pressure_angle_deg", "addendum", "dedendum") for s in (-1, 1)}
    assert moves["pressure_angle_deg", 1].unit == "deg" and moves["pressure_angle_deg", 1].tolerance == 0.02
    assert moves["addendum", -1].unit == "mm" and moves["addendum", -1].tolerance == 2e-3
    free = {p.key for p in design.family.free_parameters(design.tooth, design.drive)}
    assert free == {"pressure_angle_deg", "addendum", "dedendum"}
    # Every free parameter of the best candidate lies in its box.
    for p in design.family.free_parameters(design.tooth, design.drive):
        value = result.best.design.tooth
        v = math.degrees(value.pressure_angle) if p.key == "pressure_angle_deg" else getattr(value, p.key)
        assert p.low - 1e-9 <= v <= p.high + 1e-9


def test_imported_fs_tooth_from_its_own_csv_gives_the_same_tooth(liu, tmp_path):
    from strainwave.design.pipeline import evaluate
    from strainwave.outputs.exports_csv import write_profiles
    write_profiles(liu, tmp_path)
    data = tomllib.loads(LIU.read_text())
    data["flexspline_tooth"] = {"type": "imported", "file": "fs.csv", "frame": "centre"}
    design = design_from_dict(data, "imported", tmp_path)
    ev = evaluate(design, sensitivity=False)
    assert ev.rack is None and ev.fs.flank[0].name == "FS imported flank"
    assert 0 < ev.tooth.derived["fit_error_estimate_mm"] < 1e-3
    a, b = liu.figures, ev.figures
    assert b["fs_tip_thickness_mm"] == pytest.approx(a["fs_tip_thickness_mm"], abs=1e-6)
    assert b["cs_root_radius_mm"] == pytest.approx(a["cs_root_radius_mm"], abs=1e-6)
    # Conjugate contact ends where the fitted profile's envelope does: the 0.6 um fit moves it by 0.007 deg.
    assert b["meshing_start_deg"] == pytest.approx(a["meshing_start_deg"], abs=0.01)
    assert abs(b["min_clearance_mm"]) < 1e-6 and b["interference"] == a["interference"]
    data["flexspline_tooth"]["frame"] = "tooth"          # read in the wrong frame: it misses the tip circle
    with pytest.raises(ValueError, match="flexspline_tooth"):
        evaluate(design_from_dict(data, "imported", tmp_path), sensitivity=False)


@pytest.mark.parametrize("kinematics", ["paper", "exact"])
def test_s_tooth_locus_is_the_limit_of_the_exact_motion_as_z_grows(kinematics):
    # Ishikawa's rack approximation (references 2.2): with a cosine WG, n = 1 and w0 = kappa m n the
    # FS tooth's origin moves relative to its CS space along x = m n (theta - kappa sin theta) / 2,
    # y = kappa m n cos theta, theta = 2 phi. The motion strainwave meshes with (either reading) must
    # converge to it as Z grows at fixed m and w0, the error falling as m / r.
    from strainwave.drive.generators.cosine import CosineSpec
    from strainwave.drive.kinematics import HarmonicMotion
    m, kappa = 0.5, 0.8
    phi = np.linspace(0.0, math.pi / 2, 181)
    theta = 2 * phi
    locus = np.stack([m * (theta - kappa * np.sin(theta)) / 2, kappa * m * np.cos(theta)], axis=-1)
    errors = []
    for z in (100, 400, 1600):
        r = m * z / 2 - 0.6 * m                          # the neutral curve a little inside the pitch circle
        motion = HarmonicMotion(CosineSpec().build(r, kappa * m), r, z, z + 2, kinematics=kinematics)
        rho, gamma = motion.polar(phi)
        exact = np.stack([r * gamma, rho - r], axis=-1)
        errors.append(float(np.abs(exact - locus).max()))
    assert errors[2] < 0.005 * m
    for coarse, fine in zip(errors, errors[1:]):
        assert fine / coarse == pytest.approx(0.25, abs=0.03)   # O(m / r): a quarter per four times Z


def test_liu_tooth_on_liu_drive_engages_as_an_independent_implementation_finds(liu):
    # Liu et al.'s drive is the example's (cosine WG, w0 = m = 0.5, their Eqs 14-27 are the paper
    # reading; brandonkxo's equations.py uses w0 0.5). tritao/materia's independent implementation
    # (references 2.4, "D2", derived CS, no load) finds the flanks engaged on 14.2 % / 34.7 % of the
    # teeth within 5 / 20 um, within +-14 deg of the major axis. Flank engagement: either flank of
    # the tooth within the clearance, the FS tip corner not counted.
    from strainwave.meshing.contact import clearance
    ev = liu
    phi = np.radians(np.linspace(-90.0, 90.0, 1801))
    c = clearance(ev.samples, ev.motion, ev.wall, phi, ev.cs_tip_theta, math.pi / 102)
    for tol, share, zone in ((5e-3, 14.2, 14.0), (20e-3, 34.7, None)):
        right = (c.clearance <= tol) & ~c.at_corner
        either = right | right[::-1]                     # the left flank at phi is the right one at -phi
        assert 100 * either.mean() == pytest.approx(share, abs=1.0)
        if zone is not None:
            assert math.degrees(np.abs(phi[either]).max()) == pytest.approx(zone, abs=1.5)


def _s_tooth_pair(z: int):
    """The S-tooth as a rack (generated FS) and given on the FS, on the paper's drive scaled to Z_R = z
    at fixed m, w0 and pitch-line height (r = m z / 2 - 1.8 mm)."""
    out = []
    for name in ("paper-90-s-tooth.toml", "paper-90-s-tooth-curve.toml"):
        data = tomllib.loads((EXAMPLES / name).read_text())
        data["drive"].update(flexspline_teeth=z, circular_spline_teeth=z + 2, neutral_radius=0.18 * z - 1.8)
        out.append(build_tooth(design_from_dict(data)).fs)
    return out


def test_s_curve_on_the_fs_is_what_the_s_rack_generates_up_to_order_m2_over_r():
    # Two routes to one published tooth: the rack generates the FS (Eq. 1), the curve family lays the
    # curve on the FS. Their addenda, each where the other is defined, differ by O(m^2 / r): 3.2 um
    # on the paper's drive, a quarter of it at four times Z_R.
    from scipy.spatial import cKDTree
    gaps = []
    for z in (260, 1040):
        generated, given = _s_tooth_pair(z)
        gen, cur = generated.part("FS addendum"), given.part("FS addendum")
        p = gen.point(np.linspace(gen.u_start, gen.u_end, 400))
        q = cur.point(np.linspace(cur.u_start, cur.u_end, 40001))
        gaps.append(float(cKDTree(q).query(p)[0].max()))
        # The pitch point and the tip circle are common to both.
        assert generated.tip_radius == given.tip_radius
    assert 2e-3 < gaps[0] < 4e-3
    assert gaps[1] / gaps[0] == pytest.approx(0.25, abs=0.05)


@pytest.mark.parametrize("change, key", [({"flexspline_tooth": {"dedendum": 0.36}}, "flexspline_tooth.dedendum"),
                                         ({"drive": {"circular_spline_teeth": 264}}, "drive.circular_spline_teeth")])
def test_bad_s_tooth_curve_names_the_key(change, key):
    from strainwave.errors import DesignError
    data = tomllib.loads((EXAMPLES / "paper-90-s-tooth-curve.toml").read_text())
    for section, values in change.items():
        data[section].update(values)
    with pytest.raises(DesignError) as info:
        design_from_dict(data)
    assert info.value.key == key
