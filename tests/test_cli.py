"""The command line as a user meets it: the summary, JSON and CSV, and errors that name the key."""

import csv
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from strainwave.cli.main import main
from strainwave.design.files import example_path

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper-90.toml"


def test_shipped_example_is_the_packaged_default():
    assert EXAMPLE.read_text() == example_path().read_text()


def test_design_json_and_csv(tmp_path, capsys):
    out_json = tmp_path / "out.json"
    assert main(["design", str(EXAMPLE), "--json", str(out_json), "--out", str(tmp_path / "csv")]) == 0
    text = capsys.readouterr().out
    assert "meshing start 62.598 deg" in text and "FS involute" in text
    data = json.loads(out_json.read_text())
    # The example's smallest clearance, a contact solved to -3.7e-12 mm, is not printed as "-0.0000 um".
    assert abs(data["figures"]["min_clearance_mm"]) < 1e-10
    assert re.search(r"min clearance -?\d\.\de-\d\d um \(numerically zero\)", text) and "-0.0000 um" not in text
    # Limits in modules read as such, never as metres ("0.2 m = 0.0720 mm").
    assert ">= 0.2 m_n = 0.0720 mm" in text and not re.search(r"\d m = ", text)
    for key in ("fs_tip_thickness_mm", "meshing_start_deg", "meshing_area_percent", "contact_percent",
                "gap_addendum_outside_mm", "gap_dedendum_outside_mm", "interference", "min_clearance_mm",
                "max_clearance_in_meshing_zone_mm", "edge_contact"):
        assert key in data["figures"]
    assert all(set(c) >= {"id", "name", "value", "limit", "margin", "passed"} for c in data["checks"])
    for part in ("rack", "fs", "cs"):
        rows = list(csv.DictReader((tmp_path / "csv" / f"{part}.csv").open()))
        n = np.array([[float(r["nx"]), float(r["ny"])] for r in rows])
        assert len(rows) > 100 and np.allclose(np.hypot(n[:, 0], n[:, 1]), 1.0, atol=1e-9)
    # Nothing the user wrote is overwritten without --force.
    assert main(["design", str(EXAMPLE), "--json", str(out_json)]) == 2
    assert "exists" in capsys.readouterr().err
    assert main(["design", str(EXAMPLE), "--json", str(out_json), "--force"]) == 0


def test_default_design_is_the_example(capsys):
    assert main(["design"]) == 0
    assert "paper-90" in capsys.readouterr().out


BAD = [
    ("[drive]\nflexspline_teeth = 260\n", "drive.circular_spline_teeth", "missing"),
    ("colour = 1\n", "colour", "unknown"),
    ("[drive]\nflexspline_teeth = 260.5\n", "drive.flexspline_teeth", "integer"),
    ("[rack]\nconvex_radius = -0.5\n", "rack.convex_radius", "positive"),
    ("[rack]\ntip_fillet_radius = 0.2\n", "rack.tip_fillet_radius", "full round"),
    ("[rack]\nconvex_center_offset = 0.3\n", "rack.convex_center_offset", "tangent"),
    ("[drive]\ncircular_spline_teeth = 263\n", "drive.circular_spline_teeth", "even"),
    ("[wave_generator]\ntype = \"elliptic\"\n", "wave_generator.type", "four-force"),
    ("[rack]\npressure_angle_deg = \"16.5\"\n", "rack.pressure_angle_deg", "number"),
    ("[drive]\nneutral_radius = 50.0\n", "drive.neutral_radius", "inside"),
    ("[drive]\nneutral_radius = 46.5\n", "drive.neutral_radius", "root circle"),
    ("[wave_generator]\nbeta_deg = 43.9\n", "wave_generator.beta_deg", "major axis"),
]


