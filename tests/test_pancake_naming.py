"""What the pancake drive's dynamic spline (DS, design.pancake) is called and what the drive says about it.

The DS's profile CSV names its tip land after it (it said "CS tip land") and reads back as an imported
spline under either name; the generator turns per output turn are the drive's own (they were read from
the name "DS"). The half of the motion in which the flank meshes is not the drive's to say: a CS flank
may form its wall at phi < 0, and the branches' reach finds it.
"""

import csv
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from strainwave.design.files import design_from_dict, load_design
from strainwave.design.pancake import dynamic_spline_design
from strainwave.design.pipeline import Accuracy, evaluate
from strainwave.errors import DesignError
from strainwave.meshing.circular_spline import candidates
from strainwave.meshing.contact import clearance
from strainwave.meshing.double_envelope import meshing_half
from strainwave.geometry.profile_csv import read_profile
from strainwave.meshing.imported_cs import TIP_LAND_SEGMENTS, imported_wall
from strainwave.outputs.exports_csv import write_profiles

PANCAKE = Path(__file__).resolve().parent.parent / "examples" / "paper-90-pancake.toml"
#: The imported DS wall against the generated one (mm): the Hermite fits through the CSV's points, 2 um
#: apart, written to 1e-9 mm, bridge each kink of the wall from a piece's last point (0.58 nm at most,
#: just past the involute's end).
ROUND_TRIP_TOLERANCE_MM = 1e-6


@pytest.fixture(scope="module")
def ds():
    return evaluate(dynamic_spline_design(load_design(PANCAKE)), Accuracy(), sensitivity=False)


def _segments(path):
    with path.open(newline="", encoding="utf-8") as fh:
        return [row["segment"] for row in csv.DictReader(fh)]


def _rename(path, old, new):
    path.write_text(path.read_text(encoding="utf-8").replace(old, new), encoding="utf-8")


def test_the_ds_profile_csv_names_its_tip_land_the_ds_tip_land(ds, tmp_path):
    write_profiles(ds, tmp_path)
    names = set(_segments(tmp_path / "cs.csv"))
    assert "DS tip land" in names and not any(n.startswith("CS") for n in names)


def test_a_ds_profile_csv_reads_back_as_the_ds_wall_under_either_tip_land_name(ds, tmp_path):
    write_profiles(ds, tmp_path)
    path = tmp_path / "cs.csv"
    d = ds.design.drive
    walls = []
    for name in ("DS tip land", "CS tip land"):       # as written now, and as files written before
        _rename(path, "DS tip land", name)
        assert name in _segments(path)
        wall, tip_theta, _fit_error = imported_wall(read_profile(str(path), None, "circular_spline.file"),
                                                   d.cs_tip_radius, d.circular_spline_teeth)
        assert not any(p.source in TIP_LAND_SEGMENTS for p in wall.pieces)
        walls.append((wall, tip_theta))
        theta = np.linspace(0.0, ds.cs_tip_theta, 2001)
        assert np.max(np.abs(wall.radius(theta) - ds.wall.radius(theta))) < ROUND_TRIP_TOLERANCE_MM
        assert tip_theta == pytest.approx(ds.cs_tip_theta, abs=1e-9)
    (a, ta), (b, tb) = walls
    theta = np.linspace(0.0, ta, 513)
    assert ta == tb and np.array_equal(a.radius(theta), b.radius(theta))


@pytest.mark.parametrize("fs_teeth, cs_teeth", [(260, 262), (100, 102), (120, 124)])
def test_the_drive_says_how_often_the_generator_turns_against_its_mating_spline_per_output_turn(fs_teeth, cs_teeth):
    # By the tooth counts: per output turn the FS (CS fixed) passes Z_R teeth of the generator's
    # Z_G - Z_R per turn against the CS; the DS, locked to the FS, adds the output's own turn.
    base = load_design(PANCAKE)
    drive = replace(base.drive, flexspline_teeth=fs_teeth, circular_spline_teeth=cs_teeth)
    ds = dynamic_spline_design(replace(base, drive=drive)).drive
    against_cs = fs_teeth / (cs_teeth - fs_teeth)
    assert drive.wg_turns_against_mating_spline_per_output_turn == pytest.approx(against_cs, rel=1e-15)
    assert ds.wg_turns_against_mating_spline_per_output_turn == pytest.approx(against_cs + 1, rel=1e-15)
    assert ds.wg_turns_against_mating_spline_per_output_turn == pytest.approx(cs_teeth / (cs_teeth - fs_teeth), rel=1e-15)



