"""The CMM point list of ``strainwave export --format csv`` read back as a profile: the designed CS as an
imported CS and the designed FS tooth as an imported tooth give the design's own figures (its '#'
header lines are comments to the reader, geometry/profile_csv.py), and a bad line is named by its line
in the file, comments counted."""

from pathlib import Path

import pytest

from strainwave.cli.main import main
from strainwave.design.files import load_design
from strainwave.design.pipeline import evaluate
from strainwave.errors import DesignError
from strainwave.geometry.profile_csv import read_profile

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.fixture(scope="module")
def cmm(tmp_path_factory):
    """The example's CS and FS CMM point lists (tooth 0): at the export's default spacing (0.01 mm) and
    the CS's at 0.002 mm too."""
    out = tmp_path_factory.mktemp("cmm")
    for part in ("cs", "fs"):
        assert main(["export", str(EXAMPLES / "paper-90.toml"), "--format", "csv", "--part", part,
                     "--out", str(out)]) == 0
    assert main(["export", str(EXAMPLES / "paper-90.toml"), "--format", "csv", "--part", "cs", "--spacing", "0.002",
                 "--out", str(out / "fine")]) == 0
    return out


def _with(tmp_path, source: str, section: str, body: str) -> Path:
    """The example file ``source`` with ``section`` set to ``body`` (added where it is missing)."""
    text = (EXAMPLES / source).read_text()
    head, sep, rest = text.partition(f"[{section}]")
    if sep:
        tail = rest.partition("\n[")
        text = head + f"[{section}]\n{body}\n" + ("[" + tail[2] if tail[1] else "")
    else:
        text += f"\n[{section}]\n{body}\n"
    path = tmp_path / "design.toml"
    path.write_text(text)
    return path


def test_the_cmm_list_of_the_cs_imported_gives_the_enveloped_cs_figures(cmm, tmp_path, example):
    """The CS's CMM list (both flanks and the tip land, '#' header) as the imported CS. Each segment of the
    list starts a step after the joint, which the list gives to the segment before: the wall passes
    through the joint (each segment fitted alone and carried over the step read 1.11 um too deep beside
    the CS root at the default 0.01 mm). Against the enveloped wall: within 0.35 um at 0.01 mm, where a
    segment shorter than the step (the FS tip corner's, one point) is unresolved and the design says so
    (1.121 um: the wall fitted through the joint against the segment's points alone); at 0.002 mm the
    meshing against it is the enveloped CS's to 10 nm."""
    text = (cmm / "cs.csv").read_text()
    assert text.startswith("# design: paper-90") and "point,index,flank,segment,x_mm,y_mm" in text
    coarse = evaluate(load_design(_with(tmp_path, "paper-90.toml", "circular_spline",
                                        f'type = "imported"\nfile = "{cmm / "cs.csv"}"')), sensitivity=False)
    step = [w for w in coarse.warnings if "wall is resolved only to" in w]
    assert len(step) == 1 and "about 1.121 um where two segments" in step[0]
    import numpy as np
    theta = np.linspace(0.0, min(coarse.cs_tip_theta, example.cs_tip_theta), 20001)
    off = np.max(np.abs(coarse.wall.radius(theta) - example.wall.radius(theta)))
    assert 0.3e-3 < off < 0.35e-3 and off < coarse.wall.largest_jump
    ev = evaluate(load_design(_with(tmp_path, "paper-90.toml", "circular_spline",
                                    f'type = "imported"\nfile = "{cmm / "fine" / "cs.csv"}"')), sensitivity=False)
    f, g = ev.figures, example.figures
    assert ev.wall.largest_jump < 1e-5 and coarse.wall.largest_jump > 1e-3
    assert f["cs_import_fit_error_estimate_mm"] < 1e-7
    assert f["cs_root_radius_mm"] == pytest.approx(g["cs_root_radius_mm"], abs=1e-8)
    assert f["min_clearance_mm"] == pytest.approx(g["min_clearance_mm"], abs=1e-5)     # at the 7 nm step
    assert f["contact_percent"] == pytest.approx(g["contact_percent"], abs=0.01)
    assert f["max_clearance_in_meshing_zone_mm"] == pytest.approx(g["max_clearance_in_meshing_zone_mm"], abs=2e-8)


def test_the_cmm_list_of_the_fs_imported_gives_the_designed_tooth(cmm, tmp_path, example):
    """The FS's CMM list (200 points, frame at the FS centre) as an imported FS tooth: the CS enveloped
    from it meshes as the design's, meshing start to 1e-6 deg, tip thickness to 1e-8 mm."""
    path = _with(tmp_path, "paper-90.toml", "rack",
                 f'type = "imported"\nfile = "{cmm / "fs.csv"}"\nframe = "centre"\nsmoothing = 0.0')
    path.write_text(path.read_text().replace("[rack]", "[flexspline_tooth]"))
    design = load_design(path)
    # The tooth is the imported one, read from the list's 200 points (its '#' header skipped).
    assert design.tooth.type == "imported" and design.rack is None and len(design.tooth.profile.points) == 200
    ev = evaluate(design, sensitivity=False)
    f, g = ev.figures, example.figures
    assert "fit_error_estimate_mm" in ev.tooth.derived
    assert f["meshing_start_deg"] == pytest.approx(g["meshing_start_deg"], abs=1e-6)
    assert f["fs_tip_thickness_mm"] == pytest.approx(g["fs_tip_thickness_mm"], abs=1e-8)
    assert f["cs_root_radius_mm"] == pytest.approx(g["cs_root_radius_mm"], abs=1e-8)


def test_a_bad_row_is_named_by_its_line_in_the_file_comments_counted(tmp_path):
    """Comment lines ('#') and blank lines are skipped, and the line a problem names is the file's."""
    path = tmp_path / "points.csv"
    rows = ["0.0,46.9", "0.01,46.91", "0.02,46.92", "0.03,oops", "0.04,46.94"]
    path.write_text("# a header\n# frame: CS centre\nx_mm,y_mm\n" + "\n".join(rows[:2]) + "\n\n  # mid-file note, indented\n"
                    + "\n".join(rows[2:]) + "\n")
    with pytest.raises(DesignError) as err:
        read_profile(str(path), None, "circular_spline.file")
    assert "line 9:" in str(err.value) and "circular_spline.file" in str(err.value)
    path.write_text(path.read_text().replace("oops", "46.93"))
    assert len(read_profile(str(path), None, "circular_spline.file").points) == 5
