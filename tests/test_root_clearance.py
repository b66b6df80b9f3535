"""The root clearance is the radial gap from the FS tip to the CS root at the major axis, everywhere.

Its definition (design.asbuilt_files, docs/asbuilt.md: "radial gap between the FS tip and the CS root at
the major axis"; [modification] root_clearance deepens the root by that much). The design warning and
the report measured it from the wall's deepest point instead, 0.19 deg off the axis, where the FS tip
land's sweep lies 5.035 nm deeper: "Root clearance 0.005 um" on the ideal envelope, whose FS tip
touches its root, and 10.005 um for a 10 um root clearance. analyse (meshing.modification.
major_axis_clearances) measured the wall on the axis. Now all of them do.
"""

import re
from pathlib import Path

import numpy as np
import pytest

from strainwave.cli.main import main
from strainwave.design.files import load_design
from strainwave.design.pipeline import Accuracy, evaluate
from strainwave.drive.kinematics import to_cs
from strainwave.outputs.report_sections import key_figures

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
#: The clearance's arithmetic: radii of about 47 mm differenced.
CLEARANCE_TOLERANCE_MM = 1e-9
#: Half the last digit the warning prints (3 decimals of um).
WARNING_DIGIT_MM = 0.5e-6


def _warned_mm(ev) -> float:
    """The root clearance the warning states (um, 3 decimals), in mm."""
    (text,) = [w for w in ev.warnings if w.startswith("Root clearance")]
    return float(re.match(r"Root clearance (-?[\d.]+) um", text).group(1)) * 1e-3


def _report_mm(ev) -> float:
    return float(re.search(r"root clearance at the major axis</td><td class='num'>([-\d.e+]+)", key_figures(ev)).group(1))


def test_the_ideal_envelope_has_no_root_clearance(example):
    # Independently: the FS tip land's axis point placed by the motion at phi = 0 (the major axis)
    # lies on the CS wall's axis point.
    tip = np.array([[0.0, example.fs.tip_radius - example.design.drive.neutral_radius]])
    reach = float(np.hypot(*to_cs(tip, example.motion.state(np.array([0.0])))[0]))
    assert float(example.wall.radius(0.0)) - reach == pytest.approx(0.0, abs=CLEARANCE_TOLERANCE_MM)
    assert _warned_mm(example) == pytest.approx(0.0, abs=WARNING_DIGIT_MM)
    assert _report_mm(example) == pytest.approx(0.0, abs=CLEARANCE_TOLERANCE_MM)
    # The wall's deepest point is not on the axis (what the warning measured).
    assert example.figures["cs_root_radius_mm"] - float(example.wall.radius(0.0)) == pytest.approx(5.035e-6, abs=1e-9)


def test_a_root_clearance_of_10_um_is_10_um_in_the_warning_the_report_and_analyse(capsys):
    ev = evaluate(load_design(EXAMPLES / "paper-90-as-built.toml"), Accuracy(), sensitivity=False)
    assert ev.design.modification.root_clearance == 0.010
    assert _warned_mm(ev) == pytest.approx(0.010, abs=WARNING_DIGIT_MM)
    assert _report_mm(ev) == pytest.approx(0.010, abs=CLEARANCE_TOLERANCE_MM)
    assert ev.figures["modification"]["root_clearance_um"] == pytest.approx(10.0, abs=CLEARANCE_TOLERANCE_MM * 1e3)
    # analyse: the same wall on the axis, with the cam 2 um short of w0 (12 um), and named so.
    assert main(["analyse", str(EXAMPLES / "paper-90-as-built.toml"), "--steps", "1", "--torque", "0"]) == 0
    out = capsys.readouterr().out
    assert ev.design.errors.cam_amplitude == -0.002
    assert "clearance at the major axis, the cam error included: root (FS tip to CS root) 12.000 um" in out


def test_a_root_clearance_of_micrometres_is_not_said_to_touch(example):
    """The warning says the FS tip touches the CS root only where the clearance is nil (below
    advice.TOUCHING_MM); the as-built example's 10 um (0.028 m_n, under the 0.05 m_n warned of) clears
    it by little, and is said so."""
    from strainwave.design.advice import root_clearance_warning
    d = example.design.drive
    (touch,) = root_clearance_warning(0.0, d)
    (near,) = root_clearance_warning(0.010, d)
    assert "touches the CS root" in touch and "clears the CS root by less than 0.05 m_n" not in touch
    assert near.startswith("Root clearance 10.000 um (0.0278 m_n)") and "touches" not in near
    assert "clears the CS root by less than 0.05 m_n" in near
    assert root_clearance_warning(0.05 * d.module, d) == []
    (into,) = root_clearance_warning(-0.002, d)
    assert "runs 2.000 um into the CS root" in into and "touches" not in into
