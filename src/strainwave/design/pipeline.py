"""The whole method on one design: tooth family (rack -> FS by Eq. 1, or the FS given) -> motion (Eq. 2-4) -> CS (Eq. 5) -> checks.

:func:`evaluate` runs every stage and returns an :class:`Evaluation` holding each stage's result
(the arrays the figures, reports and exports are made from) and the key ``figures`` and ``checks``.
Accuracy is set by :class:`Accuracy`; :meth:`Accuracy.refined` divides every grid step by a factor
for convergence studies.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from strainwave.meshing.checks import (ADDENDUM_SOURCES, DEDENDUM_SOURCES, Check, EnvelopeGap, envelope_gap,
                     recommended_ranges)
from strainwave.meshing.circular_spline import CSWall, assemble_wall, candidates, wall_composition
from strainwave.meshing.contact import FlankSamples, Meshing, flank_samples, meshing, tooth_clearance
from strainwave.geometry.curves import sample_count
from strainwave.design.files import Design
from strainwave.design.tooth_checks import tooth_checks
from strainwave.meshing.imported_cs import imported_wall
from strainwave.errors import DesignError
from strainwave.meshing.envelope import Branch, corner_path, envelope
from strainwave.geometry.families import ToothShape
from strainwave.geometry.generation import FSTooth
from strainwave.drive.kinematics import HarmonicMotion
from strainwave.geometry.rack import Rack
from strainwave.drive.generators import generator_module
from strainwave.drive.rim import wave_generator_figures


@dataclass(frozen=True)
class Accuracy:
    """Grid steps of every stage. The defaults keep key figures within 1e-6 mm / 0.01 deg of 4x finer.

    The grids only decide where the exact solvers start and how densely exact points are placed:
    every envelope point is solved to machine precision and every contact limit is root-solved, so
    the figures converge far faster than the grid steps suggest (benchmarks/bench_evaluate.py).
    """

    envelope_phi_step_deg: float = 0.2      #: phi grid of the envelope condition
    envelope_u_spacing: float = 0.008       #: mm between u rows on each FS segment
    wall_theta_count: int = 1024            #: theta samples when assembling the CS wall
    contact_phi_step_deg: float = 0.5       #: phi grid of the clearance analysis
    contact_spacing: float = 0.004          #: mm between FS samples in the clearance analysis
    gap_count: int = 401                    #: samples of the double-envelope comparison

    def refined(self, factor: float) -> "Accuracy":
        return Accuracy(self.envelope_phi_step_deg / factor, self.envelope_u_spacing / factor,
                        int(self.wall_theta_count * factor), self.contact_phi_step_deg / factor,
                        self.contact_spacing / factor, int(self.gap_count * factor))


@functools.lru_cache(maxsize=32)
def _build_generator(spec, neutral_radius: float, w0: float):
    # Generators are immutable and tabulate their exact curve once: the optimiser's candidates, which
    # differ in the rack only, share one.
    return spec.build(neutral_radius, w0)


def wave_generator_of(design: Design, w0: float | None = None, neutral_radius: float | None = None):
    """The design's wave generator, at its own r and w_0 or at the ones given (sensitivity runs)."""
    d = design.drive
    return _build_generator(design.wave_generator, d.neutral_radius if neutral_radius is None else neutral_radius,
                            d.max_radial_deformation if w0 is None else w0)


def kinematics_of(design: Design) -> str:
    """``[analysis] kinematics``, or the wave generator's default reading ("paper" or "exact")."""
    return design.analysis.kinematics or generator_module(design.wave_generator.type).DEFAULT_KINEMATICS


def motion_of(design: Design, neutral_radius: float | None = None, w0: float | None = None) -> HarmonicMotion:
    d = design.drive
    return HarmonicMotion(wave_generator_of(design, w0, neutral_radius),
                          d.neutral_radius if neutral_radius is None else neutral_radius,
                          d.flexspline_teeth, d.circular_spline_teeth, design.analysis.exact_normal,
                          kinematics_of(design))


def build_tooth(design: Design, neutral_radius: float | None = None, check_undercut: bool = True,
                rack: Rack | None = None) -> ToothShape:
    """The design's tooth family builds the FS tooth (and its rack, where a rack generates it).

    ``rack`` reuses a rack already built for this design (a rack family only).
    """
    d = design.drive
    r = d.neutral_radius if neutral_radius is None else neutral_radius
    if rack is not None:
        return design.family.build(design.tooth, d, r, check_undercut, rack=rack)
    return design.family.build(design.tooth, d, r, check_undercut)


def generate_flexspline(design: Design, rack: Rack | None = None, neutral_radius: float | None = None,
                        check_undercut: bool = True) -> FSTooth:
    return build_tooth(design, neutral_radius, check_undercut, rack).fs