SMOOTH = ("FS addendum", "FS dedendum")
#: A CS design of tests/test_designs.py's stability sweep (seed 20261214, the 14th; values rounded): its
#: right flank forms the CS wall at phi < 0, next to the major axis.
CS_FORMED_AT_NEGATIVE_PHI = {
    "name": "CS wall formed at phi < 0",
    "drive": {"flexspline_teeth": 210, "circular_spline_teeth": 212, "module": 0.475344, "neutral_radius": 48.1359,
              "max_radial_deformation": 0.50509, "working_depth": 0.782352},
    "wave_generator": {"type": "four-force", "beta_deg": 39.2507},
    "rack": {"type": "double-circular-arc", "pressure_angle_deg": 21.2691, "addendum": 0.516367,
             "dedendum": 0.51185, "convex_radius": 0.721326, "concave_radius": 0.743367,
             "convex_center_shift": 0.0239805, "concave_center_shift": 0.0597415},
}


def test_a_cs_flank_may_mesh_at_negative_phi_so_the_meshing_half_is_read_from_the_reach():
    # Why meshing_half does not take the half from the mating spline ("CS: phi > 0"): on this CS (and
    # about one random design in ten) the smooth FS parts form the wall at phi -7.1..-3.3 deg, and the
    # right flank touches it (within 0.1 um) only from phi -8.25 to +1 deg, never later.
    ev = evaluate(design_from_dict(CS_FORMED_AT_NEGATIVE_PHI), Accuracy(), sensitivity=False)
    formed = [p for p in ev.wall.pieces if p.source in SMOOTH]
    assert formed and all(np.nanmax(p.phi_values) < 0 for p in formed)
    phi = np.radians(np.arange(-12.0, 80.0, 0.25))
    touching = phi[clearance(ev.samples, ev.motion, ev.wall, phi, ev.cs_tip_theta,
                             math.pi / ev.design.drive.circular_spline_teeth).clearance < 1e-4]
    assert math.degrees(touching.min()) == pytest.approx(-8.25) and math.degrees(touching.max()) < 1.01
    cands = candidates(ev.branches)
    dropped = [c for c in cands if c not in meshing_half(cands)]
    assert dropped and all(c.source in SMOOTH and c.phi.min() > 0 for c in dropped)


def test_a_ds_that_cannot_be_built_is_named_the_ds():
    # The S-tooth's DS is pointed (the wall is still 0.12 mm above r_aG on the tooth's axis); it read
    # "the CS wall never comes down ... the CS tooth would be pointed".
    s_tooth = load_design(PANCAKE.parent / "paper-90-s-tooth.toml")
    design = dynamic_spline_design(replace(s_tooth, drive=replace(s_tooth.drive, dynamic_spline=True)))
    with pytest.raises(DesignError, match="the DS wall never comes down") as err:
        evaluate(design, Accuracy(), sensitivity=False)
    assert "the DS tooth would be pointed" in str(err.value) and "CS" not in str(err.value)


def test_the_ds_of_a_drive_without_one_is_refused_naming_what_asked_for_it(tmp_path, capsys):
    from strainwave.cli.main import main
    with pytest.raises(DesignError) as err:
        dynamic_spline_design(load_design(PANCAKE.parent / "paper-90.toml"), "spline")
    assert err.value.key == "spline" and "needs a pancake drive" in str(err.value)
    assert main(["design", str(PANCAKE.parent / "paper-90.toml"), "--spline", "dynamic"]) == 2
    assert capsys.readouterr().err.startswith("strainwave: error: --spline: dynamic needs a pancake drive")
