"""The drive as built and under load (docs/asbuilt.md).

modify.py   modifications of the ideal pair (root clearance, thickness allowances, tip relief)
solver.py   the fixed-CS solver: closing angle of every tooth at every wave-generator angle
turn.py     backlash, engaged teeth, transmission error and lost motion over a turn
offsets.py  the FS ring offsets (runout, misalignment) to first order, over each flank's candidate contacts
exact.py    the ring offsets solved exactly at every step (--offsets exact), and the offsets' figures
coning.py   sections across the face width of a cup or hat flexspline
load.py     tooth stiffness, load sharing under torque, root and contact stress
analysis.py everything at once for ``strainwave analyse``

Layer: above design/ (uses design.pipeline's evaluation), below outputs/ and cli/.
"""

#: How the ring offsets enter the turn (``strainwave analyse --offsets``): the first-order model
#: (offsets.py), or exact closing solves at every step (exact.py). Here, not in analysis.py, so that the
#: command line's help names them without loading NumPy.
OFFSET_MODES = ("first-order", "exact")
