"""Inspection data: over / between balls on the actual profile against the involute closed form."""

import math

import numpy as np
import pytest

from strainwave.design.files import paper_example
from strainwave.design.pipeline import evaluate
from strainwave.outputs.inspection import ball_on_axis, inspection_data, involute, involute_over_balls


def involute_points(teeth, m, alpha, half_angle_at_pitch, r_low, r_high, count=200001):
    """Both flanks of a tooth (or an internal gear's space) centred on +y whose half angle at the
    reference radius is ``half_angle_at_pitch``: theta(R) = half + inv(alpha) - inv(alpha_R)."""
    rp = m * teeth / 2
    rb = rp * math.cos(alpha)
    R = np.linspace(max(r_low, rb * (1 + 1e-12)), r_high, count)
    theta = half_angle_at_pitch + involute(alpha) - involute(np.arccos(rb / R))
    right = np.column_stack([R * np.sin(theta), R * np.cos(theta)])
    return np.concatenate([right * [-1, 1], right])


def rotate(p, a):
    c, s = math.cos(a), math.sin(a)
    return np.column_stack([c * p[:, 0] + s * p[:, 1], -s * p[:, 0] + c * p[:, 1]])


@pytest.mark.parametrize("teeth", [40, 41])
def test_over_balls_of_an_external_involute_gear_is_the_closed_form(teeth):
    m, alpha, ball = 1.0, math.radians(20), 1.728
    rp = m * teeth / 2
    s = math.pi * m / 2 + 0.1                                   # a thickened tooth
    tooth = involute_points(teeth, m, alpha, s / (2 * rp), rp - 1.25 * m, rp + m)
    cloud = np.concatenate([tooth, rotate(tooth, 2 * math.pi / teeth)])
    parts = np.array(["involute"] * len(cloud))
    got = ball_on_axis(cloud, parts, math.pi / teeth, ball, rp + m + ball, rp - 1.25 * m, teeth, internal=False)
    radius, dimension = involute_over_balls(teeth, m, alpha, s, ball)
    assert got.centre_radius == pytest.approx(radius, abs=1e-7)
    assert got.dimension == pytest.approx(dimension, abs=2e-7)
    assert got.contact_part == "involute"


@pytest.mark.parametrize("teeth", [100, 101])
def test_between_balls_of_an_internal_involute_gear_is_the_closed_form(teeth):
    m, alpha, ball = 0.5, math.radians(20), 0.85
    rp = m * teeth / 2
    e = math.pi * m / 2 - 0.05
    space = involute_points(teeth, m, alpha, e / (2 * rp), rp - m, rp + 1.25 * m)
    parts = np.array(["involute"] * len(space))
    got = ball_on_axis(space, parts, 0.0, ball, rp - m - ball, rp + 1.25 * m, teeth, internal=True)
    radius, dimension = involute_over_balls(teeth, m, alpha, e, ball, internal=True)
    assert got.centre_radius == pytest.approx(radius, abs=1e-7)
    assert got.dimension == pytest.approx(dimension, abs=2e-7)


def test_inspection_data_of_the_example():
    ev = evaluate(paper_example(), sensitivity=False)
    data = inspection_data(ev, cutter_teeth=None)
    fs = {label: value for label, value, _unit, _note in data["FS (undeformed)"]}
    cs = {label: value for label, value, _unit, _note in data["CS"]}
    d = ev.design.drive
    # A rack-cut tooth without profile shift: half the pitch on the reference circle.
    assert fs["tooth thickness on the reference circle (arc)"] == pytest.approx(math.pi * d.module / 2, abs=1e-7)
    assert fs["tip diameter"] == pytest.approx(2 * d.fs_tip_radius)
    assert cs["root diameter"] == pytest.approx(2 * ev.figures["cs_root_radius_mm"], abs=1e-6)
    # Over balls exceeds the tip diameter (the balls stand out); between balls is inside the CS tips.
    assert fs["dimension over two balls M_d"] > fs["tip diameter"]
    assert cs["dimension between two balls M_i"] < cs["tip diameter (inside)"]
    hob = {label: value for label, value, _unit, _note in data["Hob (single start)"]}
    assert hob["axial pitch"] == pytest.approx(ev.rack.pitch / math.cos(math.radians(3.0)))
