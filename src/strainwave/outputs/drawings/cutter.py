"""The pinion-type shaper cutter of the CS and the CS regenerated from it (the round trip).

Frame c: origin at the cutter centre, +y along the axis of cutter tooth 0. See :func:`shaper_cutter`
for how the cutter is found (circle inversion of the CS positions' inner boundary) and
:func:`regenerate` for the round trip.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from strainwave.drive.kinematics import GearPairMotion
from strainwave.errors import DesignError, GeometryError
from strainwave.geometry.curves import Line, sample_count
from strainwave.meshing.circular_spline import CSWall, assemble_wall, candidates
from strainwave.meshing.envelope import Branch, corner_path, envelope
from strainwave.outputs.drawings.options import CutterOptions
from strainwave.outputs.drawings.outlines import (EvenRadius, InvertedRadius, PartOutline, Piece, PolarSegment,
                                                  cs_tip_land, cs_wall_segments)

@dataclass(frozen=True)
class ShaperCutter:
    """A shaper cutter in its frame c (origin at the cutter centre, +y along the axis of tooth 0).

    ``segments`` is the right half of tooth 0 from the tooth axis (theta = 0, the tip) to the axis of
    the space that follows (theta = pi / z_c, the root) as :class:`PolarSegment` pieces with normals out
    of the cutter (and a :class:`Line` across each step between them, ``largest_step``); ``boundary`` is
    the circle-inverted :class:`CSWall` they come from (see :func:`shaper_cutter`).
    """

    teeth: int
    module: float
    gear_teeth: int
    pitch_radius: float
    center_distance: float
    segments: tuple
    boundary: CSWall
    largest_step: float = 0.0      #: largest step (mm) bridged by a straight span (:func:`_bridged`)
    spline: str = "CS"             #: what it cuts: "CS", or "DS" for a pancake's dynamic spline

    @property
    def tip_radius(self) -> float:
        return float(self.segments[0].radius(0.0))

    @property
    def root_radius(self) -> float:
        return float(self.segments[-1].radius(self.segments[-1].u_end))


def cutter_motion(gear_teeth: int, cutter_teeth: int, module: float) -> GearPairMotion:
    """The CS frame g moving in the cutter frame c; the motion parameter is the CS's turn psi.

    The shaping motion is the internal gear pair: the cutter (pitch radius m z_c / 2) rolls inside the
    CS pitch circle (m Z_G / 2), centre distance a = m (Z_G - z_c) / 2, the CS turning by
    (z_c / Z_G) times the cutter's turn. :class:`GearPairMotion` (a, z_c / Z_G) places the cutter frame
    in the CS frame; seen from the cutter, the CS centre is at distance a on the cutter's -y axis and
    the CS turns relative to it by psi minus the cutter's turn (Z_G / z_c) psi -- the same class with
    centre distance -a and ratio Z_G / z_c. In the centred position psi = 0 the CS space 0 sits on the
    cutter's tooth 0 (both along +y) and the two pitch circles touch at (0, m z_c / 2).
    """
    return GearPairMotion(-module * (gear_teeth - cutter_teeth) / 2.0, gear_teeth / cutter_teeth)


def shaping_motion(gear_teeth: int, cutter_teeth: int, module: float) -> GearPairMotion:
    """The cutter frame c moving in the CS frame g (motion parameter: the cutter's turn)."""
    return GearPairMotion(module * (gear_teeth - cutter_teeth) / 2.0, cutter_teeth / gear_teeth)


def _kink_paths(segments, motion, phi, closing=None) -> list[Branch]:
    """Paths of every joint of consecutive ``segments`` (and of ``closing``'s start after the last).

    A joint where the profile turns is a sharp corner whose path bounds the swept region like an
    envelope; a smooth joint's path lies inside it and does no harm.
    """
    ends = list(segments) + ([closing] if closing is not None else [])
    out = []
    for s, t in zip(ends[:-1], ends[1:]):
        p = s.point(s.u_end)
        normals = (s.normal(s.u_end), t.normal(t.u_start))
        if np.linalg.norm(normals[0] + normals[1]) < 1e-9:
            continue
        out.append(corner_path(tuple(p), normals, motion, phi, source=f"{s.name} | {t.name}"))
    return out


def _envelopes(segments, motion, phi, u_spacing, closing=None) -> list[Branch]:
    """Envelopes of ``segments`` (and ``closing``) and the paths of their joints.

    The first segment is a land on the profile's symmetry axis (theta = 0); it is enveloped across the
    axis so that the envelopes reach the mating part's axis from both sides.
    """
    first = segments[0]
    if isinstance(first.radius, EvenRadius):
        segments = [replace(first, u_start=-first.u_end)] + list(segments[1:])
    out = []
    for seg in list(segments) + ([closing] if closing is not None else []):
        n_u = sample_count(seg, u_spacing, minimum=8)
        out += envelope(seg, motion, phi, n_u)
    return out + _kink_paths(segments, motion, phi, closing)


def _invert(branch: Branch, rho0: float) -> Branch:
    """Inversion in the circle of radius rho0: R -> rho0^2 / R at the same polar angle.

    It turns the inner boundary of a family of curves (the least R on each ray, which a cutter is)
    into the outer boundary that :func:`assemble_wall` finds. Tangents are reflected in the line
    normal to the radius (the inversion is anti-conformal), which keeps dR/dtheta exact.
    """
    p = branch.point
    r2 = np.sum(p * p, axis=-1, keepdims=True)
    e_r = p / np.sqrt(r2)

    def reflect(v):
        return v - 2.0 * np.sum(v * e_r, axis=-1, keepdims=True) * e_r

    return Branch(branch.source, branch.u, branch.phi, p * rho0**2 / r2, reflect(branch.tangent),
                  reflect(branch.normal))


def _phi_grid(cutter_teeth: int, gear_teeth: int, options: CutterOptions, cs_turn: bool) -> np.ndarray:
    span = options.roll_pitches * 2 * math.pi / cutter_teeth
    if cs_turn:
        span *= cutter_teeth / gear_teeth
    return np.linspace(-span, span, options.phi_count)


def shaper_cutter(wall: CSWall, tip_theta: float, gear_teeth: int, module: float,
                  options: CutterOptions = CutterOptions(), spline: str = "CS") -> ShaperCutter:
    """The shaper cutter with ``options.teeth`` teeth that generates the CS space wall ``wall``
    (``spline`` names what it cuts in its segments and title: "DS" for a pancake's dynamic spline).

    The cutter is what the CS never occupies as it rolls against it (:func:`cutter_motion`): on each
    ray from the cutter centre its outline is the nearest point of any CS position. That inner
    boundary is made of the envelopes of the CS wall pieces (theta in [0, tip_theta], the space's root
    land continued across its axis), of the CS tip land, and the paths of the wall's kinks and of the
    CS tip corner. Inverting them in the cutter's pitch circle turns the nearest into the farthest, so
    :func:`strainwave.meshing.circular_spline.assemble_wall` assembles it exactly (crossings solved, pieces
    named); :class:`InvertedRadius` turns each piece back. The CS material is outside the wall, so the
    envelope normals point into the cutter and the cutter's outward normal is their opposite; its
    material is inside (smaller R).
    """
    z = options.teeth
    if not 2 < z < gear_teeth:
        raise DesignError("cutter_teeth", f"must lie between 3 and Z_G - 1 = {gear_teeth - 1}, got {z}")
    rho0 = module * z / 2.0
    wall_segs = cs_wall_segments(wall, tip_theta, spline)
    # The whole tip land, not its half up to the CS tooth axis: it forms the cutter's root across the
    # cutter space axis, and a half land whose image stops short of that axis hands the last sliver
    # of the outline to the CS tip corner's path (a radial step there on a thin-tipped CS).
    land = cs_tip_land(wall.tip_radius, tip_theta, gear_teeth, spline)
    motion = cutter_motion(gear_teeth, z, module)
    phi = _phi_grid(z, gear_teeth, options, cs_turn=True)
    branches = _envelopes(wall_segs, motion, phi, options.u_spacing, closing=land)
    inverse = assemble_wall(candidates([_invert(b, rho0) for b in branches]), rho0, math.pi / z, options.theta_count)
    segs = []
    for p in inverse.pieces:
        radius = InvertedRadius(p.radius, rho0)
        segs.append(PolarSegment(f"cutter ({p.source})", EvenRadius(radius) if p.theta_start == 0.0 else radius,
                                 p.theta_start, p.theta_end, False))
    if abs(segs[-1].u_end - math.pi / z) > 1e-12:
        raise GeometryError("the cutter outline does not reach the axis of its space")
    try:
        segs, step = _bridged(segs)
    except GeometryError as e:
        raise DesignError("cutter_teeth", f"{e}: a cutter of {z} teeth (pitch radius {rho0:.4f} mm) does not "
                          "follow this CS wall; give it more teeth") from None
    return ShaperCutter(z, module, gear_teeth, rho0, module * (gear_teeth - z) / 2.0, tuple(segs), inverse, step,
                        spline)


#: Steps (mm) in the cutter's assembled outline below this are rounding, and join as they are.
STEP_JOINED = 1e-9
#: The largest step (mm) bridged by a straight span: the default drawing chord tolerance.
STEP_BRIDGED = 5e-4


def _bridged(segs: list) -> tuple[list, float]:
    """``segs`` with a straight span across each step between consecutive pieces, and the largest step.

    Where the envelope that wins on one side of a ray ends abruptly (a branch ending at a fold or at
    the rolling range), the nearest-point boundary jumps to the next envelope (CSWall.largest_jump):
    tens of nanometres on some drives, where the true outline is some envelope sliver between them.
    A straight span across is within the drawing's chord tolerance of it; the round trip
    (:func:`regenerate`) checks the cutter so drawn. A larger step is an error.
    """
    out, largest = [segs[0]], 0.0
    for seg in segs[1:]:
        prev = out[-1]
        a, b = prev.point(prev.u_end), seg.point(seg.u_start)
        gap = float(np.linalg.norm(b - a))
        if gap > STEP_BRIDGED:
            raise GeometryError(f"the cutter outline steps by {gap * 1e3:.3f} um at R {float(np.hypot(*a)):.4f} mm "
                                f"between {prev.name} and {seg.name}, more than the {STEP_BRIDGED * 1e3:g} um "
                                "a straight span may bridge")
        if gap > STEP_JOINED:
            # Out of the cutter: the normal on the same side of the direction of travel as the piece
            # before's (Line's normal_sign +1 is the direction turned counter-clockwise).
            t, n = prev.tangent(prev.u_end), prev.normal(prev.u_end)
            side = 1.0 if t[0] * n[1] - t[1] * n[0] > 0 else -1.0
            out.append(Line(f"cutter step ({prev.name} | {seg.name})", tuple(a), tuple((b - a) / gap), gap, side))
            largest = max(largest, gap)
        out.append(seg)
    return out, largest


def cutter_outline(cutter: ShaperCutter) -> PartOutline:
    """All cutter teeth: per tooth, left half space axis to tip, right half tip to space axis."""
    pieces = tuple(Piece(s, "left", mirror=True, reverse=True) for s in reversed(cutter.segments))
    pieces += tuple(Piece(s, "right") for s in cutter.segments)
    return PartOutline("cutter", f"{cutter.spline} shaper cutter, {cutter.teeth} teeth, m = {cutter.module}",
                       "origin cutter centre, +y along tooth 0's axis, tooth k at k 360/z_c deg towards +x", pieces,
                       cutter.teeth, True, turn=2 * math.pi / cutter.teeth, pitch_radius=cutter.pitch_radius)


@dataclass(frozen=True)
class RoundTrip:
    """The CS regenerated from the cutter against the designed one.

    ``deviation`` (mm) is the largest normal distance between the two walls on the working flank, R in
    ``flank_range`` (positive: the regenerated CS has less material), at radius ``radius_at``;
    ``wall_deviation`` / ``wall_radius_at`` the same over the whole wall from the space's root centre to
    the tip corner, root zone included.
    """

    regenerated: CSWall
    deviation: float
    radius_at: float
    flank_range: tuple
    wall_deviation: float
    wall_radius_at: float


def regenerate(cutter: ShaperCutter, wall: CSWall, tip_theta: float, options: CutterOptions = CutterOptions(),
               root_zone: float = 0.01, samples: int = 8001) -> RoundTrip:
    """Generate the CS back from ``cutter`` (:func:`shaping_motion`) and compare it with ``wall``.

    The regenerated space wall is the outer boundary of the region the cutter sweeps (the envelopes of
    its pieces and the paths of its kinks), assembled like the designed wall. The working flank is the
    CS tooth flank from the tip corner (r_aG) up to ``root_zone`` modules short of the CS root radius:
    the root zone, where the FS tip land and tip corner meet the CS at the major axis, carries no load,
    and a groove the FS tip corner cuts there (a micrometre deep) is more than a small cutter's tip can
    follow; its deviation is reported apart.
    """
    motion = shaping_motion(cutter.gear_teeth, cutter.teeth, cutter.module)
    phi = _phi_grid(cutter.teeth, cutter.gear_teeth, options, cs_turn=False)
    branches = _envelopes(cutter.segments, motion, phi, options.u_spacing)
    regen = assemble_wall(candidates(branches), wall.tip_radius, math.pi / cutter.gear_teeth, options.theta_count)
    theta = np.linspace(0.0, tip_theta, samples)
    R, dR = wall.radius(theta), wall.radius(theta, 1)
    # A radial difference at fixed theta is a normal distance times R / |dP/dtheta|.
    dev = (regen.radius(theta) - R) * R / np.hypot(R, dR)
    r_top = float(R.max()) - root_zone * cutter.module
    flank = R <= r_top
    k_all = int(np.argmax(np.abs(dev)))
    k = int(np.flatnonzero(flank)[np.argmax(np.abs(dev[flank]))])
    return RoundTrip(regen, float(dev[k]), float(R[k]), (float(R[flank].min()), r_top),
                     float(dev[k_all]), float(R[k_all]))