def envelopes(fs: FSTooth, motion, accuracy: Accuracy, sources=None,
              phi_range: tuple[float, float] = (-math.pi / 2, math.pi / 2)) -> list[Branch]:
    """Every envelope branch of the FS outline and the tip corner's path over ``phi_range`` (rad).

    The full range [-90, 90] deg is the FS tooth's passage through one CS space; ``sources`` limits
    the FS parts (by name, ``"FS tip corner"`` for the corner's path).
    """
    lo, hi = phi_range
    n_phi = int(round(math.degrees(hi - lo) / accuracy.envelope_phi_step_deg)) + 1
    phi = np.linspace(lo, hi, n_phi)
    out = []
    for seg in fs.segments:
        if sources is not None and seg.name not in sources:
            continue
        n_u = sample_count(seg, accuracy.envelope_u_spacing, minimum=8)
        out += envelope(seg, motion, phi, n_u)
    if sources is None or "FS tip corner" in sources:
        last = fs.flank[-1]
        normals = (last.normal(last.u_end), fs.tip_land.normal(fs.tip_land.u_start))
        out.append(corner_path(fs.corner, normals, motion, phi))
    return out


@dataclass(frozen=True)
class Evaluation:
    """Everything computed for one design (see module doc)."""

    design: Design
    accuracy: Accuracy
    rack: Rack | None              #: the generating rack; None for a tooth given directly
    fs: FSTooth
    motion: HarmonicMotion
    branches: list
    wall: CSWall
    cs_tip_theta: float
    composition: list
    gap: EnvelopeGap
    gap_sensitivity: dict
    meshing: Meshing
    samples: FlankSamples          #: the FS outline points the clearance analysis uses
    edge_contact: dict
    figures: dict
    checks: list
    warnings: list = field(default_factory=list)
    tooth: ToothShape | None = None   #: what the tooth family built (FS, rack, derived values)

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def tooth_clearance(self, phi) -> np.ndarray:
        """Clearance (mm) of the FS tooth, both flanks, against the CS at wave-generator angles phi (rad)."""
        return tooth_clearance(self.samples, self.motion, self.wall, self.cs_tip_theta,
                               math.pi / self.design.drive.circular_spline_teeth, phi)


#: The FS parts whose envelopes the double-envelope gap compares (E_A and E_D, see checks).
GAP_SOURCES = ADDENDUM_SOURCES + DEDENDUM_SOURCES


def _gap_window(branches, gap: EnvelopeGap, r_low: float, r_high: float, margin: float = math.radians(5.0)):
    """phi range (rad) of the points of E_A (FS addendum, tip corner) and E_D near the gap zone, widened.

    A 0.1 % change of r or w_0 moves these branches by far less than the margin, so the sensitivity
    runs solve the envelope on this window only.
    """
    if not gap.theta.size:
        return (-math.pi / 2, math.pi / 2)
    # Points on (or near) the rays the gap compares: the polar-angle range of the comparison, widened.
    t_lo, t_hi = gap.theta.min(), gap.theta.max()
    widen = 0.5 * (t_hi - t_lo) + 1e-4
    phis = []
    for b in branches:
        if b.source in GAP_SOURCES:
            R = np.hypot(b.point[:, 0], b.point[:, 1])
            th = np.arctan2(b.point[:, 0], b.point[:, 1])
            near = (R >= r_low - 0.05) & (R <= r_high + 0.05) & (th >= t_lo - widen) & (th <= t_hi + widen)
            phis.append(b.phi[near])
    allphi = np.concatenate(phis) if phis else np.empty(0)
    if not allphi.size:
        return (-math.pi / 2, math.pi / 2)
    return (max(-math.pi / 2, float(allphi.min()) - margin), min(math.pi / 2, float(allphi.max()) + margin))


def _gap_of(design, accuracy, phi_range, rack, fs, neutral_radius=None, w0=None) -> EnvelopeGap:
    if neutral_radius is not None:
        fs = generate_flexspline(design, rack, neutral_radius, check_undercut=False)
    mot = motion_of(design, neutral_radius, w0)
    br = envelopes(fs, mot, accuracy, sources=GAP_SOURCES, phi_range=phi_range)
    d = design.drive
    return envelope_gap(candidates(br), d.cs_tip_radius, d.cs_pitch_radius, accuracy.gap_count)


