"""The global method: seeded differential evolution with every check as a constraint, then band searches,
a polish along the band and confirmation at the default accuracy (package doc)."""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from strainwave.design.budget import Budget, BudgetSpent
from strainwave.design.files import Design
from strainwave.design.optimise.band import BAND_REFINE, CENTRED, Step, band_search, centred, polish, seeds
from strainwave.design.optimise.candidates import (CONVEX_OFFSET_RANGE, CONVEX_OFFSET_WIDE, DE_SHARE, Outcome,
                                                   Progress, Settings, _require_arc_rack, addendum_for_tip_round,
                                                   assess, band_fixable,
                                                   closeness, convex_offset, describe, variables, with_rack_values,
                                                   with_root_round)
from strainwave.design.optimise.paper import Result, paper_loop
from strainwave.design.optimise.robustness import Tolerances, budgeted_judge, robustness
from strainwave.design.pipeline import evaluate
from strainwave.design.suggest import design_to_dict

# ------------------------------------------------------------------------------------ global method
def _bounds(design: Design, settings: Settings) -> list[tuple[float, float]]:
    vs = variables(design.drive.ratio)
    return [getattr(vs[name], "recommended" if settings.box == "recommended" else "wide") for name in settings.free]


def _design_of(design: Design, free: tuple, x) -> Design:
    """The design for a vector x of the free variables (lengths in m, a_0 in deg, rho_f as rho_f/rho_a)."""
    m = design.rack.module
    r = design.rack
    values = dict(zip(free, x))
    rho_a = values.get("convex_radius", r.convex_radius / m) * m
    ratio = values.get("concave_ratio", r.concave_radius / r.convex_radius)
    out = {"convex_radius": rho_a, "concave_radius": ratio * rho_a}
    if "pressure_angle" in values:
        out["pressure_angle_deg"] = values["pressure_angle"]
    for name in ("convex_center_shift", "concave_center_shift"):
        if name in values:
            out[name] = values[name] * m
    return with_rack_values(design, **out)


def perturbations(design: Design, settings: Settings) -> list[tuple[str, Design]]:
    """The best design moved by +-``perturbation`` in each free variable (m for lengths, 10x deg for a_0)."""
    m = design.rack.module
    r = design.rack
    h = settings.perturbation
    out = []
    for name in settings.free:
        for sign in (-1, 1):
            if name == "pressure_angle":
                d = with_rack_values(design, pressure_angle_deg=math.degrees(r.pressure_angle) + sign * 10 * h)
                label = f"a_0 {sign * 10 * h:+.3g} deg"
            elif name == "concave_ratio":
                d = with_rack_values(design, concave_radius=r.concave_radius + sign * h * m)
                label = f"rho_f {sign * h:+.3g} m_n"
            else:
                d = with_rack_values(design, **{name: getattr(r, name) + sign * h * m})
                label = f"{variables(1)[name].symbol} {sign * h:+.3g} m_n"
            out.append((label, d))
    return out


#: First steps of :func:`polish` (a_0 in deg, l_a and e_f in m, rho_f/rho_a as is).

def _reserve(free: tuple) -> int:
    """Evaluations a method keeps for its end: the result's moves by +-each tolerance (at the default
    accuracy) and its full evaluation."""
    return 2 * len(free) + 1


def _portion(budget: Budget, keep: int, fraction: float = 1.0) -> int | None:
    """``fraction`` of what ``budget`` has left beyond ``keep`` evaluations (None: no limit)."""
    left = budget.left
    return None if left is None else int(max(0, left - keep) * fraction)


