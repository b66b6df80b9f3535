"""Optimising a design of any tooth family over the family's own free parameters and box.

The double-circular-arc rack has its tailored methods (:mod:`strainwave.design.optimise`); every other
family (:mod:`strainwave.geometry.families`) declares its free parameters with a box
(``Family.free_parameters``) and is searched here by SciPy's differential evolution. Each candidate
is built through the design-file dict (lengths rounded to 1 nm), so the design evaluated is the one
written. Score (minimised): a failed check costs 10 (so every passing design beats every failing one),
then the global method's default objective, the meshing area first (weight 1000 per unit share) and
the contact measure second (:class:`strainwave.design.optimise.Objective`), the largest clearance while
meshing as a tie-breaker. The best candidate is re-evaluated at the default accuracy.
"""

from __future__ import annotations

import math
import time

from strainwave.design.budget import Budget, BudgetSpent
from strainwave.design.files import Design, design_from_dict
from strainwave.design.optimise import SEARCH_ACCURACY, Objective, Outcome, Result
from strainwave.design.pipeline import evaluate
from strainwave.design.suggest import LENGTH_DIGITS, design_to_dict
from strainwave.errors import DesignError, GeometryError

#: Cost of one failed check in the score.
FAILED_CHECK_COST = 10.0


def with_values(design: Design, values: dict) -> Design:
    """``design`` with the family table's keys replaced (via the design-file dict, nm lengths)."""
    data = design_to_dict(design)
    table = data[design.family.section]
    for key, value in values.items():
        table[key] = round(float(value), 9 if key.endswith("_deg") else LENGTH_DIGITS)
    return design_from_dict(data, design.name)


def assess(design: Design, objective: Objective = Objective(), accuracy=SEARCH_ACCURACY) -> Outcome:
    """One candidate's Outcome; a design that cannot be built is a failed Outcome with its reason."""
    try:
        ev = evaluate(design, accuracy, sensitivity=False)
    except (DesignError, GeometryError, ValueError) as exc:
        return Outcome(design, None, (), math.inf, {}, math.inf, f"{type(exc).__name__}: {exc}")
    f = ev.figures
    failed = {c.name: 1.0 for c in ev.checks if not c.passed}
    clearance = f["max_clearance_in_meshing_zone_mm"]
    score = (FAILED_CHECK_COST * len(failed) - objective.area * f["meshing_area_percent"] / 100
             - objective.contact * f["contact_percent"] / 100
             + objective.clearance * (clearance if clearance == clearance else 0.0) / (0.01 * design.drive.module))
    return Outcome(design, f, tuple(ev.checks), float(len(failed)), failed, score)


def optimise_family(design: Design, seed: int = 0, max_evaluations: int = 300, objective: Objective = Objective(),
                    progress: bool = False, budget: Budget | None = None) -> Result:
    """Differential evolution over the family's free parameters (module doc); with ``budget``, every
    evaluation spends one of it (a hard cap: the search stops where it is spent, one kept for the end)."""
    from scipy.optimize import differential_evolution
    free = design.family.free_parameters(design.tooth, design.drive)
    started = time.perf_counter()
    budget = budget if budget is not None else Budget()
    search = budget.share(None if budget.left is None else budget.left - 1)
    search.spend()
    start = assess(design, objective)
    best = [start]
    count = [1]

    def cost(x):
        values = {p.key: v for p, v in zip(free, x)}
        try:
            candidate = with_values(design, values)
        except DesignError:
            return 1e6
        search.spend()
        o = assess(candidate, objective)
        count[0] += 1
        if o.score < best[0].score:
            best[0] = o
        return o.score if math.isfinite(o.score) else 1e6

    popsize = 5
    generations = max(1, max_evaluations // (popsize * len(free)) - 1)
    spent = False
    try:
        differential_evolution(cost, [(p.low, p.high) for p in free], seed=seed, popsize=popsize,
                               maxiter=generations, polish=False, tol=0.0, init="sobol", disp=progress)
    except BudgetSpent:
        spent = True
    budget.spend()
    confirmed = evaluate(best[0].design)
    notes = (f"{design.family.type}: free {', '.join(f'{p.symbol} [{p.low:.6g}, {p.high:.6g}]' for p in free)}",)
    if spent:
        notes += (f"the search stopped at the evaluation budget ({budget.root.limit})",)
    if not confirmed.passed:
        notes += ("no candidate passed every check; the best-scoring one is written",)
    return Result("family", start, best[0], confirmed, (), count[0], time.perf_counter() - started, notes)
