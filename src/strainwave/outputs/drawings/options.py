"""The drawing and cutter settings and the drawable parts, apart from the geometry that uses them.

No equations: the command line's help shows these defaults, and reading them here keeps NumPy and the
whole method out of `strainwave --help` (see benchmarks/bench_startup.py).
"""

from __future__ import annotations

from dataclasses import dataclass

PARTS = ("fs", "cs", "rack", "hob-axial", "cutter")


@dataclass(frozen=True)
class DrawingOptions:
    """How generated profiles become chords, and what the drawings show."""

    chord_tolerance: float = 0.5e-3     #: largest distance (mm) of the computed profile from its chords
    probes: int = 32                    #: points per chord at which the deviation is measured
    rack_pitches: int = 5               #: rack (and hob axial) teeth drawn
    dimensions: bool = True             #: dimension the rack and the hob axial section


@dataclass(frozen=True)
class CutterOptions:
    """The pinion-type shaper cutter and the grids of its envelopes."""

    teeth: int = 60                 #: z_c
    roll_pitches: float = 4.0       #: cutter pitches rolled each way from the centred position
    phi_count: int = 2401           #: motion samples of each envelope grid
    u_spacing: float = 0.002        #: mm between profile rows of each envelope grid
    theta_count: int = 8192         #: polar samples when assembling a boundary
