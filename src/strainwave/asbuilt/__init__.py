"""The drive as built and under load (docs/asbuilt.md).

modify.py   modifications of the ideal pair (root clearance, thickness allowances, tip relief)
solver.py   the fixed-CS solver: closing angle of every tooth at every wave-generator angle
turn.py     backlash, engaged teeth, transmission error and lost motion over a turn
coning.py   sections across the face width of a cup or hat flexspline
load.py     tooth stiffness, load sharing under torque, root and contact stress
analysis.py everything at once for ``strainwave analyse``

Layer: above design/ (uses design.pipeline's evaluation), below outputs/ and cli/.
"""
