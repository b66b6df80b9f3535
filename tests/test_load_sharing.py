"""Load sharing under torque: the lever arms of the contact normals against static equilibrium.

The independent route for the lever arm L = n . dP/d(delta) (the solver's, mm/rad): the moment of the
contact normal about the CS axis, (P x n)_z, from the contact's geometry alone. Turning the FS and the
wave generator together by eps turns the output past its ideal position by eps Z_G / Z_R, so

    (P x n)_z = L (Z_G / Z_R) (1 + d delta+ / d phi)

for every tooth; summed with the tooth loads, sum f (P x n)_z = T Z_G / Z_R, the fixed CS's reaction
(output torque plus input torque). d delta+ / d phi reaches 7.8e-3 on these drives (the lever test).
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from strainwave.asbuilt.analysis import _gear, analyse
from strainwave.asbuilt.contacts import table_contacts
from strainwave.asbuilt.pose import tooth_state
from strainwave.asbuilt.solver import contact_neighbourhood, flank_clearance
from strainwave.design.files import load_design
from strainwave.drive.kinematics import to_cs, vectors_to_cs
from strainwave.meshing.contact import solid_clearance

from s_tooth import s_tooth_as_built


@pytest.fixture(scope="module")
def s_tooth(tmp_path_factory):
    """The S-tooth example with the load, without and with a 2 um short cam (cam_um: design, analysis)."""
    out = {}
    for cam_um in (0.0, -2.0):
        design = s_tooth_as_built(tmp_path_factory.mktemp("s"), cam_um)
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
    # The moment arm neglects d delta+ / d phi (the FS material slides through the wave as the output
    # turns), so L ratio / M - 1 is -d delta+ / d phi itself, measured here from the table: within 1e-3
    # of it where both neighbours are one step away (it reaches 7.1e-3 on the teeth closing 0.9 mrad
    # late, near phi 32 deg), within 3.5e-3 of the chord to a farther neighbour elsewhere (at phi -23.5
    # deg, the nearest closing 11 deg away: 7.8e-3 against a chord of 4.8e-3).
    rel = t.lever_plus[entries] * ratio / _moment_arms(design, result, entries) - 1
    order = np.argsort(t.phi[entries])
    phi, closing, rel = t.phi[entries][order], t.plus[entries][order], rel[order]
    step = 2 * math.pi / (design.drive.flexspline_teeth * result.figures["wg_steps_per_cs_pitch"])
    one_step = np.abs(np.diff(phi) - step) < 1e-9
    both = np.r_[False, one_step] & np.r_[one_step, False]
    slope = -np.gradient(closing, phi)         # L (Z_G / Z_R)(1 + d delta+ / d phi) = (P x n)_z, signed
    assert both.sum() > 0.9 * entries.size
    assert np.max(np.abs(rel[both] - slope[both])) < 1e-3
    assert np.max(np.abs(rel[~both] - slope[~both])) < 3.5e-3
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
        seconds = [table_contacts(result.pair, gear, result.turn.table, [int(m)])[0][1] for m in entries]
        at = np.array([np.argmin(np.hypot(*(result.pair.samples.points - c.point).T)) for c in seconds])
        moment += float(np.dot(second[loaded], _moment_arms(design, result, entries, at, np.array([c.delta for c in seconds]))))
    T = result.load["torque_nm"] * 1e3
    assert moment == pytest.approx(T * d.circular_spline_teeth / d.flexspline_teeth, rel=2e-3)


def test_the_peak_tooths_torque_share_is_named_as_such(s_tooth):
    """The figure that read "tangential 1060.22 N" beside a 969.98 N normal load is the peak tooth's
    share of the torque over r_G: f L / r_G, named so, with the share itself in N m."""
    _, result = s_tooth[-2.0]
    ld = result.load
    assert "peak_tangential_load_n" not in ld
    # f L / r_G with every lever below r_G: below the normal load f (226.48 N of 235.28 N; the misread
    # lever of 51.6 mm/rad made it 1060.22 N of 969.98 N).
    assert ld["peak_tooth_force_at_cs_pitch_circle_n"] < ld["peak_tooth_load_n"]
    assert ld["peak_tooth_force_at_cs_pitch_circle_n"] == pytest.approx(226.48, rel=2e-3)
    # The tooth shares f_j L_j add up to the output torque T (load.share_steps): one tooth carries at most T.
    assert 0 < ld["peak_tooth_torque_nm"] <= ld["torque_nm"]


def test_a_rectangular_tooths_compliance_is_the_closed_form_in_series_with_rim_and_hertz():
    """A rectangular tooth (thickness s, height h) loaded at its top by a normal force across it: the
    Timoshenko cantilever F h^3 / (3 E' I) + 1.2 F h / (G' A) with I = b s^3 / 12, A = b s, written as in
    load.py with plane-strain E' (4 h^3 / s^3 + 2.4 (1 + nu) h / s) / (E' b), plus O'Donnell's foundation
    16.67 h^2 / (pi E' b s^2), the rim's 3 p y_L^2 / (2 E' b s_r^3) and Yang and Lin's 4 (1 - nu^2) / (pi E b),
    added in series, each closed form."""
    from strainwave.asbuilt.load import compliance_matrix
    E, nu, b, s, h, y0, p, s_r = 206000.0, 0.3, 10.0, 0.5, 0.4, 1.6, 1.131, 2.865
    y = np.linspace(y0, y0 + h, 4001)
    flank = np.column_stack([np.full(y.size, s / 2), y])
    contact, normal = np.array([s / 2, y0 + h]), np.array([1.0, 0.0])
    c = {key: float(v[0, 0]) for key, v in compliance_matrix(flank, [contact], [normal], b, E, nu, p, s_r).items()}
    e1 = E / (1 - nu**2)
    tooth = (4 * h**3 / s**3 + 2.4 * (1 + nu) * h / s + 16.67 * h**2 / (math.pi * s**2)) / (e1 * b)
    rim = 3 * p * (y0 + h) ** 2 / (2 * e1 * b * s_r**3)
    hertz = 4 * (1 - nu**2) / (math.pi * E * b)
    assert c["tooth"] == pytest.approx(tooth, rel=1e-6)
    assert c["rim"] == pytest.approx(rim, rel=1e-12)
    assert c["contact"] == pytest.approx(hertz, rel=1e-12)
    assert c["total"] == pytest.approx(tooth + rim + hertz, rel=1e-12)
    # Yang and Lin's k_h = pi E b / (4 (1 - nu^2)): 1.7779e6 N/mm for steel, b 10 mm.
    assert 1 / hertz == pytest.approx(1.7779e6, rel=1e-4)


#: ISO 6336-1 (2019) 9.3: c' ~ 14 N/(mm um) for a pair of solid steel spur teeth (both teeth and the
#: contact): an order-of-magnitude yardstick for one FS tooth and its contact, per mm of face width.
ISO_SINGLE_STIFFNESS = 14.0


@pytest.mark.parametrize("cam_um, low, high", [(0.0, 5.993e4, 1.4460e6), (-2.0, 5.458e4, 1.4460e6)])
def test_the_s_tooths_contact_stiffness_is_each_contacts_own_and_physical(s_tooth, cam_um, low, high):
    """Before: one k for every tooth, at a representative contact 74 um above the FS root circle (with the
    short cam the CS tip corner 48 um above it), 5.98e6 and 7.57e6 N/mm (no contact compliance), stiffer
    than the Hertz contact alone.
    Now each contact's own: the FS tip corner high on the tooth (2.088 mm above the neutral curve) the
    softest, the CS tip corner near the root the stiffest, Hertz 81 % of its compliance there. (Without the
    cam error the softest loaded contact was 6.296e4 N/mm while a tooth's two contacts were uncoupled
    springs; coupled, another set of contacts carries and the softest loaded one is 5.993e4.)"""
    design, result = s_tooth[cam_um]
    ld = result.load
    b, E, nu = design.face.face_width, design.material.youngs_modulus, design.load.poisson_ratio
    k_hertz = math.pi * E * b / (4 * (1 - nu**2))
    assert ld["loaded_contact_stiffness_min_n_per_mm"] == pytest.approx(low, rel=2e-3)
    assert ld["loaded_contact_stiffness_max_n_per_mm"] == pytest.approx(high, rel=2e-3)
    # In series with the Hertz contact no spring exceeds k_h (exact: 177.8 N/(mm um) per mm of face
    # width); the softest stays within an order of magnitude of ISO's c' (5.5 N/(mm um) at the FS tip
    # corner; 30.6-82.6 on the as-built example, docs/asbuilt.md).
    assert ld["loaded_contact_stiffness_max_n_per_mm"] < k_hertz
    assert ld["loaded_contact_stiffness_min_n_per_mm"] > ISO_SINGLE_STIFFNESS * 1e3 * b / 10


def test_the_cs_tip_corner_on_the_fs_flank_is_an_edge_without_hertz_stress(s_tooth):
    """Before, with a 2 um short cam, the peak-loaded tooth's contact of the CS tip corner on the FS
    dedendum was given a Hertz line-contact stress of 1842.7 MPa (R_x 0.488 mm, a circle fitted over the
    corner); it is an edge: no Hertz stress, said so, and the most loaded smooth contact reported."""
    _, result = s_tooth[-2.0]
    ld = result.load
    assert "contact_stress_mpa" not in ld
    assert "edge (CS tip corner)" in ld["contact_stress_note"]
    assert ld["peak_tooth_load_n"] == pytest.approx(235.08, rel=2e-3)
    assert ld["smooth_load_n"] < 10 and ld["smooth_contact_stress_mpa"] == pytest.approx(117.51, rel=2e-3)


@pytest.mark.parametrize("cam_um, two_point_teeth", [(0.0, 14), (-2.0, 0)])
def test_the_contact_shares_add_up_to_the_torque(s_tooth, cam_um, two_point_teeth):
    """sum f L = T over every loaded contact, first and second (load.share_steps solves it exactly)."""
    design, result = s_tooth[cam_um]
    d, t = design.drive, result.turn.table
    first, second = (np.asarray(f) for f in result.load["contact_forces_at_psi0_n"])
    steps = result.turn.psi.size // d.circular_spline_teeth
    gear = _gear(design, result.pair, d.max_radial_deformation + design.errors.cam_amplitude)
    torque = float(np.dot(first, np.nan_to_num(result.turn.lever_plus[0])))
    for j in np.nonzero(second > 0)[0]:
        m = int(np.mod(steps * j, steps * d.flexspline_teeth // 2))
        torque += second[j] * table_contacts(result.pair, gear, t, [m])[0][1].lever
    assert torque == pytest.approx(result.load["torque_nm"] * 1e3, rel=1e-9)
    # Without the cam error 14 teeth touch at two points at psi 0 (the S-tooth's FS tip and the CS tip
    # corner low on the FS flank, 1.4e6 N/mm against 5.5e4), with it none there (at most 2 over the turn).
    assert np.count_nonzero(second) == two_point_teeth


def test_a_second_contact_is_never_radial():
    """A flank's second contact obeys the turn's radial bound (RADIAL_LEVER_FRACTION r_G), as its first
    contact does: on the as-built example 14 second contacts had a lever under 9.43 mm/rad (down to
    0.0007, FS tip-land touches closing 20-37 rad away) and stood as springs."""
    from strainwave.asbuilt.analysis import _springs
    from strainwave.asbuilt.turn import RADIAL_LEVER_FRACTION
    design = load_design("examples/paper-90-as-built.toml")
    result = analyse(design, sections=1, steps=4)
    w0 = design.drive.max_radial_deformation + design.errors.cam_amplitude
    gear = _gear(design, result.pair, w0)
    springs = _springs(design, result.pair, gear, result.turn.table, result.pair.fs,
                       design.material.youngs_modulus)
    second = springs["lever"][np.isfinite(springs["lever"])]
    assert second.size > 50
    assert second.min() >= RADIAL_LEVER_FRACTION * design.drive.cs_pitch_radius


def test_a_stress_factor_outside_the_fits_pressure_angles_is_said_to_be(s_tooth):
    from strainwave.asbuilt.load import dolan_broghamer, dolan_broghamer_applies
    from strainwave.cli.analyse import load_lines
    # The table's ends apply; beyond them the end row is held (14.5 and 25 deg).
    assert dolan_broghamer_applies(math.radians(14.5)) and dolan_broghamer_applies(math.radians(25.0))
    assert not dolan_broghamer_applies(math.radians(30.0))
    assert dolan_broghamer(math.radians(30.0)) == dolan_broghamer(math.radians(25.0)) == pytest.approx((0.14, 0.11, 0.50))
    result = s_tooth[0.0][1]
    ld = result.load
    # The S-tooth's flank runs nearly circumferentially where it crosses the pitch circle.
    assert ld["stress_concentration_pressure_angle_deg"] == pytest.approx(89.43, abs=0.05)
    assert "outside the fit's range" in ld["stress_concentration_note"]
    assert any("89.4 deg" in line for line in load_lines(result, 50.0))


def test_the_as_built_examples_stress_factor_is_within_the_fit():
    design = load_design("examples/paper-90-as-built.toml")
    ld = analyse(design, torque_nm=50.0, sections=0, steps=1).load
    assert ld["stress_concentration_pressure_angle_deg"] == pytest.approx(16.49, abs=0.02)
    assert "stress_concentration_note" not in ld


def test_a_sharing_that_leaves_a_closing_contact_unloaded_is_refused(monkeypatch):
    """One tooth with two contacts closing together (C = [[1, 0.3], [0.3, 1]] 1e-6 mm/N, levers 40
    mm/rad): both carry. Forced onto the piece with the first contact alone, the forces still carry T
    (the equilibrium check passes), but the turn closes the second contact by 0.7 of its approach: the
    complementarity check refuses it."""
    from strainwave.asbuilt import load
    from strainwave.errors import ConvergenceError
    delta, lever = np.zeros((1, 1, 2)), np.full((1, 1, 2), 40.0)
    compliance = np.array([[[[1.0, 0.3], [0.3, 1.0]]]]) * 1e-6
    T = 1e3
    turn, force, _ = load.share_steps(delta, lever, compliance, T)
    # Both loaded, equal: f = u / (C_11 + C_12), sum f L = T.
    assert force[0, 0] == pytest.approx([T / 80.0, T / 80.0], rel=1e-12)
    assert turn[0] == pytest.approx(T / 80.0 * 1.3e-6 / 40.0, rel=1e-12)
    first_alone = load._active_sets(2).index((0,))
    monkeypatch.setattr(load, "_loaded", lambda pieces, turn: np.full((np.size(turn), 1), first_alone))
    with pytest.raises(ConvergenceError, match="leaves a contact unloaded that the turn closes"):
        load.share_steps(delta, lever, compliance, T)
