"""The global method: seeded differential evolution with every check as a constraint, then band searches,
a polish along the band and confirmation at the default accuracy (package doc)."""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from strainwave.design.files import Design
from strainwave.design.optimise.band import Step, band_search, polish
from strainwave.design.optimise.candidates import (BAND_END, CONVEX_OFFSET_RANGE, CONVEX_OFFSET_WIDE, DE_SHARE,
                                                   Outcome, Progress, Settings, _require_arc_rack, assess,
                                                   convex_offset, describe, variables, with_rack_values)
from strainwave.design.optimise.paper import Result, paper_loop
from strainwave.design.optimise.robustness import Tolerances, robustness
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
                label = f"rho_f {sign * h:+.3g} m"
            else:
                d = with_rack_values(design, **{name: getattr(r, name) + sign * h * m})
                label = f"{variables(1)[name].symbol} {sign * h:+.3g} m"
            out.append((label, d))
    return out


#: First steps of :func:`polish` (a_0 in deg, l_a and e_f in m, rho_f/rho_a as is).

def optimise_global(design: Design, settings: Settings = Settings()) -> Result:
    """The global method (:func:`optimise_in_box`), started from the paper's loop.

    The paper's loop (:func:`paper_loop`, at most ``max_evaluations`` or 200 iterations beyond the budget) runs
    first; when it ends on a design that passes every check, that design starts the global search (it
    is a member of the first population) and is the answer should the search confirm nothing better. The search is chaotic on
    this design space (a small change of a setting can flip whether a drive's search finds the narrow
    passing band), so this keeps a passing answer whenever the deterministic loop finds one.
    ``box="auto"`` then tries the paper's box with half the budget and, if no candidate passed every
    check there, the wide box with the rest.
    """
    loop = paper_loop(design, settings.accuracy, max_iterations=min(200, settings.max_evaluations), progress=False)
    # The loop's few dozen evaluations come on top of the budget, so that where it finds nothing the
    # global search runs exactly as it would alone.
    seed = loop.best.design if loop.confirmed.passed else design
    found = _optimise_boxes(seed, settings)
    found = replace(found, start=loop.start, steps=loop.steps + found.steps,
                    evaluations=loop.evaluations + found.evaluations, seconds=loop.seconds + found.seconds)
    if found.confirmed.passed or not loop.confirmed.passed:
        return found
    note = "the global search confirmed no passing design; the paper's loop's result is kept"
    margins = tuple((label, assess(d, settings.accuracy, settings.objective))
                    for label, d in perturbations(loop.best.design, settings))
    rob = robustness(loop.best.design, tuple(settings.free),
                     Tolerances(settings.tolerance_length, settings.tolerance_angle_deg),
                     margins=settings.robustness_margins)
    return replace(found, best=loop.best, confirmed=loop.confirmed, margins=margins,
                   notes=found.notes + (note,), robustness=rob)