def _gap_checks(gap: EnvelopeGap, double_arc: bool, tolerance: float, limit_modules: float,
                limit: float, note: str = "") -> list[Check]:
    """The double-envelope checks; not applicable (``note`` says why) to a profile without FS addendum
    and dedendum arcs, or to a CS that is given rather than enveloped."""
    if not double_arc:
        note = note or "not applicable: the FS has no addendum and dedendum arcs enveloping the CS addendum"
        return [Check("E_A contains E_D", None, "n/a", True, note),
                Check("double-envelope gap", None, "n/a", True, note)]
    if gap.addendum_outside != gap.addendum_outside:       # NaN: E_A and E_D never both in the zone
        note = "E_A and E_D do not both reach the CS addendum zone [r_aG, r_G]: no double conjugacy"
        return [Check("E_A contains E_D", None, "both envelopes in [r_aG, r_G]", False, note),
                Check("double-envelope gap", None, "both envelopes in [r_aG, r_G]", False, note)]
    return [
        Check("E_A contains E_D", gap.dedendum_outside, f"<= {tolerance} mm (E_D outside E_A)",
              bool(gap.dedendum_outside <= tolerance)),
        Check("double-envelope gap", gap.addendum_outside, f"<= {limit_modules} m = {limit:.4f} mm",
              bool(gap.addendum_outside <= limit)),
    ]


def _round_checks(shape: ToothShape, round_min: float) -> list[Check]:
    """The transition-radius checks (> 0.4 m); not applicable to a family without rounds."""
    if not shape.rounds:
        note = "not applicable: the tooth family has no tip and root rounds"
        return [Check(name, None, "n/a", True, note) for name in ("tip round R_a", "root round R_f")]
    return [Check(name, radius, f"> 0.4 m = {round_min:.4f} mm", radius > round_min) for name, radius in shape.rounds]


#: Depth (in modules) of the CS root zone in which the FS tip corner meeting the CS is tip-to-root
#: contact at the major axis, not edge contact on a flank.
ROOT_ZONE_MODULES = 0.01


def _cs_tip_theta(wall: CSWall, drive) -> float:
    """Polar angle (rad) of the CS tip corner: where the wall comes down to the CS tip circle r_aG."""
    try:
        return wall.theta_at_radius(drive.cs_tip_radius)
    except ValueError:
        lowest = float(wall.radius(wall.theta_end))
        raise DesignError(
            "drive.working_depth",
            f"the CS wall never comes down to its tip circle r_aG = r_G - h_n/2 = {drive.cs_tip_radius:.4f} mm "
            f"within the CS tooth (it is at {lowest:.4f} mm on the tooth's axis): the CS tooth would be "
            "pointed; reduce h_n or w_0") from None


def _edge_contact(wall: CSWall, tip_theta: float, composition: list, module: float) -> dict:
    """Where the FS tip corner forms the CS flank: between r_aG and the root zone (see ROOT_ZONE_MODULES).

    Each corner-formed wall piece is clipped to that band; ``radial_extent_mm`` (how much of the flank,
    radially, the corner forms) is the continuous measure the optimisers use.
    """
    root = float(np.max(wall.radius(np.linspace(0.0, tip_theta, 2001))))
    top = root - ROOT_ZONE_MODULES * module
    extent = 0.0
    for p in wall.pieces:
        if p.source != "FS tip corner" or p.theta_start >= tip_theta:
            continue
        R = p.radius(np.linspace(p.theta_start, min(p.theta_end, tip_theta), 65))
        band = R[R <= top]
        if band.size:
            extent += float(band.max() - band.min())
    corner_rows = [r for r in composition if r["source"] == "FS tip corner"]
    return {"edge_contact": extent > 0.0, "zones": corner_rows, "radial_extent_mm": extent,
            "root_radius_mm": root}


