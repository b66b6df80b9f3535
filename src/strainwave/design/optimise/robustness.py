"""Robustness of a design to manufacturing tolerances on its free rack parameters.

A design is robust to tolerances (default 1 um on lengths, 0.01 deg on a_0, :class:`Tolerances`) when
it still passes every check with each free rack parameter alone moved by plus and minus its
tolerance, evaluated at the default accuracy (coarse grids overstate the tip corner's clearance from
the CS flank). Its robustness margin per parameter and sign is the largest such move at which it
still passes: found by doubling from the tolerance while it passes (up to ``reach`` tolerances), or
halving it while it fails (down to 1/2**REACH_DOWN of it), then bisection between the last passing and
the first failing move (``steps`` halvings), so each margin is bracketed, the passing end reported.

The free parameters are the rack optimiser's variable names (:data:`MOVED`) or, for any other tooth
family, :class:`Direction` objects that say how to move them (``strainwave.design.family_optimise``).

Every evaluation goes through a ``failing`` callable (default: :func:`_failing` at ``accuracy``); the
optimiser passes one that spends its evaluation budget and remembers designs already judged. Where
the budget runs out while a margin is being searched, that margin is the largest passing move found
so far and is marked incomplete.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from strainwave.design.budget import Budget, BudgetSpent
from strainwave.design.files import Design
from strainwave.design.optimise.candidates import with_rack_values
from strainwave.design.pipeline import Accuracy, evaluate
from strainwave.design.suggest import design_to_dict
from strainwave.errors import DesignError, GeometryError

#: A move failing at the tolerance is halved down to tolerance / 2**REACH_DOWN (1/64: 0.016 um on
#: 1 um) looking for the margin; below that the margin is reported as 0.
REACH_DOWN = 6

#: Free variables of the optimiser -> (rack file key moved, unit of the tolerance).
MOVED = {"pressure_angle": ("pressure_angle_deg", "deg"), "convex_radius": ("convex_radius", "mm"),
         "concave_ratio": ("concave_radius", "mm"), "convex_center_shift": ("convex_center_shift", "mm"),
         "concave_center_shift": ("concave_center_shift", "mm")}
SYMBOLS = {"pressure_angle": "a_0", "convex_radius": "rho_a", "concave_ratio": "rho_f",
           "convex_center_shift": "e_a", "concave_center_shift": "e_f"}


@dataclass(frozen=True)
class Tolerances:
    """Manufacturing tolerances of the rack parameters: lengths in mm, a_0 in deg."""

    length: float = 1e-3
    angle_deg: float = 0.01

    def of(self, unit: str) -> float:
        return self.angle_deg if unit == "deg" else self.length


@dataclass(frozen=True)
class Direction:
    """A free parameter as robustness moves it: ``unit`` "mm", "deg" or "" (a ratio), ``tolerance``
    in that unit, ``move(design, amount)`` the design with the parameter moved by ``amount``."""

    name: str
    symbol: str
    unit: str
    tolerance: float
    move: Callable[[Design, float], Design]


def rack_direction(name: str, tolerances: Tolerances) -> Direction:
    """The rack optimiser's free variable ``name`` (a key of :data:`MOVED`) as a Direction."""
    unit = MOVED[name][1]
    return Direction(name, SYMBOLS[name], unit, tolerances.of(unit), lambda design, move: _moved(design, name, move))


@dataclass(frozen=True)
class Margin:
    """One free parameter moved one way: does the design pass at the tolerance, and how far can it move."""

    parameter: str
    symbol: str
    sign: int
    unit: str
    tolerance: float
    passes_at_tolerance: bool
    margin: float              #: largest move (unit) found passing; 0 if even the smallest fails
    failing: str               #: checks that fail just beyond the margin ("" if none found within reach)
    complete: bool = True      #: False: the evaluation budget ran out before the margin was bracketed
    smallest_failing: float = 0.0  #: with margin 0: the smallest move tried, which failed (unit)


@dataclass(frozen=True)
class Robustness:
    margins: tuple
    tolerances: Tolerances

    @property
    def robust(self) -> bool:
        return all(m.passes_at_tolerance for m in self.margins)

    def worst_ratio(self) -> float:
        """Smallest margin over its tolerance (>= 1: robust)."""
        return min((m.margin / m.tolerance for m in self.margins), default=math.inf)

    def summary(self) -> str:
        """In words, how robust the design is."""
        if not self.margins:
            return "robustness not assessed"
        w = min(self.margins, key=lambda m: m.margin / m.tolerance)
        t = self.tolerances
        head = (f"robust to the manufacturing tolerances ({t.length * 1e3:g} um on lengths, {t.angle_deg:g} deg "
                f"on a_0)" if self.robust else
                f"NOT robust to the manufacturing tolerances ({t.length * 1e3:g} um on lengths, {t.angle_deg:g} deg on a_0)")
        unit, scale = display_unit(w.unit)
        where = f"{head}: the weakest direction is {w.symbol} {'+' if w.sign > 0 else '-'}, "
        if w.margin == 0:
            if 0 < w.smallest_failing < w.tolerance:
                return where + (f"which fails already at {w.smallest_failing * scale:.3g} {unit}, inside its tolerance "
                                f"of {w.tolerance * scale:.3g} {unit} ({w.failing})")
            return where + f"which fails at its tolerance ({w.failing})"
        return (where + f"which still passes up to {w.margin * scale:.3g} {unit}"
                + (f" ({w.failing} fails beyond)" if w.failing else ""))


