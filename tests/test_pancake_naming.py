"""What the pancake drive's dynamic spline (DS, design.pancake) is called and what the drive says about it.

The DS's profile CSV names its tip land after it (it said "CS tip land") and reads back as an imported
spline under either name; the generator turns per output turn and the half of the motion in which the
flank meshes are the drive's own (they were guessed from the name "DS" and from the branches' reach).
"""

import csv
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from strainwave.design.files import load_design
from strainwave.design.pancake import dynamic_spline_design
from strainwave.design.pipeline import Accuracy, evaluate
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
