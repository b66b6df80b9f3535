"""Compact plot data of one evaluation for the browser's live plots (lists of rounded numbers).

Every array is taken from the evaluation itself (the same rows as the CSV profiles and the report's
figures, :mod:`strainwave.outputs.exports_csv`, :mod:`strainwave.outputs.plots`), only thinned and
rounded: coordinates to 1e-6 mm, clearances and gaps to 1e-4 um. Frames and angles as in
docs/readings.md ("Frames and senses"): the CS frame g has its origin at the CS centre and y along
the CS space's axis; polar angles run from y towards x. The page places the FS tooth itself from the
motion states sent here: P_g = Rot(Phi) p_r + o (:mod:`strainwave.drive.kinematics`).
"""

from __future__ import annotations

import math

import numpy as np

from strainwave.outputs.exports_csv import cs_points
from strainwave.outputs.figure_common import PART_COLOURS

#: Sample spacing (mm) of the CS space sent to the page: about 30 nm of chord error on the example's
#: smallest radius (the 0.15 mm rounds, s^2 / 8R), far below a pixel of any view but the closest zoom.
#: The FS tooth is sent as the clearance analysis samples it (``Accuracy.contact_spacing``, 4 um).
PROFILE_SPACING = 0.006
#: Wave-generator angles (deg) at which the FS tooth's pose is sent.
POSE_STEP_DEG = 1.0
UM = 1e3


def _xy(points, digits: int = 6) -> list:
    """(n, 2) points as [x0, y0, x1, y1, ...] rounded to ``digits`` decimals."""
    return np.round(np.asarray(points, dtype=float).ravel(), digits).tolist()


def _round(values, digits: int) -> list:
    a = np.round(np.asarray(values, dtype=float), digits)
    return [None if not math.isfinite(v) else v for v in a.tolist()]


def fs_rows(samples) -> list:
    """The FS tooth outline (tooth frame r) by part, left root to right root: the points the clearance
    analysis samples the right flank and half the tip land at (ev.samples, ``contact_spacing`` apart),
    each part closed with its neighbour's first point, and their mirror for the left half."""
    pts, part = samples.points, samples.part
    right = []
    for k, name in enumerate(samples.names):
        p = pts[part == k]
        if k == len(samples.names) - 1:             # the tip land, from the tip corner to the axis
            p = np.concatenate([pts[samples.corner_index:samples.corner_index + 1], p])
        elif k + 1 < len(samples.names) - 1:        # a flank part ends where the next one starts
            p = np.concatenate([p, pts[part == k + 1][:1]])
        right.append((p, name))
    mirror = np.array([-1.0, 1.0])
    *flank, (land, land_name) = right
    rows = [(p * mirror, name) for p, name in flank]
    rows.append((np.concatenate([land * mirror, land[::-1][1:]]), land_name))
    rows += [(p[::-1], name) for p, name in reversed(flank)]
    return rows


def teeth(ev) -> dict:
    """The CS space (frame g) and the FS tooth (tooth frame r) by part, with its poses over [0, 90] deg."""
    phi = np.radians(np.arange(0.0, 90.0 + POSE_STEP_DEG / 2, POSE_STEP_DEG))
    st = ev.motion.state(phi)
    d = ev.design.drive
    return {
        "cs": [{"part": name, "xy": _xy(p)} for p, _n, name in cs_points(ev, PROFILE_SPACING)],
        "fs": [{"part": name, "xy": _xy(p)} for p, name in fs_rows(ev.samples)],
        "poses": {"phi_deg": _round(np.degrees(phi), 4), "turn": _round(st.turn, 12),
                  "x": _round(st.origin[:, 0], 7), "y": _round(st.origin[:, 1], 7)},
        "space_angle": 2 * math.pi / d.circular_spline_teeth,
        "circles": {"r_aG": d.cs_tip_radius, "r_G": d.cs_pitch_radius, "r_root": float(ev.wall.radius(0.0))},
        "colours": PART_COLOURS,
    }


def clearance(ev) -> dict:
    """Clearance (um) of the tooth and of each flank over the quarter wave, contact intervals (deg)."""
    mesh = ev.meshing
    start = mesh.meshing_start
    return {"phi_deg": _round(np.degrees(mesh.phi), 4), "tooth": _round(mesh.clearance * UM, 4),
            "right": _round(mesh.right.clearance * UM, 4), "left": _round(mesh.left.clearance * UM, 4),
            "intervals_deg": [[math.degrees(a), math.degrees(b)] for a, b in mesh.contact_intervals],
            "meshing_start_deg": math.degrees(start) if math.isfinite(start) else None,
            "tolerance_um": ev.design.analysis.near_contact_tolerance * UM}


def gap(ev) -> dict:
    """The double envelopes' signed normal gap E_A - E_D (um) against R (mm), with the limits."""
    g = ev.gap
    a = ev.design.analysis
    if g.theta.size == 0:
        return {"R": [], "gap_um": [], "limit_um": None, "containment_um": None}
    return {"R": _round(0.5 * (g.radius_a + g.radius_d), 6), "gap_um": _round(g.distance * UM, 4),
            "limit_um": a.gap_limit_modules * ev.design.drive.module * UM,
            "containment_um": a.containment_tolerance * UM, "r_aG": ev.design.drive.cs_tip_radius}


def wave_generator(ev, step_deg: float = 2.0) -> dict:
    """w, v (mm) and the tooth axis's tilt mu (arcmin) of the neutral curve over one turn, in the
    design's kinematic reading (``[analysis] kinematics``: the paper's small-displacement form or the
    exact curve, :meth:`strainwave.drive.kinematics.HarmonicMotion.wave`)."""
    motion = ev.motion
    phi = np.radians(np.arange(0.0, 360.0 + step_deg / 2, step_deg))
    shape = motion.wave(phi)
    wg = ev.design.wave_generator
    return {"phi_deg": _round(np.degrees(phi), 3), "w": _round(shape.w, 7), "v": _round(shape.v, 7),
            "mu_arcmin": _round(np.degrees(shape.mu) * 60, 5), "kinematics": motion.kinematics,
            "beta_deg": round(math.degrees(wg.beta), 6) if wg.type == "four-force" and hasattr(wg, "beta") else None}


def plot_data(ev) -> dict:
    return {"teeth": teeth(ev), "clearance": clearance(ev), "gap": gap(ev), "wave": wave_generator(ev)}
