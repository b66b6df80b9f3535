"""The wave-generator interface: a small-displacement deformation and an exact neutral curve.

Symbols: phi is the polar angle of an FS point on the *undeformed* neutral curve, measured from the
wave generator's major axis (rad); w(phi) is the radial and v(phi) the tangential displacement of the
neutral curve (mm, v positive in the sense of increasing phi); w_0 = w(0) is the largest radial
deformation.

Every generator gives both readings of the deformed FS (:mod:`strainwave.drive.kinematics` uses them):

* :meth:`WaveGenerator.deformation`: the small-displacement form (w, v, dw/dphi, d2w/dphi2) of the
  paper's Eq. 2-4, inextensible to first order, dv/dphi = -w. For an inextensible thin ring every such
  form is a modal series w = sum a_k cos k phi over k >= 2 (modes 0 and 1 carry no bending), curvature
  change Delta kappa = -(w + w'')/r^2 (references.md section 1.1).
* :meth:`WaveGenerator.curve`: the exact deformed neutral curve z(t), perimeter 2 pi r
  (:mod:`strainwave.drive.neutral_curve`), with ``curve_breaks`` where its derivatives jump.

A generator module (one per ``[wave_generator] type``) declares ``TYPE``, ``KEYS`` (design-file keys
and kinds besides ``type``), ``REQUIRED``, ``DEFAULT_KINEMATICS`` and ``spec_from_table``; its spec
(a frozen dataclass holding the file's values) has ``type``, ``file_keys()`` and ``build(r, w0)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from strainwave.drive.neutral_curve import ArcLength, arc_length, exact_pose, inextensible_material_curve


@dataclass(frozen=True)
class Deformation:
    """w, v and the derivatives of w (mm per rad^k) at an array of phi (small-displacement form)."""

    w: np.ndarray
    v: np.ndarray
    dw: np.ndarray
    d2w: np.ndarray


def modal_deformation(phi, cos_terms: dict, sin_terms: dict | None = None) -> Deformation:
    """w = sum a_k cos k phi + b_k sin k phi (k >= 2) and v = -integral of w (dv/dphi = -w)."""
    phi = np.asarray(phi, dtype=float)
    w = np.zeros_like(phi)
    v, dw, d2w = w.copy(), w.copy(), w.copy()
    for terms, odd in ((cos_terms, False), (sin_terms or {}, True)):
        for k, a in terms.items():
            c, s = np.cos(k * phi), np.sin(k * phi)
            if odd:
                c, s = s, -c          # sin k phi = cos(k phi - pi/2): the same formulas, shifted
            w += a * c
            v -= a * s / k
            dw -= a * k * s
            d2w -= a * k * k * c
    return Deformation(w, v, dw, d2w)


class WaveGenerator:
    """Base of every wave generator: subclasses give ``name``, ``neutral_radius``,
    ``max_radial_deformation``, :meth:`deformation`, :meth:`curve`, :meth:`description`."""

    curve_breaks: tuple = ()

    def deformation(self, phi) -> Deformation:
        raise NotImplementedError

    @staticmethod
    def joint_deformation(generators, phi, member) -> Deformation | None:
        """The deformation of ``generators[member[i]]`` at each ``phi[i]`` (1-D arrays) in one evaluation,
        the values each one's own :meth:`deformation` gives, or None where they cannot share one.

        They can where they are of one type that evaluates jointly and agree in its :meth:`_joint_key`:
        each one's :meth:`_joint_parameters` are gathered per point (along the last axis) and
        :meth:`_joint_evaluation` evaluates them all at once."""
        first = generators[0]
        key = first._joint_key()
        if key is None or not all(type(g) is type(first) and g._joint_key() == key for g in generators):
            return None
        per_point = np.array([g._joint_parameters() for g in generators]).T.take(member, axis=-1)
        return first._joint_evaluation(phi, per_point)

    def _joint_key(self):
        """What generators of this type must have in common (compared with ==) to share one evaluation,
        or None where they share none (the default)."""
        return None

    def _joint_parameters(self):
        """The parameters in which generators of one :meth:`_joint_key` differ (a float or a 1-D sequence)."""
        raise NotImplementedError

    def _joint_evaluation(self, phi, per_point) -> Deformation:
        """The deformation at ``phi`` with :meth:`_joint_parameters` ``per_point`` (their last axis along phi)."""
        raise NotImplementedError

    def curve(self, t):
        raise NotImplementedError

    def description(self) -> str:
        raise NotImplementedError

    def details(self) -> dict:
        """Figures of the generator itself (semi-axes, fit error...) for the summary and the JSON."""
        return {}

    @cached_property
    def arc(self) -> ArcLength:
        return arc_length(self.curve, self.curve_breaks)

    def exact_pose(self, phi):
        return exact_pose(self.arc, self.neutral_radius, phi)


class SmallDisplacementGenerator(WaveGenerator):
    """A generator defined by its small-displacement form w(phi); its exact curve is the paper's
    deformed curve made inextensible, the vertex kept at r + w0
    (:func:`~strainwave.drive.neutral_curve.inextensible_material_curve`)."""

    @cached_property
    def _exact(self):
        return inextensible_material_curve(self.deformation, self.neutral_radius, self.max_radial_deformation,
                                           self.curve_breaks)

    def curve(self, t):
        return self._exact[0](t)

    def details(self) -> dict:
        return {"exact_shape_scale": self._exact[1]}


#: Samples per turn of the harmonic analyses of w; harmonics above a quarter of it are dropped.
HARMONIC_SAMPLES = 512


def harmonics(w_of_phi) -> tuple[np.ndarray, np.ndarray]:
    """(a_k, b_k), k = 0 .. HARMONIC_SAMPLES/4, of w(phi) = sum a_k cos k phi + b_k sin k phi over a turn."""
    n = HARMONIC_SAMPLES
    f = np.fft.rfft(w_of_phi(np.arange(n) * (2 * math.pi / n))) / n
    keep = n // 4 + 1
    a, b = 2 * f.real[:keep], -2 * f.imag[:keep]
    a[0] /= 2
    return a, b


class ExactCurveGenerator(WaveGenerator):
    """A generator defined by its exact neutral curve; its small-displacement form is the modal series
    of w(phi) = rho - r in the material angle, k >= 2 (the mean, second order in w0/r, and the rigid
    shift k = 1 carry no bending and are dropped)."""

    @cached_property
    def material_harmonics(self) -> tuple[np.ndarray, np.ndarray]:
        """(a_k, b_k) of w = rho(phi) - r at the material angle phi (:func:`harmonics`)."""
        return harmonics(lambda phi: self.exact_pose(phi).radius - self.neutral_radius)

    @cached_property
    def _modal_terms(self):
        a, b = self.material_harmonics
        size = max(abs(self.max_radial_deformation), 1e-300)
        cos_terms = {k: float(a[k]) for k in range(2, a.size) if abs(a[k]) > 1e-15 * size}
        sin_terms = {k: float(b[k]) for k in range(2, b.size) if abs(b[k]) > 1e-15 * size}
        return cos_terms, sin_terms

    def deformation(self, phi) -> Deformation:
        return modal_deformation(phi, *self._modal_terms)


#: Relative gain by which a zoom sample must beat the peak found so far: above the rounding noise of
#: Delta kappa on an exact curve (at most 3e-14 relative on the examples), so that noise moves no peak.
PEAK_NOISE = 1e-12


def curvature_extreme(curvature_change, period: float = 2 * math.pi, samples: int = 1440):
    """Largest |Delta kappa| (1/mm) over a turn and the phi (rad, on [0, period)) where it occurs: the
    largest of ``samples`` points spaced evenly on [0, period), then four zooming rounds of 33 samples
    about it, each 1/16 as wide (pure NumPy, so the design summary loads no SciPy).

    A zoom sample replaces the peak only where it is larger by more than :data:`PEAK_NOISE`: a flat peak
    on the seam phi = 0 (the major axis of a symmetric generator) then stays at 0, where rounding noise
    would move it a few 1e-8 rad below the seam, which reads 360.00 deg. That locates a peak to about
    1e-6 rad (|Delta kappa| falls by about 2 (phi - phi_peak)^2 relative on the examples)."""
    phi = np.arange(samples) * (period / samples)
    values = np.abs(curvature_change(phi))
    k = int(np.argmax(values))
    centre, value, half = float(phi[k]), float(values[k]), period / samples
    for _ in range(4):
        local = np.linspace(centre - half, centre + half, 33)
        local_values = np.abs(curvature_change(local))
        j = int(np.argmax(local_values))
        if local_values[j] > value * (1.0 + PEAK_NOISE):
            centre, value = float(local[j]), float(local_values[j])
        half /= 16.0
    angle = float(np.mod(centre, period))
    # np.mod of a negative within half an ulp of the seam rounds up to the period itself.
    return value, angle if angle < period else 0.0


class GeneratorSpec:
    """Defaults of a generator's spec (the design file's values): w_0 from [drive], no keys besides
    ``type``, nothing to check beyond each key's own rule, no warnings."""

    #: The design-file key of the generator's data that sets w_0 (where :meth:`deformation_of` does).
    deformation_key = "drive.max_radial_deformation"

    def deformation_of(self, neutral_radius: float) -> float | None:
        """w_0 (mm) where the generator's own data set it, else None (it comes from [drive])."""
        return None

    def file_keys(self) -> dict:
        return {}

    def validate(self, neutral_radius: float, w0: float) -> None:
        """Raise DesignError where the drive's r and w_0 cannot be built with this generator."""

    def warnings(self, neutral_radius: float) -> tuple:
        return ()
