"""Ishikawa's S-tooth given on the FS directly: the S curve itself is the FS flank.

Source and equations: :mod:`strainwave.geometry.families.s_tooth` (S. Ishikawa, US 4,823,638, in the
rack approximation of references 2.2). Ishikawa puts the two similarity curves on the splines
themselves; the ``s-tooth`` rack family instead generates the FS from the curve by the normal-line
method, which departs from the curve by O(m^2 / r) (3.2 um on the paper's drive). Here the curve is laid
on the pitch circle r2 = m Z_R / 2 (its x an arc length along r2, its y a height above it, so that the
S curve's space axis x = pi m / 2 is the FS's at every radius), and the flank is, root to tip,

* the root land: the root circle through D up to the space axis
  (:func:`strainwave.geometry.generation.root_land`);
* the dedendum, the addendum's point mirror about the pitch point (pi m / 4 along r2), from D on the
  root circle r2 - h_f to the pitch point;
* the addendum ``x = m (theta - kappa sin theta) / 4``, ``y = kappa m (1 + cos theta) / 2`` from the
  pitch point (theta = pi) towards the tooth axis, cut by the tip circle r_aR = r2 + h_n / 2 like
  every family's (so the addendum height is the drive's h_n / 2, below kappa m).

D meets the root land in a corner (no round: the round checks do not apply). Only Z_G - Z_R = 2, for
the reason the rack family gives. kappa defaults to w_0 / m. Free parameters of the optimiser: kappa
(0.6-1.2) and h_f (0.7 m up to 0.98 kappa m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from strainwave.errors import DesignError
from strainwave.geometry.families.base import Family, FreeParameter, ToothShape, require_positive, require_rim
from strainwave.geometry.families.s_tooth import SCurve, shape_factor_of, theta_at_height
from strainwave.geometry.generation import finish_tooth, root_land

SECTION = "flexspline_tooth"
KEYS = {"type": str, "shape_factor": float, "dedendum": float}
OPTIONAL = frozenset({"shape_factor"})
#: Where the addendum stops short of the tooth axis (theta, rad): at kappa = 1 the curve has a cusp
#: there (no normal); the tip circle cuts it far below.
TIP_THETA = 1e-6


@dataclass(frozen=True)
class SToothCurveParams:
    """The S-tooth on the FS (module doc). Lengths in mm."""

    module: float
    shape_factor: float             #: kappa
    dedendum: float                 #: h_f
    shape_factor_given: bool = True     #: False when kappa was derived from w_0 (not written back)

    type = "s-tooth-curve"


@dataclass(frozen=True)
class PitchCircleSCurve(SCurve):
    """The S curve laid on the pitch circle r2 (arc length X along it, height Y above it), in frame r;
    tangent dP/du, normal out of the tooth for both pieces."""

    pitch_radius: float = 1.0
    neutral_radius: float = 0.0

    def _map(self, u):
        flat = SCurve.point(self, u)
        a = flat[..., 0] / self.pitch_radius
        R = self.pitch_radius + flat[..., 1]
        point = np.stack([R * np.sin(a), R * np.cos(a) - self.neutral_radius], axis=-1)
        # The map's Jacobian applied to the flat curve's d(addendum)/dtheta direction (orientation kept).
        d = self._addendum(u)[1]
        s, c, k = np.sin(a), np.cos(a), R / self.pitch_radius
        t = np.stack([k * c * d[..., 0] + s * d[..., 1], -k * s * d[..., 0] + c * d[..., 1]], axis=-1)
        return point, t / np.linalg.norm(t, axis=-1, keepdims=True)

    def point(self, u):
        return self._map(u)[0]

    def tangent(self, u):
        t = self._map(u)[1]
        return -t if self.mirrored else t

    def normal(self, u):
        t = self._map(u)[1]
        return np.stack([-t[..., 1], t[..., 0]], axis=-1)


def outline(p: SToothCurveParams, teeth: int, neutral_radius: float) -> tuple[list, dict]:
    """The right flank root to tip (segments in frame r) and derived values (module doc)."""
    m, k, hf = p.module, p.shape_factor, p.dedendum
    if not hf < k * m:
        raise DesignError(f"{SECTION}.dedendum", f"{hf} mm is not below the S curve's height kappa m = {k * m:.6g} mm")
    r2 = m * teeth / 2
    pitch_line = r2 - neutral_radius
    th_f = theta_at_height(m, k, hf)
    dedendum = PitchCircleSCurve("FS dedendum", m, k, th_f, math.pi, True, r2, neutral_radius)
    addendum = PitchCircleSCurve("FS addendum", m, k, math.pi, TIP_THETA, False, r2, neutral_radius)
    d_pt = dedendum.point(th_f)
    segments = [root_land(d_pt, teeth, neutral_radius, f"{SECTION}.dedendum"), dedendum, addendum]
    derived = {
        "pitch_line_mm": pitch_line,
        "shape_factor": k,
        "s_curve_height_mm": k * m,
        "pitch_circle_thickness_mm": math.pi * m / 2,
        "point_D_mm": tuple(map(float, d_pt)),
        "tip_curvature_radius_mm": m * (1 - k) ** 2 / (8 * k),
    }
    return segments, derived


def parse(t: dict, drive, base_dir=None) -> SToothCurveParams:
    require_positive(SECTION, t, ["shape_factor", "dedendum"])
    kappa, given = shape_factor_of(t, drive)
    require_rim(drive, t["dedendum"], "h_f")
    p = SToothCurveParams(drive.module, kappa, t["dedendum"], given)
    outline(p, drive.flexspline_teeth, drive.neutral_radius)     # bad geometry: one line naming the key
    return p


def to_table(p: SToothCurveParams) -> dict:
    out = {"type": p.type}
    if p.shape_factor_given:
        out["shape_factor"] = p.shape_factor
    out["dedendum"] = p.dedendum
    return out


def build(p, drive, neutral_radius: float, check_undercut: bool = True) -> ToothShape:
    segments, derived = outline(p, drive.flexspline_teeth, neutral_radius)
    fs = finish_tooth(segments, drive.fs_pitch_radius, neutral_radius, drive.fs_tip_radius, False,
                      f"{SECTION}.shape_factor", "the S curve's pieces")
    return ToothShape(fs, None, derived, (), False)


def free_parameters(p, drive) -> tuple:
    m = drive.module
    return (FreeParameter("shape_factor", "kappa", 0.6, 1.2, ""),
            FreeParameter("dedendum", "h_f", 0.7 * m, 0.98 * p.shape_factor * m))


FAMILY = Family(SToothCurveParams.type, SECTION,
                "Ishikawa's S-tooth given on the FS directly (US 4,823,638; the S curve is the flank)",
                KEYS, OPTIONAL, parse, to_table, build, free_parameters)