def evaluate(design: Design, accuracy: Accuracy = Accuracy(), sensitivity: bool = True) -> Evaluation:
    """Run every stage on ``design``; raise DesignError / GeometryError when it cannot be built."""
    d = design.drive
    shape = build_tooth(design)
    rack, fs = shape.rack, shape.fs
    motion = motion_of(design)
    imported = design.circular_spline is not None
    if imported:
        # The CS is given: no envelope; clearance, contact and interference against the given wall.
        branches, cands = [], []
        wall, tip_theta, cs_fit_error = imported_wall(design.circular_spline, d.cs_tip_radius, d.circular_spline_teeth)
    else:
        branches = envelopes(fs, motion, accuracy)
        cands = candidates(branches)
        wall = assemble_wall(cands, d.cs_tip_radius, math.pi / d.circular_spline_teeth, accuracy.wall_theta_count)
        tip_theta = _cs_tip_theta(wall, d)
    composition = wall_composition(wall, tip_theta)
    gap = envelope_gap(cands, d.cs_tip_radius, d.cs_pitch_radius, accuracy.gap_count)
    sens = {}
    if sensitivity and not imported:
        window = _gap_window(branches, gap, d.cs_tip_radius, d.cs_pitch_radius)
        # Half the grids: the gap figures stay within about 1 nm of the 4x-refined run, far inside the
        # 0.3-0.5 um a 0.1 % change of r or w_0 moves them by on the example.
        coarse = accuracy.refined(0.5)
        for label, kw in (("neutral_radius", "neutral_radius"), ("max_radial_deformation", "w0")):
            base = d.neutral_radius if kw == "neutral_radius" else d.max_radial_deformation
            for sign in (-1, 1):
                g = _gap_of(design, coarse, window, rack, fs, **{kw: base * (1 + sign * 1e-3)})
                sens[f"{label}{'+' if sign > 0 else '-'}0.1%"] = {
                    "gap_addendum_outside_mm": g.addendum_outside,
                    "gap_dedendum_outside_mm": g.dedendum_outside,
                }
    samples = flank_samples(fs, accuracy.contact_spacing)
    mesh = meshing(samples, motion, wall, tip_theta, math.pi / d.circular_spline_teeth,
                   math.radians(accuracy.contact_phi_step_deg), design.analysis.contact_tolerance)
    edge = _edge_contact(wall, tip_theta, composition, d.module)
    interference = mesh.min_clearance < -design.analysis.interference_tolerance
    m = d.module
    figures = {
        "fs_tip_thickness_mm": fs.tip_thickness,
        "meshing_start_deg": math.degrees(mesh.meshing_start),
        "meshing_area_percent": 100 * mesh.meshing_start / (math.pi / 2),
        "contact_percent": 100 * mesh.contact_share,
        "contact_intervals_deg": [[math.degrees(a), math.degrees(b)] for a, b in mesh.contact_intervals],
        "gap_addendum_outside_mm": gap.addendum_outside,
        "gap_addendum_outside_radius_mm": gap.addendum_outside_radius,
        "gap_dedendum_outside_mm": gap.dedendum_outside,
        "gap_dedendum_outside_radius_mm": gap.dedendum_outside_radius,
        "gap_zone_radius_mm": list(gap.radius_range),
        "gap_sensitivity": sens,
        "interference": bool(interference),
        "min_clearance_mm": mesh.min_clearance,
        "min_clearance_phi_deg": math.degrees(mesh.min_clearance_phi),
        "min_clearance_part": mesh.min_clearance_part,
        "min_clearance_radius_mm": mesh.min_clearance_radius,
        "max_clearance_in_meshing_zone_mm": mesh.max_clearance_in_meshing,
        "edge_contact": edge["edge_contact"],
        "edge_contact_radial_extent_mm": edge["radial_extent_mm"],
        "cs_tip_radius_mm": d.cs_tip_radius,
        "fs_tip_radius_mm": d.fs_tip_radius,
        "cs_root_radius_mm": edge["root_radius_mm"],
        "cs_tip_half_space_deg": math.degrees(tip_theta),
        "undercut": list(fs.undercut),
        "wave_generator": wave_generator_figures(
            motion, d.rim_thickness, design.material.youngs_modulus if design.material else None),
    }
    gap_limit = design.analysis.gap_limit_modules * m
    round_min = 0.4 * m
    checks = [
        Check("FS tip thickness", fs.tip_thickness, f">= 0.2 m = {0.2 * m:.4f} mm", fs.tip_thickness >= 0.2 * m),
        Check("meshing area", figures["meshing_area_percent"], "> 30 %", figures["meshing_area_percent"] > 30),
        *_gap_checks(gap, shape.double_envelope and not imported, design.analysis.containment_tolerance,
                     design.analysis.gap_limit_modules, gap_limit,
                     "not applicable: the CS is imported, not enveloped" if imported else ""),
        Check("no interference", mesh.min_clearance, f">= -{design.analysis.interference_tolerance} mm (min clearance)",
              not interference),
        Check("no edge contact", edge["edge_contact"], "FS tip corner forms no CS flank", not edge["edge_contact"]),
        *_round_checks(shape, round_min),
        Check("no undercut", ", ".join(fs.undercut) or "none", "generated FS profile does not fold", not fs.undercut)
        if rack is not None else
        Check("no undercut", None, "n/a", True, "not applicable: the FS tooth is given, not generated"),
    ]
    family_figures, family_checks, family_warnings = tooth_checks(design, motion.wave_generator)
    figures.update(family_figures)
    if imported:
        figures["cs_import_fit_error_estimate_mm"] = cs_fit_error
    checks += family_checks
    warnings = list(design.warnings) + recommended_ranges(design, shape.derived) + family_warnings
    if wall.overhang:
        warnings.append("the CS wall has a radial or overhanging stretch: its polar description is unreliable there")
    if wall.largest_jump > 1e-6:
        warnings.append(f"the CS wall has a step of {wall.largest_jump * 1e3:.3f} um on the CS tooth")
    return Evaluation(design, accuracy, rack, fs, motion, branches, wall, tip_theta, composition, gap, sens,
                      mesh, samples, edge, figures, checks, warnings, shape)
