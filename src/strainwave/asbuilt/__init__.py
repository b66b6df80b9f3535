"""The drive as built and under load (docs/asbuilt.md).

modify.py       modifications of the ideal pair (root clearance, thickness allowances, tip relief)
pose.py         an FS tooth's pose against the fixed CS, the ring offset
solver.py       the fixed-CS solver: closing angle of every tooth at every wave-generator angle
carrying.py     which FS samples carry torque (the radial-contact rule)
levers.py       the lever arm and offset gradient of a closing, at the exact contact
turn.py         backlash, engaged teeth, transmission error and lost motion over a turn
turn_figures.py the turn's figures
extremes.py     the TE's extremes refined between the samples
offsets.py      the FS ring offsets (runout, misalignment) to first order, over each flank's candidate contacts
offset_check.py the first-order offsets checked by exact solves
exact.py        the ring offsets solved exactly at every step (--offsets exact), and the offsets' figures
coning.py       sections across the face width of a cup or hat flexspline
contacts.py     where each tooth touches under load, its second contact
load.py         tooth stiffness, load sharing under torque, root and contact stress
load_steps.py   the load figures at half the steps
analysis.py     everything at once for ``strainwave analyse``

Layer: above design/ (uses design.pipeline's evaluation), below outputs/ and cli/.
"""

import math

#: How the ring offsets enter the turn (``strainwave analyse --offsets``): the first-order model
#: (offsets.py), or exact closing solves at every step (exact.py). Here, not in analysis.py, so that the
#: command line's help names them without loading NumPy.
OFFSET_MODES = ("first-order", "exact")

#: Arcseconds per radian: angles at the output are reported in arcseconds.
ARCSEC = math.degrees(1.0) * 3600.0
