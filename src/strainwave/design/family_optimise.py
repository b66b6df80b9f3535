"""Optimising a design of any tooth family over the family's own free parameters and box.

The double-circular-arc rack has its tailored methods (:mod:`strainwave.design.optimise`); every other
family (:mod:`strainwave.geometry.families`) declares its free parameters with a box
(``Family.free_parameters``) and is searched here by SciPy's differential evolution. Each candidate
is built through the design-file dict (lengths rounded to 1 nm), so the design evaluated is the one
written. Score (minimised): a failed check costs 10 (so every passing design beats every failing one),
then the global method's objective (:func:`strainwave.design.optimise.candidates.score_of`: the smooth
meshing area first, the conjugate contact share second, near contact and the largest clearance while
meshing as tie-breakers). The best candidate is re-evaluated at the default accuracy and its
robustness found as the rack optimiser's is (:mod:`strainwave.design.optimise.robustness`): each free
parameter moved alone by +-its manufacturing tolerance, then its margin, so the command prints the
same robustness table. The evaluations those moves need are kept from the search.
"""

from __future__ import annotations

import math
import time

from strainwave.design.budget import Budget, BudgetSpent
from strainwave.design.files import Design, design_from_dict
from strainwave.design.optimise import SEARCH_ACCURACY, Objective, Outcome, Result
from strainwave.design.optimise.candidates import score_of
from strainwave.design.optimise.robustness import Direction, Tolerances, budgeted_judge, robustness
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


def value_of(design: Design, key: str) -> float:
    """The family table's value of ``key``, as the design file has it."""
    return float(design_to_dict(design)[design.family.section][key])


def directions(design: Design, tolerances: Tolerances = Tolerances()) -> tuple:
    """The family's free parameters as robustness :class:`Direction` objects (tolerance per unit:
    :class:`~strainwave.geometry.families.base.FreeParameter`)."""
    m = design.drive.module
    out = []
    for p in design.family.free_parameters(design.tooth, design.drive):
        tol = {"deg": tolerances.angle_deg, "mm": tolerances.length}.get(p.unit, tolerances.length / m)
        out.append(Direction(p.key, p.symbol, p.unit, tol,
                             lambda d, move, key=p.key: with_values(d, {key: value_of(d, key) + move})))
    return tuple(out)


def assess(design: Design, objective: Objective = Objective(), accuracy=SEARCH_ACCURACY) -> Outcome:
    """One candidate's Outcome; a design that cannot be built is a failed Outcome with its reason."""
    try:
        ev = evaluate(design, accuracy, sensitivity=False)
    except (DesignError, GeometryError, ValueError) as exc:
        return Outcome(design, None, (), math.inf, {}, math.inf, f"{type(exc).__name__}: {exc}")
    f = ev.figures
    failed = {c.name: 1.0 for c in ev.checks if not c.passed}
    score = FAILED_CHECK_COST * len(failed) + score_of(f, design.drive.module, objective)
    if not math.isfinite(score):
        return Outcome(design, None, (), math.inf, {}, math.inf, "non-finite figures")
    return Outcome(design, f, tuple(ev.checks), float(len(failed)), failed, score)


def optimise_family(design: Design, seed: int = 0, max_evaluations: int = 300, objective: Objective = Objective(),
                    progress: bool = False, budget: Budget | None = None, tolerances: Tolerances = Tolerances(),
                    margins: bool = True) -> Result:
    """Differential evolution over the family's free parameters (module doc); with ``budget``, every
    evaluation spends one of it (a hard cap: the search stops where it is spent; the confirmation and
    the moves by +-each tolerance are kept for the end, the margins get what is left)."""
    from scipy.optimize import differential_evolution
    free = design.family.free_parameters(design.tooth, design.drive)
    started = time.perf_counter()
    budget = budget if budget is not None else Budget()
    keep = 2 * len(free) + 1
    search = budget.share(None if budget.left is None else max(1, budget.left - keep))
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
    generations = max(1, max_evaluations // (popsize * max(1, len(free))) - 1)
    spent = False
    if free:
        try:
            differential_evolution(cost, [(p.low, p.high) for p in free], seed=seed, popsize=popsize,
                                   maxiter=generations, polish=False, tol=0.0, init="sobol", disp=progress)
        except BudgetSpent:
            spent = True
    budget.spend()
    confirmed = evaluate(best[0].design)
    notes = (f"{design.family.type}: free {', '.join(f'{p.symbol} [{p.low:.6g}, {p.high:.6g}]' for p in free) or 'none'}",)
    if spent:
        notes += (f"the search stopped at the evaluation budget ({budget.root.limit})",)
    if not confirmed.passed:
        notes += ("no candidate passed every check; the best-scoring one is written",)
    try:
        rob = robustness(best[0].design, directions(best[0].design, tolerances), tolerances, margins=margins,
                         failing=budgeted_judge(budget))
    except BudgetSpent:
        rob = None
        notes += ("the evaluation budget left no moves by the tolerances: robustness not assessed",)
    if rob is not None and not all(mg.complete for mg in rob.margins):
        notes += ("the evaluation budget ran out while the robustness margins were searched; those marked are "
                  "lower bounds",)
    return Result("family", start, best[0], confirmed, (), budget.used, time.perf_counter() - started, notes, rob)
