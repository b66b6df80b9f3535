"""One period of each exported part as exact segments in contour order (a :class:`PartOutline`).

Frames (lengths in mm; angles in rad inside, polar angles theta measured from +y towards +x as in the
rest of strainwave; every output is in the part's own frame, seen from +z):

* ``fs``: the undeformed flexspline in frame 2 -- origin at the FS centre, +y along the axis of
  tooth 0, tooth k turned by k 2 pi / Z_R towards +x. The right flank of a tooth is the one on its +x
  (increasing theta) side.
* ``cs``: the circular spline in frame g -- origin at the CS centre, +y along the axis of tooth *space*
  0, space k at k 2 pi / Z_G; the CS teeth lie between the spaces, their tip lands on r_aG. The right
  flank of a space is its wall on the +x side (the left flank of the CS tooth that follows).
* ``rack``: the basic rack = the hob's normal section, frame K (pitch line Y = 0, a tooth centred on
  X = 0, addendum at Y > 0); tooth k centred on X = k t.
* ``hob-axial``: the hob's axial section for lead angle lambda, frame K stretched along the pitch
  line: (X / cos lambda, Y). See :func:`hob_axial_outline` for the derivation.
* ``cutter``: the pinion-type shaper cutter of the CS (:mod:`strainwave.outputs.drawings.cutter`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from strainwave.errors import DesignError
from strainwave.geometry.curves import Arc, rotate
from strainwave.meshing.circular_spline import CSWall
from strainwave.outputs.spline_names import mating_names

#: Parts that can be exported, in the order ``--part all`` writes them.
@dataclass(frozen=True)
class EvenRadius:
    """R(|theta|): a polar profile continued across its symmetry axis theta = 0 (a root or tip land)."""

    radius: object

    def __call__(self, theta, derivative: int = 0):
        theta = np.asarray(theta, dtype=float)
        value = self.radius(np.abs(theta), derivative)
        return value * np.where(theta < 0, (-1.0) ** derivative, 1.0)


@dataclass(frozen=True)
class InvertedRadius:
    """rho0^2 / R_inv(theta): undoes the circle inversion that turns an inner boundary into an outer one."""

    radius: object
    rho0: float

    def __call__(self, theta, derivative: int = 0):
        r = self.radius(theta)
        if derivative == 0:
            return self.rho0**2 / r
        if derivative == 1:
            return -self.rho0**2 * self.radius(theta, 1) / r**2
        raise ValueError("only R and dR/dtheta are available")


@dataclass(frozen=True)
class PolarSegment:
    """A stretch of a polar profile R(theta) about the frame's origin as a segment (u = theta).

    ``radius(theta, derivative)`` is a spline (or :class:`EvenRadius` / :class:`InvertedRadius`);
    ``material_outside`` says on which side the part's material lies: True for the CS (material at
    larger R), False for the cutter. ``normal`` points out of the material.
    """

    name: str
    radius: object
    u_start: float
    u_end: float
    material_outside: bool

    def _frame(self, u):
        u = np.asarray(u, dtype=float)
        R, dR = self.radius(u), self.radius(u, 1)
        e_r = np.stack([np.sin(u), np.cos(u)], axis=-1)
        e_t = np.stack([np.cos(u), -np.sin(u)], axis=-1)
        return R, dR, e_r, e_t

    def point(self, u):
        R, _, e_r, _ = self._frame(u)
        return R[..., None] * e_r

    def tangent(self, u):
        R, dR, e_r, e_t = self._frame(u)
        t = dR[..., None] * e_r + R[..., None] * e_t
        sense = 1.0 if self.u_end >= self.u_start else -1.0
        return sense * t / np.linalg.norm(t, axis=-1, keepdims=True)

    def normal(self, u):
        # R e_r - R' e_theta is perpendicular to the tangent R' e_r + R e_theta and points away from
        # the centre.
        R, dR, e_r, e_t = self._frame(u)
        n = R[..., None] * e_r - dR[..., None] * e_t
        n /= np.linalg.norm(n, axis=-1, keepdims=True)
        return -n if self.material_outside else n

    def point_normal(self, u):
        return self.point(u), self.normal(u)


@dataclass(frozen=True)
class Piece:
    """One segment of an outline period: traversed from u_start to u_end, or the other way
    (``reverse``), and mirrored x -> -x first when ``mirror`` (a left flank is the right one mirrored).
    ``flank`` is ``"left"``, ``"right"`` or ``"tip"`` (a tip land centred on the period's axis)."""

    segment: object
    flank: str
    mirror: bool = False
    reverse: bool = False


@dataclass(frozen=True)
class PartOutline:
    """One period of a part's outline in its frame and how the periods repeat.

    Points of the pieces are shifted by ``shift`` (the FS flank is computed in its tooth frame r), then
    period k is turned by ``k * turn`` about the origin (gears) or moved by ``k * step`` along x (racks),
    for k in ``range(first, first + count)``. Finally x is multiplied by ``stretch`` (the hob's axial
    section; 1 elsewhere). ``pitch_radius`` / ``pitch_line`` give the reference circle or line.
    """

    part: str
    title: str
    frame: str
    pieces: tuple
    count: int
    closed: bool
    first: int = 0
    turn: float = 0.0
    step: float = 0.0
    shift: tuple = (0.0, 0.0)
    stretch: float = 1.0
    pitch_radius: float | None = None

    def place(self, points, normals, k: int):
        """Points and normals (None: points only) moved from the tooth frame to period k."""
        p = points + np.asarray(self.shift)
        n = np.zeros_like(p) + [0.0, 1.0] if normals is None else normals
        if self.turn:
            p, n = rotate(p, k * self.turn), rotate(n, k * self.turn)
        p = p + np.array([k * self.step, 0.0])
        if self.stretch != 1.0:
            # x' = s x: normals transform with the inverse transpose.
            p = p * [self.stretch, 1.0]
            n = n * [1.0 / self.stretch, 1.0]
            n = n / np.linalg.norm(n, axis=-1, keepdims=True)
        return p, n


def fs_outline(fs, teeth: int) -> PartOutline:
    """The undeformed FS of ``teeth`` teeth: per tooth, left flank root to tip, tip land, right flank
    tip to root."""
    pieces = [Piece(s, "left", mirror=True) for s in fs.flank]
    pieces.append(Piece(fs.tip_land, "tip", reverse=True))
    pieces += [Piece(s, "right", reverse=True) for s in reversed(fs.flank)]
    return PartOutline("fs", f"flexspline, {teeth} teeth, undeformed",
                       "origin FS centre, +y along tooth 0's axis, tooth k at k 360/Z_R deg towards +x",
                       tuple(pieces), teeth, True,
                       turn=2 * math.pi / teeth, shift=(0.0, fs.neutral_radius), pitch_radius=fs.pitch_radius)


def cs_wall_segments(wall: CSWall, tip_theta: float, spline: str = "CS") -> list[PolarSegment]:
    """The CS space's right wall from the space axis (theta = 0) to the CS tip corner, one segment per
    wall piece (so that every kink of the wall is a segment end); the first piece is continued across
    the space axis by symmetry. ``spline`` names the segments ("DS wall (FS involute)" on a pancake's
    dynamic spline)."""
    segs = []
    for p in wall.pieces:
        a, b = p.theta_start, min(p.theta_end, tip_theta)
        if b <= a:
            continue
        radius = EvenRadius(p.radius) if a == 0.0 else p.radius
        segs.append(PolarSegment(f"{spline} wall ({p.source})", radius, a, b, True))
    return segs


def cs_tip_land(tip_radius: float, tip_theta: float, teeth: int, spline: str = "CS") -> Arc:
    """The CS tooth's tip land on r_aG, from the right wall's tip corner to the next space's (Arc
    angles run from +x towards +y, so theta maps to pi/2 - theta). The CS material is outside it."""
    return Arc(f"{spline} tip land", (0.0, 0.0), tip_radius, math.pi / 2 - tip_theta,
               math.pi / 2 - (2 * math.pi / teeth - tip_theta), False)


def cs_outline(ev) -> PartOutline:
    """The CS: per space, left wall tip to root, right wall root to tip, then the next CS tooth's tip land."""
    z = ev.design.drive.circular_spline_teeth
    # A pancake drive's dynamic spline (design.pancake) is drawn as the CS, and named as itself.
    names = mating_names(ev.design.drive)
    segs = cs_wall_segments(ev.wall, ev.cs_tip_theta, names.abbreviation)
    pieces = [Piece(s, "left", mirror=True, reverse=True) for s in reversed(segs)]
    pieces += [Piece(s, "right") for s in segs]
    pieces.append(Piece(cs_tip_land(ev.wall.tip_radius, ev.cs_tip_theta, z, names.abbreviation), "tip"))
    return PartOutline("cs", f"{names.name}, {z} teeth",
                       f"origin {names.abbreviation} centre, +y along space 0's axis, space k at k 360/"
                       f"{names.teeth_symbol} deg towards +x",
                       tuple(pieces), z, True, turn=2 * math.pi / z,
                       pitch_radius=ev.design.drive.cs_pitch_radius)


def _rack_period(rack) -> tuple:
    return (tuple(Piece(s, "left", mirror=True, reverse=True) for s in reversed(rack.segments))
            + tuple(Piece(s, "right") for s in rack.segments))


def rack_outline(rack, pitches: int = 5) -> PartOutline:
    """``pitches`` rack teeth centred on X = 0, each from its left space axis to its right one."""
    return PartOutline("rack", f"basic rack = hob normal section, m = {rack.module}",
                       "frame K: pitch line y = 0, tooth 0 centred on x = 0, addendum at y > 0", _rack_period(rack),
                       pitches, False, first=-(pitches // 2), step=rack.pitch)


def hob_axial_outline(rack, lead_angle: float, pitches: int = 5) -> PartOutline:
    """The hob's axial section for lead angle ``lead_angle`` (rad).

    Derivation: at the pitch cylinder take the radial direction r, the circumferential direction c and
    the axis z. The thread runs along d = cos(lambda) c + sin(lambda) z; the normal section is the plane
    (r, n) with n = -sin(lambda) c + cos(lambda) z, where the profile is the basic rack (X along n,
    Y along r). The thread surface is that profile swept along d: X n + Y r + s d. The axial plane
    (r, z) is where its c component -X sin(lambda) + s cos(lambda) vanishes, s = X tan(lambda), and
    there the axial coordinate is X cos(lambda) + s sin(lambda) = X / cos(lambda). So the axial section
    is the normal section stretched by 1 / cos(lambda) along the pitch line with heights unchanged: the
    axial pitch is t / cos(lambda), lines stay lines (tan a_x = tan a_0 / cos(lambda)) and arcs become
    ellipses with semi-axes rho / cos(lambda) and rho. This treats the thread as a rack swept along its
    helix tangent, the usual basic-rack model of a hob; it ignores the thread's curvature around the
    hob axis, a second-order effect in (tooth height / hob pitch radius) tan(lambda).
    """
    if not 0 <= lead_angle < math.radians(45):
        raise DesignError("lead_angle_deg", f"must lie in [0, 45) deg, got {math.degrees(lead_angle):.4g}")
    k = 1.0 / math.cos(lead_angle)
    return PartOutline("hob-axial", f"hob axial section, lead angle {math.degrees(lead_angle):.4g} deg, "
                       f"axial pitch {rack.pitch * k:.6f} mm",
                       "axial section: x along the hob axis (= X / cos lead), y radial from the pitch line, "
                       "tooth 0 centred on x = 0", _rack_period(rack), pitches, False,
                       first=-(pitches // 2), step=rack.pitch, stretch=k)
