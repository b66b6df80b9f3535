"""Load sharing under torque: the lever arms of the contact normals against static equilibrium.

The independent route for the lever arm L = n . dP/d(delta) (the solver's, mm/rad): the moment of the
contact normal about the CS axis, (P x n)_z, from the contact's geometry alone. Turning the FS and the
wave generator together by eps turns the output past its ideal position by eps Z_G / Z_R, so

    (P x n)_z = L (Z_G / Z_R) (1 + d delta+ / d phi)

for every tooth; summed with the tooth loads, sum f (P x n)_z = T Z_G / Z_R, the fixed CS's reaction
(output torque plus input torque). d delta+ / d phi stays below 2e-3 on these drives.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from strainwave.asbuilt.analysis import _gear, analyse
from strainwave.asbuilt.contacts import position_contacts
from strainwave.asbuilt.solver import contact_neighbourhood, flank_clearance, tooth_state
from strainwave.design.files import load_design
from strainwave.drive.kinematics import to_cs, vectors_to_cs
from strainwave.meshing.contact import solid_clearance

S_TOOTH_AS_BUILT = """
[modification]
root_clearance = 0.010

[errors]
cam_amplitude = -0.002

[load]
torque_nm = 50.0
engaged_clearance = 0.002

[material]
youngs_modulus = 206000.0
"""


@pytest.fixture(scope="module")
def s_tooth(tmp_path_factory):
    """The S-tooth example with the load, without and with a 2 um short cam (cam_um: design, analysis)."""
    text = open("examples/paper-90-s-tooth.toml").read().replace(
        "working_depth = 0.576", "working_depth = 0.576\nface_width = 10.0\ncup_length = 40.0")
    out = {}
    for cam_um in (0.0, -2.0):
        path = tmp_path_factory.mktemp("s") / "s-tooth-as-built.toml"
        path.write_text(text + S_TOOTH_AS_BUILT.replace("cam_amplitude = -0.002", f"cam_amplitude = {cam_um * 1e-3}"))
        design = load_design(path)
        out[cam_um] = design, analyse(design, sections=1, steps=4)
    return out


def _moment_arms(design, result, entries, at=None, delta=None):
    """(P x n)_z (mm) of the table's drive-flank closures ``entries``: n the FS outline's normal, or at
    the FS tip corner the CS wall's (the gradient of the corner's clearance just before it closes); the
    contact nearest the sample closing first, or nearest the samples ``at`` with the output at ``delta``."""
    pair, t = result.pair, result.turn.table
    gear = _gear(design, pair, design.drive.max_radial_deformation + design.errors.cam_amplitude)
    body, psi = t.body[entries], t.body[entries] - t.phi[entries]
    delta = t.plus[entries] if delta is None else delta
    zero = np.zeros((entries.size, 2))
    # The contact among the samples that carry torque (the table's): a radial touch (the FS tip over the
    # CS root) may lie nearer at the closing, but has no moment arm to compare.
    carrying = t.carrying_plus[entries]
    if at is None:
        at = flank_clearance(gear, body, psi, zero, False, delta, carrying=carrying)[1]
    window = np.clip(at[:, None] + np.arange(-3, 4), 0, len(pair.samples.points) - 1)
    _, part, u = contact_neighbourhood(gear, body, psi, zero, False, delta, window, carrying=carrying)
    segments = pair.fs.flank + (pair.fs.tip_land,)
    arm = np.empty(entries.size)
    for i in range(entries.size):
        point, normal = (a[0] for a in segments[part[i]].point_normal(np.array([u[i]])))
        state = tooth_state(gear, body[i:i + 1] + delta[i], psi[i:i + 1], zero[:1], False)
        P, n = to_cs(point[None], state)[0], vectors_to_cs(normal[None], state)[0]
        if np.hypot(*(point - pair.samples.points[pair.samples.corner_index])) < 1e-6:
            P = to_cs(point[None], tooth_state(gear, body[i:i + 1] + delta[i] - 2e-8, psi[i:i + 1], zero[:1], False))[0]
            g = [solid_clearance(pair.wall, pair.tip_theta, pair.half_pitch, (P + e)[None])[0] for e in
                 ((1e-7, 0), (-1e-7, 0), (0, 1e-7), (0, -1e-7))]
            n = -np.array([g[0] - g[1], g[2] - g[3]]) / 2e-7
        arm[i] = abs(P[0] * n[1] - P[1] * n[0]) / np.hypot(*n)
    return arm


@pytest.mark.parametrize("cam_um", [0.0, -2.0])
def test_lever_arms_agree_with_the_moment_of_the_contact_normal(s_tooth, cam_um):
    design, result = s_tooth[cam_um]
    t = result.turn.table
    ratio = design.drive.circular_spline_teeth / design.drive.flexspline_teeth
    entries = np.nonzero(np.isfinite(t.plus))[0]
    assert entries.size > 50
    # Before, with ideal flanks: the FS tip corner read 29.12 mm/rad against (P x n) Z_R / Z_G = 23.15 at
    # phi 1.04 deg, and 557.7 at 7.27 deg (the central difference across a jump of the clearance); with
    # the short cam, where the CS tip corner touches the FS dedendum (phi 6.6-9.7 deg), 51.6 against 45.4.
    # Within the neglected d delta+ / d phi (up to 1.3e-3 here: delta+ grows by 1.5 arcsec a step at the
    # FS tip corner), but where the contact moves onto that corner (phi 10.04 deg with the short cam:
    # 3.8e-3, the corner's normal taken 1 nm before the closure).
    rel = np.abs(t.lever_plus[entries] * ratio / _moment_arms(design, result, entries) - 1)
    assert np.max(rel) < 5e-3 and np.mean(rel < 1.5e-3) > 0.95
    assert np.nanmax(t.lever_plus) < design.drive.cs_pitch_radius


@pytest.mark.parametrize("cam_um", [0.0, -2.0])
def test_tooth_loads_balance_the_torque_about_the_cs_axis(s_tooth, cam_um):
    # Before: 50638 and 44314 N mm against T Z_G / Z_R = 50385 (0.5 % and 12 % off). A tooth touching
    # at two points carries a force at each (asbuilt.contacts), each with its own moment arm.
    design, result = s_tooth[cam_um]
    d = design.drive
    first, second = (np.asarray(f) for f in result.load["contact_forces_at_psi0_n"])
    assert np.allclose(first + second, result.load["forces_at_psi0_n"], rtol=0, atol=1e-12)
    # Tooth j at generator step 0 is table entry steps j (turn.solve_turn's index).
    steps = result.turn.psi.size // d.circular_spline_teeth
    loaded = np.nonzero(first > 0)[0]
    moment = float(np.dot(first[loaded], _moment_arms(design, result, np.mod(steps * loaded, steps * d.flexspline_teeth // 2))))
    loaded = np.nonzero(second > 0)[0]
    if loaded.size:
        entries = np.mod(steps * loaded, steps * d.flexspline_teeth // 2)
        gear = _gear(design, result.pair, design.drive.max_radial_deformation + design.errors.cam_amplitude)
        seconds = [position_contacts(result.pair, gear, result.turn.table, int(m))[1] for m in entries]
        at = np.array([np.argmin(np.hypot(*(result.pair.samples.points - c.point).T)) for c in seconds])
        moment += float(np.dot(second[loaded], _moment_arms(design, result, entries, at, np.array([c.delta for c in seconds]))))
    T = result.load["torque_nm"] * 1e3
    assert moment == pytest.approx(T * d.circular_spline_teeth / d.flexspline_teeth, rel=2e-3)


def test_the_peak_tooths_torque_share_is_named_as_such(s_tooth):
    """The figure that read "tangential 1060.22 N" beside a 969.98 N normal load is the peak tooth's
    share of the torque over r_G: f L / r_G, named so, with the share itself in N m."""
    design, result = s_tooth[-2.0]
    ld = result.load
    assert "peak_tangential_load_n" not in ld
    r = design.drive.cs_pitch_radius
    assert ld["peak_tooth_force_at_cs_pitch_circle_n"] == pytest.approx(ld["peak_tooth_torque_nm"] * 1e3 / r, rel=1e-12)
    # The tooth shares f_j L_j add up to the output torque T (load.share): one tooth carries at most T.
    assert 0 < ld["peak_tooth_torque_nm"] <= ld["torque_nm"]
