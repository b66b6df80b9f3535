"""The drive as built, all at once: modifications, errors over a turn, sections, load (``strainwave analyse``).

:func:`analyse` returns an :class:`AsBuilt` whose ``figures`` dict is what the command prints and
writes as JSON (angles in arcseconds at the output, lengths in micrometres where named ``_um``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from strainwave.asbuilt.coning import relief_per_face, section_positions
from strainwave.asbuilt.contacts import table_contacts
from strainwave.asbuilt import ARCSEC, OFFSET_MODES
from strainwave.asbuilt.exact import exact_turn, offset_figures
from strainwave.asbuilt.load import compliance_matrix, dolan_broghamer_applies, hertz, share_steps
from strainwave.asbuilt.load_steps import peak_tooth, step_figures, tooth_root_stress
from strainwave.asbuilt.modify import Pair, major_axis_clearances, modified_pair
from strainwave.asbuilt.offsets import offset_size
from strainwave.asbuilt.pose import Gear
from strainwave.asbuilt.turn import RADIAL_LEVER_FRACTION, Turn, harmonics, solve_table, solve_turn, table_index
from strainwave.asbuilt.turn_figures import sampled_te_figures, te_figures, tooth_backlash_figures, turn_figures
from strainwave.design.pipeline import evaluate, motion_of
from strainwave.geometry.tooth_measures import pitch_pressure_angle, root_corner_angle, root_round_radius
from strainwave.meshing.quarter_wave import meshing

#: Flank clearance (mm) at the ideal position beyond which a tooth position is not solved ("open"),
#: while some position is within half of it (else all are solved: asbuilt.turn._screened).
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
    """The turn at ``steps`` generator steps per CS pitch, the ring offsets to first order."""
    gear = _gear(design, pair, w0)
    table = solve_table(gear, design.drive, steps, SCREEN_MM,
                        offset_size(design.errors))
    return solve_turn(gear, design.drive, design.errors, table, steps, design.load.engaged_clearance)


def solved_turn(design, pair, w0, steps, offsets: str) -> tuple[Turn, int | None]:
    """The turn with the ring offsets as ``offsets`` asks, and how many of the first-order model's
    closings the exact solve did not find (None: not solved exactly, ``offsets`` first-order or no
    offsets to solve)."""
    turn = run_turn(design, pair, w0, steps)
    if offsets == "exact" and design.errors.offsets:
        return exact_turn(_gear(design, pair, w0), design.drive, design.errors, turn)
    return turn, None


def _sections(ev, design, pair, steps, count, main_figures, offsets: str) -> list:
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
        if same:
            figs, jammed = main_figures, main_figures.get("offsets_exact_teeth_not_closing")
        else:
            turn, jammed = solved_turn(design, pair, wz, steps, offsets)
            figs = turn_figures(turn, d.cs_pitch_radius, a.interference_tolerance)
        rows.append({
            "z_mm": float(zi), "w0_mm": float(wz), "main": bool(same),
            # Near contact (clearance within [analysis] near_contact_tolerance): a section of the
            # as-built pair is not conjugate, so its contact is the clearance band's, named as such.
            # None (not NaN) where no phi is in near contact: the section has lost contact.
            "near_contact_end_deg": math.degrees(mesh.meshing_start) if math.isfinite(mesh.meshing_start) else None,
            "near_contact_percent": 100 * mesh.contact_share,
            "near_contact_tolerance_um": a.near_contact_tolerance * 1e3,
            "min_clearance_um": mesh.min_clearance * 1e3,
            "max_clearance_in_meshing_zone_um": (mesh.max_clearance_in_meshing * 1e3
                                                 if math.isfinite(mesh.max_clearance_in_meshing) else None),
            "interference": bool(mesh.min_clearance < -a.interference_tolerance),
            "contact_lost": bool(not mesh.contact_intervals),
            "backlash_min_arcsec": figs["backlash_min_arcsec"],
            "backlash_max_arcsec": figs["backlash_max_arcsec"],
            # The sections' TE p-p is the sampled one (refining every section would triple the work).
            "transmission_error_pp_sampled_arcsec": figs["transmission_error_pp_sampled_arcsec"],
            "engaged_teeth_min": figs["engaged_teeth_min"],
            "engaged_teeth_max": figs["engaged_teeth_max"],
        })
        if jammed is not None:
            # --offsets exact: the model's closings the section's exact solve did not find (its turn is
            # without them), as the main section reports.
            rows[-1]["offsets_exact_teeth_not_closing"] = jammed
    # The relief is interference beyond the main section's (docs/asbuilt.md); section_positions
    # always includes z_main, so the base does not depend on the section count.
    base = max(0.0, -next(r["min_clearance_um"] for r in rows if r["main"]))
    for r in rows:
        r["suggested_relief_um"] = max(0.0, -r["min_clearance_um"] - base)
    return rows


def _springs(design, pair, gear, table, fs, youngs) -> dict:
    """Each closing table position's contacts (asbuilt.contacts: the first, a second and a third, or None)
    as one tooth's: their compliance matrix (n, 3, 3) (mm/N; asbuilt.load.compliance_matrix, or the
    user's tooth_stiffness, 1 / k uncoupled on the diagonal); each one's stiffness alone, 1 / C_ii (n, 3)
    (N/mm); the closing past the table's closing (rad) and the lever (mm/rad) of the second and third,
    (n, 3) (the first's column unused: the turn has its own); NaN where there is no such contact; and the
    compliance parts of each contact alone (the diagonals of asbuilt.load.compliance_matrix)."""
    ld, d = design.load, design.drive
    n = table.plus.size
    out = {"compliance": np.full((n, 3, 3), np.nan), "later": np.full((n, 3), np.nan), "lever": np.full((n, 3), np.nan)}
    out["contacts"], out["parts"] = {}, {}
    rim = d.rim_thickness if d.rim_thickness is not None else 2 * (fs.root_radius - d.neutral_radius)
    out["rim_thickness"] = rim
    flank = pair.samples.points[: pair.samples.corner_index + 1]
    closing = np.nonzero(np.isfinite(table.plus))[0]
    min_lever = RADIAL_LEVER_FRACTION * d.cs_pitch_radius
    for m, contacts in zip(closing, table_contacts(pair, gear, table, closing, min_lever)):
        out["contacts"][m] = contacts
        slots = [slot for slot, c in enumerate(contacts) if c is not None]
        for slot in slots[1:]:
            out["later"][m, slot], out["lever"][m, slot] = contacts[slot].delta - table.plus[m], contacts[slot].lever
        at = np.ix_([m], slots, slots)
        if ld.tooth_stiffness is not None:
            out["compliance"][at] = np.eye(len(slots)) / ld.tooth_stiffness
            continue
        parts = compliance_matrix(flank, [contacts[k].point for k in slots], [contacts[k].normal for k in slots],
                                  design.face.face_width, youngs, ld.poisson_ratio, math.pi * d.module, rim)
        out["compliance"][at] = parts["total"]
        for i, slot in enumerate(slots):
            out["parts"][slot, m] = {key: float(v[i, i]) for key, v in parts.items()}
    out["stiffness"] = 1.0 / np.diagonal(out["compliance"], axis1=1, axis2=2)
    return out


def _load(design, pair, gear, turn: Turn, torque_nm: float, fs) -> dict:
    ld, d = design.load, design.drive
    b = design.face.face_width
    table = turn.table
    flank = pair.samples.points[: pair.samples.corner_index + 1]
    out = {"torque_nm": torque_nm}
    youngs = design.material.youngs_modulus if design.material is not None else None
    if b is None:
        out["note"] = "no load sharing: [drive] face_width is not given"
        return out
    if youngs is None and ld.tooth_stiffness is None:
        out["note"] = "no load sharing: give [material] youngs_modulus (MPa) or [load] tooth_stiffness (N/mm)"
        return out
    sp = _springs(design, pair, gear, table, fs, youngs)
    if ld.tooth_stiffness is not None:
        source = "user value ([load] tooth_stiffness), every contact, uncoupled"
    else:
        source = ("at each contact: FS tooth cantilever (bending + shear + foundation rotation) + rim bending "
                  f"(rim {sp['rim_thickness']:.3f} mm{'' if d.rim_thickness is not None else ', 2 (r_f - r)'}) + "
                  "linearised Hertz contact (Yang and Lin 1987), in series; a tooth's two contacts coupled "
                  "through its cantilever and rim; docs/asbuilt.md")
        out["rim_thickness_mm"] = sp["rim_thickness"]
    # Tooth j at generator step k is table entry steps j - k (turn.solve_turn); each tooth has a first
    # contact (the turn's closing and lever, offsets included) and maybe a second, closing later by the
    # table's amount: one tooth's contacts, coupled by its compliance matrix (load.share_steps).
    z = d.flexspline_teeth
    steps = turn.psi.size // d.circular_spline_teeth
    index = table_index(d, steps)
    T = torque_nm * 1e3
    # (K, Z_R, 3): each generator step's teeth and their contacts.
    closing = turn.plus[:, :, None] + np.concatenate([np.zeros(index.shape + (1,)), sp["later"][index][..., 1:]], axis=2)
    lever = np.concatenate([turn.lever_plus[:, :, None], sp["lever"][index][..., 1:]], axis=2)
    compliance = sp["compliance"][index]
    turns, contact_forces, stiff = share_steps(closing[..., :2], lever[..., :2], compliance[..., :2, :2], T)
    forces = contact_forces.transpose(0, 2, 1)              # (K, 2, Z_R): each contact's normal force (N)
    levers = lever[..., :2]
    # The third point's rigid approach less the tooth's deflection there under the two loaded
    # contacts: > 0, it would close (and carry) but is left out. (K, Z_R) mm, NaN: no third point.
    overlap = (lever[..., 2] * (turns[:, None] - closing[..., 2])
               - np.einsum("kjc,kjc->kj", np.nan_to_num(compliance[..., 2, :2]), contact_forces))
    tooth = forces.sum(axis=1)
    loaded = forces > 0
    k_loaded = sp["stiffness"][index][..., :2].transpose(0, 2, 1)[loaded]
    both = loaded.all(axis=1)
    C = compliance[both]
    coupling = C[:, 0, 1] / np.sqrt(C[:, 0, 0] * C[:, 1, 1])
    lever_mean = float(np.mean(levers.transpose(0, 2, 1)[loaded]))
    r = d.cs_pitch_radius
    # The peak-loaded tooth over the turn's sampled steps, its table position and its most loaded contact.
    row, j = peak_tooth(tooth)
    m = int(index[row, j])
    slot = int(np.argmax(forces[row, :, j]))
    contacts = sp["contacts"][m]
    peak = contacts[slot]
    torque_share = float(np.dot(forces[row, :, j], np.nan_to_num(levers[row, j])))
    third = np.nan_to_num(overlap, nan=-np.inf) > 0
    out.update({
        "tooth_stiffness_source": source,
        # A range, each loaded contact's own, carrying alone on its tooth (1 / C_ii): a tooth touching at
        # two points has two, coupled (the next figure).
        "loaded_contact_stiffness_min_n_per_mm": float(k_loaded.min()),
        "loaded_contact_stiffness_max_n_per_mm": float(k_loaded.max()),
        # C_12 / sqrt(C_11 C_22) over the teeth loaded at two points: 0 uncoupled, 1 one point.
        "two_point_coupling_max": float(coupling.max()) if coupling.size else None,
        "peak_contact_stiffness_n_per_mm": float(sp["stiffness"][m, slot]),
        "loaded_teeth_at_psi0": int(np.count_nonzero(tooth[0] > 0)),
        "loaded_teeth_min": int((tooth > 0).sum(axis=1).min()), "loaded_teeth_max": int((tooth > 0).sum(axis=1).max()),
        "teeth_loaded_at_two_points_max": int(both.sum(axis=1).max()),
        # A third point of a flank is left out of the sharing: where it would close under the load, said so.
        "teeth_with_third_contact_closing_max": int(third.sum(axis=1).max()),
        "third_contact_overlap_max_um": float(overlap[third].max()) * 1e3 if third.any() else None,
        "peak_tooth_load_n": float(tooth[row, j]), "peak_tooth_load_at_psi0_n": float(tooth[0].max()),
        "peak_tooth_contacts_loaded": int(np.count_nonzero(forces[row, :, j] > 0)),
        # The peak tooth's share of the torque, sum f L (L mm/rad: N mm), and the same as a force along the
        # CS pitch circle: not a component of f (with one tooth loaded it is T / r_G whatever f is).
        "peak_tooth_torque_nm": torque_share * 1e-3,
        "peak_tooth_force_at_cs_pitch_circle_n": torque_share / r,
        "peak_tooth_phi_deg": math.degrees(peak.phi), "peak_contact_part": peak.part,
        "peak_contact_height_mm": float(peak.point[1]), "peak_contact_load_n": float(forces[row, slot, j]),
        # The twin's continuous limit of the normal load (asbuilt.load), pi T / (Z_R L), with the loaded
        # contacts' mean lever for L (r_G cos alpha there): it compares with the normal loads above
        # (pi T / (r_G Z_R) is a force along the CS pitch circle).
        "loaded_contact_lever_mean_mm_per_rad": lever_mean,
        "uniform_estimate_normal_n": math.pi * T / (z * lever_mean),
        "mesh_stiffness_n_m_per_arcmin": float(np.mean(stiff)) * 1e-3 / 60 / math.degrees(1.0),
        "mesh_stiffness_n_mm_per_rad": float(np.mean(stiff)),
        "windup_at_psi0_arcsec": float((turns[0] - np.nanmin(turn.plus[0])) * ARCSEC),
        "stiffness_note": (f"the FS teeth, their rim and the contacts only: the {d.mating_spline} tooth is rigid here "
                           "(its bending is not in the contact or mesh stiffness, nor the flexspline's torsion or the wave "
                           "generator's bearing)" if ld.tooth_stiffness is None else
                           "the user's tooth_stiffness, whatever it includes (one spring a contact), and a rigid "
                           "flexspline cylinder and wave generator"),
        "forces_at_psi0_n": tooth[0].tolist(),
        "contact_forces_at_psi0_n": forces[0].tolist(),
    })
    if third.any():
        n = out["teeth_with_third_contact_closing_max"]
        out["third_contact_note"] = ((f"up to {n} teeth at a generator angle touch" if n > 1 else
                                      "a tooth touches") + " at a third point that would close under the load (by up "
                                     f"to {out['third_contact_overlap_max_um']:.3f} um); the sharing takes two "
                                     f"contacts a tooth and leaves it out, so {'these teeth read' if n > 1 else 'it reads'} "
                                     "too soft")
    if (slot, m) in sp["parts"]:
        parts = sp["parts"][slot, m]
        out.update(peak_contact_rim_share_of_compliance=parts["rim"] / parts["total"],
                   peak_contact_hertz_share_of_compliance=parts["contact"] / parts["total"])
    root_round, corner = root_round_radius(fs), root_corner_angle(fs)
    pressure_angle = _pressure_angle(design, pair)
    out.update(tooth_root_stress(contacts, forces[row, :, j], flank, b, root_round, pressure_angle))
    out.update(step_figures(tooth, forces, index, sp["contacts"], steps,
                            lambda c, f: tooth_root_stress(c, f, flank, b, root_round, pressure_angle)["root_stress_mpa"],
                            out["peak_tooth_load_n"], out["root_stress_mpa"]))
    out["root_round_mm"] = root_round
    out["stress_concentration_pressure_angle_deg"] = math.degrees(pressure_angle)
    if not dolan_broghamer_applies(pressure_angle):
        # An S-shaped flank runs nearly circumferentially at its inflection (89.4 deg on the S-tooth).
        out["stress_concentration_note"] = (
            f"K_t is the Dolan-Broghamer fit's, made for flanks of 14.5-25 deg pressure angle; this flank's at the "
            f"pitch circle is {math.degrees(pressure_angle):.1f} deg, so K_t (of its nearest row) and the root stress "
            "are an estimate outside the fit's range")
    if corner > 0:
        # A tooth given directly may meet its root land in a corner (Liu's D): the factor above reads
        # the concave radius beside it, so the corner's own concentration is not in it.
        out["root_corner_deg"] = corner
        out["root_stress_note"] = (f"the FS root has a {corner:.1f} deg corner; the stress factor uses the "
                                   f"{root_round:.4f} mm round beside it and is optimistic there")
    if youngs is None:
        out["contact_stress_note"] = "no Hertz stress: give [material] youngs_modulus"
    elif peak.edge is None:
        out.update(hertz(float(forces[row, slot, j]), b, peak.kappa_fs, peak.kappa_cs, youngs, ld.poisson_ratio))
    else:
        # An edge has no Hertz line contact (its stress is set by the edge's rounding, not modelled):
        # the most loaded smooth contact at that generator angle is reported instead.
        out["contact_stress_note"] = (f"the peak-loaded tooth's most loaded contact is an edge ({peak.edge}): "
                                      "no Hertz line-contact stress there")
        f = forces[row]
        for sl, jj in zip(*np.unravel_index(np.argsort(f, axis=None)[::-1], f.shape)):
            if f[sl, jj] <= 0:
                break
            c = sp["contacts"][int(index[row, jj])][sl]
            if c.edge is None:
                h = hertz(float(f[sl, jj]), b, c.kappa_fs, c.kappa_cs, youngs, ld.poisson_ratio)
                out.update({f"smooth_{key}": v for key, v in h.items()})
                out.update(smooth_load_n=float(f[sl, jj]), smooth_contact_phi_deg=math.degrees(c.phi),
                           smooth_contact_part=c.part)
                break
    return out


def analyse(design, torque_nm: float | None = None, sections: int = 3, steps: int = 4,
            ev=None, offsets: str = "first-order") -> AsBuilt:
    """Analyse ``design`` as built (see module doc); ``steps`` wave-generator steps per CS pitch; the ring
    offsets to first order, or solved exactly at every step (``offsets``, OFFSET_MODES)."""
    if offsets not in OFFSET_MODES:
        raise ValueError(f"offsets must be one of {', '.join(OFFSET_MODES)}, got {offsets!r}")
    ev = evaluate(design, sensitivity=False) if ev is None else replace(ev, design=design)
    pair = modified_pair(ev)
    w0 = design.drive.max_radial_deformation + design.errors.cam_amplitude
    turn, jammed = solved_turn(design, pair, w0, steps, offsets)
    exact = jammed is not None
    figures = {k: v * 1e3 for k, v in major_axis_clearances(ev, pair).items()}
    figures = {k.replace("_mm", "_um"): v for k, v in figures.items()}
    figures.update(turn_figures(turn, design.drive.cs_pitch_radius, design.analysis.interference_tolerance))
    figures.update(sampled_te_figures(turn) if exact else
                   te_figures(_gear(design, pair, w0), design.drive, design.errors, turn))
    figures["engaged_clearance_um"] = design.load.engaged_clearance * 1e3
    figures["closures_not_polished"] = turn.table.unpolished
    figures["wg_steps_per_cs_pitch"] = steps
    # The solver holds the mating spline fixed and turns the generator once round it; no modelled error
    # is bound to a tooth or to the output, so the turn (its TE pattern) repeats this often per output turn.
    figures["wg_turns_per_output_turn"] = design.drive.wg_turns_against_mating_spline_per_output_turn
    figures.update(offset_figures(_gear(design, pair, w0), design, turn, figures, jammed))
    figures["transmission_error_harmonics"] = [
        {"order_per_wg_turn": h["order"], "amplitude_arcsec": h["amplitude_rad"] * ARCSEC, "phase_deg": h["phase_deg"]}
        for h in harmonics(turn.drive)]
    figures.update(tooth_backlash_figures(turn.tooth_backlash))
    secs = _sections(ev, design, pair, steps, sections, figures, offsets)
    figures["sections"] = secs
    if secs:
        z_main = section_positions(design.face, sections)[1]
        rear = design.face.cup_length
        figures["relief"] = relief_per_face([s["z_mm"] for s in secs], [s["suggested_relief_um"] for s in secs],
                                            [s["contact_lost"] for s in secs], z_main,
                                            (rear, rear + design.face.face_width))
        figures["sections_flagged"] = [s["z_mm"] for s in secs if s["interference"] or s["contact_lost"]]
    torque = design.load.torque_nm if torque_nm is None else torque_nm
    load = _load(design, pair, _gear(design, pair, w0), turn, torque, ev.fs) if torque > 0 else {}
    figures["load"] = {k: v for k, v in load.items() if k not in ("forces_at_psi0_n", "contact_forces_at_psi0_n")}
    return AsBuilt(ev, pair, turn, secs, load, figures)
