"""Each modelled error alone, small, against its first-order closed form (docs/asbuilt.md, "First order").

Every error moves the FS material point P at a closure by a small Delta p (the FS ring translated by an
offset d; the wave scaled by a cam error). The flank clearance falls by n . Delta p (n the CS wall's
unit normal at P, into the CS), and it falls at L per radian of output turn (L the lever arm), so
the closing angle moves by

    Delta delta = -n . Delta p / L,

the transmission error is TE+ = min_j (delta_j + Delta delta_j) and the backlash TE+ - TE-. For a
cam error Delta on a generator whose wave is linear in w_0 (the four-force ring in the paper's
reading) the tooth frame's pose (r + w, gamma = a + v / r, Phi = gamma + mu) changes by
(Delta / w_0)(w, v / r, v / r + mu), so Delta p = (Delta / w_0)[w e_r + (r + w)(v / r) e_t + (v / r + mu) J (P - o)],
e_r, e_t the radial and tangential unit vectors at the tooth frame's origin o and J (X, Y) = (Y, -X)
the derivative of the turn. The tests solve the perturbed drive exactly and compare.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from strainwave.asbuilt.analysis import SCREEN_MM, _gear, run_turn
from strainwave.asbuilt.modify import modified_pair
from strainwave.asbuilt.pose import cs_offset, tooth_state
from strainwave.asbuilt.solver import closing_angles
from strainwave.asbuilt.polish import polish
from strainwave.asbuilt.turn import solve_table
from strainwave.design.files import paper_example
from strainwave.design.pipeline import evaluate
from strainwave.drive.kinematics import to_cs, vectors_to_cs
from strainwave.meshing.contact import solid_clearance
from strainwave.geometry.curves import rotate


@pytest.fixture(scope="module")
def drive():
    d = paper_example()
    ev = evaluate(d, sensitivity=False)
    pair = modified_pair(ev)
    gear = _gear(d, pair, d.drive.max_radial_deformation)
    table = solve_table(gear, d.drive, 1, SCREEN_MM)
    return d, ev, pair, gear, table


def _contacts(gear, table, sel, near=1e-4):
    """Every contact of the table's drive-side closures ``sel``: rows (table index, clearance c, contact
    point P, normal n into the CS, tooth frame origin o, lever arm L), CS frame turned to face space 0.

    A closure may touch at two points at once (where E_A and E_D cross) or nearly: every local
    minimum of the flank's clearance within ``near`` mm is a contact, located on the exact outline.
    """
    s, fs, p = gear.pair.samples, gear.pair.fs, gear.pair
    segments = fs.flank + (fs.tip_land,)
    rows = []
    for t in sel:
        body, psi, delta = table.body[t:t + 1], table.body[t:t + 1] - table.phi[t:t + 1], table.plus[t]
        zero = np.zeros((1, 2))
        st = tooth_state(gear, body + delta, psi, zero, False)

        def gap_at(points):
            return solid_clearance(p.wall, p.tip_theta, p.half_pitch, to_cs(points, st))

        g = gap_at(s.points)
        for i in np.nonzero((g < near) & (g <= np.roll(g, 1)) & (g <= np.roll(g, -1)))[0]:
            seg = segments[s.part[i]]
            lo = s.u[i - 1] if i > 0 and s.part[i - 1] == s.part[i] else s.u[i]
            hi = s.u[i + 1] if i + 1 < len(g) and s.part[i + 1] == s.part[i] else s.u[i]
            for _ in range(12):                              # zoom onto the exact minimum
                u = np.linspace(lo, hi, 9)
                j = int(np.argmin(gap_at(seg.point(u))))
                lo, hi = u[max(j - 1, 0)], u[min(j + 1, 8)]
            u0 = np.array([u[j]])
            P = to_cs(seg.point(u0), st)
            at_corner = seg is fs.flank[-1] and abs(u0[0] - seg.u_end) < 1e-12
            # n: the FS outline's outward normal (into the CS; it also holds where the FS flank meets
            # the CS tip corner), or at the FS tip corner the CS wall's.
            n = (p.wall.points(np.arctan2(P[:, 0], P[:, 1]))[1] if at_corner
                 else vectors_to_cs(seg.normal(u0), st))
            # L: the rate at which turning the output drives P along n (the FS material sliding on).
            h = 1e-7
            rate = (to_cs(seg.point(u0), tooth_state(gear, body + delta + h, psi, zero, False))
                    - to_cs(seg.point(u0), tooth_state(gear, body + delta - h, psi, zero, False))) / (2 * h)
            rows.append((t, float(gap_at(seg.point(u0))[0]), P[0], n[0], st.origin[0], float(n[0] @ rate[0])))
    return rows


def _predicted(rows, table, sel, dp_of):
    """delta+ of each closure under a small error moving P by dp_of(row): the first of its contacts to
    close, min over them of delta_0 + (c - n . Delta p) / L."""
    best = {t: np.inf for t in sel}
    for row in rows:
        t, c, P, n, o, L = row
        best[t] = min(best[t], table.plus[t] + (c - n @ dp_of(row)) / L)
    return np.array([best[t] for t in sel])


def _in_contact(table, lever_min=30.0):
    """Table positions closing near delta = 0 on a flank with a real lever arm (torque-carrying)."""
    return np.nonzero(np.isfinite(table.plus) & (np.abs(table.plus) < 1e-9) & (table.lever_plus > lever_min))[0]


def test_cam_error_moves_the_closures_by_the_first_order_formula(drive):
    d, ev, pair, gear, table = drive
    w0, cam = d.drive.max_radial_deformation, -0.000002
    sel = _in_contact(table)
    assert sel.size > 15
    r = d.drive.neutral_radius

    def dp(row):
        t, c, P, n, o, L = row
        wave = gear.motion.wave(table.phi[t:t + 1])
        rho = math.hypot(*o)
        e_r, e_t = o / rho, np.array([o[1], -o[0]]) / rho
        rel = P - o
        return (cam / w0) * (wave.w[0] * e_r + rho * wave.v[0] / r * e_t
                             + (wave.v[0] / r + wave.mu[0]) * np.array([rel[1], -rel[0]]))

    predicted = _predicted(_contacts(gear, table, sel), table, sel, dp)
    exact = solve_table(_gear(d, pair, w0 + cam), d.drive, 1, SCREEN_MM).plus[sel]
    scale = np.max(np.abs(predicted))
    assert scale > 1e-8                                   # 2 nm of cam error: 0.05 urad at the output
    assert np.max(np.abs(exact - predicted)) < 0.01 * scale
    # The transmission error is the first pair to close: min over the teeth, first order likewise.
    assert exact.min() == pytest.approx(predicted.min(), rel=0.01)


def _offset_in_table_frame(gear, table, t, offset):
    """``offset`` (mm, CS frame) as the solver applies it to table position t: turned with the tooth."""
    r = gear.neutral_radius
    gamma = table.body[t] + table.plus[t] + gear.motion.wave(table.phi[t:t + 1]).v[0] / r
    pitch = 2 * gear.pair.half_pitch
    return rotate(np.asarray(offset, float), -round(gamma / pitch) * pitch)


@pytest.mark.parametrize("error", ["cs_runout", "misalignment", "wg_runout"])
def test_ring_offset_moves_the_closures_by_the_first_order_formula(drive, error):
    d, ev, pair, gear, table = drive
    e, phase = 0.00002, 0.7
    errors = replace(d.errors, **{error: e, f"{error}_phase": phase})
    sel = _in_contact(table)
    body, psi = table.body[sel], table.body[sel] - table.phi[sel]
    d_psi = cs_offset(errors, psi)
    # Direction of d: a CS runout is the CS moving, i.e. the FS ring moving the other way; the WG's
    # runout turns with it (phase from the major axis at psi).
    sign = -1 if error == "cs_runout" else 1
    angle = phase + (psi if error == "wg_runout" else 0.0)
    assert np.allclose(d_psi, sign * e * np.stack([np.sin(angle), np.cos(angle)] * np.ones((1, 1)), -1)
                       if np.ndim(angle) else sign * e * np.array([math.sin(angle), math.cos(angle)]), atol=1e-15)
    index = {t: i for i, t in enumerate(sel)}
    predicted = _predicted(_contacts(gear, table, sel), table, sel,
                           lambda row: _offset_in_table_frame(gear, table, row[0], d_psi[index[row[0]]]))
    lever = table.lever_plus[sel]
    delta, closest = closing_angles(gear, body, psi, d_psi, False, table.plus[sel], lever)
    exact, _ = polish(gear, body, psi, d_psi, False, delta, closest, lever)
    scale = np.max(np.abs(predicted))
    assert scale > 2e-7
    assert np.max(np.abs(exact - predicted)) < 0.01 * scale
    assert exact.min() == pytest.approx(predicted.min(), rel=0.01)


def test_cs_runout_transmission_error_over_the_turn_is_the_first_order_closed_form(drive):
    # TE+(psi) of the whole turn under a small CS runout against the closed form min_j over the teeth
    # of delta_0 + (c - n . d_j) / L, d_j the offset turned into tooth j's table frame.
    d, ev, pair, gear, table = drive
    e = 0.00002
    d2 = replace(d, errors=replace(d.errors, cs_runout=e, cs_runout_phase=0.3))
    turn = run_turn(d2, pair, d.drive.max_radial_deformation, 1)
    zr, zg = d.drive.flexspline_teeth, d.drive.circular_spline_teeth
    sel = np.nonzero(np.isfinite(table.plus) & (table.plus < 2e-6))[0]
    rows = _contacts(gear, table, sel)
    off = cs_offset(d2.errors, np.zeros(1))[0]
    for k in (0, 37, 101, 200):
        psi = turn.psi[k]
        index = np.mod(np.arange(zr) - k, zr // 2)           # tooth j at step k is table entry j - k
        bodies = 2 * math.pi * np.arange(zr) / zr - psi * (zg - zr) / zr
        turned = {}
        for j, t in enumerate(index):
            if t in set(sel.tolist()):
                # The solver poses tooth j as table entry t turned by their body-angle difference.
                c, s = math.cos(bodies[j] - table.body[t]), math.sin(bodies[j] - table.body[t])
                turned[j] = _offset_in_table_frame(gear, table, t, [off[0] * c - off[1] * s, off[0] * s + off[1] * c])
        best = np.inf
        for j, dj in turned.items():
            t = index[j]
            for row in rows:
                if row[0] == t:
                    best = min(best, table.plus[t] + (row[1] - row[3] @ dj) / row[5])
        assert turn.drive[k] == pytest.approx(best, rel=0.02, abs=1e-9)
    assert np.ptp(turn.drive) > 0.05 * e / d.drive.cs_pitch_radius


@pytest.mark.parametrize("which", ["cs_thickness", "fs_thickness"])
def test_thickness_error_closes_the_play_by_e_over_r(drive, which):
    # A tooth e thicker on its pitch circle is a negative allowance: every tooth's play falls by e / r.
    d, ev, *_ = drive
    e = 0.0005
    d2 = replace(d, errors=replace(d.errors, **{which: e}))
    turn = run_turn(d2, modified_pair(replace(ev, design=d2)), d.drive.max_radial_deformation, 1)
    radius = d.drive.cs_pitch_radius if which == "cs_thickness" else d.drive.fs_pitch_radius
    tol = 0.01 if which == "cs_thickness" else 0.002
    assert turn.backlash.max() == pytest.approx(-e / radius, rel=tol)
    assert turn.backlash.min() == pytest.approx(-e / radius, rel=tol)


def test_offset_check_with_every_tooth_jammed_is_not_measured_and_warns_nothing(drive, monkeypatch):
    # Where the exact solve finds every tooth jammed there is nothing to compare: None, not a NaN
    # (that printed as "0.000") and no All-NaN RuntimeWarning; the summary says it was not checked.
    import warnings
    import strainwave.asbuilt.offset_check as check_module
    from strainwave.asbuilt.offset_check import check_offsets
    from strainwave.cli.analyse import _offset_check_line
    d, ev, pair, gear, table = drive
    d2 = replace(d, errors=replace(d.errors, cs_runout=0.00002))
    turn = run_turn(d2, pair, d.drive.max_radial_deformation, 1)
    monkeypatch.setattr(check_module, "torque_closing_angles",
                        lambda *a, **k: (np.full(len(a[1]), np.nan), None, None, np.full(len(a[1]), np.nan)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        chk = check_offsets(gear, d2.drive, d2.errors, turn)
    assert chk["te_rad"] is None and chk["tooth_rad"] is None and chk["compared_teeth"] == 0
    assert chk["jammed_teeth"] > 0
    line = _offset_check_line({"offset_model_check": {"te_arcsec": None, "tooth_arcsec": None,
                                                      "jammed_teeth": chk["jammed_teeth"], "psi_deg": chk["psi_deg"]}})
    assert "no tooth closes in the exact solves" in line and "could not be checked" in line and "0.000" not in line


def test_the_offset_check_compares_the_same_teeth(drive, monkeypatch):
    # Exact solves that close every tooth 1e-6 rad later than the model, except the model's first to
    # close, which they drop: the TE difference is over the teeth both close (1e-6 rad exactly; it was
    # 1e-6 plus the gap to the model's second closer, the dropped tooth setting the model's TE alone),
    # and the dropped first closer is counted with the move of the model's TE it makes (that gap).
    import strainwave.asbuilt.offset_check as check_module
    from strainwave.asbuilt.offset_check import check_offsets
    from strainwave.cli.analyse import _offset_check_line
    d, ev, pair, gear, table = drive
    d2 = replace(d, errors=replace(d.errors, cs_runout=0.00002))
    turn = run_turn(d2, pair, d.drive.max_radial_deformation, 1)
    late = 1e-6

    def exact(gear, body, psi, offset, mirror, start, slope, min_lever):
        out = start + late
        out[np.argmin(start)] = np.nan
        return out, None, None, slope

    monkeypatch.setattr(check_module, "torque_closing_angles", exact)
    chk = check_offsets(gear, d2.drive, d2.errors, turn, count=1)
    rows = check_module.check_rows(turn, 1)
    gaps, n = [], 0
    for row in rows:
        for closings, sign in ((turn.plus[row], 1.0), (turn.minus[row], -1.0)):
            first_two = np.sort(sign * closings[np.isfinite(closings)])[:2]
            gaps.append(first_two[1] - first_two[0])
            n += int(np.isfinite(closings).sum()) - 1
    assert chk["te_rad"] == pytest.approx(late, rel=1e-6)
    assert chk["tooth_rad"] == pytest.approx(late, rel=1e-6)
    assert chk["jammed_teeth"] == chk["jammed_first"] == 2 * rows.size
    assert chk["te_jammed_rad"] == pytest.approx(max(gaps), rel=1e-9)
    assert chk["compared_teeth"] == n
    arcsec = math.degrees(1.0) * 3600
    line = _offset_check_line({"offset_model_check": {
        "te_arcsec": chk["te_rad"] * arcsec, "tooth_arcsec": chk["tooth_rad"] * arcsec, "jammed_teeth": 2,
        "compared_teeth": n, "jammed_first": 2, "te_jammed_arcsec": chk["te_jammed_rad"] * arcsec,
        "checks_without_exact_closing": 0, "psi_deg": chk["psi_deg"], "bound_arcsec": 0.5, "reliable": True}})
    assert f"over the {n} tooth closings both find" in line and "at 2 of the checks such a tooth" in line
    # Unreliable by the dropped tooth alone (0.01 arcsec like for like, 3 of the 0.5 arcsec floor): the
    # summary names that cause, not the other.
    check = {"te_arcsec": 0.01, "tooth_arcsec": 0.01, "jammed_teeth": 1, "compared_teeth": n, "jammed_first": 1,
             "te_jammed_arcsec": 3.0, "checks_without_exact_closing": 0, "psi_deg": chk["psi_deg"], "bound_arcsec": 0.5,
             "reliable": False}
    line = _offset_check_line({"offset_model_check": check, "transmission_error_pp_arcsec": 1.0,
                               "transmission_error_reverse_pp_arcsec": 1.0})
    assert "UNRELIABLE" in line and "teeth only it closes move its TE that far" in line
    assert "its TE is that far from the exact solves" not in line


def test_a_check_where_the_exact_solve_closes_no_tooth_is_not_reliable(drive, monkeypatch):
    # Exact solves that drop every tooth at the first checked step only: nothing to compare there (the
    # model's TE rests wholly on teeth the exact solve drops), which must not read as agreement.
    import strainwave.asbuilt.offset_check as check_module
    from strainwave.asbuilt.analysis import analyse
    d, ev, pair, gear, table = drive
    d2 = replace(d, errors=replace(d.errors, cs_runout=0.00002))
    turn = run_turn(d2, pair, d.drive.max_radial_deformation, 1)
    first_psi = turn.psi[check_module.check_rows(turn, 3)[0]]
    real = check_module.torque_closing_angles

    def exact(gear, body, psi, offset, mirror, start, slope, min_lever, *rest):
        out = real(gear, body, psi, offset, mirror, start, slope, min_lever, *rest)
        if psi.size and np.all(psi == first_psi):
            return (np.full(start.size, np.nan),) + tuple(out[1:])
        return out

    monkeypatch.setattr(check_module, "torque_closing_angles", exact)
    chk = check_module.check_offsets(gear, d2.drive, d2.errors, turn)
    assert chk["unmatched"] == 2 and chk["jammed_first"] == 0 and chk["te_rad"] is not None
    result = analyse(d2, torque_nm=0.0, sections=0, steps=1, ev=ev)
    check = result.figures["offset_model_check"]
    assert check["checks_without_exact_closing"] == 2 and check["reliable"] is False

def test_a_cs_thinned_beyond_the_screen_still_has_its_backlash(drive):
    # Every flank opens by more than the 30 um screen: all positions are solved (before: none was,
    # and the turn had no first pair to close: All-NaN warnings, then a crash). Backlash t / r_G.
    import warnings
    d, ev, *_ = drive
    t_mm = 0.1
    d2 = replace(d, modification=replace(d.modification, cs_thickness_allowance=t_mm))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        turn = run_turn(d2, modified_pair(replace(ev, design=d2)), d.drive.max_radial_deformation, 2)
    expected = t_mm / d.drive.cs_pitch_radius
    assert turn.backlash.min() == pytest.approx(expected, rel=0.02)
    assert turn.backlash.max() == pytest.approx(expected, rel=0.02)


def test_an_offset_model_far_from_its_exact_check_is_said_to_be_unreliable(tmp_path):
    """The S-tooth with the as-built example's errors: the first-order TE differs from exact solves by
    67.8 arcsec of a 79.0 arcsec p-p (contacts that the offset moves between features); it is said to
    be UNRELIABLE. The example's 5 um of CS runout without its short cam: 0.24 of 17.2 (0.76 before the
    flanks' candidate contacts, asbuilt/offsets.py), reliable."""
    from pathlib import Path
    from strainwave.asbuilt.analysis import analyse
    from strainwave.cli.analyse import _offset_check_line
    from strainwave.design.files import load_design
    examples = Path(__file__).resolve().parents[1] / "examples"
    as_built = (examples / "paper-90-as-built.toml").read_text()
    path = tmp_path / "s-tooth-as-built.toml"
    path.write_text((examples / "paper-90-s-tooth.toml").read_text() + "\n" + as_built[as_built.index("[modification]"):])
    s_tooth = analyse(load_design(path), torque_nm=0.0, sections=1, steps=2).figures
    check = s_tooth["offset_model_check"]
    assert check["reliable"] is False and check["te_arcsec"] > 0.1 * s_tooth["transmission_error_reverse_pp_arcsec"]
    assert "UNRELIABLE" in _offset_check_line(s_tooth)
    d = load_design(examples / "paper-90-as-built.toml")
    runout = analyse(replace(d, errors=replace(d.errors, cam_amplitude=0.0)), torque_nm=0.0, sections=1, steps=2).figures
    assert runout["offset_model_check"]["reliable"] is True
    assert runout["offset_model_check"]["te_arcsec"] == pytest.approx(0.235, abs=0.01)
    assert "UNRELIABLE" not in _offset_check_line(runout)


