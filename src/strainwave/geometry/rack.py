"""The basic rack: the normal section of the hob (paper, Fig. 1).

Frame K (X, Y), in mm, as in Fig. 1 (docs/readings.md, "Frames and senses"): the pitch line is Y = 0, one
rack tooth is centred on X = 0 with its addendum at Y > 0, and its right flank lies at X > 0. The
profile of one right flank is built from the rack tooth's axis (X = 0, tip) to the space axis
(X = t/2, root), as exact segments:

    [tip land] - tip round R_a - convex arc rho_a - common tangent - concave arc rho_f - root round R_f - [root land]

Symbols (paper, Fig. 1): a_0 pressure angle (between the flank line and the Y axis), h_a addendum,
h_f dedendum, rho_a / rho_f convex / concave arc radius, e_a / e_f centre shifts, l_a / l_f centre
offsets, R_a / R_f tip / root round radius, m module, t = pi m pitch, S_a = pi m / 2 tooth thickness.

Readings of the paper used here (docs/readings.md, "The rack"):

* The common tangent runs through the pitch point (S_a/2, 0) at a_0.
* The convex-arc centre is at (-l_a, -e_a) (beyond the tooth axis, below the pitch line), the
  concave-arc centre at (+l_f, +e_f), both offsets measured from the rack tooth's axis. Tangency of
  each arc to the flank line fixes the offsets:
  ``l_a = (rho_a - e_a sin a_0)/cos a_0 - S_a/2`` and ``l_f = (rho_f - e_f sin a_0)/cos a_0 + S_a/2``.
  Given offsets are accepted when they agree with these within ``OFFSET_TOLERANCE``; the exact
  values are used and both are reported.
* The rounds are internally tangent to their arcs and to the tip / root line; a round whose centre
  would have to cross the tooth (space) axis is larger than the full round and cannot fit. Left
  out, a round is the full round (the paper's 0.153 mm is the full round to 4 digits).

The straight-sided rack (``type = "involute"``) has the same rounds on a straight flank through the
pitch point; it generates an involute flexspline and serves as the closed-form check and as a
comparison profile.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from strainwave.geometry.curves import Arc, Line
from strainwave.errors import DesignError

#: Largest accepted disagreement (mm) between a given centre offset and the one tangency requires.
OFFSET_TOLERANCE = 1e-4


@dataclass(frozen=True)
class DoubleArcRackParams:
    """Double-circular-arc basic rack (paper, Fig. 1). Lengths in mm, angles in rad."""

    module: float                       #: m
    pressure_angle: float               #: a_0 (rad)
    addendum: float                     #: h_a
    dedendum: float                     #: h_f
    convex_radius: float                #: rho_a
    concave_radius: float               #: rho_f
    convex_center_shift: float          #: e_a
    concave_center_shift: float         #: e_f
    convex_center_offset: float | None = None   #: l_a, derived from tangency when None
    concave_center_offset: float | None = None  #: l_f, derived from tangency when None
    tip_fillet_radius: float | None = None      #: R_a, full round when None
    root_fillet_radius: float | None = None     #: R_f, full round when None

    type = "double-circular-arc"


@dataclass(frozen=True)
class StraightRackParams:
    """Straight-sided (involute) basic rack with tip and root rounds. Lengths in mm, angles in rad."""

    module: float
    pressure_angle: float
    addendum: float
    dedendum: float
    tip_fillet_radius: float | None = None
    root_fillet_radius: float | None = None

    type = "involute"


@dataclass(frozen=True)
class Rack:
    """A built rack: its right-flank segments (tip to root) and the values derived on the way.

    ``segments`` are exact :mod:`strainwave.geometry.curves` segments in frame K, ordered from the tooth axis
    (tip) to the space axis (root), tangent-continuous. ``derived`` holds every derived value in mm
    (and deg where the key says so) for reports.
    """

    params: DoubleArcRackParams | StraightRackParams
    segments: tuple
    derived: dict = field(hash=False, compare=False)

    @property
    def module(self) -> float:
        return self.params.module

    @property
    def pitch(self) -> float:
        """t = pi m (mm)."""
        return math.pi * self.params.module

    def segment(self, name: str):
        for s in self.segments:
            if s.name == name:
                return s
        raise KeyError(name)


def _check_positive(value: float, key: str) -> None:
    if not (value > 0 and math.isfinite(value)):
        raise DesignError(key, f"must be a positive length in mm, got {value}")


def full_round_tip(h_a: float, l_a: float, e_a: float, rho_a: float) -> float:
    """Radius (mm) of the tip round centred on the tooth axis, tangent to Y = h_a and inside the convex circle.

    From l_a^2 + (h_a + e_a - R)^2 = (rho_a - R)^2.
    """
    return (rho_a**2 - l_a**2 - (h_a + e_a) ** 2) / (2.0 * (rho_a - h_a - e_a))


def full_round_root(h_f: float, l_f: float, e_f: float, rho_f: float, half_pitch: float) -> float:
    """Radius (mm) of the root round centred on the space axis X = t/2, tangent to Y = -h_f and inside the concave circle."""
    return (rho_f**2 - (l_f - half_pitch) ** 2 - (e_f + h_f) ** 2) / (2.0 * (rho_f - e_f - h_f))


def tangent_offsets(p: DoubleArcRackParams) -> tuple[float, float]:
    """(l_a, l_f) (mm) that make both arcs tangent to the flank line through the pitch point at a_0.

    l_a = (rho_a - e_a sin a_0)/cos a_0 - S_a/2 and l_f = (rho_f - e_f sin a_0)/cos a_0 + S_a/2
    (docs/readings.md, "The rack").
    """
    ca, sa = math.cos(p.pressure_angle), math.sin(p.pressure_angle)
    half_thickness = math.pi * p.module / 4.0
    return ((p.convex_radius - p.convex_center_shift * sa) / ca - half_thickness,
            (p.concave_radius - p.concave_center_shift * sa) / ca + half_thickness)


def _round_radii(p, full_tip: float, full_root: float) -> tuple[float, float]:
    """The tip and root round radii: the given ones, or the full rounds; a round above its full round cannot fit."""
    radii = []
    for key, given, full in (("rack.tip_fillet_radius", p.tip_fillet_radius, full_tip),
                             ("rack.root_fillet_radius", p.root_fillet_radius, full_root)):
        radius = full if given is None else given
        if radius > full * (1 + 1e-9):
            raise DesignError(key, f"{radius} mm is larger than the full round {full:.6f} mm: it cannot fit")
        radii.append(radius)
    return radii[0], radii[1]


def build_rack(params) -> Rack:
    """Build the exact right-flank profile of the rack; raise :class:`DesignError` if impossible."""
    if isinstance(params, DoubleArcRackParams):
        return _build_double_arc(params)
    if isinstance(params, StraightRackParams):
        return _build_straight(params)
    raise DesignError("rack.type", f"unknown rack parameters {type(params).__name__}")


#: The smallest pressure angle (deg) taken: no gear rack has one below, and a value typed in radians
#: (0.288 for 16.5 deg) is said to be one (:func:`radians_slip`).
RADIANS_LIKE_DEG = 1.0


def radians_slip(typed_deg: float, largest_deg: float) -> str:
    """What to say of an angle key's value ``typed_deg`` that looks typed in radians: below
    RADIANS_LIKE_DEG, positive, and read as radians within the key's range (below ``largest_deg``);
    empty for any other value."""
    if not (0 < typed_deg < RADIANS_LIKE_DEG and math.degrees(typed_deg) < largest_deg):
        return ""
    return f"angles are given in degrees ({typed_deg:.4g} rad would be {math.degrees(typed_deg):.4g} deg)"


def check_rack_values(p) -> None:
    """The rules every rack's own values obey, whatever its family (RADIANS_LIKE_DEG <= a_0 < 45 deg,
    positive module, heights and rounds): DesignError naming the key. build_rack applies them; a sweep applies them to
    the ends of its ranges before any work."""
    _check_positive(p.module, "drive.module")
    typed = math.degrees(p.pressure_angle)
    if not RADIANS_LIKE_DEG <= typed < 45:
        # A value in radians read as degrees fails much later, in another key's rule (an arc that
        # cannot share the flank's tangent): said here, where the slip is.
        slip = radians_slip(typed, 45)
        raise DesignError("rack.pressure_angle_deg", f"must lie between {RADIANS_LIKE_DEG:g} and 45 deg, "
                          f"got {typed:.4g}" + (f"; {slip}" if slip else ""))
    _check_positive(p.addendum, "rack.addendum")
    _check_positive(p.dedendum, "rack.dedendum")
    for key, value in (("rack.tip_fillet_radius", p.tip_fillet_radius),
                       ("rack.root_fillet_radius", p.root_fillet_radius)):
        if value is not None:
            _check_positive(value, key)


def _build_double_arc(p: DoubleArcRackParams) -> Rack:
    check_rack_values(p)
    _check_positive(p.convex_radius, "rack.convex_radius")
    _check_positive(p.concave_radius, "rack.concave_radius")
    for key, value in (("rack.convex_center_shift", p.convex_center_shift),
                       ("rack.concave_center_shift", p.concave_center_shift)):
        if not math.isfinite(value):
            raise DesignError(key, f"must be a finite length in mm, got {value}")
    a0 = p.pressure_angle
    ca, sa = math.cos(a0), math.sin(a0)
    m = p.module
    half_pitch = math.pi * m / 2.0          # t/2
    half_thickness = math.pi * m / 4.0      # S_a/2
    ha, hf = p.addendum, p.dedendum
    rho_a, rho_f = p.convex_radius, p.concave_radius
    e_a, e_f = p.convex_center_shift, p.concave_center_shift

    l_a, l_f = tangent_offsets(p)
    for key, given, exact, rule in (
        ("rack.convex_center_offset", p.convex_center_offset, l_a,
         "l_a = (rho_a - e_a sin a_0)/cos a_0 - S_a/2"),
        ("rack.concave_center_offset", p.concave_center_offset, l_f,
         "l_f = (rho_f - e_f sin a_0)/cos a_0 + S_a/2"),
    ):
        if given is not None and abs(given - exact) > OFFSET_TOLERANCE:
            raise DesignError(
                key, f"{given} mm does not let the arc share the flank tangent at a_0 through the "
                f"pitch point: tangency needs {rule} = {exact:.6f} mm (tolerance {OFFSET_TOLERANCE} mm); "
                "change it, leave it out, or change the radius, shift or pressure angle")

    normal = np.array([ca, sa])            # outward normal of the right flank line
    pitch_point = np.array([half_thickness, 0.0])
    c_a = np.array([-l_a, -e_a])
    c_f = np.array([l_f, e_f])
    t_a = c_a + rho_a * normal             # convex arc meets the line
    t_f = c_f - rho_f * normal             # concave arc meets the line
    if not (t_a[1] > t_f[1]):
        raise DesignError(
            "rack.convex_center_shift",
            f"the convex arc meets the flank line at Y = {t_a[1]:.4f} mm, below the concave arc's "
            f"Y = {t_f[1]:.4f} mm: the arcs overlap and cannot share the common tangent; "
            "raise e_a / e_f or reduce the radii")
    if not (t_a[1] < ha):
        raise DesignError("rack.convex_center_shift",
                          f"the convex arc meets the flank line at Y = {t_a[1]:.4f} mm, above the "
                          f"addendum h_a = {ha} mm")
    if not (t_f[1] > -hf):
        raise DesignError("rack.concave_center_shift",
                          f"the concave arc meets the flank line at Y = {t_f[1]:.4f} mm, below the "
                          f"dedendum -h_f = {-hf} mm")

    full_tip = full_round_tip(ha, l_a, e_a, rho_a)
    full_root = full_round_root(hf, l_f, e_f, rho_f, half_pitch)
    if not (0 < full_tip < rho_a) or ha + e_a >= rho_a:
        # Where the convex arcs of the two flanks meet on the tooth axis (if they reach it).
        meet = -e_a + math.sqrt(max(rho_a**2 - l_a**2, 0.0))
        raise DesignError("rack.addendum",
                          f"the convex arcs (rho_a = {rho_a} mm, l_a = {l_a:.4f}, e_a = {e_a}) of the two flanks "
                          f"meet on the tooth axis at Y = {meet:.4f} mm, below the tip line h_a = {ha} mm: the "
                          "rack tooth is pointed and no tip round can join them; lower h_a, or raise rho_a or e_a")
    if not (0 < full_root < rho_f) or hf + e_f >= rho_f:
        dx = l_f - half_pitch
        meet = e_f - math.sqrt(max(rho_f**2 - dx**2, 0.0))
        raise DesignError("rack.dedendum",
                          f"the concave arcs (rho_f = {rho_f} mm, l_f = {l_f:.4f}, e_f = {e_f}) of the two flanks "
                          f"meet on the space axis at Y = {meet:.4f} mm, above the root line -h_f = {-hf} mm: "
                          "the rack space is pointed and no root round can join them; lower h_f, or raise rho_f or e_f")
    r_tip, r_root = _round_radii(p, full_tip, full_root)

    # Tip round: tangent to Y = h_a, internally tangent to the convex circle.
    x_tc = max(0.0, math.sqrt((rho_a - r_tip) ** 2 - (ha - r_tip + e_a) ** 2) - l_a)
    c_tip = np.array([x_tc, ha - r_tip])
    ang_tip = math.atan2(*(c_tip - c_a)[::-1])   # direction centre-of-convex -> centre-of-round
    # Root round: tangent to Y = -h_f, internally tangent to the concave circle.
    x_rc = min(half_pitch, l_f - math.sqrt((rho_f - r_root) ** 2 - (e_f + hf - r_root) ** 2))
    c_root = np.array([x_rc, -hf + r_root])
    ang_root = math.atan2(*(c_root - c_f)[::-1]) % (2 * math.pi)
    if not ang_tip > a0:
        raise DesignError("rack.tip_fillet_radius",
                          f"the tip round {r_tip} mm swallows the whole convex arc; make it smaller")
    if not ang_root > math.pi + a0:
        raise DesignError("rack.root_fillet_radius",
                          f"the root round {r_root} mm swallows the whole concave arc; make it smaller")

    segments = []
    if x_tc > 1e-12:
        segments.append(Line("tip land", (0.0, ha), (1.0, 0.0), x_tc, 1.0))
    segments += [
        Arc("tip round", tuple(c_tip), r_tip, math.pi / 2, ang_tip, True),
        Arc("convex arc", tuple(c_a), rho_a, ang_tip, a0, True),
        Line("flank line", tuple(t_a), (sa, -ca), float(np.hypot(*(t_f - t_a))), 1.0),
        Arc("concave arc", tuple(c_f), rho_f, math.pi + a0, ang_root, False),
        Arc("root round", tuple(c_root), r_root, ang_root, 1.5 * math.pi, False),
    ]
    if half_pitch - x_rc > 1e-12:
        segments.append(Line("root land", (x_rc, -hf), (1.0, 0.0), half_pitch - x_rc, 1.0))

    p_tip_round_end = c_tip + r_tip * np.array([math.cos(ang_tip), math.sin(ang_tip)])
    p_root_round_start = c_root + r_root * np.array([math.cos(ang_root), math.sin(ang_root)])
    derived = {
        "pitch_mm": 2 * half_pitch,
        "tooth_thickness_mm": 2 * half_thickness,
        "convex_center_offset_exact_mm": l_a,
        "concave_center_offset_exact_mm": l_f,
        "convex_center_offset_given_mm": p.convex_center_offset,
        "concave_center_offset_given_mm": p.concave_center_offset,
        "tip_full_round_mm": full_tip,
        "root_full_round_mm": full_root,
        "tip_fillet_radius_mm": r_tip,
        "root_fillet_radius_mm": r_root,
        "convex_tangent_point_mm": tuple(t_a),
        "concave_tangent_point_mm": tuple(t_f),
        "pitch_point_mm": tuple(pitch_point),
        "height_tip_round_mm": (float(p_tip_round_end[1]), ha),
        "height_convex_arc_mm": (float(t_a[1]), float(p_tip_round_end[1])),
        "height_flank_line_mm": (float(t_f[1]), float(t_a[1])),
        "height_concave_arc_mm": (float(p_root_round_start[1]), float(t_f[1])),
        "height_root_round_mm": (-hf, float(p_root_round_start[1])),
        "arc_span_height_mm": float(p_tip_round_end[1] - p_root_round_start[1]),
        "full_height_mm": ha + hf,
    }
    return Rack(p, tuple(segments), derived)


def _build_straight(p: StraightRackParams) -> Rack:
    check_rack_values(p)
    a0 = p.pressure_angle
    ca, sa = math.cos(a0), math.sin(a0)
    m = p.module
    half_pitch = math.pi * m / 2.0
    half_thickness = math.pi * m / 4.0
    ha, hf = p.addendum, p.dedendum
    # Line X = half_thickness - Y tan a0. A round of radius R tangent to it and to Y = h_a (inside the
    # tooth) has its centre at Y = h_a - R and X = X_line(h_a - R) - R / cos a0. The full round puts
    # that centre on the tooth axis.
    def x_line(y):
        return half_thickness - y * sa / ca

    full_tip = x_line(ha) / (1.0 / ca - sa / ca)
    full_root = (half_pitch - x_line(-hf)) / (1.0 / ca - sa / ca)
    # The flanks of a tooth meet at h_a = S_a/2 / tan a_0, those of a space at h_f = (t - S_a)/2 / tan a_0.
    if x_line(ha) <= 0:
        raise DesignError("rack.addendum", f"h_a = {ha} mm: the flanks meet below the tip line (pointed tooth); "
                                           f"h_a must stay below {half_thickness * ca / sa:.6g} mm at a_0 = {math.degrees(a0):.6g} deg")
    if x_line(-hf) >= half_pitch:
        raise DesignError("rack.dedendum", f"h_f = {hf} mm: the flanks of the space meet above the root line "
                                           f"(pointed space); h_f must stay below "
                                           f"{(half_pitch - half_thickness) * ca / sa:.6g} mm at a_0 = {math.degrees(a0):.6g} deg")
    r_tip, r_root = _round_radii(p, full_tip, full_root)
    normal = np.array([ca, sa])
    c_tip = np.array([max(0.0, x_line(ha - r_tip) - r_tip / ca), ha - r_tip])
    c_root = np.array([min(half_pitch, x_line(-hf + r_root) + r_root / ca), -hf + r_root])
    t_top = c_tip + r_tip * normal
    t_bottom = c_root - r_root * normal
    if not t_top[1] > t_bottom[1]:
        raise DesignError("rack.tip_fillet_radius", "the rounds leave no straight flank between them")
    segments = []
    if c_tip[0] > 1e-12:
        segments.append(Line("tip land", (0.0, ha), (1.0, 0.0), float(c_tip[0]), 1.0))
    segments += [
        Arc("tip round", tuple(c_tip), r_tip, math.pi / 2, a0, True),
        Line("flank line", tuple(t_top), (sa, -ca), float(np.hypot(*(t_bottom - t_top))), 1.0),
        Arc("root round", tuple(c_root), r_root, math.pi + a0, 1.5 * math.pi, False),
    ]
    if half_pitch - c_root[0] > 1e-12:
        segments.append(Line("root land", (float(c_root[0]), -hf), (1.0, 0.0),
                             float(half_pitch - c_root[0]), 1.0))
    derived = {
        "pitch_mm": 2 * half_pitch,
        "tooth_thickness_mm": 2 * half_thickness,
        "tip_full_round_mm": full_tip,
        "root_full_round_mm": full_root,
        "tip_fillet_radius_mm": r_tip,
        "root_fillet_radius_mm": r_root,
        "height_flank_line_mm": (float(t_bottom[1]), float(t_top[1])),
        "full_height_mm": ha + hf,
    }
    return Rack(p, tuple(segments), derived)
