"""What the wave generators say: where the curvature peak is reported, and the one-line refusals of
deformations and curves that cannot be of the drive (each names its key, its rule and its numbers)."""

import math
from pathlib import Path

import numpy as np
import pytest
import tomllib
import tomlkit

from strainwave.cli.main import main
from strainwave.design.files import load_design
from strainwave.design.pipeline import motion_of
from strainwave.drive.generators.base import curvature_extreme
from strainwave.drive.generators.cosine import CosineCam
from strainwave.drive.neutral_curve import inextensible_polar_curve
from strainwave.drive.rim import wave_generator_figures
from strainwave.errors import GeometryError

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _write(tmp_path, example: str, change: dict) -> Path:
    data = tomllib.loads((EXAMPLES / example).read_text())
    for section, values in change.items():
        data.setdefault(section, {}).update(values)
    path = tmp_path / "design.toml"
    path.write_text(tomlkit.dumps(data))
    return path


def _refusal(capsys, path: Path) -> str:
    assert main(["design", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    return err


def _measured_with(tmp_path, radius) -> Path:
    """The measured example with each radius of its CSV replaced by radius(angle_deg, radius_mm)."""
    rows = [line.split(",") for line in (EXAMPLES / "paper-90-measured.csv").read_text().splitlines()
            if line and not line.startswith(("#", "angle"))]
    (tmp_path / "curve.csv").write_text("angle_deg,radius_mm\n" + "".join(
        f"{a},{radius(float(a), float(r)):.9f}\n" for a, r in rows))
    return _write(tmp_path, "paper-90-measured.toml", {"wave_generator": {"file": "curve.csv"}})


# ---------------------------------------------------------------- the curvature peak on the seam

def test_elliptical_cam_curvature_peak_is_reported_at_0_not_360(capsys):
    g = wave_generator_figures(motion_of(load_design(EXAMPLES / "paper-90-elliptical-cam.toml")))
    assert g["max_curvature_change_phi_deg"] == 0.0
    assert main(["design", str(EXAMPLES / "paper-90-elliptical-cam.toml")]) == 0
    assert "largest |dkappa| 5.41569e-04 /mm at phi 0.00 deg" in capsys.readouterr().out


def test_curvature_extreme_keeps_a_noisy_seam_peak_at_0_and_wraps_onto_0_to_360():
    # cos 2 phi with rounding-level noise (3e-14 relative, as on an exact curve): the peak stays at 0.
    noisy = lambda phi: np.cos(2 * phi) * (1 + 3e-14 * np.sin(7.3e7 * phi))
    assert curvature_extreme(noisy) == (pytest.approx(1.0, abs=1e-13), 0.0)
    # A peak just below the seam is found there, on [0, 2 pi).
    value, where = curvature_extreme(lambda phi: np.cos(phi + 1e-3))
    assert 0.0 <= where < 2 * math.pi and math.degrees(where) == pytest.approx(360 - math.degrees(1e-3), abs=1e-4)


# ---------------------------------------------------------------- measured curves not of this drive

def test_measured_curve_of_radius_about_1_mm_names_the_keys_and_the_bound(tmp_path, capsys):
    err = _refusal(capsys, _measured_with(tmp_path, lambda a, r: r - 44.0))
    assert "wave_generator.file" in err and "drive.neutral_radius" in err, err
    assert "must lie within 1 % of 2 pi r = 282.743 mm" in err and "scaling it by 39.8899" in err, err
    assert "9.614443875448" not in err and "cannot be built" not in err, err


def test_measured_curve_of_an_r_40_drive_is_refused_before_the_envelope(tmp_path, capsys):
    err = _refusal(capsys, _measured_with(tmp_path, lambda a, r: r - 5.0))
    assert "wave_generator.file" in err and "drive.neutral_radius" in err, err
    assert "within 1 %" in err and "by 1.12474" in err and "+4.991 mm" in err, err
    assert "did not converge" not in err, err


def test_the_example_curve_scale_is_well_inside_the_bound():
    from strainwave.drive.generators.measured import MAX_SCALE_CHANGE
    spec = load_design(EXAMPLES / "paper-90-measured.toml").wave_generator
    assert abs(spec.scale(45.0) - 1) < MAX_SCALE_CHANGE / 40      # 0.9998: -0.02 %


def test_too_large_a_deformation_for_an_exact_curve_rounds_w0_and_says_why():
    with pytest.raises(GeometryError) as info:
        CosineCam(20.0, 45.0).arc
    text = str(info.value)
    assert "w_0 = 20 mm is too large for r = 45 mm" in text and "lam in [0.5, 2]" in text, text
    assert "282.743339 mm" in text, text


# ---------------------------------------------------------------- the minor axis must be drawn in

def test_fourier_deformation_pushing_the_minor_axis_out_is_refused(tmp_path, capsys):
    err = _refusal(capsys, _write(tmp_path, "paper-90-fourier.toml", {"wave_generator": {"coefficients": [0.1, 0.26]}}))
    assert err.startswith("strainwave: error: wave_generator.coefficients:"), err
    assert "w(90 deg) = a_2 - a_4 + a_6 - ... = 0.16 mm must be negative" in err, err
    assert "minor axis in" in err, err


def test_measured_curve_with_its_minor_axis_out_is_refused(tmp_path, capsys):
    # Four lobes: out on both axes, perimeter within 0.03 % of 2 pi r.
    err = _refusal(capsys, _measured_with(tmp_path, lambda a, r: 45.0 + 0.36 * math.cos(math.radians(4 * a))))
    assert "wave_generator.file" in err and "radius at 90 deg is 45.3" in err and "not inside r = 45 mm" in err, err


# ---------------------------------------------------------------- the elliptical cam's offset

def test_elliptical_cam_offset_beyond_the_cam_gives_the_plain_bound(tmp_path, capsys):
    err = _refusal(capsys, _write(tmp_path, "paper-90-elliptical-cam.toml", {"wave_generator": {"offset": 50.0}}))
    assert err.startswith("strainwave: error: wave_generator.offset: d = 50 mm must be below "
                          "r - 2 w_0/(pi - 2) = 44.3693 mm"), err
    assert "-31.4159" not in err and "-7.85398" not in err, err


def test_elliptical_cam_offset_just_below_the_bound_still_has_a_cam():
    from scipy.optimize import brentq

    from strainwave.drive.generators.elliptical_cam import cam_semi_axes
    largest = 45.0 - 2 * 0.36 / (math.pi - 2)
    eps = 1e-6
    a, b = cam_semi_axes(45.0, 0.36, largest - eps)
    assert a == pytest.approx(45.36 - (largest - eps), abs=1e-13)
    # A flat ellipse's perimeter, 4 a E(k) with E = 1 + (k'^2/2)(ln(4/k') - 1/2) + O(k'^4 ln k'),
    # k' = b/a: 4 a + 2 (b^2/a)(ln(4a/b) - 1/2) must exceed 4 a by 2 pi (r - d) - 4 a = (2 pi - 4) eps.
    flat = brentq(lambda x: 2 * x * x / a * (math.log(4 * a / x) - 0.5) - (2 * math.pi - 4) * eps, 1e-9, 1e-2)
    assert b == pytest.approx(flat, rel=1e-5) and b == pytest.approx(3.5827e-4, rel=1e-4)


# ---------------------------------------------------------------- the cosine cam's exact curve

def test_cosine_exact_curve_is_built_in_the_material_angle():
    """cosine.py: rho = r + w_0 + lam w_0 (cos 2 phi - 1) at psi = phi - lam (w_0 / 2r) sin 2 phi, not
    rho(psi) of the same form in the polar angle, which differs by about w_0^2 / r."""
    r, w0 = 45.0, 0.36
    cam = CosineCam(w0, r)
    lam = cam.details()["exact_shape_scale"]
    assert lam == pytest.approx(1.00403, abs=1e-5)
    phi = np.linspace(0.0, 2 * math.pi, 721)
    z = cam.curve(phi).z
    assert np.abs(z) == pytest.approx(r + w0 + lam * w0 * (np.cos(2 * phi) - 1), abs=1e-12)
    psi = phi - lam * w0 / (2 * r) * np.sin(2 * phi)
    assert np.angle(z * np.exp(-1j * psi)) == pytest.approx(0.0, abs=1e-12)
    polar, lam_polar = inextensible_polar_curve(
        lambda p: (w0 * np.cos(2 * p), -2 * w0 * np.sin(2 * p), -4 * w0 * np.cos(2 * p)), r, w0)
    assert lam_polar == pytest.approx(1.00813, abs=1e-5)
    gap = np.max(np.abs(np.abs(z) - np.abs(polar(psi).z)))
    assert gap == pytest.approx(2.95e-3, abs=0.01e-3)


def test_a_pointed_cs_tooth_names_the_key_that_sets_w0_for_a_fourier_generator():
    """w_0 = 0.15 mm from the Fourier coefficients (nominal 0.36) leaves the CS tooth pointed: the error
    names wave_generator.coefficients, the key that sets w_0 there (it named
    drive.max_radial_deformation, which a Fourier generator's file must leave out)."""
    import strainwave as sw
    from strainwave.errors import DesignError
    design = sw.load(EXAMPLES / "paper-90-fourier.toml").with_values({"wave_generator.coefficients": [0.1455, 0.0045]})
    with pytest.raises(DesignError) as err:
        sw.evaluate(design)
    assert err.value.key == "wave_generator.coefficients" and "pointed" in err.value.rule


def test_a_four_force_beta_below_a_degree_is_built_and_said_to_look_like_radians(tmp_path):
    """beta = 0.436 (25 deg typed in radians) builds a ring held all but at its major axis, and the
    design says so with the value in degrees; 1 deg and up says nothing."""
    warned = load_design(_write(tmp_path, "paper-90.toml", {"wave_generator": {"beta_deg": 0.436}})).warnings
    line = [w for w in warned if w.startswith("wave_generator.beta_deg")]
    assert len(line) == 1 and "0.436 rad would be 24.98 deg" in line[0]
    quiet = load_design(_write(tmp_path, "paper-90.toml", {"wave_generator": {"beta_deg": 1.0}})).warnings
    assert not [w for w in quiet if w.startswith("wave_generator.beta_deg")]
