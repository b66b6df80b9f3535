"""The paper's optimisation loop (its Fig. 2), literally, reporting every iteration."""

from __future__ import annotations

import time
from dataclasses import dataclass

from strainwave.design.budget import Budget, BudgetSpent
from strainwave.design.files import Design
from strainwave.design.optimise.band import Step, band_search
from strainwave.design.optimise.candidates import (SEARCH_ACCURACY, Outcome, Progress, _require_arc_rack, assess,
                                                   closeness, convex_offset, describe, with_rack_values)
from strainwave.design.pipeline import Accuracy, evaluate

# ------------------------------------------------------------------------------------- paper loop
@dataclass(frozen=True)
class Result:
    """The outcome of a method: the best design, its confirmation at the default accuracy, the history."""

    method: str
    start: Outcome
    best: Outcome
    confirmed: object           #: the full Evaluation of the best design at the default accuracy
    steps: tuple
    evaluations: int
    seconds: float
    notes: tuple = ()
    robustness: object = None   #: :class:`~strainwave.design.optimise.robustness.Robustness` of the result


def paper_loop(design: Design, accuracy: Accuracy = SEARCH_ACCURACY, max_iterations: int = 200,
               progress: bool = True, budget: Budget | None = None) -> Result:
    """The paper's loop (Fig. 2), literally, reporting every iteration.

    1. FS tip thickness >= 0.2 m? If not, lower e_f (0.01 m steps; a smaller e_f thickens the FS tip).
    2. Solve the CS: meshing area > 30 %, E_A contains E_D, gap <= its limit? If not, modify l_a and
       e_a: e_a is bisected at fixed l_a (:func:`band_search`); when the band is not found at that
       l_a, l_a moves by 0.0125 m, alternately below and above the start (0.55-0.90 m).
    3. Interference and edge contact: a failure sends the loop back to step 2 (an edge contact means
       E_A still forms the CS near its tip: raise e_a).
    The rounds and undercut checks are judged at the end like the rest; rho_a follows (l_a, e_a) by
    tangency and rho_f keeps its ratio to rho_a, so both stay near the paper's ranges.

    Every evaluation, the final one at the default accuracy included, spends one of ``budget`` (a
    hard cap, at least 2); when it is spent the loop stops on the least violating design it saw.
    """
    _require_arc_rack(design)
    t0 = time.perf_counter()
    budget = budget if budget is not None else Budget()
    if budget.left is not None and budget.left < 2:
        raise ValueError("the paper loop needs an evaluation budget of at least 2")
    search = budget.share(None if budget.left is None else budget.left - 1)
    prog = Progress(progress, budget.root.limit, budget.root.used)
    steps: list[Step] = []
    seen: list[Outcome] = []
    notes: list[str] = []
    m = design.rack.module

    def record(stage, outcome, action):
        steps.append(Step(len(steps) + 1, stage, outcome, action))
        prog.line(budget.root.used, f"{stage}: {describe(outcome)} -> {action}")

    def run(d):
        search.spend()
        seen.append(assess(d, accuracy))
        return seen[-1]

    start = run(design)
    try:
        best = _loop(design, start, run, record, steps, max_iterations, m)
    except BudgetSpent:
        best = min(seen, key=closeness)
        share = "" if budget.limit == budget.root.limit else f"its share ({budget.limit}) of "
        notes.append(f"the paper loop spent {share}the evaluation budget ({budget.root.limit}) after "
                     f"{len(steps)} iterations; the least violating design seen is kept")
    budget.spend()
    confirmed = evaluate(best.design)
    return Result("paper", start, best, confirmed, tuple(steps), budget.used, time.perf_counter() - t0,
                  tuple(notes))


def _loop(design, start, run, record, steps, max_iterations, m) -> Outcome:
    """Steps 1-3 of :func:`paper_loop` from its start; the best outcome."""
    current = design
    o = start
    # Step 1: the FS tip thickness, by e_f.
    while o.built and o.violations["FS tip thickness"] > 0 and len(steps) < max_iterations:
        e_f = current.rack.concave_center_shift - 0.01 * m
        record("e_f", o, f"FS tip too thin: lower e_f to {e_f / m:.4f} m_n")
        current = with_rack_values(current, concave_center_shift=e_f)
        o = run(current)
    best = o
    if o.passed:
        record("check", o, "all checks pass: stop")
    else:
        l_start, e_start = convex_offset(current), current.rack.convex_center_shift
        offsets = [l_start] + [l_start + sign * k * 0.0125 * m for k in range(1, 30) for sign in (-1, 1)]
        for l_a in offsets:
            if not 0.55 * m <= l_a <= 0.90 * m or len(steps) >= max_iterations:
                continue
            found = band_search(current, l_a, e_start, run, record)
            if found is not None:
                best = found
                break
        else:
            best = min((s.outcome for s in steps), key=closeness)
    return best


