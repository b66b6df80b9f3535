"""Load sharing over uncoupled springs (one contact a tooth), for the tests: asbuilt.load.share_teeth
with one contact per tooth and a 1 x 1 compliance 1 / k."""

import numpy as np

from strainwave.asbuilt.load import Sharing, share_teeth


def share(delta, lever, stiffness, torque_nmm: float) -> Sharing:
    """Teeth closing at ``delta`` (n,) (rad, NaN: open) with levers (mm/rad) and stiffness (N/mm; 0: no
    spring) carrying ``torque_nmm``: the forces (n,) (N)."""
    delta = np.asarray(delta, float)
    k = np.broadcast_to(np.asarray(stiffness, float), delta.shape)
    s = share_teeth(np.where(k > 0, delta, np.nan)[:, None], np.asarray(lever, float)[:, None],
                    (1 / np.where(k > 0, k, 1.0))[:, None, None], torque_nmm)
    return Sharing(s.turn, s.force[:, 0], s.stiffness)