def _patched(change: str) -> str:
    """The example with the keys in ``change`` replaced (or added) in their tables."""
    import tomllib
    data = tomllib.loads(EXAMPLE.read_text())
    patch = tomllib.loads(change)
    for k, v in patch.items():
        if isinstance(v, dict):
            data[k].update(v)
        else:
            data[k] = v
    if "flexspline_teeth = 260\n" == change.split("]\n", 1)[-1]:
        del data["drive"]["circular_spline_teeth"]
    import tomlkit
    return tomlkit.dumps(data)


@pytest.mark.parametrize("change, key, word", BAD)
def test_bad_design_files_name_the_key_and_exit_2(tmp_path, change, key, word):
    path = tmp_path / "bad.toml"
    path.write_text(_patched(change))
    proc = subprocess.run([sys.executable, "-m", "strainwave.cli.main", "design", str(path)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert key in proc.stderr and word in proc.stderr.lower(), proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_unreadable_files(tmp_path, capsys):
    assert main(["design", str(tmp_path / "none.toml")]) == 2
    (tmp_path / "x.toml").write_text("name = [unclosed")
    assert main(["design", str(tmp_path / "x.toml")]) == 2
    err = capsys.readouterr().err
    assert "does not exist" in err and "not valid TOML" in err


def test_deformation_off_the_tooth_difference_warns(tmp_path, capsys):
    path = tmp_path / "w.toml"
    path.write_text(_patched("[drive]\nmax_radial_deformation = 0.40\n"))
    assert main(["design", str(path)]) == 0
    assert "w_0 = 0.4 mm differs from m (Z_G - Z_R)/2" in capsys.readouterr().out


def test_csv_normals_point_out_of_each_part(example):
    from strainwave.outputs.exports_csv import cs_points, fs_points, rack_points
    rack = np.concatenate([p for p, _, _ in rack_points(example.rack)])
    rack_n = np.concatenate([n for _, n, _ in rack_points(example.rack)])
    # The rack tooth's tip (top point) has its normal up, out of the tooth.
    k = np.argmax(rack[:, 1])
    assert rack_n[k] == pytest.approx([0.0, 1.0], abs=1e-9)
    land = [(p, n) for p, n, name in fs_points(example.fs) if name == "FS tip land"]
    p, n = land[0]
    # FS frame 2 has its origin at the FS centre: the tip land's normal is radial, outwards.
    assert np.allclose(n, p / np.hypot(p[:, 0], p[:, 1])[:, None], atol=1e-12)
    fs = np.concatenate([p for p, _, _ in fs_points(example.fs)])
    rows = cs_points(example)
    cs = np.concatenate([p for p, _, _ in rows])
    cs_n = np.concatenate([n for _, n, _ in rows])
    k = np.argmin(np.abs(cs[:, 0]))
    assert cs_n[k] @ (-cs[k] / np.hypot(*cs[k])) > 0.9999                # CS root: into the space, to the centre
    tips = [(p, n) for p, n, name in rows if name == "CS tip land"]
    for p, n in tips:
        assert np.allclose(n, -p / np.hypot(p[:, 0], p[:, 1])[:, None], atol=1e-12)
    # The outlines are continuous polylines from one end to the other (no jumps across the tooth).
    for pts in (rack, fs, cs):
        assert np.max(np.hypot(*np.diff(pts, axis=0).T)) < 0.01


@pytest.mark.parametrize("args, word", [
    (["--json", "{tmp}/no/such/folder/out.json"], "does not exist"),
    (["--json", "{tmp}"], "is a folder"),
    (["--out", "{tmp}/file.txt"], "is a file"),
])
def test_output_paths_that_cannot_be_written_give_one_line(tmp_path, args, word):
    (tmp_path / "file.txt").write_text("mine")
    args = [a.format(tmp=tmp_path) for a in args]
    proc = subprocess.run([sys.executable, "-m", "strainwave.cli.main", "design", *args],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert word in proc.stderr.lower() and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert (tmp_path / "file.txt").read_text() == "mine"
