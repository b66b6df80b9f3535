"""Family-neutral measures of the FS tooth (geometry/tooth_measures.py) against closed forms, and the
web view of a tooth that no rack generated (analyse on every family: tests/test_family_matrix.py)."""

import math
from pathlib import Path

import pytest

from strainwave.design.files import load_design
from strainwave.design.pipeline import build_tooth
from strainwave.errors import GeometryError
from strainwave.geometry.tooth_measures import pitch_pressure_angle, root_corner_angle, root_round_radius
from strainwave.meshing.contact import flank_samples

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _flank(fs, spacing=1e-3):
    s = flank_samples(fs, spacing)
    return s.points[: s.corner_index + 1]


def test_rack_tooth_pressure_angle_at_the_pitch_circle_is_the_racks():
    # The rack touches the FS at the pitch point with its pitch line tangent to r2 (Eq. 1), so the
    # generated flank crosses r2 at the rack's own profile angle; the chord costs O(spacing^2).
    fs = build_tooth(load_design(EXAMPLES / "paper-90-involute.toml")).fs
    for spacing in (2e-3, 5e-4):
        angle = pitch_pressure_angle(_flank(fs, spacing), fs.pitch_radius, fs.neutral_radius)
        assert math.degrees(angle) == pytest.approx(20.0, abs=2e-3)
    with pytest.raises(GeometryError, match="pitch circle"):
        pitch_pressure_angle(_flank(fs), fs.tip_radius + 0.1, fs.neutral_radius)


def test_root_round_of_liu_tooth_is_its_concave_arc_and_its_corner_is_reported():
    shape = build_tooth(load_design(EXAMPLES / "liu-2025-common-tangent.toml"))
    # Liu's dedendum is the concave arc r2 = 0.78482551 mm meeting the root land in a corner at D.
    assert root_round_radius(shape.fs) == pytest.approx(0.78482551, abs=1e-6)
    # At D the arc's radius makes beta with the pitch line, so its tangent 90 deg - beta; the root land
    # there is the root circle, tilted by the polar angle of D about the FS centre (0, -r).
    x_d, y_d = shape.derived["point_D_mm"]
    land_tilt = math.degrees(math.atan2(x_d, y_d + shape.fs.neutral_radius))
    expected = 90 - shape.derived["arc_angle_beta_deg"] - land_tilt
    assert root_corner_angle(shape.fs) == pytest.approx(expected, abs=1e-6)


def test_generated_root_fillet_is_near_the_hob_tip_round_and_smooth():
    shape = build_tooth(load_design(EXAMPLES / "paper-90.toml"))
    rho = shape.rack.derived["tip_fillet_radius_mm"]
    # The generated fillet is the hob round's envelope rolled on r2: a little wider than the round.
    assert rho < root_round_radius(shape.fs) < 1.02 * rho
    assert root_corner_angle(shape.fs) == pytest.approx(0.0, abs=1e-6)


def test_web_view_shows_the_derived_values_of_a_tooth_given_directly():
    import tomllib
    from strainwave.web.service import live_view
    data = tomllib.loads((EXAMPLES / "liu-2025-common-tangent.toml").read_text())
    view = live_view(data)
    assert view["tooth_derived"]["pressure_angle_deg"] == pytest.approx(16.4479, abs=1e-4)
