"""geometry.curves.length: sqrt(x^2 + y^2) in place of np.hypot agrees with it to rounding."""

import numpy as np

from strainwave.geometry.curves import length


def test_length_agrees_with_hypot_to_rounding():
    rng = np.random.default_rng(4)
    # Lengths as the clearance loops meet them: CS-frame radii (~1-500 mm), gaps down to 1e-9 mm.
    x = rng.uniform(-500, 500, 20000) * 10.0 ** rng.integers(-12, 1, 20000)
    y = rng.uniform(-500, 500, 20000) * 10.0 ** rng.integers(-12, 1, 20000)
    exact = np.hypot(x, y)
    assert np.max(np.abs(length(x, y) - exact) / exact) <= 4e-16
    assert length(3.0, 4.0) == 5.0 and length(np.zeros(3), np.zeros(3)).tolist() == [0.0, 0.0, 0.0]