def optimise_global(design: Design, settings: Settings = Settings(), budget: Budget | None = None) -> Result:
    """The global method (:func:`optimise_in_box`), started from the paper's loop.

    ``budget`` (default ``Budget(settings.max_evaluations)``) is a hard cap on every evaluation made,
    at the search accuracy and at the default accuracy alike: the paper's loop gets at most half of
    it (and 200), the boxes the rest, and the robustness margins of the result what is left at the end.
    The paper's loop (:func:`paper_loop`) runs first; when it ends on a design that passes every check,
    that design starts the global search (it is a member of the first population) and is the answer
    should the search confirm nothing better. The search is chaotic on this design space (a small
    change of a setting can flip whether a drive's search finds the narrow passing band), so this
    keeps a passing answer whenever the deterministic loop finds one. ``box="auto"`` then tries the
    paper's box with half the budget and, if no candidate passed every check there, the wide box with
    the rest.
    """
    budget = budget if budget is not None else Budget(settings.max_evaluations)
    prog = Progress(settings.progress, budget.root.limit, budget.root.used)
    free = tuple(settings.free)
    judge = budgeted_judge(budget)
    tolerances = Tolerances(settings.tolerance_length, settings.tolerance_angle_deg)
    loop_share = _portion(budget, _reserve(free), 0.5)
    loop_share = 200 if loop_share is None else min(200, loop_share)
    loop = None
    if loop_share >= 3:
        loop = paper_loop(design, settings.accuracy, max_iterations=200, progress=False,
                          budget=budget.share(loop_share))
    loop_passed = loop is not None and loop.confirmed.passed
    seed = loop.best.design if loop_passed else design
    # Where the loop passed, its result may be the answer: keep the evaluations its robustness needs.
    boxes = budget.share(_portion(budget, 2 * len(free) if loop_passed else 0))
    found = _optimise_boxes(seed, settings, boxes, judge)
    if loop is not None:
        found = replace(found, start=loop.start, steps=loop.steps + found.steps,
                        seconds=loop.seconds + found.seconds, notes=loop.notes + found.notes)
    if loop_passed and not found.confirmed.passed:
        note = "the global search confirmed no passing design; the paper's loop's result is kept"
        found = replace(found, best=loop.best, confirmed=loop.confirmed, notes=found.notes + (note,))
    rob = robustness(found.best.design, free, tolerances, margins=settings.robustness_margins, failing=judge)
    if not all(m.complete for m in rob.margins):
        found = replace(found, notes=found.notes + ("the evaluation budget ran out while the robustness margins "
                                                    "were searched; those marked are lower bounds",))
    prog.line(budget.root.used, f"done: {describe(found.best)}")
    return replace(found, robustness=rob, evaluations=budget.used)


