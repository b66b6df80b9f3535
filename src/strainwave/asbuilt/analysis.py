"""The drive as built, all at once: modifications, errors over a turn, sections, load (``strainwave analyse``).

:func:`analyse` returns an :class:`AsBuilt` whose ``figures`` dict is what the command prints and
writes as JSON (angles in arcseconds at the output, lengths in micrometres where named ``_um``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from strainwave.asbuilt.coning import relief_fit, section_positions
from strainwave.asbuilt.load import hertz, root_stress, share, tooth_compliance
from strainwave.asbuilt.modify import Pair, major_axis_clearances, modified_pair
from strainwave.asbuilt.solver import Gear, cs_offset, tooth_state
from strainwave.asbuilt.turn import Turn, check_offsets, harmonics, solve_table, solve_turn
from strainwave.design.pipeline import evaluate, motion_of
from strainwave.drive.kinematics import to_cs
from strainwave.geometry.tooth_measures import pitch_pressure_angle, root_round_radius
from strainwave.meshing.contact import meshing

ARCSEC = math.degrees(1.0) * 3600.0
#: Flank clearance (mm) at the ideal position beyond which a tooth position is not solved ("open").
SCREEN_MM = 0.03


@dataclass(frozen=True)
class AsBuilt:
    evaluation: object
    pair: Pair
    turn: Turn
    sections: list
    load: dict
    figures: dict


def _gear(design, pair, w0):
    return Gear(motion_of(design, w0=w0), design.drive.neutral_radius, pair)


def _pressure_angle(design, pair) -> float:
    """The FS flank's pressure angle at the pitch circle, as built (any tooth family)."""
    flank = pair.samples.points[: pair.samples.corner_index + 1]
    return pitch_pressure_angle(flank, design.drive.fs_pitch_radius, design.drive.neutral_radius)


def run_turn(design, pair, w0, steps) -> Turn:
    gear = _gear(design, pair, w0)
    table = solve_table(gear, design.drive, _pressure_angle(design, pair), steps, SCREEN_MM)
    return solve_turn(gear, design.drive, design.errors, table, steps, design.load.engaged_clearance)


def turn_figures(turn: Turn, cs_pitch_radius: float) -> dict:
    b = turn.backlash
    return {
        # A negative dead band is interference: the rigid drive cannot take these errors without
        # elastic deflection (preload). A CS thinned by t opens every tooth by t / r_G (docs/asbuilt.md),
        # so t = -min(backlash) r_G clears it to first order.
        "interference_as_built": bool(b.min() < 0),
        "cs_thickness_allowance_to_clear_um": float(max(0.0, -b.min()) * cs_pitch_radius * 1e3),
        "backlash_min_arcsec": float(b.min() * ARCSEC),
        "backlash_max_arcsec": float(b.max() * ARCSEC),
        "lost_motion_arcsec": float(b.mean() * ARCSEC),
        "engaged_teeth_min": int(turn.engaged_plus.min()),
        "engaged_teeth_max": int(turn.engaged_plus.max()),
        "engaged_teeth_reverse_min": int(turn.engaged_minus.min()),
        "engaged_teeth_reverse_max": int(turn.engaged_minus.max()),
        "transmission_error_pp_arcsec": float(np.ptp(turn.drive) * ARCSEC),
        "transmission_error_reverse_pp_arcsec": float(np.ptp(turn.reverse) * ARCSEC),
        "transmission_error_mean_arcsec": float(turn.drive.mean() * ARCSEC),
    }


