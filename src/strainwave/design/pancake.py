"""Pancake drives: the dynamic spline (Z_D = Z_R) evaluated as the mating spline of the FS.

A pancake drive has two rigid internal splines side by side around one FS: the circular spline (Z_G
teeth, fixed) and the dynamic spline (DS, Z_D = Z_R teeth, the output). The DS turns with the FS, so in
the DS frame the FS tooth moves by the harmonic motion of Eq. 4 with Z_R / Z_D = 1 (gamma = v / r in the
paper's reading, psi - phi in the exact one; the tooth axis tilts as for the CS). Its profile is the
envelope of the FS tooth under that motion (Eq. 5), and every stage, check, figure and export of the
CS applies to it unchanged with Z_G replaced by Z_D (:func:`dynamic_spline_design`). Radially the DS is
placed as the CS: its reference circle is the CS's r_G = m Z_G / 2, which the FS pitch point reaches at
the major axis, and its tip circle r_G - h_n / 2; the reduction ratio stays the CS stage's.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from strainwave.design.model import Design, Drive
from strainwave.errors import DesignError


@dataclass(frozen=True)
class DynamicSplineDrive(Drive):
    """The drive seen from its dynamic spline: ``circular_spline_teeth`` is Z_D = Z_R, and the radii and
    the ratio are those of the CS stage with ``cs_teeth`` = Z_G."""

    cs_teeth: int = 0               #: Z_G of the drive's circular spline
    mating_spline = "DS"

    @property
    def stage_teeth(self) -> int:
        """The CS's Z_G: the DS reference circle is the CS's r_G, the ratio and the nominal w_0 the CS
        stage's."""
        return self.cs_teeth

    @property
    def wg_turns_against_mating_spline_per_output_turn(self) -> float:
        """Z_G / (Z_G - Z_R) = ratio + 1 (131 on the paper's drive): the output is the DS, locked to the
        FS tooth for tooth (Z_D = Z_R), so omega_D = omega_R and the generator turns against it at
        omega_WG - omega_D = omega_WG Z_G / Z_R; the DS mesh sees one generator turn more per output
        turn than the CS mesh, the turn of the output itself."""
        return self.cs_teeth / (self.cs_teeth - self.flexspline_teeth)


def dynamic_spline_design(design: Design, option: str = "drive.dynamic_spline") -> Design:
    """The design whose mating spline is the dynamic spline (Z_D = Z_R) of ``design``'s drive; a drive
    without one (not a pancake drive) is a DesignError naming ``option`` (what asked for the DS)."""
    d = design.drive
    if not d.dynamic_spline:
        raise DesignError(option, "dynamic needs a pancake drive: the design has no dynamic spline "
                                  "(set drive.dynamic_spline = true)")
    if isinstance(d, DynamicSplineDrive):
        return design
    fields = {name: getattr(d, name) for name in d.__dataclass_fields__}
    drive = DynamicSplineDrive(**{**fields, "circular_spline_teeth": d.flexspline_teeth},
                               cs_teeth=d.circular_spline_teeth)
    return replace(design, name=f"{design.name} dynamic spline (Z_D = Z_R = {d.flexspline_teeth})", drive=drive)
