"""The load figures' sampling of the generator's turn, and their convergence in the step count.

The load sharing (:func:`strainwave.asbuilt.load.share_steps`) is solved at the K = N Z_G generator
angles of the turn (N = ``--steps`` per CS pitch; :mod:`strainwave.asbuilt.turn`). The load figures
that are extremes over the turn (the peak tooth load and its contact's, the root and Hertz stress at
that tooth, the loaded teeth's range and counts, the loaded contacts' stiffness range) are extremes
over those K samples: the turn between them may load a tooth more. On the as-built example (50 N m)
the peak tooth load reads 513.42 / 517.79 / 519.11 / 517.79 N at 4 / 8 / 12 / 16 steps.

Half the steps at no extra solve: for N even the table of N steps per CS pitch holds the positions of
the table of N / 2 (:func:`strainwave.asbuilt.turn.table_phi`: phi_m at N / 2 is phi_2m at N, bit for
bit), and tooth j at step k of the turn at N / 2 is table entry N / 2 j - k there, entry N j - 2 k here
(:func:`strainwave.asbuilt.turn.table_index`): tooth j at step 2 k of this turn. So every other step of
the turn is the turn at N / 2 (the ring offset depends on the generator angle alone), as long as the
position screen (:func:`strainwave.asbuilt.turn._screened`) decides alike on both grids: where the N
grid has a position within half the screen and the N / 2 grid none, a run at N / 2 solves every
position where this one leaves the far ones open (a CS thinned by about the screen), and they may
differ there. Then as each step's sharing is its own (share_steps solves them side by
side, independently), the sharing at N / 2 steps is rows 0, 2, 4, ... of this one: the peak tooth and
its root stress at N / 2 come from the same solve. Where they differ from those at N by more than
STEP_CONVERGENCE_TOLERANCE (relative), the peak is not converged in the step count. Where they agree,
that bounds nothing between the samples: the peak may sit at a step the two share (the as-built
example's at 4 steps is its 2 steps' peak, 513.42 N both, while 8 steps find 517.79). Tested: the table
and turn at N / 2 are every other entry of those at N bit for bit, and the figures at half the steps
are a run's at N / 2 to 1e-9.
"""

from __future__ import annotations

import numpy as np

from strainwave.asbuilt.load import root_stress

#: Relative difference of the peak tooth load or of its root stress between the sampled steps and half
#: of them beyond which the load peak is said not to be converged in the step count. On the as-built
#: example the peak tooth load moves 0.85 % from 4 to 8 steps and 0.26 % from 8 to 12, the root stress
#: at it 1.85 % and 0.06 %: half a percent is well above the last and below the first.
STEP_CONVERGENCE_TOLERANCE = 0.005


def peak_tooth(tooth, rows=None) -> tuple[int, int]:
    """(step, tooth) of the largest tooth load in ``tooth`` (K, Z_R), over the steps ``rows`` (all when
    None); the first in row order among equal ones, as np.argmax."""
    rows = np.arange(tooth.shape[0]) if rows is None else rows
    row, j = np.unravel_index(int(np.argmax(tooth[rows])), (rows.size, tooth.shape[1]))
    return int(rows[row]), int(j)


def tooth_root_stress(contacts, forces, flank, face_width, root_round, pressure_angle) -> dict:
    """:func:`strainwave.asbuilt.load.root_stress` of one tooth under its loaded contacts: the first two
    of a table position's ``contacts`` (asbuilt.contacts) with their normal ``forces`` (N)."""
    loads = [(c.point, c.normal, float(f)) for c, f in zip(contacts[:2], forces) if f > 0]
    return root_stress(flank, loads, face_width, root_round, pressure_angle)


def step_figures(tooth, forces, index, contacts, steps: int, stress, peak_n: float, root_stress_mpa: float) -> dict:
    """The load figures' sampling and, for an even ``steps``, the peak tooth load and its root stress at
    half the steps: every other row of ``tooth`` (K, Z_R) and ``forces`` (K, 2, Z_R) (N), ``index`` the
    table entry of each (asbuilt.turn.table_index), ``contacts`` each entry's, ``stress`` the root stress
    (MPa) of a tooth's contacts and forces (:func:`tooth_root_stress` with the outline bound); whether
    they differ from those over every step, ``peak_n`` and ``root_stress_mpa``, by more than
    STEP_CONVERGENCE_TOLERANCE (relative)."""
    out = {"load_sampled_steps_per_cs_pitch": steps, "load_sampled_generator_angles": int(tooth.shape[0]),
           "load_step_convergence_tolerance": STEP_CONVERGENCE_TOLERANCE}
    if steps % 2:
        out.update(peak_tooth_load_at_half_steps_n=None, root_stress_at_half_steps_mpa=None,
                   load_change_from_half_steps=None, load_peak_moves_at_half_steps=None,
                   load_step_convergence_note=f"not checked: half of {steps} step{'s' if steps != 1 else ''} per "
                                              "CS pitch is no whole step count (an even --steps gives the check)")
        return out
    row, j = peak_tooth(tooth, np.arange(0, tooth.shape[0], 2))
    half_n = float(tooth[row, j])
    half_mpa = stress(contacts[int(index[row, j])], forces[row, :, j])
    change = max(abs(peak_n - half_n) / peak_n, abs(root_stress_mpa - half_mpa) / root_stress_mpa)
    out.update(peak_tooth_load_at_half_steps_n=half_n, root_stress_at_half_steps_mpa=half_mpa,
               load_change_from_half_steps=change,
               load_peak_moves_at_half_steps=bool(change > STEP_CONVERGENCE_TOLERANCE))
    return out