def _sections(ev, design, pair, steps, count, main_figures) -> list:
    d = design.drive
    if design.face.face_width is None:
        return []
    z, z_main = section_positions(design.face, count)
    w0 = d.max_radial_deformation + design.errors.cam_amplitude
    acc, a = ev.accuracy, design.analysis
    rows = []
    for zi in z:
        wz = w0 * zi / z_main
        same = abs(zi - z_main) < 1e-12
        mesh = meshing(pair.samples, motion_of(design, w0=wz), pair.wall, pair.tip_theta, pair.half_pitch,
                       math.radians(acc.contact_phi_step_deg), a.near_contact_tolerance)
        figs = main_figures if same else turn_figures(run_turn(design, pair, wz, steps), d.cs_pitch_radius)
        rows.append({
            "z_mm": float(zi), "w0_mm": float(wz), "main": bool(same),
            # Near contact (clearance within [analysis] near_contact_tolerance): a section of the
            # as-built pair is not conjugate, so its contact is the clearance band's, named as such.
            "near_contact_end_deg": math.degrees(mesh.meshing_start),
            "near_contact_percent": 100 * mesh.contact_share,
            "near_contact_tolerance_um": a.near_contact_tolerance * 1e3,
            "min_clearance_um": mesh.min_clearance * 1e3,
            "max_clearance_in_meshing_zone_um": mesh.max_clearance_in_meshing * 1e3,
            "interference": bool(mesh.min_clearance < -a.interference_tolerance),
            "contact_lost": bool(not mesh.contact_intervals),
            "backlash_min_arcsec": figs["backlash_min_arcsec"],
            "backlash_max_arcsec": figs["backlash_max_arcsec"],
            "transmission_error_pp_arcsec": figs["transmission_error_pp_arcsec"],
            "engaged_teeth_min": figs["engaged_teeth_min"],
            "engaged_teeth_max": figs["engaged_teeth_max"],
        })
    base = max(0.0, -next(r["min_clearance_um"] for r in rows if r["main"]) if any(r["main"] for r in rows) else 0.0)
    for r in rows:
        r["suggested_relief_um"] = max(0.0, -r["min_clearance_um"] - base)
    return rows


