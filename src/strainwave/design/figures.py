"""The key figures and the checks of one evaluated design (definitions: docs/figures.md).

:func:`key_figures` turns the stages' results (FS, gaps, conjugate contact, clearance) into the named
figures of the JSON ``figures`` object; :func:`design_checks` judges the paper's criteria on them
(paper, "The design for the basic rack tooth profile", a-f), each a :class:`Check` with a stable id,
numeric value, limit and margin (meshing/checks.py).
"""

from __future__ import annotations

import math

from strainwave.meshing.checks import Check, at_least, at_most, not_applicable
from strainwave.meshing.double_envelope import EnvelopeGap
from strainwave.meshing.conjugate import CORNER, Conjugate, fold_quarter


def _deg(intervals) -> list:
    return [[math.degrees(a), math.degrees(b)] for a, b, *_ in intervals]


def edge_contact_of(conj: Conjugate, corner_distance: tuple, composition: list) -> dict:
    """Edge contact, exactly: the FS tip corner's path on the CS boundary in the working zone.

    ``corner_distance`` is (smallest distance of the corner's path below the CS wall in the zone, R).
    The phi ranges are folded into the quarter wave as the contact intervals are (a stretch formed at
    phi < 0, as a dynamic spline's are, counts at |phi|).
    """
    corner = [s for s in conj.stretches if s.source == CORNER and s.kind == "meshing"]
    extent = sum(s.radius[1] - s.radius[0] for s in corner)
    return {"edge_contact": bool(corner), "radial_extent_mm": float(extent),
            "phi_deg": _deg(sorted(fold_quarter(*s.phi) for s in corner)),
            "corner_clearance_mm": 0.0 if corner else float(corner_distance[0]),
            "corner_clearance_radius_mm": float(corner_distance[1]),
            "zones": [r for r in composition if r["source"] == CORNER]}


def key_figures(design, fs, tip_theta: float, gap: EnvelopeGap, gap_corner: EnvelopeGap, sens: dict,
                conj: Conjugate, mesh, edge: dict, root_radius: float) -> dict:
    d = design.drive
    interference = mesh.min_clearance < -design.analysis.interference_tolerance
    return {
        "fs_tip_thickness_mm": fs.tip_thickness,
        "meshing_start_deg": math.degrees(conj.meshing_start),
        "meshing_start_smooth_deg": math.degrees(conj.meshing_start_smooth),
        "meshing_area_percent": 100 * conj.meshing_start / (math.pi / 2),
        "meshing_area_smooth_percent": 100 * conj.meshing_start_smooth / (math.pi / 2),
        "contact_percent": 100 * conj.share,
        "contact_intervals_deg": _deg(conj.intervals),
        "contact_interval_parts": [list(p) for *_, p in conj.intervals],
        "contact_smooth_intervals_deg": _deg(conj.smooth_intervals),
        "root_contact_intervals_deg": _deg(conj.root_intervals),
        "conjugate_tolerance_mm": conj.tolerance,
        "near_contact_tolerance_mm": mesh.near_contact_tolerance,
        "near_contact_percent": 100 * mesh.near_contact_share,
        "near_contact_intervals_deg": _deg(mesh.near_contact_intervals),
        "gap_addendum_outside_mm": gap.addendum_outside,
        "gap_addendum_outside_radius_mm": gap.addendum_outside_radius,
        "gap_dedendum_outside_mm": gap.dedendum_outside,
        "gap_dedendum_outside_radius_mm": gap.dedendum_outside_radius,
        "gap_addendum_outside_with_tip_corner_mm": gap_corner.addendum_outside,
        "gap_addendum_outside_with_tip_corner_radius_mm": gap_corner.addendum_outside_radius,
        "gap_zone_radius_mm": list(gap.radius_range),
        "gap_sensitivity": sens,
        "interference": bool(interference),
        "min_clearance_mm": mesh.min_clearance,
        "min_clearance_phi_deg": math.degrees(mesh.min_clearance_phi),
        "min_clearance_part": mesh.min_clearance_part,
        "min_clearance_radius_mm": mesh.min_clearance_radius,
        "max_clearance_in_meshing_zone_mm": mesh.max_clearance_in_meshing,
        "max_clearance_in_meshing_zone_phi_deg": math.degrees(mesh.max_clearance_in_meshing_phi),
        "edge_contact": edge["edge_contact"],
        "edge_contact_radial_extent_mm": edge["radial_extent_mm"],
        "edge_contact_phi_deg": edge["phi_deg"],
        "tip_corner_clearance_mm": edge["corner_clearance_mm"],
        "cs_tip_radius_mm": d.cs_tip_radius,
        "fs_tip_radius_mm": d.fs_tip_radius,
        "cs_root_radius_mm": root_radius,
        "cs_tip_half_space_deg": math.degrees(tip_theta),
        "undercut": list(fs.undercut),
    }


