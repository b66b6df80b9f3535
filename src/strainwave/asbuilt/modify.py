"""The pair the as-built analysis meshes: the design's modified pair with the thickness errors on top.

The modifications themselves (CS root clearance, thickness allowances, tip relief) are applied by
:func:`strainwave.design.pipeline.evaluate` (:mod:`strainwave.meshing.modification`), so every figure,
check and export of the design uses them; here the ``[errors]`` thickness errors, negative
allowances, are added to them, and the FS outline is sampled for the solver. Lengths mm, angles rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from strainwave.meshing.circular_spline import CSWall
from strainwave.meshing.contact import FlankSamples, flank_samples
from strainwave.meshing.modification import BuiltPair, major_axis_clearances as clearances, modified_pair as built_pair


@dataclass(frozen=True)
class Pair:
    """The FS outline and CS wall as built, and what was done to them."""

    wall: CSWall
    tip_theta: float                #: polar angle of the CS tip corner (rad)
    half_pitch: float               #: pi / Z_G (rad)
    samples: FlankSamples           #: FS right flank and tip land, modified (tooth frame)
    fs: object                      #: the FS tooth as built (FSTooth)


def modified_pair(ev, spacing: float = 0.004) -> Pair:
    """The pair of ``ev`` (a :class:`strainwave.design.pipeline.Evaluation`) with the design's thickness errors."""
    d = ev.design
    dr, mod, err = d.drive, d.modification, d.errors
    half_pitch = math.pi / dr.circular_spline_teeth
    fs, wall, tip_theta = ev.fs, ev.wall, ev.cs_tip_theta
    # ``ev`` holds the pair its design's [modification] made (ev.ideal: the pair before it); rebuilt from
    # the ideal pair where thickness errors add to it or ``ev`` was evaluated unmodified.
    if err.fs_thickness or err.cs_thickness or (mod.any and ev.ideal is None):
        ideal = ev.ideal or BuiltPair(fs, wall, tip_theta, ev.figures["cs_root_radius_mm"], 0.0, 0.0, 0.0)
        built = built_pair(ideal.fs, ideal.wall, ideal.tip_theta, ideal.root_radius, dr, mod.root_clearance,
                           mod.fs_thickness_allowance - err.fs_thickness, mod.cs_thickness_allowance - err.cs_thickness,
                           mod.tip_relief, mod.tip_relief_height, key="errors")
        fs, wall, tip_theta = built.fs, built.wall, built.tip_theta
    samples = ev.samples if spacing == ev.accuracy.contact_spacing and fs is ev.fs else flank_samples(fs, spacing)
    return Pair(wall, tip_theta, half_pitch, samples, fs)


def major_axis_clearances(ev, pair: Pair) -> dict:
    """Radial clearances (mm) at the major axis, the cam error included: FS tip to CS root, CS tip to FS root."""
    d = ev.design
    return clearances(pair.fs, pair.wall, d.drive, d.drive.max_radial_deformation + d.errors.cam_amplitude)