def test_the_offset_check_solves_where_the_te_peaks():
    """The as-built example (2 um short cam, 5 um CS runout) at 1 step: the check solves exactly at the
    three even generator angles and at the steps of the sampled TE extremes, where the first closer is
    the tooth the offset moves most. With one contact a flank, the model's TE differed there by 4.598
    arcsec (the worst of all 262 steps; the even three found 0.19), at the TE+ peak, where the teeth
    at the major axis close first and the offset moves their contact to another FS point. With each
    flank's candidate contacts (asbuilt/offsets.py) the check finds 0.193, under a tenth of the p-p."""
    from pathlib import Path
    from strainwave.asbuilt.exact import OFFSET_MODEL_SHARE
    from strainwave.asbuilt.offset_check import check_offsets, check_rows
    from strainwave.design.files import load_design
    d = load_design(Path(__file__).resolve().parents[1] / "examples" / "paper-90-as-built.toml")
    ev = evaluate(d, sensitivity=False)
    pair = modified_pair(ev)
    w0 = d.drive.max_radial_deformation + d.errors.cam_amplitude
    turn = run_turn(d, pair, w0, 1)
    chk = check_offsets(_gear(d, pair, w0), d.drive, d.errors, turn)
    arcsec = math.degrees(1.0) * 3600
    assert chk["te_rad"] * arcsec == pytest.approx(0.193, abs=0.02)
    assert chk["te_rad"] < OFFSET_MODEL_SHARE * np.ptp(turn.drive)
    rows = check_rows(turn, 3)
    for extreme in (np.argmax(turn.drive), np.argmin(turn.drive), np.argmax(turn.reverse), np.argmin(turn.reverse)):
        assert extreme in rows
    assert np.allclose(chk["psi_deg"], np.degrees(turn.psi[rows]))


