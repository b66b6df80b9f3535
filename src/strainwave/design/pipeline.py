"""The whole method on one design: tooth family (rack -> FS by Eq. 1, or the FS given) -> motion (Eq. 2-4) -> CS (Eq. 5) -> checks.

:func:`evaluate` runs every stage and returns an :class:`Evaluation` holding each stage's result
(the arrays the figures, reports and exports are made from) and the key ``figures`` and ``checks``.
Accuracy is set by :class:`Accuracy`; :meth:`Accuracy.refined` divides every grid step by a factor
for convergence studies.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, replace

import numpy as np

from strainwave.design.advice import design_warnings
from strainwave.design.figures import design_checks, edge_contact_of, key_figures
from strainwave.meshing.checks import recommended_ranges
from strainwave.design.envelope_runs import GAP_SOURCES, envelopes, envelopes_of, gap_jobs, gap_window
from strainwave.meshing.double_envelope import EnvelopeGap, gap_extremes, zone_samples
from strainwave.meshing.conjugate import (ROOT_ZONE_MODULES, Conjugate, PointSolver, conjugate_contact,
                                          corner_wall_distance)
from strainwave.meshing.circular_spline import CSWall, assemble_wall, candidates, wall_composition
from strainwave.meshing.contact import FlankSamples, flank_samples, nearest_clearance, tooth_clearance
from strainwave.meshing.quarter_wave import Meshing, meshing
from strainwave.design.files import Design
from strainwave.design.tooth_checks import tooth_checks
from strainwave.meshing.imported_cs import imported_wall
from strainwave.meshing.modification import BuiltPair, major_axis_clearances, modified_pair
from strainwave.errors import DesignError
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
    grid_shift: float = 0.0                 #: interior nodes of the phi and u grids moved by this many steps

    def shifted(self, shift: float) -> "Accuracy":
        """The same grids with their interior nodes moved by ``shift`` steps (grid-independence tests)."""
        return replace(self, grid_shift=shift)

    def refined(self, factor: float) -> "Accuracy":
        return Accuracy(self.envelope_phi_step_deg / factor, self.envelope_u_spacing / factor,
                        int(self.wall_theta_count * factor), self.contact_phi_step_deg / factor,
                        self.contact_spacing / factor, int(self.gap_count * factor), self.grid_shift)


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
    conjugate: Conjugate | None = None       #: conjugate contact (meshing/conjugate.py)
    gap_with_tip_corner: EnvelopeGap | None = None   #: E_A extended by the tip corner's path, against E_D
    ideal: BuiltPair | None = None   #: the pair before [modification] (fs, wall ... are as built); None: unmodified

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def tooth_clearance(self, phi) -> np.ndarray:
        """Clearance (mm) of the FS tooth, both flanks, against the CS at wave-generator angles phi (rad)."""
        return tooth_clearance(self.samples, self.motion, self.wall, self.cs_tip_theta,
                               math.pi / self.design.drive.circular_spline_teeth, phi)

    def nearest_clearance(self) -> tuple[np.ndarray, np.ndarray]:
        """The right and left flank's clearance (mm) on the quarter-wave grid ``meshing.phi`` as the exact
        nearest-point distance to the CS (:func:`~strainwave.meshing.contact.nearest_clearance`)."""
        phi = self.meshing.phi
        c = nearest_clearance(self.samples, self.motion, self.wall, np.concatenate([phi, -phi]), self.cs_tip_theta,
                              math.pi / self.design.drive.circular_spline_teeth)
        return c[: phi.size], c[phi.size:]


def _sensitivity_samples(design, accuracy, phi_range, rack, fs) -> tuple[list, list]:
    """The gap comparisons with r and with w_0 changed by -+0.1 %: (run labels, two zone samples per
    run), the four envelopes solved together. E_D outside the E_A with the tip corner is not reported,
    so not measured."""
    d = design.drive
    runs = {}
    for label, kw in (("neutral_radius", "neutral_radius"), ("max_radial_deformation", "w0")):
        base = d.neutral_radius if kw == "neutral_radius" else d.max_radial_deformation
        for sign in (-1, 1):
            value = base * (1 + sign * 1e-3)
            tooth = generate_flexspline(design, rack, value, check_undercut=False) if kw == "neutral_radius" else fs
            runs[f"{label}{'+' if sign > 0 else '-'}0.1%"] = (tooth, motion_of(design, **{kw: value}))
    branches = envelopes_of(list(runs.values()), accuracy, sources=GAP_SOURCES, phi_range=phi_range)
    jobs = [job for br in branches for job in gap_jobs(candidates(br), corner_sides=(1,))]
    return list(runs), zone_samples(jobs, d.cs_tip_radius, d.cs_pitch_radius, accuracy.gap_count)


def _sensitivity_figures(labels, gaps) -> dict:
    """The reported gap figures of each sensitivity run (its two comparisons in ``gaps``)."""
    return {key: {"gap_addendum_outside_mm": g.addendum_outside, "gap_dedendum_outside_mm": g.dedendum_outside,
                  "gap_addendum_outside_with_tip_corner_mm": gc.addendum_outside}
            for key, g, gc in zip(labels, gaps[0::2], gaps[1::2])}


def _cs_tip_theta(wall: CSWall, drive, deformation_key: str) -> float:
    """Polar angle (rad) of the CS tip corner: where the wall comes down to the CS tip circle r_aG.

    ``deformation_key`` is the key that sets w_0 in the design file (the wave generator's
    ``deformation_key``: a Fourier or measured generator has no drive.max_radial_deformation). The
    errors name the mating spline (a pancake's DS, design.pancake)."""
    cs = drive.mating_spline
    try:
        return wall.theta_at_radius(drive.cs_tip_radius)
    except ValueError:
        lowest = float(wall.radius(wall.theta_end))
        r_tip = drive.cs_tip_radius
        if lowest > r_tip:
            # A w_0 short of m (Z_G - Z_R)/2 does not carry the FS tooth out of the CS space far enough
            # (on the example from w_0 = 0.2 mm down; a w_0 above it fails on a step of the wall instead).
            nominal = drive.nominal_deformation
            w0 = drive.max_radial_deformation
            advice = (f"w_0 = {w0:.6g} mm is short of m (Z_G - Z_R)/2 = {nominal:.6g} mm: raise it, or reduce h_n"
                      if w0 < nominal else "reduce h_n")
            raise DesignError(
                deformation_key if w0 < 0.5 * nominal else "drive.working_depth",
                f"the {cs} wall never comes down to its tip circle r_aG = r_G - h_n/2 = {r_tip:.4f} mm within the "
                f"{cs} tooth (it is at {lowest:.4f} mm on the tooth's axis): the {cs} tooth would be pointed; {advice}"
            ) from None
        # The wall falls from its root (above r_aG) to `lowest` (below it) and no piece's ends bracket
        # r_aG, so it jumps across r_aG between two pieces: where one envelope ends and a deeper one
        # takes over.
        ends = [(float(a.radius(a.theta_end)), float(b.radius(b.theta_start)), a.source)
                for a, b in zip(wall.pieces[:-1], wall.pieces[1:])]
        high, low, source = next((h, lo, src) for h, lo, src in ends if lo <= r_tip <= h)
        raise DesignError(
            deformation_key,
            f"the {cs} wall steps from R {high:.4f} to {low:.4f} mm where the {source} envelope ends, past its tip "
            f"circle r_aG = r_G - h_n/2 = {r_tip:.4f} mm: the {cs} tooth has no flank down to r_aG; w_0 = "
            f"{drive.max_radial_deformation:g} mm against the nominal m (Z_G - Z_R)/2 = "
            f"{drive.nominal_deformation:.4g} mm, r = {drive.neutral_radius:g} mm, h_n = {drive.working_depth:g} mm: "
            "bring w_0 nearer the nominal or reduce h_n") from None


def _cs_root_radius(wall: CSWall, tip_theta: float) -> float:
    """The CS root radius (mm): the deepest point of the wall over the space."""
    return float(np.max(wall.radius(np.linspace(0.0, tip_theta, 2001))))


def evaluate(design: Design, accuracy: Accuracy = Accuracy(), sensitivity: bool = True) -> Evaluation:
    """Run every stage on ``design``; raise DesignError / GeometryError when it cannot be built."""
    d = design.drive
    shape = build_tooth(design)
    rack, fs = shape.rack, shape.fs
    motion = motion_of(design)
    imported = design.circular_spline is not None
    branches = envelopes(fs, motion, accuracy)
    cands = candidates(branches)
    if imported:
        wall, tip_theta, cs_fit_error = imported_wall(design.circular_spline, d.cs_tip_radius, d.circular_spline_teeth)
    else:
        wall = assemble_wall(cands, d.cs_tip_radius, math.pi / d.circular_spline_teeth, accuracy.wall_theta_count)
        tip_theta = _cs_tip_theta(wall, d, design.wave_generator.deformation_key)
    composition = wall_composition(wall, tip_theta)
    samples = zone_samples(gap_jobs([] if imported else cands), d.cs_tip_radius, d.cs_pitch_radius,
                           accuracy.gap_count)
    labels = []
    if sensitivity and not imported:
        window = gap_window(branches, samples[1], d.cs_pitch_radius)
        # Half the grids: the gap figures stay within about 1 nm of the 4x-refined run, far inside the
        # 0.3-0.5 um a 0.1 % change of r or w_0 moves them by on the example.
        labels, more = _sensitivity_samples(design, accuracy.refined(0.5), window, rack, fs)
        samples += more
    # The extremes of the design's comparisons and of its sensitivity runs', measured in one batch.
    gaps = gap_extremes(samples, d.cs_tip_radius, d.cs_pitch_radius)
    gap, gap_corner = gaps[:2]
    sens = _sensitivity_figures(labels, gaps[2:])
    root = _cs_root_radius(wall, tip_theta)
    r_work = root - ROOT_ZONE_MODULES * d.module
    ideal, built = _as_built(design, fs, wall, tip_theta, root)
    samples = flank_samples(built.fs, accuracy.contact_spacing)
    half_pitch, phi_step = math.pi / d.circular_spline_teeth, math.radians(accuracy.contact_phi_step_deg)
    solver = PointSolver({seg.name: seg for seg in fs.segments}, fs.corner, motion)
    conj = conjugate_contact(cands, wall, solver, d.cs_tip_radius, r_work, design.analysis.conjugate_tolerance)
    edge = edge_contact_of(conj, corner_wall_distance(cands, wall, d.cs_tip_radius, r_work), composition)
    mesh = meshing(samples, motion, built.wall, built.tip_theta, half_pitch, phi_step,
                   design.analysis.near_contact_tolerance, conj.meshing_start,
                   [(a, b) for a, b, _ in conj.intervals], accuracy.grid_shift)
    fs, wall, tip_theta = built.fs, built.wall, built.tip_theta
    figures = key_figures(design, fs, tip_theta, gap, gap_corner, sens, conj, mesh, edge, built.root_radius)
    if ideal is not None:
        figures["modification"] = _modification_figures(design, built)
    figures["wave_generator"] = wave_generator_figures(
        motion, d.rim_thickness, design.material.youngs_modulus if design.material else None)
    checks = design_checks(design, shape, figures, gap, gap_corner, imported)
    family_figures, family_checks, family_warnings = tooth_checks(design, motion.wave_generator)
    figures.update(family_figures)
    if imported:
        figures["cs_import_fit_error_estimate_mm"] = cs_fit_error
    checks += family_checks
    root_clearance = major_axis_clearances(fs, wall, d, d.max_radial_deformation)["root_clearance_mm"]
    warnings = (design_warnings(checks, figures, d, gap.addendum_outside, sens, root_clearance) + list(design.warnings)
                + recommended_ranges(design, shape.derived) + family_warnings)
    if wall.overhang:
        warnings.append(f"the {d.mating_spline} wall has a radial or overhanging stretch: its polar description is "
                        "unreliable there")
    if wall.largest_jump > 1e-6:
        cs = d.mating_spline
        warnings.append(
            f"the imported {cs} wall is resolved only to about {wall.largest_jump * 1e3:.3f} um where two segments of "
            "its points meet (a step between two segments, or, where the wall passes through the joint, how far a "
            "segment's own points alone would lie off over the step to its first point): points closer together "
            "there settle it" if imported else
            f"the {cs} wall has a step of {wall.largest_jump * 1e3:.3f} um on the {cs} tooth")
    return Evaluation(design, accuracy, rack, fs, motion, branches, wall, tip_theta, composition, gap, sens,
                      mesh, samples, edge, figures, checks, warnings, shape, conj, gap_corner, ideal)


def _as_built(design: Design, fs: FSTooth, wall: CSWall, tip_theta: float, root: float):
    """(ideal pair or None, pair as built): the design's [modification] applied (meshing/modification.py)."""
    ideal = BuiltPair(fs, wall, tip_theta, root, 0.0, 0.0, 0.0)
    m = design.modification
    if not m.any:
        return None, ideal
    return ideal, modified_pair(fs, wall, tip_theta, root, design.drive, m.root_clearance, m.fs_thickness_allowance,
                                m.cs_thickness_allowance, m.tip_relief, m.tip_relief_height)


def _modification_figures(design: Design, built: BuiltPair) -> dict:
    """The [modification] as built: the major-axis clearances (um) and the turns it made."""
    c = major_axis_clearances(built.fs, built.wall, design.drive, design.drive.max_radial_deformation)
    m = design.modification
    return {"root_clearance_um": c["root_clearance_mm"] * 1e3, "tip_clearance_um": c["tip_clearance_mm"] * 1e3,
            "cs_root_deepening_um": m.root_clearance * 1e3,
            "fs_thickness_allowance_um": m.fs_thickness_allowance * 1e3,
            "cs_thickness_allowance_um": m.cs_thickness_allowance * 1e3,
            "tip_relief_um": m.tip_relief * 1e3,
            "angular_play_from_allowances_arcsec": math.degrees(2 * (built.cs_thinning + built.fs_thinning)) * 3600,
            "note": "clearance, near contact, interference, tip thickness, figures and exports use the modified pair; "
                    "conjugate contact, edge contact and the double-envelope gap describe the generating envelope"}
