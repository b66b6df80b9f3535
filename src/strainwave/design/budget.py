"""An evaluation budget that is a hard cap: the optimisers' ``--max-evaluations``.

A :class:`Budget` counts evaluations as they are spent and refuses the one past its limit by raising
:class:`BudgetSpent`, which the searches catch at their stage boundaries (keeping what they found).
:meth:`Budget.share` hands a stage part of the budget: spending there spends the whole budget too,
so every stage together never exceeds the cap, and the whole budget's ``used`` is the one count the
progress lines and the report show. No equations here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, TypeVar

T = TypeVar("T")


class BudgetSpent(Exception):
    """The evaluation budget has no evaluation left."""


@dataclass
class Budget:
    """At most ``limit`` evaluations (None: no limit); ``used`` so far."""

    limit: int | None = None
    used: int = 0
    parent: "Budget | None" = None

    @property
    def left(self) -> int | None:
        """Evaluations left here and in every enclosing budget (None: no limit anywhere)."""
        mine = None if self.limit is None else self.limit - self.used
        above = None if self.parent is None else self.parent.left
        if mine is None:
            return above
        return mine if above is None else min(mine, above)

    def spend(self) -> None:
        """Count one evaluation, or raise :class:`BudgetSpent` (counting nothing) when none is left."""
        left = self.left
        if left is not None and left <= 0:
            raise BudgetSpent(f"the evaluation budget of {self.root.limit} is spent")
        budget: Budget | None = self
        while budget is not None:
            budget.used += 1
            budget = budget.parent

    @property
    def root(self) -> "Budget":
        """The whole budget this one is a share of."""
        return self if self.parent is None else self.parent.root

    def share(self, limit: int | None) -> "Budget":
        """A part of this budget of at most ``limit`` evaluations (None: whatever is left)."""
        return Budget(limit, 0, self)

    def guard(self, function: Callable[..., T]) -> Callable[..., T]:
        """``function`` that spends one evaluation of this budget per call."""
        def guarded(*args, **kwargs) -> T:
            self.spend()
            return function(*args, **kwargs)
        return guarded
