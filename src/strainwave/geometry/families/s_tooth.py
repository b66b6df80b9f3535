"""Ishikawa's S-tooth as a basic rack (the rack approximation of the mapped meshing locus).

Source: S. Ishikawa, US 4,823,638 (1989) "Tooth profile of spline of strain wave gearing", as read in
the references (section 2.2): for a cosine wave generator with n = (Z_G - Z_R)/2 and the deformation
coefficient (shape factor) kappa = w_0 / (m n), the FS tooth's locus relative to the CS in the rack
approximation is ``x = 1/2 m n (theta - kappa sin theta)``, ``y = kappa m n cos theta`` (theta = 2 phi).
The S-tooth addendum is that locus scaled by 1/2 about its deepest point theta = 0,

    X = 1/4 m n (theta - kappa sin theta),   Y = 1/2 kappa m n (1 + cos theta),   0 <= theta <= pi,

from the tooth's tip (X = 0, Y = kappa m n) to the pitch point (pi m n / 4, 0), and the dedendum is its
point mirror about the pitch point (so the flank is convex above the pitch line and concave below:
an S). At kappa = n = 1 this is exactly the cycloid of Yao et al., *Actuators* 2025, Eq. 11,
``x = m (t - sin t)/4, y = m (1 + cos t)/2`` (tests/test_families.py).

Here that profile is the basic rack in frame K (:mod:`strainwave.geometry.rack`: pitch line Y = 0,
tooth axis X = 0), truncated at the addendum h_a and dedendum h_f by tip and root lands with rounds
tangent to the curve and the land (full rounds when left out), and the FS tooth is generated from it
by the normal-line method (Eq. 1), like every rack family. The half-pitch fit needs n = 1
(Z_G - Z_R = 2): the published form (the locus's half loop scaled by 1/2) spans pi m n / 4 from tip
to pitch point, and addendum plus dedendum fill the rack's half pitch pi m / 2 only for n = 1; any
other tooth difference would need a different similarity ratio, which the patent's form does not
give, so it is refused (drive.circular_spline_teeth).

Verification: the locus is the limit of the motion strainwave meshes with (both kinematic readings)
as Z grows at fixed m and w_0, the largest distance falling as m / r (m 0.5, kappa 0.8:
0.0246 / 0.0063 / 0.0016 mm at Z_R 100 / 400 / 1600; tests/test_families.py). kappa defaults to w_0 / m. Free parameters of the optimiser: kappa (0.6-1.2), h_a and
h_f (0.7 m up to kappa m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from strainwave.errors import DesignError
from strainwave.geometry.brent import brent_root
from strainwave.geometry.curves import Arc, Line
from strainwave.geometry.families.base import Family, FreeParameter, require_positive, require_rim
from strainwave.geometry.families.double_arc_rack import build_rack_shape
from strainwave.geometry.rack import Rack

KEYS = {"type": str, "shape_factor": float, "addendum": float, "dedendum": float,
        "tip_fillet_radius": float, "root_fillet_radius": float}
OPTIONAL = frozenset({"shape_factor", "tip_fillet_radius", "root_fillet_radius"})


@dataclass(frozen=True)
class SToothRackParams:
    """S-tooth basic rack (module doc). Lengths in mm."""

    module: float
    shape_factor: float             #: kappa
    addendum: float                 #: h_a
    dedendum: float                 #: h_f
    tip_fillet_radius: float | None = None
    root_fillet_radius: float | None = None
    shape_factor_given: bool = True     #: False when kappa was derived from w_0 (not written back)

    type = "s-tooth"


@dataclass(frozen=True)
class SCurve:
    """The S-tooth's addendum (``mirrored`` False) or its point mirror, the dedendum, in frame K.

    ``u`` is theta; the addendum runs theta up from the tip side to pi, the dedendum from pi down.
    Normals point out of the rack tooth.
    """

    name: str
    module: float
    kappa: float
    u_start: float
    u_end: float
    mirrored: bool

    def _addendum(self, u):
        u = np.asarray(u, dtype=float)
        m, k = self.module, self.kappa
        p = np.stack([0.25 * m * (u - k * np.sin(u)), 0.5 * k * m * (1 + np.cos(u))], axis=-1)
        d = np.stack([0.25 * m * (1 - k * np.cos(u)), -0.5 * k * m * np.sin(u)], axis=-1)
        return p, d / np.linalg.norm(d, axis=-1, keepdims=True)

    def point(self, u):
        p, _ = self._addendum(u)
        return np.array([math.pi * self.module / 2, 0.0]) - p if self.mirrored else p

    def tangent(self, u):
        # Both run from the tip towards the root, which is the direction of d(addendum)/dtheta.
        return self._addendum(u)[1]

    def normal(self, u):
        t = self.tangent(u)
        return np.stack([-t[..., 1], t[..., 0]], axis=-1)

    def point_normal(self, u):
        return self.point(u), self.normal(u)


def _round(curve: SCurve, line_y: float, radius: float, lo: float, hi: float) -> tuple[float, np.ndarray]:
    """(theta, centre) of the round of ``radius`` tangent to ``curve`` and to the land Y = ``line_y``.

    The tip round lies inside the tooth (centre = point - R n), the root round in the space (+ R n).
    """
    side = 1.0 if curve.mirrored else -1.0

    def gap(u):
        p, n = curve.point_normal(u)
        return float(p[1] + side * radius * n[1] - (line_y + side * radius))

    u = brent_root(gap, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)
    p, n = curve.point_normal(u)
    return u, p + side * radius * n


def theta_at_height(m: float, k: float, y: float) -> float:
    """theta in [0, pi] where the addendum is at Y = y (0 < y < kappa m)."""
    return math.acos(2 * y / (k * m) - 1)


def build_s_rack(p: SToothRackParams) -> Rack:
    m, k, ha, hf = p.module, p.shape_factor, p.addendum, p.dedendum
    half_pitch = math.pi * m / 2
    for key, h in (("rack.addendum", ha), ("rack.dedendum", hf)):
        if not h < k * m:
            raise DesignError(key, f"{h} mm is not below the S-curve's height kappa m = {k * m:.6g} mm")
    add = SCurve("S addendum", m, k, 0.0, math.pi, False)
    ded = SCurve("S dedendum", m, k, math.pi, 0.0, True)
    th_a, th_f = theta_at_height(m, k, ha), theta_at_height(m, k, hf)

    def rounds(curve, line_y, lo, hi, axis_x, given, key):
        """The round of ``given`` radius, or the full one (its centre on the axis X = axis_x)."""
        def centre_x(radius):
            return _round(curve, line_y, radius, lo, hi)[1][0] - axis_x
        r_hi = 0.999 * (k * m)
        full = brent_root(centre_x, 1e-9 * m, r_hi, xtol=1e-15) if centre_x(1e-9 * m) * centre_x(r_hi) < 0 else r_hi
        radius = full if given is None else given
        if radius > full * (1 + 1e-9):
            raise DesignError(key, f"{radius} mm is larger than the full round {full:.6f} mm: it cannot fit")
        u, c = _round(curve, line_y, radius, lo, hi)
        return radius, full, u, c

    r_tip, full_tip, u_t, c_t = rounds(add, ha, th_a, math.pi, 0.0, p.tip_fillet_radius, "rack.tip_fillet_radius")
    r_root, full_root, u_r, c_r = rounds(ded, -hf, th_f, math.pi, half_pitch, p.root_fillet_radius,
                                         "rack.root_fillet_radius")
    n_t, n_r = add.normal(u_t), ded.normal(u_r)
    segments = []
    if c_t[0] > 1e-12:
        segments.append(Line("tip land", (0.0, ha), (1.0, 0.0), float(c_t[0]), 1.0))
    segments += [
        Arc("tip round", tuple(map(float, c_t)), r_tip, math.pi / 2, math.atan2(n_t[1], n_t[0]), True),
        SCurve("S addendum", m, k, u_t, math.pi, False),
        SCurve("S dedendum", m, k, math.pi, u_r, True),
        Arc("root round", tuple(map(float, c_r)), r_root, math.atan2(-n_r[1], -n_r[0]) % (2 * math.pi),
            1.5 * math.pi, False),
    ]
    if half_pitch - c_r[0] > 1e-12:
        segments.append(Line("root land", (float(c_r[0]), -hf), (1.0, 0.0), float(half_pitch - c_r[0]), 1.0))
    derived = {
        "pitch_mm": 2 * half_pitch,
        "tooth_thickness_mm": half_pitch,
        "shape_factor": k,
        "s_curve_height_mm": k * m,
        "tip_full_round_mm": full_tip,
        "root_full_round_mm": full_root,
        "tip_fillet_radius_mm": r_tip,
        "root_fillet_radius_mm": r_root,
        "tip_curvature_radius_mm": m * (1 - k) ** 2 / (8 * k),
        "full_height_mm": ha + hf,
    }
    return Rack(p, tuple(segments), derived)


def shape_factor_of(table: dict, drive) -> tuple[float, bool]:
    """(kappa, whether the table gives it) for an S-tooth on ``drive``: kappa defaults to w0 / m, and the
    S curve spans half a pitch only for a tooth difference of two (n = 1), refused otherwise."""
    n = (drive.circular_spline_teeth - drive.flexspline_teeth) // 2
    if n != 1:
        raise DesignError("drive.circular_spline_teeth",
                          f"the S-tooth spans half a pitch only for Z_G - Z_R = 2 (n = 1), got n = {n}")
    given = "shape_factor" in table
    return (table["shape_factor"] if given else drive.max_radial_deformation / drive.module), given


def parse(r: dict, drive, base_dir=None) -> SToothRackParams:
    require_positive("rack", r, ["shape_factor", "addendum", "dedendum", "tip_fillet_radius", "root_fillet_radius"])
    kappa, given = shape_factor_of(r, drive)
    require_rim(drive, r["addendum"], "h_a")
    p = SToothRackParams(drive.module, kappa, r["addendum"], r["dedendum"], r.get("tip_fillet_radius"),
                         r.get("root_fillet_radius"), given)
    build_s_rack(p)        # bad geometry is one line naming the key, before any work
    return p


def to_table(p: SToothRackParams) -> dict:
    out = {"type": p.type}
    if p.shape_factor_given:
        out["shape_factor"] = p.shape_factor
    out.update(addendum=p.addendum, dedendum=p.dedendum)
    for k in ("tip_fillet_radius", "root_fillet_radius"):
        if getattr(p, k) is not None:
            out[k] = getattr(p, k)
    return out


def build(p, drive, neutral_radius: float, check_undercut: bool = True, rack=None):
    return build_rack_shape(p, drive, neutral_radius, check_undercut, build_s_rack(p) if rack is None else rack)


def free_parameters(p, drive) -> tuple:
    m = drive.module
    return (FreeParameter("shape_factor", "kappa", 0.6, 1.2, ""),
            FreeParameter("addendum", "h_a", 0.7 * m, 0.98 * p.shape_factor * m),
            FreeParameter("dedendum", "h_f", 0.7 * m, 0.98 * p.shape_factor * m))


FAMILY = Family(SToothRackParams.type, "rack",
                "Ishikawa's S-tooth rack (US 4,823,638; kappa = 1 is Yao's cycloid), FS by the normal-line method",
                KEYS, OPTIONAL, parse, to_table, build, free_parameters)
