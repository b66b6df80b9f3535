"""What the figures, the report and the comparison call the spline the FS meshes with.

An evaluation's mating spline is the circular spline (CS, Z_G teeth) or, seen from a pancake drive's
dynamic spline (:mod:`strainwave.design.pancake`), the dynamic spline (DS, Z_D = Z_R teeth); every
stage computes both alike, so the outputs only have to name the right one. The drive says which
(``Drive.mating_spline``). No equations here.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SplineNames:
    """The mating spline's abbreviation ("CS"), its name ("circular spline") and its tooth count's symbol."""

    abbreviation: str
    name: str
    teeth_symbol: str
    #: The spline named in full in a sentence, e.g. "the circular spline (CS)".
    in_full: str


CIRCULAR = SplineNames("CS", "circular spline", "Z_G", "the circular spline (CS)")
DYNAMIC = SplineNames("DS", "dynamic spline", "Z_D", "the dynamic spline (DS) of this pancake drive")


def mating_names(drive) -> SplineNames:
    """The names of ``drive``'s mating spline: :data:`DYNAMIC` for a pancake's dynamic spline, else :data:`CIRCULAR`."""
    return DYNAMIC if drive.mating_spline == DYNAMIC.abbreviation else CIRCULAR


def dynamic_spline_note(drive) -> str | None:
    """The line a figure of a pancake's dynamic spline carries under its title (None for a CS): the
    figure's "DS" is placed radially as the CS, on r_G = m Z_G / 2 of the drive's circular spline (Z_G)."""
    if mating_names(drive) is not DYNAMIC:
        return None
    return (f"(this is the DS, the pancake drive's dynamic spline: Z_D = Z_R = {drive.circular_spline_teeth}, placed "
            f"on r_G = m Z_G / 2, Z_G = {drive.cs_teeth})")
