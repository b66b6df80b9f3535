"""Design procedure: the paper's optimisation loop (its Fig. 2) and a global constrained optimiser.

Both work on the double-circular-arc rack of a design and leave the drive (Z_R, Z_G, m, r, w_0, h_n)
and the wave generator alone. Every candidate is built through the design-file dict
(:func:`~strainwave.design.suggest.design_to_dict` -> :func:`~strainwave.design.files.design_from_dict`), with
lengths rounded to 1 nm, so the design that was evaluated is exactly the one written to the file.
A candidate whose geometry cannot be built (DesignError, GeometryError, or a ValueError from the
envelope stage) is a failed candidate with its reason, never a crash.

Free variables. l_a is derived from tangency (``l_a = (rho_a - e_a sin a_0)/cos a_0 - S_a/2``), so it
is never a free variable itself: the paper loop moves (l_a, e_a) and derives rho_a from them
(``rho_a = (l_a + S_a/2) cos a_0 + e_a sin a_0``, rho_f following at a fixed rho_f/rho_a); the global
method moves the file's keys a_0, rho_a, rho_f/rho_a, e_a, e_f and keeps l_a inside its box by a
constraint.

What the searches learnt about the design space (paper-notes, "design space"; docs/readings.md,
"Robustness"): with the other parameters fixed, raising e_a (or lowering l_a) moves the CS addendum
from the FS addendum's envelope E_A to the FS dedendum's E_D. On the E_A side the FS tip corner forms
part of the CS wall near its tip (edge contact); on the E_D side E_D sticks out of E_A (and further on
the meshing collapses to a few degrees). With R_f above 0.4 m every rack whose E_D lies inside E_A has
edge contact, so the designs that pass every check lie in the thin band between, where E_D stands out
of E_A just enough to cover the corner's path and no more than the containment tolerance (0.05 um):
0.02-0.15 um of e_a wide, since E_D-outside grows by 0.3-0.5 um per um of e_a. Both methods therefore
search e_a for that band (:func:`band_search`: steps until the band is bracketed, then regula falsi
on E_D-outside alternating with bisection, to a tenth of the containment tolerance); the global
method does so on its best candidates after the evolutionary search and then finds both ends of the
passing stretch and takes its middle (the design furthest from both cliffs). At the top of the band
the meshing area is set by where the FS tip corner leaves the CS tip corner, so it grows as the FS tip
thins (a larger e_f or a smaller rho_f/rho_a), which R_f resists.

The rack addendum h_a shapes only the FS root (the band does not move with it) but sets the full tip
round R_a; where the band lies above the e_a at which R_a keeps 0.4 m (the paper's drive with the
example's h_a), the global method lowers h_a, never below h_n/2 + 0.2 m
(:func:`~strainwave.design.optimise.candidates.addendum_for_tip_round`).

Default objective of the global method (:class:`Objective`): the meshing area first (weight 1000: a
thousandth of a percent of area is worth a percent of contact), the contact measure second, the
largest clearance while meshing and the E_A/E_D gap as tie-breakers.

Safeguards of the global method. During the search (never in the checks themselves) the rounds
must exceed 0.4 m by ``round_margin`` and the containment, gap and interference figures must sit
``limit_margin`` of their limits inside them; a candidate passing the bare checks but not a margin
is still kept as a fallback. After the search the best passing candidates are walked along the band
(:func:`polish`), the leading ones centred in it, and up to ``confirm`` of them, best first, are
re-evaluated at the default accuracy: the first that passes there is returned, so a failing design is
written only when no confirmed candidate passed (and a note says so). That fallback is the candidate
nearest to passing by :func:`~strainwave.design.optimise.candidates.closeness` (its largest single
normalised violation first, not the sum, which preferred a root round 3.5x too small to two checks
missed by hundredths of a micrometre).
"""

from __future__ import annotations


from strainwave.design.optimise.band import POLISH_STEPS, Step, band_search, polish, side
from strainwave.design.optimise.candidates import (BAND_CHECKS, CHECK_CODES, CONVEX_OFFSET_RANGE, CONVEX_OFFSET_WIDE,
                                                   DEFAULT_FREE, SEARCH_ACCURACY, Objective, Outcome, Progress,
                                                   Settings, Variable, assess, band_fixable, convex_offset,
                                                   describe, from_offset_and_shift, pressure_angle_range,
                                                   score_of, variables, violations, with_rack_values)
from strainwave.design.optimise.global_search import optimise_global, optimise_in_box, perturbations
from strainwave.design.optimise.paper import Result, paper_loop
from strainwave.design.optimise.robustness import Robustness, robustness

__all__ = ["BAND_CHECKS", "CHECK_CODES", "CONVEX_OFFSET_RANGE", "CONVEX_OFFSET_WIDE", "DEFAULT_FREE", "POLISH_STEPS",
           "SEARCH_ACCURACY", "Objective", "Outcome", "Progress", "Result", "Robustness", "Settings", "Step",
           "Variable", "assess", "band_fixable", "band_search", "convex_offset", "describe",
           "from_offset_and_shift", "optimise_global", "optimise_in_box", "paper_loop", "perturbations", "polish",
           "pressure_angle_range", "robustness", "score_of", "side", "variables", "violations", "with_rack_values"]
