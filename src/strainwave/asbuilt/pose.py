"""Where an FS tooth of the drive as built sits against the fixed CS: the pose the closing solve
(:mod:`strainwave.asbuilt.solver`) turns the output from.

Frames and symbols (docs/asbuilt.md): the CS is fixed, its frame g as in
:mod:`strainwave.meshing.circular_spline`. The wave generator's major axis is at polar angle psi
(from y_g towards x_g); FS tooth j sits at body angle a_j = 2 pi j / Z_R + theta_out, theta_out the
output (FS) turn, and at angle phi = a_j - psi from the major axis, where the generator deforms the
FS neutral curve by w(phi), v(phi) and tilts the tooth by mu(phi) (:mod:`strainwave.drive`, in the
design's ``[analysis] kinematics`` reading: :meth:`strainwave.drive.kinematics.HarmonicMotion.wave`). The
tooth frame's origin is then at

    gamma = a_j + v(phi) / r,   o = (r + w(phi)) (sin gamma, cos gamma) + d(psi),   Phi = gamma + mu(phi)

with d the offset of the FS ring (centred on the generator) from the CS axis (:func:`cs_offset`). The
ideal output turn is theta_0(psi) = -psi (Z_G - Z_R) / Z_R (:func:`ideal_output`); with theta_out =
theta_0 this is the paper's motion (Eq. 4) and the ideal CS touches the tooth where it was enveloped
from it. The left flank is posed as the right flank of the
mirrored configuration (x -> -x; the CS is symmetric about its space axes).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from strainwave.drive.kinematics import MotionState
from strainwave.geometry.curves import rotate


@dataclass(frozen=True)
class Gear:
    """What the solver needs of the drive as built."""

    motion: object              #: :class:`strainwave.drive.kinematics.HarmonicMotion` (cam error included),
                                #: in the design's kinematic reading: its ``wave`` gives w, v, mu
    neutral_radius: float       #: r (mm)
    pair: object                #: :class:`strainwave.asbuilt.modify.Pair`


def tooth_state(gear: Gear, body, psi, offset, mirror: bool) -> MotionState:
    """Tooth-frame poses at body angles ``body`` with the major axis at ``psi`` (arrays, rad)."""
    r = gear.neutral_radius
    d = gear.motion.wave(body - psi)
    mu = d.mu
    gamma = body + d.v / r
    rho = r + d.w
    # Turn the whole configuration back by whole CS pitches, so the tooth faces the CS space on its
    # y axis (the CS is periodic; the clearance then needs almost no folding).
    pitch = 2 * gear.pair.half_pitch
    back = -np.round(gamma / pitch) * pitch
    gamma = gamma + back
    origin = np.stack([rho * np.sin(gamma), rho * np.cos(gamma)], axis=-1) + rotate(np.asarray(offset, float), back)
    turn = gamma + mu
    if mirror:
        turn = -turn
        origin[..., 0] *= -1
    zero = np.zeros_like(turn)
    return MotionState(turn, zero, origin, np.zeros_like(origin))


def cs_offset(errors, psi) -> np.ndarray:
    """d(psi) (mm, (n, 2)): the generator's centre (where the FS ring is centred) from the CS axis."""
    psi = np.asarray(psi, dtype=float)

    def vec(e, angle):
        return e * np.stack([np.sin(angle), np.cos(angle)], axis=-1)

    return (vec(errors.wg_runout, psi + errors.wg_runout_phase) + vec(errors.misalignment, errors.misalignment_phase
                                                                      + 0 * psi)
            - vec(errors.cs_runout, errors.cs_runout_phase + 0 * psi))


def ideal_output(psi, drive):
    """theta_0(psi) = -psi (Z_G - Z_R) / Z_R (rad): the output turn of the ideal drive, CS fixed."""
    return -np.asarray(psi) * (drive.circular_spline_teeth - drive.flexspline_teeth) / drive.flexspline_teeth
