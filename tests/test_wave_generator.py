"""Wave generators (Eq. 2-3 corrected, cosine cam): inextensibility, continuity, symmetry."""

import math

import numpy as np
import pytest

from strainwave.drive.generators.cosine import CosineCam
from strainwave.drive.generators.four_force import FourForceRing
from strainwave.drive.kinematics import normal_rotation, theta

GENERATORS = [FourForceRing(0.36, math.radians(25), 45.0), FourForceRing(0.5, math.radians(40), 45.0),
              CosineCam(0.36, 45.0)]


@pytest.mark.parametrize("wg", GENERATORS, ids=["ring25", "ring40", "cosine"])
def test_inextensible_and_derivatives_match(wg):
    phi = np.linspace(-math.pi, math.pi, 400001)
    h = phi[1] - phi[0]
    d = wg.deformation(phi)
    # Central differences, error O(h^2) ~ 1e-10 on smooth stretches.
    assert np.max(np.abs(np.gradient(d.v, h)[1:-1] + d.w[1:-1])) < 1e-8
    assert np.max(np.abs(np.gradient(d.w, h)[1:-1] - d.dw[1:-1])) < 1e-8
    # d3w of the ring jumps at the forces (+-beta, pi +- beta), where d2w has a kink by physics: a
    # central difference there is off by ~jump * h, so compare on the smooth stretches only.
    beta = getattr(wg, "beta", None)
    smooth = np.ones(phi.size, bool)
    if beta is not None:
        folded = np.abs(np.mod(phi + math.pi / 2, math.pi) - math.pi / 2)
        smooth = np.abs(folded - beta) > 3 * h
    err = np.abs(np.gradient(d.dw, h) - d.d2w)[2:-2][smooth[2:-2]]
    assert np.max(err) < 1e-8


@pytest.mark.parametrize("wg", GENERATORS[:2], ids=["ring25", "ring40"])
def test_ring_is_continuous_at_beta_and_meets_its_ends(wg):
    b = wg.beta
    e = 1e-12
    lo, hi = wg.deformation(np.array([b - e])), wg.deformation(np.array([b + e]))
    for f in ("w", "v", "dw", "d2w"):
        assert getattr(lo, f)[0] == pytest.approx(getattr(hi, f)[0], abs=1e-10), f
    ends = wg.deformation(np.array([0.0, math.pi / 2]))
    assert ends.w[0] == pytest.approx(wg.max_radial_deformation, abs=1e-15)
    assert ends.v[0] == 0 and abs(ends.v[1]) < 1e-15       # v(90 deg) = 0 only with misprint 2 corrected
    assert abs(ends.dw[1]) < 1e-15
    # The ring's area is preserved: the mean of w is zero (inextensible, closed).
    phi = np.linspace(0, 2 * math.pi, 200001)
    assert abs(np.trapezoid(wg.deformation(phi).w, phi)) < 1e-9


def test_theta_is_v_minus_dw_over_r_and_matches_eq2():
    wg = FourForceRing(0.36, math.radians(25), 45.0)
    r = 45.0
    phi = np.linspace(0, wg.beta, 50)
    sb = math.sin(wg.beta)
    A = sb + (math.pi / 2 - wg.beta) * math.cos(wg.beta)
    eq2 = -(wg.max_radial_deformation / (r * (A - 4 / math.pi))) * (2 * sb * np.sin(phi) - 4 / math.pi * phi)
    assert np.max(np.abs(theta(wg.deformation(phi), r) - eq2)) < 1e-15


def test_exact_normal_is_close_to_the_linear_one():
    phi = np.linspace(-3, 3, 200001)
    d = FourForceRing(0.36, math.radians(25), 45.0).deformation(phi)
    lin, _ = normal_rotation(d, 45.0, exact=False)
    ex, dex = normal_rotation(d, 45.0, exact=True)
    assert np.max(np.abs(lin - ex)) < 1e-5          # rad: micrometres at the tooth
    # dmu ~ 3e-2; a wrong analytic derivative would be off by ~1e-3. The difference quotient's own
    # error peaks at the kinks of d2w (+-beta), ~h * jump.
    assert np.max(np.abs(np.gradient(ex, phi)[1:-1] - dex[1:-1])) < 1e-6