def display_unit(unit: str) -> tuple[str, float]:
    """(unit shown, factor) of a margin in ``unit``: lengths in um."""
    return ("um", 1e3) if unit == "mm" else (unit, 1.0)


def _moved(design: Design, name: str, move: float) -> Design:
    key, unit = MOVED[name]
    r = design.rack
    current = math.degrees(r.pressure_angle) if unit == "deg" else getattr(r, key)
    return with_rack_values(design, **{key: current + move})


def _failing(design: Design, accuracy: Accuracy) -> str | None:
    """Names of the failing checks ('' if all pass) at ``accuracy``, or the reason it cannot be built."""
    try:
        ev = evaluate(design, accuracy, sensitivity=False)
    except (DesignError, GeometryError, ValueError) as exc:
        return f"not built ({exc})"
    return ", ".join(c.name for c in ev.checks if not c.passed)


def budgeted_judge(budget: Budget, accuracy: Accuracy = Accuracy()) -> Callable[[Design], str]:
    """:func:`_failing` at ``accuracy`` that spends one evaluation of ``budget`` per design it has not
    judged yet (a design confirmed once is not evaluated again for its robustness)."""
    seen: dict = {}

    def judge(design: Design) -> str:
        key = repr(design_to_dict(design)[design.family.section])
        if key not in seen:
            budget.spend()
            seen[key] = _failing(design, accuracy)
        return seen[key]
    return judge


def robustness(design: Design, free: tuple, tolerances: Tolerances = Tolerances(),
               accuracy: Accuracy = Accuracy(), reach: int = 8, steps: int = 3,
               margins: bool = True, failing: Callable[[Design], str] | None = None) -> Robustness:
    """Each free parameter moved alone by +-its tolerance (and, with ``margins``, its margin found).

    The moves at the tolerance are always made (a :class:`BudgetSpent` there propagates: the caller
    keeps evaluations for them); the margin searches stop where the budget does."""
    base_judge = failing if failing is not None else (lambda d: _failing(d, accuracy))

    def judge_move(direction, move):
        """The failing checks of ``design`` moved, or why the moved design cannot be built."""
        try:
            moved = direction.move(design, move)
        except DesignError as exc:
            return f"not built ({exc})"
        return base_judge(moved)

    directions = [f if isinstance(f, Direction) else rack_direction(f, tolerances) for f in free]
    at_tolerance = []
    for direction in directions:
        tol = direction.tolerance
        for sign in (-1, 1):
            at_tolerance.append((direction, sign, tol, judge_move(direction, sign * tol)))
    # A design failing as it stands has no margin: do not look for one below the tolerance.
    base_passes, base_judged = False, True
    if margins and any(fails for *_, fails in at_tolerance):
        try:
            base_passes = base_judge(design) == ""
        except BudgetSpent:
            base_judged = False
    out = []
    for direction, sign, tol, fails in at_tolerance:
        ok = fails == ""
        good, bad, bad_fails = (tol, None, "") if ok else (0.0, tol, fails)
        complete = True
        if margins:
            try:
                if ok:
                    move = 2 * tol
                    while move <= reach * tol:
                        f = judge_move(direction, sign * move)
                        if f:
                            bad, bad_fails = move, f
                            break
                        good, move = move, 2 * move
                elif base_passes:
                    # A knife edge: halve the move until it passes (down to tol / 2**reach_down), so
                    # that a margin far below the tolerance is still measured, not reported as 0.
                    move = tol / 2
                    while move >= tol / 2 ** REACH_DOWN:
                        f = judge_move(direction, sign * move)
                        if not f:
                            good = move
                            break
                        bad, bad_fails, move = move, f, move / 2
                if bad is not None and good > 0:
                    for _ in range(steps):
                        mid = 0.5 * (good + bad)
                        f = judge_move(direction, sign * mid)
                        if f:
                            bad, bad_fails = mid, f
                        else:
                            good = mid
            except BudgetSpent:
                complete = False
        complete = complete and (ok or base_judged)
        out.append(Margin(direction.name, direction.symbol, sign, direction.unit, tol, ok, good, bad_fails, complete,
                          bad if good == 0 and bad is not None else 0.0))
    return Robustness(tuple(out), tolerances)