def _optimise_boxes(design: Design, settings: Settings) -> Result:
    """``box="auto"``: the paper's box with half the budget, then the wide box if nothing passed."""
    if settings.box != "auto":
        return optimise_in_box(design, settings)
    half = replace(settings, box="recommended", max_evaluations=settings.max_evaluations // 2)
    first = optimise_in_box(design, half)
    if first.confirmed.passed:
        return first
    second = optimise_in_box(design, replace(settings, box="wide",
                                             max_evaluations=settings.max_evaluations - first.evaluations))
    notes = ("nothing passed every check in the paper's box; searched the wide box",) + second.notes
    return replace(second, start=first.start, steps=first.steps + second.steps,
                   evaluations=first.evaluations + second.evaluations,
                   seconds=first.seconds + second.seconds, notes=notes)


def optimise_in_box(design: Design, settings: Settings) -> Result:
    """Seeded differential evolution (SciPy) with every design check as a constraint, then a band search.

    1. ``differential_evolution`` over the free variables in the box (``settings.box``), seeded, its
       initial population a Latin hypercube plus the start design; the checks are one
       NonlinearConstraint (feasible candidates beat infeasible ones, infeasible ones are ranked by
       their summed normalised violation, :func:`violations`); l_a's range is a further constraint.
       It gets DE_SHARE of ``max_evaluations``.
    2. The best few distinct candidates (by violation, then score) are moved into the E_A/E_D band
       by :func:`band_search` on e_a (the stage ends at the budget).
    3. The ``polish`` best passing candidates are walked along the band (:func:`polish`) with what
       is left of the budget.
    4. ``settings.robust``: the passing candidates are ranked by the worst score over the
       perturbations (:func:`perturbations`), a perturbation that fails a check counting as a
       violation; the final design's margins are reported either way.
    5. Up to ``confirm`` passing candidates (those keeping the search's margins first, each group by
       score) are re-evaluated at the default accuracy; the first that passes there is the result.
    """
    from scipy.optimize import NonlinearConstraint, differential_evolution

    _require_arc_rack(design)
    t0 = time.perf_counter()
    prog = Progress(settings.progress, settings.max_evaluations)
    cache: dict = {}
    steps: list[Step] = []
    m = design.rack.module
    lo_la, hi_la = CONVEX_OFFSET_RANGE if settings.box == "recommended" else CONVEX_OFFSET_WIDE
    best_holder = {}

    def run(d: Design) -> Outcome:
        key = design_to_dict(d)["rack"].__repr__()
        if key not in cache:
            cache[key] = assess(d, settings.accuracy, settings.objective, settings.round_margin,
                                settings.limit_margin)
            o = cache[key]
            b = best_holder.get("best")
            if b is None or (o.violation, o.score) < (b.violation, b.score):
                best_holder["best"] = o
            b = best_holder["best"]
            if settings.progress and (len(cache) % 25 == 0 or b is o):
                prog.line(len(cache), f"best: score {b.score:.4f}, violation {b.violation:.3g}; {describe(b)}")
        return cache[key]

    def record(stage, outcome, action):
        steps.append(Step(len(steps) + 1, stage, outcome, action))

    start = run(design)
    record("start", start, "start design")
    bounds = _bounds(design, settings)
    free = tuple(settings.free)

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
    popsize = max(5, min(12, settings.max_evaluations // (20 * dim)))
    pop = popsize * dim
    generations = max(1, int(DE_SHARE * settings.max_evaluations) // pop - 1)
    rng = np.random.default_rng(settings.seed)
    lows, highs = np.array([b[0] for b in bounds]), np.array([b[1] for b in bounds])
    # Latin hypercube rows (one per stratum per dimension), the start design as the first member.
    init = (np.stack([rng.permutation(pop) for _ in range(dim)], 1) + rng.random((pop, dim))) / pop
    init = lows + init * (highs - lows)
    x_start = _vector_of(design, free)
    init[0] = np.clip(x_start, lows, highs)
    budget_stop = {"hit": False}

    def callback(*_args, **_kw):
        # Stop at the evaluation budget (DE counts whole generations).
        if len(cache) >= DE_SHARE * settings.max_evaluations:
            budget_stop["hit"] = True
            return True
        return False

    if generations > 0 and settings.max_evaluations > 3 * pop:
        differential_evolution(
            objective, bounds, constraints=(NonlinearConstraint(constraint, -np.inf, 0.0),),
            seed=settings.seed, popsize=popsize, maxiter=generations, init=init, polish=False,
            tol=0.0, atol=0.0, mutation=(0.5, 0.9), recombination=0.8, updating="deferred",
            callback=callback)

    # Stage 2: the band search on the best distinct candidates that only a move of e_a separates from
    # passing (a candidate failing a round or the tip thickness stays failing at every e_a).
    ranked = sorted((o for o in cache.values() if o.built), key=lambda o: (o.violation, o.score))
    pool: list[Outcome] = []
    for o in ranked:
        if len(pool) >= settings.pool:
            break
        if all(abs(o.design.rack.pressure_angle - p.design.rack.pressure_angle) > 1e-4
               or abs(o.design.rack.concave_center_shift - p.design.rack.concave_center_shift) > 1e-3 * m
               for p in pool):
            pool.append(o)
    for o in pool:
        if len(cache) >= BAND_END * settings.max_evaluations:
            break
        if o.violation == 0:
            continue
        band_search(o.design, convex_offset(o.design), o.design.rack.convex_center_shift, run, record,
                    refine=6, centre=settings.robust)
    passing = sorted((o for o in cache.values() if o.passed and o.violation == 0), key=lambda o: o.score)
    # Stage 3: walk along the band from the best few passing candidates with what is left.
    for k, o in enumerate(passing[:settings.polish]):
        share = len(cache) + (settings.max_evaluations - len(cache)) // (settings.polish - k)
        polish(o, run, record, free, share, lambda: len(cache))
    # Every candidate seen that passes with the search's margins, best score first (the band searches'
    # finds are in the cache too), then those passing only the bare checks.
    passing = sorted((o for o in cache.values() if o.passed), key=lambda o: (o.violation > 0, o.score))
    notes = []
    if passing and passing[0].violation > 0:
        notes.append("no candidate kept the search's margins; the best passing the bare checks are confirmed")
    if settings.robust and passing:
        def worst(o):
            outs = [run(d) for _, d in perturbations(o.design, settings)]
            return max(p.violation for p in outs), max(p.score for p in outs)
        passing = sorted(passing[:5], key=worst) + passing[5:]
        notes.append("robust: the 5 top passing designs ranked by their worst perturbed (violation, score)")
    # Stage 4: confirm the leading candidates at the default accuracy; the first that passes (and, with
    # require_robust, still passes with each free parameter moved by its tolerance) wins; failing
    # that, the confirmed candidate passing in the most directions.
    tolerances = Tolerances(settings.tolerance_length, settings.tolerance_angle_deg)
    best, fallback = None, None
    for o in passing[:settings.confirm]:
        if not evaluate(o.design, sensitivity=False).passed:
            continue
        if not settings.require_robust:
            best = o
            break
        r = robustness(o.design, free, tolerances, margins=False)
        if r.robust:
            best = o
            break
        held = sum(mg.passes_at_tolerance for mg in r.margins)
        if fallback is None or held > fallback[0]:
            fallback = (held, o)
    if best is None and fallback is not None:
        best = fallback[1]
        notes.append("no confirmed design passes every check under the manufacturing tolerances "
                     f"({tolerances.length * 1e3:g} um, {tolerances.angle_deg:g} deg); the most robust one "
                     f"found is written ({fallback[0]} of {2 * len(free)} moves pass)")
    if best is None:
        best = min((o for o in cache.values() if o.built), key=lambda o: (o.violation, o.score), default=start)
        notes.append(f"no candidate passed every check at the default accuracy ({min(len(passing), settings.confirm)}"
                     " confirmed); the least violating one is written")
    margins = tuple((label, run(d)) for label, d in perturbations(best.design, settings))
    # The full evaluation (with the gap's sensitivity) of the winner; its checks are those confirmed.
    confirmed = evaluate(best.design)
    if budget_stop["hit"]:
        notes.append("the evolutionary stage stopped at its share of the evaluation budget")
    prog.line(len(cache), f"done: {describe(best)}")
    rob = robustness(best.design, free, tolerances, margins=settings.robustness_margins)
    return Result("global", start, best, confirmed, tuple(steps), len(cache), time.perf_counter() - t0,
                  margins, tuple(notes), rob)


def _vector_of(design: Design, free: tuple) -> np.ndarray:
    r = design.rack
    m = r.module
    values = {"pressure_angle": math.degrees(r.pressure_angle), "convex_radius": r.convex_radius / m,
              "concave_ratio": r.concave_radius / r.convex_radius,
              "convex_center_shift": r.convex_center_shift / m, "concave_center_shift": r.concave_center_shift / m}
    return np.array([values[name] for name in free])

