"""Manufacturing outputs: DXF and SVG drawings, CMM point lists, the hob's profiles, the CS shaper cutter.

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
* ``cutter``: the pinion-type shaper cutter of the CS in its frame c -- origin at the cutter centre,
  +y along the axis of cutter tooth 0. See :func:`shaper_cutter`.

Drawings are made from one *period* of each outline (a :class:`PartOutline`: exact segments in
contour order), traced into a :class:`Contour` of vertices and bulges: exact lines and arcs stay exact
(a bulge is an exact circular arc in DXF LWPOLYLINE and SVG paths alike), generated profiles become
chords chosen by bisection on their actual deviation from the computed profile, so that no point of
the computed profile is farther than the chord tolerance from the drawing; the achieved largest
deviation is reported. The same vertices feed the DXF (ezdxf) and the SVG (plain ``<path>``: M, L and
A commands in model coordinates under a ``scale(1,-1)`` group), so both reproduce the profile.

CMM point lists (:func:`cmm_points`) sample the same segments exactly at equal arc-length steps no
longer than the requested spacing; the normals are unit and point out of the part's material (out of
the FS tooth, out of the CS into its spaces, out of the rack and cutter teeth), in the plane z = 0.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from strainwave.meshing.circular_spline import CSWall, assemble_wall, candidates
from strainwave.geometry.curves import Arc, Line, rotate, sample_count
from strainwave.meshing.envelope import Branch, corner_path, envelope
from strainwave.errors import DesignError, GeometryError
from strainwave.drive.kinematics import GearPairMotion

#: Parts that can be exported, in the order ``--part all`` writes them.
PARTS = ("fs", "cs", "rack", "hob-axial", "cutter")

#: Largest gap (mm) accepted between consecutive pieces of an outline: anything larger is a bug.
_JOIN_TOLERANCE = 1e-7


# --------------------------------------------------------------------------------------------------
# Outlines: exact segments of one period of a part
# --------------------------------------------------------------------------------------------------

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


def cs_wall_segments(wall: CSWall, tip_theta: float) -> list[PolarSegment]:
    """The CS space's right wall from the space axis (theta = 0) to the CS tip corner, one segment per
    wall piece (so that every kink of the wall is a segment end); the first piece is continued across
    the space axis by symmetry."""
    segs = []
    for p in wall.pieces:
        a, b = p.theta_start, min(p.theta_end, tip_theta)
        if b <= a:
            continue
        radius = EvenRadius(p.radius) if a == 0.0 else p.radius
        segs.append(PolarSegment(f"CS wall ({p.source})", radius, a, b, True))
    return segs


def cs_tip_land(tip_radius: float, tip_theta: float, teeth: int) -> Arc:
    """The CS tooth's tip land on r_aG, from the right wall's tip corner to the next space's (Arc
    angles run from +x towards +y, so theta maps to pi/2 - theta). The CS material is outside it."""
    return Arc("CS tip land", (0.0, 0.0), tip_radius, math.pi / 2 - tip_theta,
               math.pi / 2 - (2 * math.pi / teeth - tip_theta), False)


def cs_outline(ev) -> PartOutline:
    """The CS: per space, left wall tip to root, right wall root to tip, then the next CS tooth's tip land."""
    z = ev.design.drive.circular_spline_teeth
    segs = cs_wall_segments(ev.wall, ev.cs_tip_theta)
    pieces = [Piece(s, "left", mirror=True, reverse=True) for s in reversed(segs)]
    pieces += [Piece(s, "right") for s in segs]
    pieces.append(Piece(cs_tip_land(ev.wall.tip_radius, ev.cs_tip_theta, z), "tip"))
    return PartOutline("cs", f"circular spline, {z} teeth",
                       "origin CS centre, +y along space 0's axis, space k at k 360/Z_G deg towards +x",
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


# --------------------------------------------------------------------------------------------------
# Contours: vertices with bulges within the chord tolerance
# --------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class DrawingOptions:
    """How generated profiles become chords, and what the drawings show."""

    chord_tolerance: float = 0.5e-3     #: largest distance (mm) of the computed profile from its chords
    probes: int = 32                    #: points per chord at which the deviation is measured
    rack_pitches: int = 5               #: rack (and hob axial) teeth drawn
    dimensions: bool = True             #: dimension the rack and the hob axial section


@dataclass(frozen=True)
class Contour:
    """A traced outline: ``vertices`` (n, 2) and ``bulges`` (n,) in the part's frame (mm).

    ``bulges[i]`` is tan(sweep / 4) of the span from vertex i to i + 1 (0: a straight span; the last
    one closes a closed contour), in the unstretched frame: with ``stretch`` != 1 the x coordinates of
    the vertices are already stretched and every arc span is the stretched circle, an ellipse.
    ``deviation`` is the largest measured distance (mm) of the computed profile from its chords;
    ``chords`` counts the spans that approximate generated profiles.
    """

    part: str
    title: str
    vertices: np.ndarray
    bulges: np.ndarray
    closed: bool
    stretch: float
    deviation: float
    chords: int
    pitch_radius: float | None = None

    def spans(self):
        """(start, end, bulge) of every span, closing span included."""
        n = len(self.vertices)
        last = n if self.closed else n - 1
        for i in range(last):
            yield self.vertices[i], self.vertices[(i + 1) % n], float(self.bulges[i])


def _chord_deviation(segment, a, b, probes: int):
    """Largest distance of the segment's points on (a, b) from the chord between its ends, per interval."""
    s = np.linspace(0.0, 1.0, probes + 2)[1:-1]
    u = a[:, None] + (b - a)[:, None] * s
    p = segment.point(u)
    pa, pb = segment.point(a), segment.point(b)
    d = (pb - pa)[:, None, :]
    w = p - pa[:, None, :]
    length2 = np.maximum(np.sum(d * d, axis=-1), 1e-300)
    t = np.clip(np.sum(w * d, axis=-1) / length2, 0.0, 1.0)
    return np.max(np.linalg.norm(w - t[..., None] * d, axis=-1), axis=1)


def chord_parameters(segment, tolerance: float, probes: int = 32) -> tuple[np.ndarray, float]:
    """Parameters of the chord ends on ``segment``: bisect every chord whose measured deviation from
    the segment exceeds ``tolerance``. Returns (u values from u_start to u_end, largest deviation)."""
    a, span = segment.u_start, segment.u_end - segment.u_start
    s = np.linspace(0.0, 1.0, 5)          # fractions of the parameter range (u may run downwards)
    for _ in range(60):
        u = a + span * s
        dev = _chord_deviation(segment, u[:-1], u[1:], probes)
        bad = dev > tolerance
        if not np.any(bad):
            return u, float(dev.max())
        s = np.sort(np.concatenate([s, 0.5 * (s[:-1] + s[1:])[bad]]))
    raise GeometryError(f"{segment.name}: the chords do not converge to {tolerance} mm")


def _trace_piece(piece: Piece, tolerance: float, probes: int):
    """(vertices, bulges, deviation, chords) of one piece in traversal order (mirror and reverse applied)."""
    seg = piece.segment
    if isinstance(seg, Arc):
        v = seg.point(np.array([seg.u_start, seg.u_end]))
        b = np.array([math.tan((seg.u_end - seg.u_start) / 4.0), 0.0])
        dev, chords = 0.0, 0
    elif isinstance(seg, Line):
        v = seg.point(np.array([seg.u_start, seg.u_end]))
        b = np.zeros(2)
        dev, chords = 0.0, 0
    else:
        u, dev = chord_parameters(seg, tolerance, probes)
        v = seg.point(u)
        b = np.zeros(len(u))
        chords = len(u) - 1
    if piece.mirror:
        v = v * [-1.0, 1.0]
        b = -b
    if piece.reverse:
        # Span i of the reversed chain is span n-2-i of the original run backwards.
        v = v[::-1]
        b = np.concatenate([-b[:-1][::-1], [0.0]])
    return v, b, dev, chords


def trace(outline: PartOutline, options: DrawingOptions = DrawingOptions()) -> Contour:
    """Trace every period of ``outline`` into one :class:`Contour` (see module doc)."""
    verts, bulges = [], []
    deviation, chords = 0.0, 0
    for piece in outline.pieces:
        v, b, dev, n = _trace_piece(piece, options.chord_tolerance, options.probes)
        deviation, chords = max(deviation, dev), chords + n
        if verts:
            gap = float(np.linalg.norm(verts[-1][-1] - v[0]))
            if gap > _JOIN_TOLERANCE:
                raise GeometryError(f"{outline.part}: pieces do not join ({gap:.3g} mm before {piece.segment.name})")
            verts[-1], bulges[-1] = verts[-1][:-1], bulges[-1][:-1]
        verts.append(v)
        bulges.append(b)
    period = np.concatenate(verts)
    period_b = np.concatenate(bulges)
    all_v, all_b = [], []
    for k in range(outline.first, outline.first + outline.count):
        p, _ = outline.place(period, None, k)
        # Consecutive periods share their end and start vertex: keep it once.
        all_v.append(p if not all_v else p[1:])
        all_b.append(period_b if not all_b else period_b[1:])
    v, b = np.concatenate(all_v), np.concatenate(all_b)
    if outline.closed:
        if np.linalg.norm(v[-1] - v[0]) > _JOIN_TOLERANCE:
            raise GeometryError(f"{outline.part}: the outline does not close")
        # Drop the repeated first vertex; the bulge before it becomes the closing span's.
        v, b = v[:-1], b[:-1]
    return Contour(outline.part, outline.title, v, b, outline.closed, outline.stretch, deviation,
                   chords * outline.count, outline.pitch_radius)


# --------------------------------------------------------------------------------------------------
# The CS shaper cutter
# --------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class CutterOptions:
    """The pinion-type shaper cutter and the grids of its envelopes."""

    teeth: int = 60                 #: z_c
    roll_pitches: float = 4.0       #: cutter pitches rolled each way from the centred position
    phi_count: int = 2401           #: motion samples of each envelope grid
    u_spacing: float = 0.002        #: mm between profile rows of each envelope grid
    theta_count: int = 8192         #: polar samples when assembling a boundary


@dataclass(frozen=True)
class ShaperCutter:
    """A shaper cutter in its frame c (origin at the cutter centre, +y along the axis of tooth 0).

    ``segments`` is the right half of tooth 0 from the tooth axis (theta = 0, the tip) to the axis of
    the space that follows (theta = pi / z_c, the root) as :class:`PolarSegment` pieces with normals out
    of the cutter; ``boundary`` is the circle-inverted :class:`CSWall` they come from (see
    :func:`shaper_cutter`).
    """

    teeth: int
    module: float
    gear_teeth: int
    pitch_radius: float
    center_distance: float
    segments: tuple
    boundary: CSWall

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
                  options: CutterOptions = CutterOptions()) -> ShaperCutter:
    """The shaper cutter with ``options.teeth`` teeth that generates the CS space wall ``wall``.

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
    wall_segs = cs_wall_segments(wall, tip_theta)
    land = cs_tip_land(wall.tip_radius, tip_theta, gear_teeth)
    half_land = replace(land, u_end=math.pi / 2 - math.pi / gear_teeth)
    motion = cutter_motion(gear_teeth, z, module)
    phi = _phi_grid(z, gear_teeth, options, cs_turn=True)
    branches = _envelopes(wall_segs, motion, phi, options.u_spacing, closing=half_land)
    inverse = assemble_wall(candidates([_invert(b, rho0) for b in branches]), rho0, math.pi / z, options.theta_count)
    segs = []
    for p in inverse.pieces:
        radius = InvertedRadius(p.radius, rho0)
        segs.append(PolarSegment(f"cutter ({p.source})", EvenRadius(radius) if p.theta_start == 0.0 else radius,
                                 p.theta_start, p.theta_end, False))
    if abs(segs[-1].u_end - math.pi / z) > 1e-12:
        raise GeometryError("the cutter outline does not reach the axis of its space")
    return ShaperCutter(z, module, gear_teeth, rho0, module * (gear_teeth - z) / 2.0, tuple(segs), inverse)


def cutter_outline(cutter: ShaperCutter) -> PartOutline:
    """All cutter teeth: per tooth, left half space axis to tip, right half tip to space axis."""
    pieces = tuple(Piece(s, "left", mirror=True, reverse=True) for s in reversed(cutter.segments))
    pieces += tuple(Piece(s, "right") for s in cutter.segments)
    return PartOutline("cutter", f"CS shaper cutter, {cutter.teeth} teeth, m = {cutter.module}",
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


# --------------------------------------------------------------------------------------------------
# Writers
# --------------------------------------------------------------------------------------------------

#: DXF layer colours (AutoCAD colour index) per part.
_COLOURS = {"fs": 5, "cs": 1, "rack": 3, "hob-axial": 6, "cutter": 4}


def layer_name(part: str) -> str:
    return part.upper().replace("-", "_")


def _circle_of_span(p0, p1, bulge: float, stretch: float):
    """(centre, radius, start angle, end angle) in the unstretched frame, angles (rad) counter-clockwise."""
    from ezdxf.math import bulge_to_arc
    scale = np.array([1.0 / stretch, 1.0])
    a, b = p0 * scale, p1 * scale
    if bulge < 0:
        # bulge_to_arc describes the arc counter-clockwise: a clockwise span is the same arc backwards.
        a, b, bulge = b, a, -bulge
    centre, start, end, radius = bulge_to_arc(tuple(a), tuple(b), bulge)
    return np.array([centre.x, centre.y]), radius, start, end


def _rack_dimensions(msp, rack, stretch: float, layer: str) -> None:
    """Dimensions of the central rack tooth (normal section) or its axial section (``stretch`` > 1)."""
    m = rack.module
    t, ha, hf = rack.pitch * stretch, rack.params.addendum, rack.params.dedendum
    s_half = rack.pitch / 4.0 * stretch
    text = m / 9.0
    style = {"dimlfac": 1.0, "dimzin": 8, "dimtxt": text, "dimasz": text * 0.7, "dimexo": text * 0.3, "dimexe": text * 0.5,
             "dimgap": text * 0.25, "dimdec": 4, "dimadec": 3, "dimtad": 1}
    attribs = {"layer": layer}
    top = ha + 3 * text
    msp.add_linear_dim(base=(0.0, top + 2.5 * text), p1=(s_half, 0.0), p2=(s_half + t, 0.0),
                       override=style, dxfattribs=attribs).render()
    msp.add_linear_dim(base=(0.0, top), p1=(-s_half, 0.0), p2=(s_half, 0.0),
                       override=style, dxfattribs=attribs).render()
    x_tip = -t / 2.0
    msp.add_linear_dim(base=(x_tip - 2 * text, 0.0), p1=(x_tip, 0.0), p2=(0.0, ha), angle=90,
                       override=style, dxfattribs=attribs).render()
    msp.add_linear_dim(base=(x_tip - 2 * text, 0.0), p1=(x_tip, 0.0), p2=(t / 2.0, -hf), angle=90,
                       override=style, dxfattribs=attribs).render()
    flank = next((s for s in rack.segments if s.name == "flank line"), None)
    if flank is not None:
        # Pressure angle between the flank line and the Y axis (stretched: the axial pressure angle).
        a = np.array(flank.point(flank.u_start)) * [stretch, 1.0]
        b = np.array(flank.point(flank.u_end)) * [stretch, 1.0]
        msp.add_angular_dim_2l(base=tuple((a + b) / 2 + [0.0, -hf / 2]), line1=(tuple(a), tuple(b)),
                               line2=((float(b[0]), float(b[1])), (float(b[0]), float(a[1]))),
                               override=style, dxfattribs=attribs).render()
    if stretch == 1.0:
        for seg in rack.segments:
            if isinstance(seg, Arc):
                mid = 0.5 * (seg.u_start + seg.u_end)
                msp.add_radius_dim(center=seg.center, radius=seg.radius, angle=math.degrees(mid),
                                   override=style, dxfattribs=attribs).render()


def write_dxf(path: Path, contours: list[Contour], rack=None, options: DrawingOptions = DrawingOptions()) -> None:
    """One DXF (R2010, $INSUNITS = mm) with a layer per part and a ``<PART>_PITCH`` layer for its
    reference circle or line; closed contours are one LWPOLYLINE each (exact arcs as bulges), open
    ones (rack, hob axial section) exact LINE / ARC / ELLIPSE entities. ``rack`` adds dimensions."""
    import ezdxf
    from ezdxf import units
    doc = ezdxf.new("R2010", setup=True)
    doc.units = units.MM
    doc.header["$MEASUREMENT"] = 1
    doc.header["$LUNITS"] = 2
    doc.header["$LUPREC"] = 6
    msp = doc.modelspace()
    for c in contours:
        layer = layer_name(c.part)
        doc.layers.add(layer, color=_COLOURS.get(c.part, 7))
        doc.layers.add(layer + "_PITCH", color=8, linetype="CENTER")
        attribs = {"layer": layer}
        if c.closed and c.stretch == 1.0:
            msp.add_lwpolyline(np.column_stack([c.vertices, c.bulges]).tolist(), format="xyb", close=True,
                               dxfattribs=attribs)
        else:
            for p0, p1, bulge in c.spans():
                if bulge == 0.0:
                    msp.add_line(tuple(p0), tuple(p1), dxfattribs=attribs)
                    continue
                centre, radius, start, end = _circle_of_span(p0, p1, bulge, c.stretch)
                if c.stretch == 1.0:
                    msp.add_arc(tuple(centre), radius, math.degrees(start), math.degrees(end), dxfattribs=attribs)
                else:
                    msp.add_ellipse((centre[0] * c.stretch, centre[1]), major_axis=(radius * c.stretch, 0.0),
                                    ratio=1.0 / c.stretch, start_param=start, end_param=end,
                                    dxfattribs=attribs)
        pitch = {"layer": layer + "_PITCH"}
        if c.pitch_radius is not None:
            msp.add_circle((0.0, 0.0), c.pitch_radius, dxfattribs=pitch)
        else:
            x = c.vertices[:, 0]
            msp.add_line((float(x.min()), 0.0), (float(x.max()), 0.0), dxfattribs=pitch)
        if rack is not None and c.part in ("rack", "hob-axial") and options.dimensions:
            doc.layers.add(layer + "_DIMENSIONS", color=7)
            _rack_dimensions(msp, rack, c.stretch, layer + "_DIMENSIONS")
    doc.saveas(path)


def svg_path_data(c: Contour, digits: int = 6) -> str:
    """SVG path data of a contour in model coordinates (mm): M, L, A (exact arcs; ellipses when
    stretched) and Z for a closed contour."""
    f = f"{{:.{digits}f}}"
    v0 = c.vertices[0]
    parts = [f"M{f.format(v0[0])},{f.format(v0[1])}"]
    for p0, p1, bulge in c.spans():
        end = f"{f.format(p1[0])},{f.format(p1[1])}"
        if bulge == 0.0:
            parts.append(f"L{end}")
            continue
        _, radius, _, _ = _circle_of_span(p0, p1, bulge, c.stretch)
        large = int(abs(bulge) > 1.0)         # |sweep| > 180 deg
        sweep = int(bulge > 0)                # counter-clockwise in model coordinates (y up)
        parts.append(f"A{f.format(radius * c.stretch)},{f.format(radius)} 0 {large},{sweep} {end}")
    if c.closed:
        parts.append("Z")
    return " ".join(parts)


def write_svg(path: Path, contours: list[Contour]) -> None:
    """An SVG sized in mm, one ``<path>`` per part (id = part) in a ``scale(1,-1)`` group so that the
    path data are model coordinates; the line width is a thousandth of the drawing's extent."""
    pts = np.concatenate([c.vertices for c in contours])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    margin = 0.02 * float(np.max(hi - lo))
    lo, hi = lo - margin, hi + margin
    width, height = hi - lo
    ET.register_namespace("", "http://www.w3.org/2000/svg")
    svg = ET.Element("{http://www.w3.org/2000/svg}svg", {
        "version": "1.1", "width": f"{width:.6f}mm", "height": f"{height:.6f}mm",
        "viewBox": f"{lo[0]:.6f} {-hi[1]:.6f} {width:.6f} {height:.6f}"})
    ET.SubElement(svg, "{http://www.w3.org/2000/svg}title").text = "; ".join(c.title for c in contours)
    group = ET.SubElement(svg, "{http://www.w3.org/2000/svg}g", {"transform": "scale(1,-1)"})
    colours = {"fs": "#1f4e9c", "cs": "#b22222", "rack": "#2e7d32", "hob-axial": "#8e24aa", "cutter": "#00838f"}
    stroke = f"{max(width, height) / 1000:.6g}"
    for c in contours:
        ET.SubElement(group, "{http://www.w3.org/2000/svg}path", {
            "id": c.part, "d": svg_path_data(c), "fill": "none", "stroke": colours.get(c.part, "black"),
            "stroke-width": stroke, "stroke-linejoin": "round"})
    ET.ElementTree(svg).write(path, encoding="utf-8", xml_declaration=True)


