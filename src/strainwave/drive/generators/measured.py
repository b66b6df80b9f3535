"""A measured neutral curve: points (polar angle in degrees, radius in mm) from a CSV file.

The file (``[wave_generator] file``, relative to the design file) holds one point a line, ``angle_deg,
radius_mm``, angles from the wave generator's major axis, increasing over less than one turn (a last
point at first + 360 deg closing the curve is accepted and dropped); lines starting with ``#`` and a
header line are skipped. The radius as a function of the polar angle must exist (the curve is
star-shaped about the centre) and be sampled around the whole turn (no gap over MAX_GAP_DEG).

The points are fitted by a periodic quintic smoothing spline rho(psi) (FITPACK ``splrep``, ``per=1``)
whose rms residual is ``smoothing_rms`` (mm; default 1 um, FITPACK meets it to 0.1 %) and is reported. Its perimeter L
is generally not 2 pi r: the curve is scaled by 2 pi r / L (a warning says by how much), which makes
it inextensible; a scale more than MAX_SCALE_CHANGE from 1 is refused (the curve is not of this drive).
w_0 is then its radius at psi = 0 minus r, which must be positive, and its radius at psi = 90 deg must
be below r (the minor axis drawn in). Exact kinematics by default; the small-displacement form is its
modal series (base.ExactCurveGenerator).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import ClassVar

import numpy as np

from strainwave.drive.generators.base import ExactCurveGenerator, GeneratorSpec
from strainwave.drive.neutral_curve import inextensible_polar_curve, perimeter, polar_curve
from strainwave.errors import DesignError

TYPE = "measured"
KEYS = {"file": str, "smoothing_rms": float}
REQUIRED = {"file"}
DEFAULT_KINEMATICS = "exact"

#: Largest angular gap (deg) between neighbouring points around the turn.
MAX_GAP_DEG = 30.0
#: Fewest points.
MIN_POINTS = 16
#: Closing point (at first + 360 deg) may differ from the first by this much (mm).
CLOSURE_TOLERANCE = 1e-6
#: Largest |scale - 1| of the perimeter scaling 2 pi r / L. A neutral curve measured on the drive is
#: off in perimeter by its measuring error only (the example's 0.02 %; 50 K of warming lengthens
#: steel 0.06 %), while 1 % of r is already about w_0 (m (Z_G - Z_R)/2 = 0.8 % of r on the example): a
#: curve that needs more is another drive's, or another surface's (the bore of the example's rim needs
#: 3.3 %), and scaling it would make up the deformation rather than measure it.
MAX_SCALE_CHANGE = 0.01


def read_points(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(angle rad, radius mm) of a CSV curve file; DesignError naming ``wave_generator.file``."""
    key = "wave_generator.file"
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise DesignError(key, f"{path} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DesignError(key, f"cannot read {path}: {exc}") from None
    rows, header = [], False
    for number, line in enumerate(lines, 1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        fields = [f.strip() for f in text.replace(";", ",").split(",")]
        try:
            values = [float(f) for f in fields]
        except ValueError:
            if not rows and not header:
                header = True                               # a header line before the data
                continue
            raise DesignError(key, f"{path.name} line {number}: want 'angle_deg, radius_mm', got {text!r}") from None
        if len(values) != 2 or not all(math.isfinite(v) for v in values) or values[1] <= 0:
            raise DesignError(key, f"{path.name} line {number}: want two finite numbers, angle (deg) and a "
                              f"positive radius (mm), got {text!r}")
        rows.append(values)
    data = np.array(rows, dtype=float).reshape(-1, 2)
    angle, radius = np.radians(data[:, 0]), data[:, 1]
    if angle.size >= 2 and abs(angle[-1] - angle[0] - 2 * math.pi) < 1e-9:
        if abs(radius[-1] - radius[0]) > CLOSURE_TOLERANCE:
            raise DesignError(key, f"the curve is not closed: its radius at {math.degrees(angle[0]):g} and "
                              f"{math.degrees(angle[-1]):g} deg differs by {abs(radius[-1] - radius[0]):.3g} mm")
        angle, radius = angle[:-1], radius[:-1]
    if angle.size < MIN_POINTS:
        raise DesignError(key, f"{path.name} has {angle.size} points; a closed curve needs at least {MIN_POINTS}")
    steps = np.diff(angle)
    if np.any(steps <= 0):
        i = int(np.argmax(steps <= 0))
        raise DesignError(key, f"the angles must increase along the file (a star-shaped curve: one radius per "
                          f"angle), but {math.degrees(angle[i + 1]):g} deg follows {math.degrees(angle[i]):g} deg")
    gaps = np.append(steps, angle[0] + 2 * math.pi - angle[-1])
    if gaps[-1] <= 0 or gaps.max() > math.radians(MAX_GAP_DEG):
        raise DesignError(key, f"the points must go once around the turn with no gap over {MAX_GAP_DEG:g} deg; "
                          f"they span {math.degrees(angle[-1] - angle[0]):.4g} deg with a largest gap of "
                          f"{math.degrees(max(gaps.max(), 0)):.4g} deg: not a closed curve")
    return angle, radius


@dataclass(frozen=True)
class MeasuredSpec(GeneratorSpec):
    file: str                       #: the CSV file, as resolved (absolute)
    angles: tuple                   #: polar angles (rad)
    radii: tuple                    #: radii (mm)
    smoothing_rms: float = 1e-3     #: largest rms residual of the fit (mm)

    type: ClassVar[str] = TYPE

    @cached_property
    def fit(self):
        """(spline of rho(psi), rms residual, largest residual) of the periodic smoothing fit."""
        from scipy.interpolate import BSpline, splrep
        x = np.append(self.angles, self.angles[0] + 2 * math.pi)
        y = np.append(self.radii, self.radii[0])
        tck = splrep(x, y, k=5, per=True, s=len(self.angles) * self.smoothing_rms**2)
        spline = BSpline(*tck, extrapolate="periodic")
        residual = spline(np.asarray(self.angles)) - np.asarray(self.radii)
        return spline, float(np.sqrt(np.mean(residual**2))), float(np.max(np.abs(residual)))

    @cached_property
    def _curve(self):
        spline = self.fit[0]
        d1, d2 = spline.derivative(1), spline.derivative(2)
        breaks = tuple(np.unique(np.mod(spline.t, 2 * math.pi)))
        return (lambda psi: (spline(psi), d1(psi), d2(psi))), breaks

    @cached_property
    def perimeter(self) -> float:
        return perimeter(polar_curve(self._curve[0]), self._curve[1])

    def scale(self, neutral_radius: float) -> float:
        return 2 * math.pi * neutral_radius / self.perimeter

    deformation_key = "wave_generator.file"

    def deformation_of(self, neutral_radius: float) -> float:
        """w_0 (mm): the scaled curve's radius on the major axis minus r."""
        return self.scale(neutral_radius) * float(self.fit[0](0.0)) - neutral_radius

    def file_keys(self) -> dict:
        return {"file": self.file, "smoothing_rms": self.smoothing_rms}

    def build(self, neutral_radius: float, w0: float) -> "MeasuredCurve":
        return MeasuredCurve(self, w0, neutral_radius)

    def validate(self, neutral_radius: float, w0: float) -> None:
        r, s = neutral_radius, self.scale(neutral_radius)
        if abs(s - 1) > MAX_SCALE_CHANGE:
            raise DesignError("wave_generator.file",
                              f"the curve's perimeter {self.perimeter:.6g} mm must lie within "
                              f"{MAX_SCALE_CHANGE * 100:g} % of 2 pi r = {2 * math.pi * r:.6g} mm "
                              f"(drive.neutral_radius r = {r:g} mm); scaling it by {s:.6g} would move its radii by "
                              f"{(1 - 1 / s) * r:+.4g} mm, more than a measuring error: the curve is not this "
                              "drive's neutral curve")
        if not w0 > 0:
            raise DesignError("wave_generator.file", f"the scaled curve's radius at 0 deg is {w0 + r:.6g} mm, "
                              f"not outside r = {r:g} mm: angle 0 must be the major axis")
        minor = s * float(self.fit[0](math.pi / 2))
        if not minor < r:
            raise DesignError("wave_generator.file", f"the scaled curve's radius at 90 deg is {minor:.6g} mm, not "
                              f"inside r = {r:g} mm: a two-wave generator draws the minor axis in, so that the "
                              "FS teeth there come out of the CS")

    def warnings(self, neutral_radius: float) -> tuple:
        s = self.scale(neutral_radius)
        return (f"wave_generator.file: the measured curve's perimeter {self.perimeter:.6f} mm is not 2 pi r = "
                f"{2 * math.pi * neutral_radius:.6f} mm; its radii are scaled by {s:.9f} ({(s - 1) * 1e2:+.4f} %, "
                f"{(s - 1) * neutral_radius * 1e3:+.2f} um at r) to make it inextensible",)


@dataclass(frozen=True)
class MeasuredCurve(ExactCurveGenerator):
    """The fitted, scaled measured curve; for another r or w_0 (sensitivity runs) it is scaled to r and
    its deformation to w_0, then made inextensible again (the shape scale is 1 at the design's own)."""

    spec: MeasuredSpec
    max_radial_deformation: float   #: w_0 (mm)
    neutral_radius: float           #: r (mm)

    name: ClassVar[str] = "measured"

    @cached_property
    def _exact(self):
        r, w0 = self.neutral_radius, self.max_radial_deformation
        radius, breaks = self.spec._curve
        s = self.spec.scale(r)
        gain = w0 / self.spec.deformation_of(r)

        def shape(psi):
            rho, d1, d2 = radius(psi)
            return gain * (s * rho - r), gain * s * d1, gain * s * d2
        return inextensible_polar_curve(shape, r, w0, breaks)

    @property
    def curve_breaks(self) -> tuple:
        return self.spec._curve[1]

    def curve(self, t):
        return self._exact[0](t)

    def description(self) -> str:
        return f"measured curve {Path(self.spec.file).name} ({len(self.spec.angles)} points)"

    def details(self) -> dict:
        _spline, rms, largest = self.spec.fit
        return {"points": len(self.spec.angles), "fit_rms_mm": rms, "fit_max_mm": largest,
                "measured_perimeter_mm": self.spec.perimeter, "perimeter_scale": self.spec.scale(self.neutral_radius),
                "exact_shape_scale": self._exact[1]}


def spec_from_table(values: dict, base_dir) -> MeasuredSpec:
    path = Path(values["file"])
    if not path.is_absolute():
        path = Path(base_dir or ".") / path
    smoothing = values.get("smoothing_rms", 1e-3)
    if not smoothing >= 0:
        raise DesignError("wave_generator.smoothing_rms", f"must be zero or positive (mm), got {smoothing}")
    angle, radius = read_points(path)
    return MeasuredSpec(str(path.resolve()), tuple(angle.tolist()), tuple(radius.tolist()), smoothing)