def _gap_checks(design, gap: EnvelopeGap, gap_corner: EnvelopeGap, applicable: bool, note: str) -> list[Check]:
    """The double-envelope checks; not applicable (``note`` says why) to a tooth without FS addendum and
    dedendum arcs, or to a CS that is given rather than enveloped."""
    a, m = design.analysis, design.drive.module
    ids = (("ea_contains_ed", "E_A contains E_D"), ("double_envelope_gap", "double-envelope gap"))
    if not applicable:
        return [not_applicable(i, n, "mm", note) for i, n in ids]
    if not (math.isfinite(gap.addendum_outside) and math.isfinite(gap_corner.addendum_outside)):
        note = f"E_A and E_D do not both reach the {design.drive.mating_spline} addendum zone [r_aG, r_G]: no double conjugacy"
        return [Check(i, n, None, None, None, False, "both envelopes in [r_aG, r_G]", "mm", note) for i, n in ids]
    limit = a.gap_limit_modules * m
    return [
        at_most("ea_contains_ed", "E_A contains E_D", gap.dedendum_outside, a.containment_tolerance, "mm",
                f"E_D outside E_A <= {a.containment_tolerance:g} mm (numerical tolerance)"),
        at_most("double_envelope_gap", "double-envelope gap", gap_corner.addendum_outside, limit, "mm",
                f"E_A (with tip corner) outside E_D <= {a.gap_limit_modules:g} m_n = {limit:.4f} mm"),
    ]


def _round_checks(shape, round_min: float) -> list[Check]:
    """The transition-radius checks (> 0.4 m); not applicable to a tooth family without rounds."""
    ids = {"tip round R_a": "tip_round", "root round R_f": "root_round"}
    if not shape.rounds:
        note = "not applicable: the tooth family has no tip and root rounds"
        return [not_applicable(i, n, "mm", note) for n, i in ids.items()]
    return [at_least(ids.get(name, name.replace(" ", "_")), name, radius, round_min, "mm",
                     f"> 0.4 m_n = {round_min:.4f} mm", strict=True) for name, radius in shape.rounds]


def design_checks(design, shape, figures: dict, gap: EnvelopeGap, gap_corner: EnvelopeGap,
                  imported: bool = False) -> list[Check]:
    a, m = design.analysis, design.drive.module
    fs = shape.fs
    edge = figures["edge_contact"]
    extent, corner_gap = figures["edge_contact_radial_extent_mm"], figures["tip_corner_clearance_mm"]
    area = figures["meshing_area_percent"]
    spline = design.drive.mating_spline       # a pancake's dynamic spline is evaluated as the CS
    gap_note = (f"not applicable: the {spline} is imported, not enveloped" if imported else
                "not applicable: the tooth family has no convex addendum and concave dedendum arcs that both "
                f"envelope the {spline} addendum (its E_A / E_D figures, where both envelopes exist, are reported, not judged)")
    # Edge contact is exact (the corner's path on the CS flank); its margin is how far the corner
    # stays below the flank (passing) or how much of the flank it forms radially (failing).
    edge_check = Check("no_edge_contact", "no edge contact", extent if edge else -corner_gap, 0.0,
                       -extent if edge else corner_gap, not edge,
                       f"FS tip corner forms no {spline} flank (value: radial extent formed, or minus the corner's "
                       "clearance)", "mm")
    if shape.rack is not None:
        undercut = Check("no_undercut", "no undercut", len(fs.undercut), 0, None, not fs.undercut,
                         "generated FS profile does not fold (value: parts that fold)", "count",
                         ", ".join(fs.undercut))
    else:
        undercut = not_applicable("no_undercut", "no undercut", "count", "not applicable: the FS tooth is given, not generated")
    return [
        at_least("fs_tip_thickness", "FS tip thickness", figures["fs_tip_thickness_mm"], 0.2 * m, "mm",
                 f">= 0.2 m_n = {0.2 * m:.4f} mm"),
        at_least("meshing_area", "meshing area", area if math.isfinite(area) else 0.0, 30.0, "%",
                 "> 30 % (conjugate meshing start, tip corner included, / 90 deg)", strict=True),
        *_gap_checks(design, gap, gap_corner, shape.double_envelope and not imported, gap_note),
        at_least("no_interference", "no interference", figures["min_clearance_mm"], -a.interference_tolerance,
                 "mm", f"smallest clearance >= -{a.interference_tolerance:g} mm"),
        edge_check,
        *_round_checks(shape, 0.4 * m),
        undercut,
    ]
