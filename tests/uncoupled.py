"""One generator step's load sharing, for the tests: asbuilt.load.share_steps at one step (share_teeth),
and over uncoupled springs, one contact a tooth and a 1 x 1 compliance 1 / k (share)."""

from dataclasses import dataclass

import numpy as np

from strainwave.asbuilt.load import share_steps


@dataclass(frozen=True)
class Sharing:
    turn: float                 #: Delta (rad), the output's turn past the ideal position under T
    force: np.ndarray           #: normal force on each contact (N), (n,) or (n, c) as given
    stiffness: float            #: dT/dDelta (N mm / rad)

    @property
    def loaded(self) -> int:
        return int(np.count_nonzero(self.force > 0))

    @property
    def peak(self) -> float:
        return float(np.max(self.force)) if self.force.size else 0.0


def share_teeth(delta, lever, compliance, torque_nmm: float) -> Sharing:
    """:func:`strainwave.asbuilt.load.share_steps` at one generator step: delta, lever (n, c),
    compliance (n, c, c)."""
    turn, force, slope = share_steps(np.asarray(delta, float)[None], np.asarray(lever, float)[None],
                                     np.asarray(compliance, float)[None], torque_nmm)
    return Sharing(float(turn[0]), force[0], float(slope[0]))


def share(delta, lever, stiffness, torque_nmm: float) -> Sharing:
    """Teeth closing at ``delta`` (n,) (rad, NaN: open) with levers (mm/rad) and stiffness (N/mm; 0: no
    spring) carrying ``torque_nmm``: the forces (n,) (N)."""
    delta = np.asarray(delta, float)
    k = np.broadcast_to(np.asarray(stiffness, float), delta.shape)
    s = share_teeth(np.where(k > 0, delta, np.nan)[:, None], np.asarray(lever, float)[:, None],
                    (1 / np.where(k > 0, k, 1.0))[:, None, None], torque_nmm)
    return Sharing(s.turn, s.force[:, 0], s.stiffness)