def _arc_length_parameters(segment, spacing: float) -> np.ndarray:
    """Parameters of points at equal arc-length steps no longer than ``spacing``, ends included."""
    u = np.linspace(segment.u_start, segment.u_end, 2001)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(segment.point(u), axis=0), axis=-1))])
    n = max(1, int(math.ceil(s[-1] / spacing - 1e-9)))
    return np.interp(np.linspace(0.0, s[-1], n + 1), s, u)


@dataclass(frozen=True)
class CMMPoints:
    """Nominal points with unit outward normals: ``index`` (tooth / space / rack tooth), ``flank``
    ("left", "right", "tip"), ``segment`` (profile part), ``points`` and ``normals`` (n, 2), mm."""

    part: str
    index: np.ndarray
    flank: np.ndarray
    segment: np.ndarray
    points: np.ndarray
    normals: np.ndarray


def cmm_points(outline: PartOutline, spacing: float = 0.01, teeth: str = "one") -> CMMPoints:
    """Points on every piece of the outline of tooth 0 (``teeth="one"``) or of all teeth, in contour
    order, at equal arc-length steps no longer than ``spacing`` mm per segment (each joint once)."""
    if not spacing > 0:
        raise DesignError("spacing", f"must be a positive length in mm, got {spacing}")
    rows = []
    for piece in outline.pieces:
        seg = piece.segment
        u = _arc_length_parameters(seg, spacing)
        p, n = seg.point_normal(u)
        if piece.mirror:
            p, n = p * [-1.0, 1.0], n * [-1.0, 1.0]
        if piece.reverse:
            p, n = p[::-1], n[::-1]
        if rows:
            p, n = p[1:], n[1:]            # the joint belongs to the previous piece
        rows.append((p, n, piece.flank, seg.name))
    period_p = np.concatenate([r[0] for r in rows])
    period_n = np.concatenate([r[1] for r in rows])
    flank = np.concatenate([[r[2]] * len(r[0]) for r in rows])
    name = np.concatenate([[r[3]] * len(r[0]) for r in rows])
    ks = [0] if teeth == "one" else list(range(outline.first, outline.first + outline.count))
    if teeth not in ("one", "all"):
        raise DesignError("teeth", f"must be 'one' or 'all', got {teeth!r}")
    placed = [outline.place(period_p, period_n, k) for k in ks]
    count = len(period_p)
    return CMMPoints(outline.part, np.repeat(ks, count), np.tile(flank, len(ks)), np.tile(name, len(ks)),
                     np.concatenate([p for p, _ in placed]), np.concatenate([n for _, n in placed]))


def write_cmm_csv(path: Path, pts: CMMPoints) -> None:
    """CSV: point, index, flank, segment, x_mm, y_mm, z_mm, nx, ny, nz (z = 0, the measuring plane)."""
    import csv
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["point", "index", "flank", "segment", "x_mm", "y_mm", "z_mm", "nx", "ny", "nz"])
        for i, (k, fl, sg, (x, y), (nx, ny)) in enumerate(zip(pts.index, pts.flank, pts.segment,
                                                               pts.points, pts.normals)):
            w.writerow([i, int(k), fl, sg, f"{x:.9f}", f"{y:.9f}", "0.000000000", f"{nx:.12f}", f"{ny:.12f}",
                        "0.000000000000"])
