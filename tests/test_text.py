"""strainwave.text: numbers written for people."""

import math

from strainwave.text import fixed


def test_fixed_drops_the_sign_of_a_value_that_rounds_to_zero_only():
    assert fixed(-1.6e-15, 3) == "0.000" and fixed(-0.0, 2) == "0.00" and fixed(-4e-5, 4) == "0.0000"
    assert fixed(-0.0006, 3) == "-0.001" and fixed(-52.929, 3) == "-52.929" and fixed(3.14159, 2) == "3.14"
    assert fixed(-1e-9, 4, plus=True) == "+0.0000" and fixed(2.5, 1, plus=True) == "+2.5"
    assert fixed(-2.5, 1, plus=True) == "-2.5" and fixed(-7.7e-6) == "0.000" and fixed(1.5, 1, width=6) == "   1.5"


def test_fixed_writes_no_number_for_a_missing_one():
    assert fixed(None) == "n/a" and fixed(math.nan, 1, plus=True) == "n/a" and fixed(-math.inf, width=5) == "  n/a"
