"""Modifications of the ideal pair, as exact transformations of the CS wall and the FS outline.

The ideal CS is the envelope of the FS tooth (:mod:`strainwave.meshing.circular_spline`): zero
backlash, the FS tip touching the CS root at the major axis. A drive as built departs from it by
(design file ``[modification]`` plus the thickness errors of ``[errors]``, docs/asbuilt.md):

* **CS root clearance** c_r: the wall moved radially outwards by ``c_r s(R)``, with s = 1 on the root
  zone (within ROOT_ZONE_MODULES m of the root radius, where the FS tip forms the CS root) falling
  to 0 along a C2 smoothstep over RAMP_MODULES m below it (the wall resampled, 257 points a piece). R + c_r s(R) increases with R, so the wall
  stays a graph over theta and the working flank below the ramp is untouched.
* **CS thinning** t_cs on the pitch circle r_G: each wall of the space turned about the CS centre by
  eps_cs = t_cs / (2 r_G) away from the space axis, R'(theta) = R(|theta| - eps_cs) (the root
  between the two turned walls is the flat continuation R(0)).
* **FS thinning** t_fs on the FS pitch circle r2: the flank turned about the FS centre (0, -r) by
  eps_fs = t_fs / (2 r2) towards the tooth axis; the tip land stays on its circle.
* **Tip relief** Delta over a height h: FS flank points within h of the tip circle moved inwards along
  their normal by Delta ((rho - (r_aR - h)) / h)^2, rho their distance from the FS centre.

All angles are radians, lengths mm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from strainwave.design.pipeline import ROOT_ZONE_MODULES
from strainwave.geometry.curves import rotate
from strainwave.meshing.circular_spline import CSWall, Hermite, WallPiece
from strainwave.meshing.contact import FlankSamples, flank_samples
from strainwave.errors import DesignError

#: Radial length (modules) over which the root clearance fades out below the root zone.
RAMP_MODULES = 0.05


@dataclass(frozen=True)
class Pair:
    """The FS outline and CS wall as built, and what was done to them."""

    wall: CSWall
    tip_theta: float                #: polar angle of the CS tip corner (rad)
    half_pitch: float               #: pi / Z_G (rad)
    samples: FlankSamples           #: FS right flank and tip land, modified (tooth frame)
    cs_thinning: float              #: eps_cs (rad), each CS wall turned by it
    fs_thinning: float              #: eps_fs (rad), each FS flank turned by it
    root_depth: float               #: c_r (mm), CS root deepening
    root_radius: float              #: CS root radius as built (mm)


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


def transform_flank(samples: FlankSamples, neutral_radius: float, tip_radius: float, thinning: float,
                    relief: float, relief_height: float) -> FlankSamples:
    """The FS right flank turned by ``thinning`` (rad) towards the axis, then tip-relieved (see module doc)."""
    centre = np.array([0.0, -neutral_radius])
    land = samples.part == len(samples.names) - 1
    flank = rotate(samples.points[~land] - centre, -thinning)
    if relief:
        # Normals from the polyline's central differences, turned out of the tooth (towards +x).
        tangent = np.gradient(flank, axis=0)
        normal = np.stack([tangent[:, 1], -tangent[:, 0]], axis=-1)
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        rho = np.hypot(flank[:, 0], flank[:, 1])
        x = (rho - (tip_radius - relief_height)) / relief_height
        flank = flank - (relief * np.clip(x, 0.0, None) ** 2)[:, None] * normal
    corner = flank[-1]
    # The tip land: its own circle about the FS centre, from the corner's polar angle to the tooth axis.
    a_corner = math.atan2(corner[0], corner[1])
    if a_corner <= 0:
        raise DesignError("modification.fs_thickness_allowance",
                          "the thinned or relieved FS tooth has no tip land left (pointed tooth)")
    n_land = int(np.count_nonzero(land))
    a = np.linspace(a_corner, 0.0, n_land + 1)[1:]
    tip = np.stack([tip_radius * np.sin(a), tip_radius * np.cos(a)], axis=-1)
    points = np.concatenate([flank, tip]) + centre
    return FlankSamples(points, samples.part, samples.names, samples.corner_index)


def modified_pair(ev, spacing: float = 0.004) -> Pair:
    """The pair of ``ev`` (a :class:`strainwave.design.pipeline.Evaluation`) as the design file builds it."""
    d = ev.design
    dr, mod, err = d.drive, d.modification, d.errors
    eps_cs = (mod.cs_thickness_allowance - err.cs_thickness) / (2 * dr.cs_pitch_radius)
    eps_fs = (mod.fs_thickness_allowance - err.fs_thickness) / (2 * dr.fs_pitch_radius)
    root = float(ev.figures["cs_root_radius_mm"])
    half_pitch = math.pi / dr.circular_spline_teeth
    wall = ev.wall
    if eps_cs or mod.root_clearance:
        wall = transform_wall(wall, eps_cs, mod.root_clearance, root, ROOT_ZONE_MODULES * dr.module,
                              RAMP_MODULES * dr.module)
    tip_theta = ev.cs_tip_theta + eps_cs if mod.root_clearance == 0 else wall.theta_at_radius(dr.cs_tip_radius)
    if tip_theta >= half_pitch:
        raise DesignError("modification.cs_thickness_allowance", "the thinned CS tooth has no tip land left")
    samples = ev.samples if spacing == ev.accuracy.contact_spacing else flank_samples(ev.fs, spacing)
    tip_r = ev.fs.tip_land.radius
    if eps_fs or mod.tip_relief:
        height = mod.tip_relief_height if mod.tip_relief_height is not None else dr.working_depth / 4
        samples = transform_flank(samples, dr.neutral_radius, tip_r, eps_fs, mod.tip_relief, height)
    return Pair(wall, tip_theta, half_pitch, samples, eps_cs, eps_fs, mod.root_clearance,
                root + mod.root_clearance)


def major_axis_clearances(ev, pair: Pair) -> dict:
    """Radial clearances (mm) at the major axis: FS tip to CS root and CS tip to FS root.

    The FS at phi = 0 sits on the deformed neutral curve r + w_0 + (cam error), its axis radial.
    """
    d = ev.design
    w0 = d.drive.max_radial_deformation + d.errors.cam_amplitude
    base = d.drive.neutral_radius + w0
    fs_tip = base + float(np.max(pair.samples.points[:, 1]))
    fs_root = base + float(pair.samples.points[0, 1])
    return {"root_clearance_mm": float(pair.wall.radius(0.0)) - fs_tip,
            "tip_clearance_mm": d.drive.cs_tip_radius - fs_root}