def _optimise_boxes(design: Design, settings: Settings, budget: Budget, judge) -> Result:
    """``box="auto"``: the paper's box with half the budget, then the wide box if nothing passed."""
    if settings.box != "auto":
        return optimise_in_box(design, settings, budget, judge)
    half = _portion(budget, _reserve(tuple(settings.free)), 0.5)
    first = optimise_in_box(design, replace(settings, box="recommended", max_evaluations=settings.max_evaluations // 2),
                            budget.share(None if half is None else half + _reserve(tuple(settings.free))), judge)
    if first.confirmed.passed:
        return first
    if budget.left is not None and budget.left <= _reserve(tuple(settings.free)):
        return replace(first, notes=first.notes + ("nothing passed every check in the paper's box and the "
                                                   "evaluation budget leaves nothing to search the wide box",))
    second = optimise_in_box(design, replace(settings, box="wide",
                                             max_evaluations=settings.max_evaluations - first.evaluations),
                             budget, judge)
    notes = ("nothing passed every check in the paper's box; searched the wide box",) + first.notes + second.notes
    if not second.confirmed.passed and closeness(first.best) < closeness(second.best):
        # Neither box gave a passing design: keep the less violating of the two.
        second = replace(second, best=first.best, confirmed=first.confirmed, robustness=first.robustness)
        notes += ("nothing passed in the wide box either; the paper's box's least violating design is kept",)
    return replace(second, start=first.start, steps=first.steps + second.steps,
                   seconds=first.seconds + second.seconds, notes=notes)


def optimise_in_box(design: Design, settings: Settings, budget: Budget | None = None, judge=None) -> Result:
    """Seeded differential evolution (SciPy) with every design check as a constraint, then a band search.

    Every evaluation spends one of ``budget`` (default ``Budget(settings.max_evaluations)``), a hard
    cap; the search (stages 1-4) gets what is left beyond the evaluations the confirmation keeps
    (2 per free parameter + 1), and each stage stops where the budget does, keeping what it found.

    1. ``differential_evolution`` over the free variables in the box (``settings.box``), seeded, its
       initial population a Latin hypercube plus the start design; the checks are one
       NonlinearConstraint (feasible candidates beat infeasible ones, infeasible ones are ranked by
       their summed normalised violation, :func:`violations`); l_a's range is a further constraint.
       It gets DE_SHARE of the search's evaluations.
    2. The best few distinct candidates (by violation, then score) are moved into the E_A/E_D band
       by :func:`band_search` on e_a.
    3. The ``polish`` best passing candidates are walked along the band (:func:`polish`) with what
       is left of the search's evaluations.
    4. ``settings.robust``: the passing candidates are ranked by the worst score over the
       perturbations (:func:`perturbations`), a perturbation that fails a check counting as a violation.
    5. Up to ``confirm`` passing candidates (those keeping the search's margins first, each group by
       score) are re-evaluated at the default accuracy while the budget allows; the first that passes
       there (and, with ``require_robust``, under the manufacturing tolerances) is the result.
    """
    from scipy.optimize import NonlinearConstraint, differential_evolution

    _require_arc_rack(design)
    t0 = time.perf_counter()
    budget = budget if budget is not None else Budget(settings.max_evaluations)
    judge = judge if judge is not None else budgeted_judge(budget)
    free = tuple(settings.free)
    reserve = _reserve(free)
    size = _portion(budget, reserve)
    size = settings.max_evaluations if size is None else min(size, settings.max_evaluations)
    search = budget.share(size)
    prog = Progress(settings.progress, budget.root.limit, budget.root.used)
    cache: dict = {}
    steps: list[Step] = []
    notes: list[str] = []
    m = design.rack.module
    lo_la, hi_la = CONVEX_OFFSET_RANGE if settings.box == "recommended" else CONVEX_OFFSET_WIDE
    best_holder = {}

    def run(d: Design) -> Outcome:
        d = addendum_for_tip_round(d)
        key = design_to_dict(d)["rack"].__repr__()
        if key not in cache:
            search.spend()
            cache[key] = assess(d, settings.accuracy, settings.objective, settings.round_margin,
                                settings.limit_margin)
            o = cache[key]
            b = best_holder.get("best")
            if b is None or closeness(o) < closeness(b):
                best_holder["best"] = o
            b = best_holder["best"]
            if settings.progress and (len(cache) % 25 == 0 or b is o):
                prog.line(budget.root.used, f"best: score {b.score:.4f}, violation {b.violation:.3g} (of the checks with "
                                                 f"the search's margins); {describe(b)}")
        return cache[key]

    def record(stage, outcome, action):
        steps.append(Step(len(steps) + 1, stage, outcome, action))

    if size < 1:
        raise BudgetSpent(f"the evaluation budget of {budget.root.limit} leaves nothing for the search")
    start = run(design)
    record("start", start, "start design")
    bounds = _bounds(design, settings)

    def outcome_of(x) -> Outcome:
        return run(_design_of(design, free, x))

    def constraint(x) -> np.ndarray:
        o = outcome_of(x)
        if not o.built:
            return np.array([1e3, 0.0])
        l_a = convex_offset(o.design) / m
        la_violation = max(0.0, lo_la - l_a, l_a - hi_la) / 0.05
        return np.array([o.violation, la_violation])

    def objective(x) -> float:
        return outcome_of(x).score

    dim = len(free)
    popsize = max(5, min(12, size // (20 * dim)))
    pop = popsize * dim
    generations = max(1, int(DE_SHARE * size) // pop - 1)
    rng = np.random.default_rng(settings.seed)
    lows, highs = np.array([b[0] for b in bounds]), np.array([b[1] for b in bounds])
    # Latin hypercube rows (one per stratum per dimension), the start design as the first member.
    init = (np.stack([rng.permutation(pop) for _ in range(dim)], 1) + rng.random((pop, dim))) / pop
    init = lows + init * (highs - lows)
    x_start = _vector_of(design, free)
    init[0] = np.clip(x_start, lows, highs)

    def callback(*_args, **_kw):
        # Stop at the stage's share of the evaluations (DE counts whole generations).
        return search.used >= DE_SHARE * size

    if size > 3 * pop:
        try:
            differential_evolution(
                objective, bounds, constraints=(NonlinearConstraint(constraint, -np.inf, 0.0),),
                seed=settings.seed, popsize=popsize, maxiter=generations, init=init, polish=False,
                tol=0.0, atol=0.0, mutation=(0.5, 0.9), recombination=0.8, updating="deferred",
                callback=callback)
        except BudgetSpent:
            notes.append("the evolutionary stage stopped at the evaluation budget")

    # The end keeps evaluations for centring the leading candidates in the band and confirming them
    # (with their moves by +-each tolerance) at the default accuracy.
    end_keep = CENTRED * (BAND_REFINE + 8 + reserve)
    try:
        _band_and_polish(cache, run, record, search, max(0, size - end_keep), settings, m, seeds(design))
    except BudgetSpent:
        notes.append("the band search and polish stopped at the evaluation budget")
    # Every candidate seen that passes with the search's margins, best score first (the band searches'
    # finds are in the cache too), then those passing only the bare checks.
    passing = sorted((o for o in cache.values() if o.passed), key=lambda o: (o.violation > 0, o.score))
    if settings.robust or settings.require_robust:
        try:
            passing = centred(passing[:CENTRED], run, record) + passing[CENTRED:]
        except BudgetSpent:
            notes.append("centring the passing candidates in the band stopped at the evaluation budget")
    if passing and passing[0].violation > 0:
        notes.append("no candidate kept the search's margins; the best passing the bare checks are confirmed")
    if settings.robust and passing:
        ranked = []
        try:
            for o in passing[:5]:
                outs = [run(d) for _, d in perturbations(o.design, settings)]
                ranked.append(((max(p.violation for p in outs), max(p.score for p in outs)), o))
        except BudgetSpent:
            notes.append("the robust ranking stopped at the evaluation budget")
        ranked.sort(key=lambda item: item[0])
        passing = [o for _, o in ranked] + [o for o in passing if all(o is not r for _, r in ranked)]
        notes.append(f"robust: {len(ranked)} top passing designs ranked by their worst perturbed (violation, score)")
    # Stage 5: confirm the leading candidates at the default accuracy; the first that passes (and, with
    # require_robust, still passes with each free parameter moved by its tolerance) wins; failing
    # that, the confirmed candidate passing in the most directions.
    tolerances = Tolerances(settings.tolerance_length, settings.tolerance_angle_deg)
    best, fallback, confirmed_count = None, None, 0
    for o in passing[:settings.confirm]:
        if budget.left is not None and budget.left < 2 * reserve:
            notes.append(f"the evaluation budget allowed {confirmed_count} of {min(len(passing), settings.confirm)} "
                         "confirmations at the default accuracy")
            break
        confirmed_count += 1
        if judge(o.design):
            continue
        if not settings.require_robust:
            best = o
            break
        r = robustness(o.design, free, tolerances, margins=False, failing=judge)
        if r.robust:
            best = o
            break
        # Not robust: its robustness margin (the smallest over the directions, as a share of the
        # tolerance) ranks it, then how many moves pass at the tolerance; the margins below the
        # tolerance are measured (halving, then two bisections; a lower bound where the budget
        # ends), not those above it.
        try:
            r = robustness(o.design, free, tolerances, reach=1, steps=2, failing=judge)
        except BudgetSpent:
            pass
        key = (r.worst_ratio(), sum(mg.passes_at_tolerance for mg in r.margins))
        if fallback is None or key > fallback[0]:
            fallback = (key, o)
    if best is None and fallback is not None:
        best = fallback[1]
        notes.append("no confirmed design passes every check under the manufacturing tolerances "
                     f"({tolerances.length * 1e3:g} um, {tolerances.angle_deg:g} deg); the most robust one "
                     "confirmed is written (" + (f"its smallest margin {fallback[0][0]:.3g} of the tolerance"
                                                 if fallback[0][0] > 0 else
                                                 "its weakest direction fails inside the tolerance")
                     + f", {fallback[0][1]} of {2 * len(free)} moves pass)")
    if best is None:
        best = min((o for o in cache.values() if o.built), key=closeness, default=start)
        notes.append(f"no candidate passed every check at the default accuracy ({confirmed_count} confirmed); "
                     "the least violating one is written")
    rob = robustness(best.design, free, tolerances, margins=False, failing=judge)
    # The full evaluation (with the gap's sensitivity) of the winner; its checks are those confirmed.
    budget.spend()
    confirmed = evaluate(best.design)
    prog.line(budget.root.used, f"box {settings.box} done: {describe(best)}")
    return Result("global", start, best, confirmed, tuple(steps), budget.used, time.perf_counter() - t0,
                  tuple(notes), rob)


def _band_and_polish(cache: dict, run, record, search: Budget, size: int, settings: Settings, m: float,
                     starts: list) -> None:
    """Stages 2 and 3 of :func:`optimise_in_box`: band searches from the best distinct candidates that
    only a move of e_a separates from passing (a candidate failing a round or the tip thickness stays
    failing at every e_a), then a walk along the band from the best passing ones."""
    # Those failing only checks that a move of e_a trades (band_fixable) or the root round, which a
    # lower e_f mends (with_root_round), first: the band search cannot mend the tip thickness or an
    # undercut (and the tip round is mended in run()).
    def mendable(o):
        return band_fixable(replace(o, violations={**o.violations, "root round R_f": 0.0}))
    ranked = sorted((o for o in cache.values() if o.built), key=lambda o: (not mendable(o), closeness(o)))
    pool: list[Outcome] = []
    for o in ranked:
        if len(pool) >= settings.pool:
            break
        if all(abs(o.design.rack.pressure_angle - p.design.rack.pressure_angle) > 1e-4
               or abs(o.design.rack.concave_center_shift - p.design.rack.concave_center_shift) > 1e-3 * m
               for p in pool):
            pool.append(o)
    for o in pool + [run(d) for d in starts]:
        if o.violation == 0:
            continue
        d = with_root_round(o.design)
        if d is not o.design:
            record("R_f", run(d), f"root round short: lower e_f to {d.rack.concave_center_shift / m:.4f} m_n")
        # Centre in the band where robustness is asked for: the passing stretch of e_a is a fraction of
        # a micrometre wide, and its middle is the design furthest from both cliffs.
        band_search(d, convex_offset(d), d.rack.convex_center_shift, run, record,
                    refine=BAND_REFINE, centre=settings.robust or settings.require_robust)
    passing = sorted((o for o in cache.values() if o.passed and o.violation == 0), key=lambda o: o.score)
    for k, o in enumerate(passing[:settings.polish]):
        share = search.used + (size - search.used) // (settings.polish - k)
        polish(o, run, record, tuple(settings.free), share, lambda: search.used)


def _vector_of(design: Design, free: tuple) -> np.ndarray:
    r = design.rack
    m = r.module
    values = {"pressure_angle": math.degrees(r.pressure_angle), "convex_radius": r.convex_radius / m,
              "concave_ratio": r.concave_radius / r.convex_radius,
              "convex_center_shift": r.convex_center_shift / m, "concave_center_shift": r.concave_center_shift / m}
    return np.array([values[name] for name in free])

