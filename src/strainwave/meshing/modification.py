"""The pair as built: the ideal CS wall and FS tooth with the design's ``[modification]`` applied.

The ideal CS is the envelope of the FS tooth (:mod:`strainwave.meshing.circular_spline`): zero
backlash, the FS tip touching the CS root at the major axis. The modifications (docs/asbuilt.md):

* **CS root clearance** c_r: the wall moved radially outwards by ``c_r s(R)``, with s = 1 on the root
  zone (within ROOT_ZONE_MODULES m of the root radius, where the FS tip forms the CS root) falling
  to 0 along a C2 smoothstep over RAMP_MODULES m below it (each piece resampled, 257 points).
  R + c_r s(R) increases with R, so the wall stays a graph over theta, the root radius grows by
  exactly c_r and the working flank below the ramp is untouched.
* **CS thinning** t_cs on the pitch circle r_G: each wall of the space turned about the CS centre by
  eps_cs = t_cs / (2 r_G) away from the space axis, R'(theta) = R(|theta| - eps_cs) (the root
  between the two turned walls is the flat continuation R(0)).
* **FS thinning and tip relief**: :mod:`strainwave.geometry.modification`.

:func:`modified_pair` returns the pair every figure, check and export of a modified design uses;
:func:`major_axis_clearances` the radial clearances at the major axis. Lengths mm, angles rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from strainwave.errors import DesignError
from strainwave.geometry.modification import modified_fs
from strainwave.meshing.circular_spline import CSWall, WallPiece
from strainwave.meshing.hermite import Hermite
from strainwave.meshing.conjugate import ROOT_ZONE_MODULES

#: Radial length (modules) over which the root clearance fades out below the root zone.
RAMP_MODULES = 0.05


@dataclass(frozen=True)
class BuiltPair:
    """The FS tooth and CS wall as built, and the turns and deepening that made them."""

    fs: object                 #: :class:`strainwave.geometry.generation.FSTooth`, modified
    wall: CSWall
    tip_theta: float           #: polar angle of the CS tip corner (rad)
    root_radius: float         #: CS root radius as built (mm)
    cs_thinning: float         #: eps_cs (rad), each CS wall turned by it
    fs_thinning: float         #: eps_fs (rad), each FS flank turned by it
    root_depth: float          #: c_r (mm), CS root deepening


def _smoothstep(x):
    """C2 step 0 -> 1 on [0, 1] and its derivative (so the deepened wall keeps the wall's smoothness)."""
    x = np.clip(x, 0.0, 1.0)
    return x**3 * (10 - 15 * x + 6 * x * x), 30 * x * x * (1 - x) ** 2


def transform_wall(wall: CSWall, shift: float, depth: float, root_radius: float, band: float,
                   ramp: float) -> CSWall:
    """The wall turned by ``shift`` (rad) away from the space axis and its root deepened by ``depth``."""
    def radial(R):
        s, ds = _smoothstep((R - (root_radius - band - ramp)) / ramp)
        return R + depth * s, 1.0 + depth * ds / ramp

    pieces = []
    if shift > 0:
        r0 = float(radial(wall.radius(0.0))[0])
        pieces.append(WallPiece("CS root (thinned CS)", 0.0, shift, Hermite(np.array([0.0, shift]),
                                np.array([r0, r0]), np.zeros(2)), np.array([0.0, shift]), np.zeros(2)))
    for p in wall.pieces:
        if depth:
            h = p.radius
            t = np.union1d(h.x[(h.x > p.theta_start) & (h.x < p.theta_end)],
                           np.linspace(p.theta_start, p.theta_end, 257))
            y, dy = radial(h(t))
            curve = Hermite(t + shift, y, dy * h(t, 1))
        else:
            curve = Hermite.__new__(Hermite)
            curve.x, curve.c = p.radius.x + shift, p.radius.c
        pieces.append(WallPiece(p.source, p.theta_start + shift, p.theta_end + shift, curve,
                                p.phi_theta + shift, p.phi_values))
    return CSWall(tuple(pieces), wall.tip_radius, wall.overhang, wall.largest_jump)


def modified_pair(fs, wall: CSWall, tip_theta: float, root_radius: float, drive, root_clearance: float,
                  fs_thinning_mm: float, cs_thinning_mm: float, tip_relief: float = 0.0,
                  tip_relief_height: float | None = None, key: str = "modification") -> BuiltPair:
    """The ideal pair (``fs``, ``wall`` with its tip angle and root radius) as built.

    ``fs_thinning_mm`` / ``cs_thinning_mm`` are arc lengths on r2 / r_G (a thickness allowance minus a
    thickness error; negative thickens). ``key`` names the design-file section blamed for a pointed tooth.
    """
    eps_cs = cs_thinning_mm / (2 * drive.cs_pitch_radius)
    eps_fs = fs_thinning_mm / (2 * drive.fs_pitch_radius)
    if eps_cs or root_clearance:
        wall = transform_wall(wall, eps_cs, root_clearance, root_radius, ROOT_ZONE_MODULES * drive.module,
                              RAMP_MODULES * drive.module)
        tip_theta = tip_theta + eps_cs if root_clearance == 0 else wall.theta_at_radius(drive.cs_tip_radius)
    if tip_theta >= math.pi / drive.circular_spline_teeth:
        raise DesignError(f"{key}.cs_thickness_allowance", "the thinned CS tooth has no tip land left")
    height = tip_relief_height if tip_relief_height is not None else drive.working_depth / 4
    fs = modified_fs(fs, eps_fs, tip_relief, height)
    return BuiltPair(fs, wall, tip_theta, root_radius + root_clearance, eps_cs, eps_fs, root_clearance)


def major_axis_clearances(fs, wall: CSWall, drive, w0: float) -> dict:
    """Radial clearances (mm) at the major axis, the FS on the deformed neutral curve's vertex r + w0
    with its axis radial: FS tip to CS root, and CS tip circle to FS root."""
    return {"root_clearance_mm": float(wall.radius(0.0)) - (fs.tip_radius + w0),
            "tip_clearance_mm": drive.cs_tip_radius - (fs.root_radius + w0)}
