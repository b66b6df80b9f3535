"""The evaluation budget is a hard cap, shares included."""

import pytest

from strainwave.design.budget import Budget, BudgetSpent


def test_budget_is_a_hard_cap_across_shares():
    whole = Budget(10)
    loop = whole.share(4)
    calls = []
    run = loop.guard(lambda x: calls.append(x) or x)
    for i in range(4):
        assert run(i) == i
    with pytest.raises(BudgetSpent):
        run(99)
    assert calls == [0, 1, 2, 3] and loop.used == 4 and whole.used == 4 and whole.left == 6
    search = whole.share(None)
    for _ in range(6):
        search.spend()
    with pytest.raises(BudgetSpent, match="budget of 10"):
        search.spend()
    assert whole.used == 10 and search.used == 6 and whole.left == 0 and loop.left == 0


def test_unlimited_budget_counts():
    b = Budget()
    for _ in range(3):
        b.spend()
    assert b.used == 3 and b.left is None and b.share(2).left == 2