def _contact_geometry(pair: Pair, gear, table):
    """A representative drive-side contact: the middle in-contact position of the table."""
    # Flank contacts only: the FS tip corner's edge contact has no curvature and no cantilever height.
    flank = table.closest_plus < pair.samples.corner_index - 2
    gap = np.where(flank, table.plus * table.lever_plus, np.nan)
    live = np.nonzero(np.isfinite(gap) & (gap <= np.nanmin(gap) + 1e-6))[0]
    m = live[np.argsort(table.phi[live])[live.size // 2]]
    k = int(table.closest_plus[m])
    pts = pair.samples.points
    t = np.gradient(pts, axis=0)[k]
    normal = np.array([t[1], -t[0]]) / math.hypot(*t)
    d1, d2 = np.gradient(pts, axis=0), np.gradient(np.gradient(pts, axis=0), axis=0)
    kappa_fs = abs(d1[k, 0] * d2[k, 1] - d1[k, 1] * d2[k, 0]) / math.hypot(*d1[k]) ** 3
    st = tooth_state(gear, table.body[m:m + 1] + table.plus[m], table.body[m:m + 1] - table.phi[m], np.zeros((1, 2)), False)
    P = to_cs(pts[k][None, :], st)[0]
    th = abs(math.atan2(P[0], P[1]))
    th = abs((th + pair.half_pitch) % (2 * pair.half_pitch) - pair.half_pitch)
    R, dR, d2R = (float(pair.wall.radius(th, n)) for n in (0, 1, 2))
    kappa_cs = (R**2 + 2 * dR**2 - R * d2R) / (R**2 + dR**2) ** 1.5
    return pts[k], normal, kappa_fs, kappa_cs, float(table.phi[m])


def _load(design, pair, gear, turn: Turn, torque_nm: float, fs) -> dict:
    ld, d = design.load, design.drive
    b = design.face.face_width
    point, normal, k_fs, k_cs, phi_c = _contact_geometry(pair, gear, turn.table)
    out = {"torque_nm": torque_nm, "contact_phi_deg": math.degrees(phi_c),
           "contact_height_mm": float(point[1])}
    youngs = design.material.youngs_modulus if design.material is not None else None
    if b is None:
        out["note"] = "no load sharing: [drive] face_width is not given"
        return out
    if youngs is None and ld.tooth_stiffness is None:
        out["note"] = "no load sharing: give [material] youngs_modulus (MPa) or [load] tooth_stiffness (N/mm)"
        return out
    if ld.tooth_stiffness is not None:
        k, source = ld.tooth_stiffness, "user value ([load] tooth_stiffness)"
    else:
        k = 1.0 / tooth_compliance(pair.samples.points[: pair.samples.corner_index + 1], point, normal, b,
                                   youngs, ld.poisson_ratio)
        source = "FS tooth cantilever (bending + shear + foundation rotation), docs/asbuilt.md"
    T = torque_nm * 1e3
    peaks, counts, stiff = [], [], []
    first = None
    for row in range(turn.psi.size):
        s = share(turn.plus[row], turn.lever_plus[row], k, T)
        peaks.append(s.peak)
        counts.append(s.loaded)
        stiff.append(s.stiffness)
        if first is None:
            first = s
    r = d.cs_pitch_radius
    uniform = math.pi * T / (r * d.flexspline_teeth)
    j = int(np.argmax(first.force))
    lever = float(turn.lever_plus[0][j])
    out.update({
        "tooth_stiffness_n_per_mm": k, "tooth_stiffness_source": source,
        "loaded_teeth_at_psi0": first.loaded, "loaded_teeth_min": int(min(counts)), "loaded_teeth_max": int(max(counts)),
        "peak_tooth_load_n": float(max(peaks)), "peak_tooth_load_at_psi0_n": first.peak,
        "peak_tangential_load_n": float(max(peaks)) * lever / r,
        "uniform_estimate_n": uniform,
        "mesh_stiffness_nm_per_arcmin": float(np.mean(stiff)) * 1e-3 / 60 / math.degrees(1.0),
        "mesh_stiffness_nmm_per_rad": float(np.mean(stiff)),
        "windup_arcsec": float((first.turn - np.nanmin(turn.plus[0])) * ARCSEC),
        "forces_at_psi0_n": first.force.tolist(),
    })
    out.update(root_stress(pair.samples.points[: pair.samples.corner_index + 1], point, normal, max(peaks), b,
                           root_round_radius(fs), _pressure_angle(design, pair)))
    if youngs is not None:
        out.update(hertz(max(peaks), b, k_fs, k_cs, youngs, ld.poisson_ratio))
    return out


def analyse(design, torque_nm: float | None = None, sections: int = 3, steps: int = 4,
            ev=None) -> AsBuilt:
    """Analyse ``design`` as built (see module doc); ``steps`` wave-generator steps per CS pitch."""
    ev = evaluate(design, sensitivity=False) if ev is None else replace(ev, design=design)
    pair = modified_pair(ev)
    w0 = design.drive.max_radial_deformation + design.errors.cam_amplitude
    turn = run_turn(design, pair, w0, steps)
    figures = {k: v * 1e3 for k, v in major_axis_clearances(ev, pair).items()}
    figures = {k.replace("_mm", "_um"): v for k, v in figures.items()}
    figures.update(turn_figures(turn, design.drive.cs_pitch_radius))
    figures["engaged_clearance_um"] = design.load.engaged_clearance * 1e3
    figures["wg_steps_per_cs_pitch"] = steps
    figures["offsets_first_order"] = design.errors.offsets
    if design.errors.offsets:
        chk = check_offsets(_gear(design, pair, w0), design.drive, design.errors, turn)
        figures["offset_model_check"] = {"te_arcsec": chk["te_rad"] * ARCSEC, "tooth_arcsec": chk["tooth_rad"] * ARCSEC,
                                         "jammed_teeth": chk["jammed_teeth"], "psi_deg": chk["psi_deg"]}
        # The FS tip against the CS root at both ends of the major axis, the ring offset along it.
        d = cs_offset(design.errors, turn.psi)
        along = np.abs(d[:, 0] * np.sin(turn.psi) + d[:, 1] * np.cos(turn.psi))
        figures["root_clearance_min_um"] = figures["root_clearance_um"] - float(along.max()) * 1e3
    figures["transmission_error_harmonics"] = [
        {"order_per_wg_turn": h["order"], "amplitude_arcsec": h["amplitude_rad"] * ARCSEC, "phase_deg": h["phase_deg"]}
        for h in harmonics(turn.drive)]
    tb = turn.tooth_backlash
    figures["tooth_backlash_min_arcsec"] = float(np.nanmin(tb) * ARCSEC)
    secs = _sections(ev, design, pair, steps, sections, figures)
    figures["sections"] = secs
    if secs:
        z_main = section_positions(design.face, sections)[1]
        figures["relief"] = relief_fit([s["z_mm"] for s in secs], [s["suggested_relief_um"] for s in secs], z_main)
        figures["relief"]["rear_contact_lost"] = secs[0]["contact_lost"]
        figures["sections_flagged"] = [s["z_mm"] for s in secs if s["interference"] or s["contact_lost"]]
    torque = design.load.torque_nm if torque_nm is None else torque_nm
    load = _load(design, pair, _gear(design, pair, w0), turn, torque, ev.fs) if torque > 0 else {}
    figures["load"] = {k: v for k, v in load.items() if k != "forces_at_psi0_n"}
    return AsBuilt(ev, pair, turn, secs, load, figures)