def test_the_offset_model_takes_lever_and_gradient_from_one_contact(tmp_path):
    """An elliptical cam with 3 um of CS runout (10 um root clearance): the exact contact's lever beside
    the sampled clearance's offset gradient (the CS tip corner on the FS flank, where the sampled
    derivative reads 102.6 mm/rad for 43.6) gave a TE of 46.1 / 40.1 arcsec p-p at 2 / 4 steps, 34
    arcsec from the exact solves, and 109 once the lever alone was exact. Both rates of the exact
    contact: 11.37 / 11.03 arcsec (the refined p-p; its smallest values lie on jumps of the TE, so it
    moves with the steps), within 0.5 arcsec of the exact solves at every step count (0.45 / 0.47 with
    exact solves at the TE extremes' steps too; 0.17 at the three even steps alone)."""
    from pathlib import Path
    from strainwave.asbuilt.analysis import analyse
    from strainwave.design.files import load_design
    text = (Path(__file__).resolve().parents[1] / "examples" / "paper-90-elliptical-cam.toml").read_text()
    path = tmp_path / "cam-runout.toml"
    path.write_text(text + "\n[modification]\nroot_clearance = 0.010\n\n[errors]\ncs_runout = 0.003\n")
    runs = [analyse(load_design(path), torque_nm=0.0, sections=1, steps=steps).figures for steps in (2, 4)]
    for f in runs:
        assert f["offset_model_check"]["reliable"] is True and f["offset_model_check"]["te_arcsec"] < 0.5
    assert abs(runs[0]["transmission_error_pp_arcsec"] - runs[1]["transmission_error_pp_arcsec"]) < 0.5
    assert runs[1]["transmission_error_pp_arcsec"] == pytest.approx(11.03, abs=0.05)


