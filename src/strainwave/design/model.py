"""The design's data: the drive's tooth numbers and sizes (:class:`Drive`), its FS material, the
checks' tolerances (:class:`AnalysisSettings`) and the whole :class:`Design` that every stage reads
(the wave generator's spec and the tooth family's parameters, the as-built sections, an imported CS).
:mod:`strainwave.design.files` makes them from a design file and validates them.

The drive's radii follow the paper's reading of docs/readings.md: r2 = m Z_R / 2 and r_G = m Z_G / 2,
the FS tip circle r2 + h_n / 2 and the CS tip circle r_G - h_n / 2 (h_n the working depth of the pair);
the neutral radius r is the FS neutral curve's, not r2.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from strainwave.design.asbuilt_files import Errors, Face, LoadSettings, Modification
from strainwave.geometry.families import family_of
from strainwave.geometry.profile_csv import ProfilePoints


@dataclass(frozen=True)
class Drive:
    """Tooth numbers and sizes of the drive (mm)."""

    flexspline_teeth: int           #: Z_R
    circular_spline_teeth: int      #: Z_G
    module: float                   #: m
    neutral_radius: float           #: r, undeformed FS neutral curve
    max_radial_deformation: float   #: w_0
    working_depth: float            #: h_n
    rim_thickness: float | None = None  #: s, FS rim under the tooth roots (optional; for the rim stress)
    dynamic_spline: bool = False    #: a pancake drive: a dynamic spline (Z_D = Z_R) beside the CS

    #: The mating spline's short name in what is written about it ("DS" for design.pancake's view).
    mating_spline = "CS"

    @property
    def fs_pitch_radius(self) -> float:
        """r2 = m Z_R / 2 (mm)."""
        return self.module * self.flexspline_teeth / 2.0

    @property
    def stage_teeth(self) -> int:
        """Z_G of the CS stage, which sets the radii and the ratio: the CS's own (a pancake's dynamic
        spline, design.pancake, keeps its CS's)."""
        return self.circular_spline_teeth

    @property
    def cs_pitch_radius(self) -> float:
        """r_G = m Z_G / 2 (mm)."""
        return self.module * self.stage_teeth / 2.0

    @property
    def fs_tip_radius(self) -> float:
        """r_aR = r2 + h_n / 2 (mm)."""
        return self.fs_pitch_radius + self.working_depth / 2.0

    @property
    def cs_tip_radius(self) -> float:
        """r_aG = r_G - h_n / 2 (mm)."""
        return self.cs_pitch_radius - self.working_depth / 2.0

    @property
    def ratio(self) -> float:
        """Reduction ratio with the CS fixed, Z_R / (Z_G - Z_R)."""
        return self.flexspline_teeth / (self.stage_teeth - self.flexspline_teeth)

    @property
    def nominal_deformation(self) -> float:
        """m (Z_G - Z_R) / 2 (mm): the w_0 that puts the FS pitch point on the CS pitch circle."""
        return self.module * (self.stage_teeth - self.flexspline_teeth) / 2.0

    @property
    def wg_turns_against_mating_spline_per_output_turn(self) -> float:
        """Turns of the wave generator against the mating spline per output turn: Z_R / (Z_G - Z_R), the
        ratio (130 on the paper's drive).

        With the CS fixed (omega_G = 0) the FS, the output, turns at omega_R = -omega_WG (Z_G - Z_R) / Z_R,
        so per output turn the generator turns Z_R / (Z_G - Z_R) times against the CS. A pancake's
        dynamic spline says otherwise (design.pancake.DynamicSplineDrive).
        """
        return self.ratio


@dataclass(frozen=True)
class Material:
    """The FS material (optional [material] section)."""

    youngs_modulus: float           #: E (MPa = N/mm^2)


@dataclass(frozen=True)
class AnalysisSettings:
    """Limits and tolerances of the checks (mm unless named otherwise)."""

    gap_limit_modules: float = 0.01         #: largest E_A/E_D gap, in modules (docs/readings.md, misprint 5)
    near_contact_tolerance: float = 1e-3    #: clearance at or below which phi counts as near contact (no check uses it)
    containment_tolerance: float = 5e-5     #: how far E_D may stand outside E_A and E_A still "contain" it
    interference_tolerance: float = 1e-4    #: penetration beyond which it is interference
    exact_normal: bool = False              #: paper's reading: exact deformed normal instead of mu = -w'/r
    conjugate_tolerance: float = 1e-6       #: how close to the CS boundary an envelope point is "on" it (contact)
    kinematics: str | None = None           #: "paper" or "exact"; None: the wave generator's default


@dataclass(frozen=True)
class Design:
    name: str
    drive: Drive
    wave_generator: object          #: the spec of a strainwave.drive.generators module (its ``type``)
    tooth: object                   #: the tooth family's parameters (strainwave.geometry.families)
    analysis: AnalysisSettings = field(default_factory=AnalysisSettings)
    warnings: tuple = ()
    modification: Modification = field(default_factory=Modification)   #: [modification] (as built)
    errors: Errors = field(default_factory=Errors)                     #: [errors] (as built)
    load: LoadSettings = field(default_factory=LoadSettings)           #: [load] (as built)
    face: Face = field(default_factory=Face)                           #: [drive] face width (coning)
    circular_spline: ProfilePoints | None = None   #: [circular_spline] imported CS; None: the envelope
    material: Material | None = None                #: [material] (the rim's bending stress)
    origin: str | None = None                       #: ``derived_from``: the design this one was made from

    @property
    def family(self):
        """The tooth family (:class:`strainwave.geometry.families.base.Family`)."""
        return family_of(self.tooth)

    @property
    def rack(self):
        """The rack's parameters where the FS is generated by a rack, else None."""
        return self.tooth if self.family.section == "rack" else None

    def with_tooth(self, **changes) -> "Design":
        return replace(self, tooth=replace(self.tooth, **changes))

    with_rack = with_tooth