def test_a_polish_that_reaches_no_sign_change_finds_no_distant_closing(tmp_path):
    """The involute with an FS thickness error of 0.5 um at 2 steps: one closing's bracket went on
    doubling while others widened and closed 50 rad away (a 2.4 m overlap, TE p-p 1e7 arcsec). The
    dead band is -e / r2 = -2.204 arcsec all turn, as at 1 step."""
    from pathlib import Path
    from strainwave.asbuilt.analysis import analyse
    from strainwave.design.files import load_design
    text = (Path(__file__).resolve().parents[1] / "examples" / "paper-90-involute.toml").read_text()
    path = tmp_path / "fs-thickness.toml"
    path.write_text(text + "\n[errors]\nfs_thickness = 0.0005\n")
    f = analyse(load_design(path), sections=1, steps=2).figures
    expected = -math.degrees(0.0005 / 46.8) * 3600
    assert f["backlash_min_arcsec"] == pytest.approx(expected, rel=0.01)
    assert f["backlash_max_arcsec"] == pytest.approx(expected, rel=0.01)
    assert f["transmission_error_reverse_pp_arcsec"] < 0.01


def test_a_position_whose_nearest_point_is_radial_is_still_solved():
    """Next to the major axis, the involute's CS thinned by 1 um leaves the FS tip 5.3 um over the CS
    root and the right flank 5.5 um open: the screen took the nearest point's lever (0.11 mm: radial)
    and dropped the position, though its flank closes under the turn (lever 44.5 mm). It closes at
    the unthinned closing angle plus eps = t / (2 r_G) (2.2037 arcsec), as every other position does."""
    from pathlib import Path
    from strainwave.design.files import load_design
    d = load_design(Path(__file__).resolve().parents[1] / "examples" / "paper-90-involute.toml")
    ev = evaluate(d, sensitivity=False)
    tables = {}
    for t in (0.0, 0.001):
        d2 = replace(d, modification=replace(d.modification, cs_thickness_allowance=t))
        tables[t] = run_turn(d2, modified_pair(replace(ev, design=d2)), d.drive.max_radial_deformation, 2).table
    arcsec = math.degrees(1.0) * 3600
    eps = 0.001 / (2 * d.drive.cs_pitch_radius) * arcsec
    i = 252                                                   # phi = -5.54 deg
    assert math.degrees(tables[0.0].phi[i]) == pytest.approx(-5.538, abs=1e-3)
    assert (tables[0.001].plus[i] - tables[0.0].plus[i]) * arcsec == pytest.approx(eps, abs=0.02)
