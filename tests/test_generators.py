"""Wave generators against closed forms and published numbers (references.md section 1, tests (i)-(vi)),
the exact reading's arc length, and the two readings' second-order agreement."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from strainwave.drive.generators import registry
from strainwave.drive.generators.base import modal_deformation
from strainwave.drive.generators.cosine import CosineCam
from strainwave.drive.generators.elliptical_cam import EllipticalCam, cam_semi_axes
from strainwave.drive.generators.four_force import FourForceRing, loaded_ring_coefficients
from strainwave.drive.generators.fourier import FourierDeformation
from strainwave.drive.generators.measured import MeasuredSpec
from strainwave.drive.generators.two_roller import TwoRoller
from strainwave.drive.kinematics import HarmonicMotion
from strainwave.drive.rim import material_harmonics


def _measured(r=45.0):
    """A synthetic measured curve: an ellipse-like oval with a 4th harmonic, 5 % long, 120 points."""
    psi = np.radians(np.arange(0.0, 360.0, 3.0))
    rho = 1.05 * (r + 0.36 * np.cos(2 * psi) + 0.004 * np.cos(4 * psi))
    return MeasuredSpec("synthetic.csv", tuple(psi), tuple(rho), 0.0)


def _all_generators(r=45.0, w0=0.36):
    spec = _measured(r)
    return {
        "four-force": FourForceRing(w0, math.radians(25), r), "two-roller": TwoRoller(w0, 0.0, r),
        "cosine": CosineCam(w0, r), "elliptical-cam": EllipticalCam(w0, 4.0, r),
        "fourier": FourierDeformation((0.3555, 0.0045), w0, r), "measured": spec.build(r, spec.deformation_of(r)),
    }


def test_every_registered_type_is_tested():
    assert set(registry()) == set(_all_generators())


# (i) the four-force ring's modal series cos(k beta)/(k^2 - 1)^2 is Eq. 2-3.
@pytest.mark.parametrize("beta_deg", [0.0, 10.0, 22.5, 30.0, 40.0])
def test_modal_series_of_the_loaded_ring_is_eq2(beta_deg):
    beta, w0 = math.radians(beta_deg), 1.0
    phi = np.linspace(0.0, math.pi, 361)
    closed = FourForceRing(w0, beta, 45.0).deformation(phi)
    series = modal_deformation(phi, loaded_ring_coefficients(beta, w0, 5000))
    assert np.max(np.abs(series.w - closed.w)) < 1e-10 * w0
    assert np.max(np.abs(series.v - closed.v)) < 1e-10 * w0


# (ii) two-roller (Resal): the minor axis and the curvature change at the rollers.
def test_two_roller_minor_axis_and_curvature_at_the_rollers():
    r, w0 = 45.0, 0.36
    wave = HarmonicMotion(TwoRoller(w0, 0.0, r), r, 260, 262).wave(np.array([0.0, math.pi / 2]))
    assert wave.w[1] / w0 == pytest.approx(-0.918277, abs=1e-6)
    assert abs(wave.curvature_change[0]) * r * r / w0 == pytest.approx(4.2790, abs=1e-4)
    # The closed form at beta = 0: (w + w'')(0) / w(0) = -1/2 / (pi^2/16 - 1/2).
    assert wave.curvature_change[0] * r * r / w0 == pytest.approx(0.5 / (math.pi**2 / 16 - 0.5), rel=1e-12)


# (iii) the cosine cam is the k = 2 mode alone.
def test_cosine_has_only_the_second_harmonic():
    h = material_harmonics(HarmonicMotion(CosineCam(0.36, 45.0), 45.0, 260, 262))
    assert h["a2"] == pytest.approx(0.36, abs=1e-15)
    assert max(abs(h[k]) for k in ("a0", "a4", "a6", "a8")) < 1e-15


# (iv) the inextensible ellipse (offset 0): b, material-angle harmonics, v(45 deg); Ramanujan's b.
@pytest.mark.parametrize("r, w0, b, a0, a2, a4", [
    (25.0, 0.5, 24.494948722, -5.050e-3, 0.5024622, 2.523e-3),
    (20.0, 0.3, 19.697732803, -2.267e-3, 0.3011123, 1.133e-3),
])
def test_inextensible_ellipse_matches_the_oracles(r, w0, b, a0, a2, a4):
    cam = EllipticalCam(w0, 0.0, r)
    assert cam.semi_axes[1] == pytest.approx(b, abs=1e-9)
    a = r + w0
    assert cam.semi_axes[1] == pytest.approx((12 * r - 7 * a + 4 * math.sqrt(a * (3 * r - 2 * a))) / 9, abs=1e-6)
    h = material_harmonics(HarmonicMotion(cam, r, 100, 102, kinematics="exact"))
    assert h["a0"] == pytest.approx(a0, abs=1e-6)
    assert h["a2"] == pytest.approx(a2, abs=1e-7)
    assert h["a4"] == pytest.approx(a4, abs=1e-6)


def test_ellipse_v_at_45_and_its_departure_from_the_linear_rule():
    r, w0 = 25.0, 0.5
    motion = HarmonicMotion(EllipticalCam(w0, 0.0, r), r, 100, 102, kinematics="exact")
    assert motion.wave(np.array([math.pi / 4])).v[0] == pytest.approx(-0.251440, abs=1e-6)
    # The exact ellipse breaks dv/dphi = -w at second order: 20.2 um here (references.md 1.3).
    phi = np.linspace(0.0, math.pi, 20001)
    wave = motion.wave(phi)
    assert np.max(np.abs(np.gradient(wave.v, phi) + wave.w)) == pytest.approx(20.2e-3, abs=0.1e-3)


def test_zheng_scale_ellipse():
    assert cam_semi_axes(46.8, 0.36, 0.0)[1] == pytest.approx(46.438610008, abs=1e-9)


# (vi) simeonwolf/harmonic-drive config/i50: d_i 100, s_st 2, ball 5, z 100 (neutral radius 51, offset 6).
def test_simeonwolf_i50_semi_axes():
    a, b = cam_semi_axes(51.0, 1.02, 6.0)
    assert a == pytest.approx(46.0200, abs=1e-9)
    assert b == pytest.approx(43.968305, abs=1e-6)


# (v) every exact curve is inextensible: arc length r phi at phi, perimeter 2 pi r.
@pytest.mark.parametrize("name", sorted(_all_generators()))
def test_exact_curve_is_inextensible_on_arc_length(name):
    wg = _all_generators()[name]
    r = wg.neutral_radius
    speed = lambda t: abs(complex(wg.curve(np.array([t])).dz[0]))
    points = [b for b in wg.curve_breaks if 0 < b < 2 * math.pi]
    total = quad(speed, 0.0, 2 * math.pi, points=points or None, epsabs=0.0, epsrel=1e-13, limit=500)[0]
    assert abs(total / (2 * math.pi * r) - 1) < 1e-12
    assert abs(wg.arc.perimeter / (2 * math.pi * r) - 1) < 1e-12
    for phi in (0.3, 1.0, 2.0, 4.0):
        t = float(wg.arc.parameter(np.array([r * phi]))[0])
        inner = [b for b in points if b < t]
        s = quad(speed, 0.0, t, points=inner or None, epsabs=0.0, epsrel=1e-13, limit=500)[0]
        assert abs(s - r * phi) < 1e-9


@pytest.mark.parametrize("name", sorted(_all_generators()))
def test_curve_derivatives_and_exact_motion_rates(name):
    wg = _all_generators()[name]
    t = np.linspace(0.05, 6.2, 97)
    h = 1e-5
    p, hi, lo = wg.curve(t), wg.curve(t + h), wg.curve(t - h)
    assert np.max(np.abs((hi.z - lo.z) / (2 * h) - p.dz)) < 1e-7 * wg.neutral_radius
    assert np.max(np.abs((hi.dz - lo.dz) / (2 * h) - p.d2z)) < 1e-6 * wg.neutral_radius
    motion = HarmonicMotion(wg, wg.neutral_radius, 260, 262, kinematics="exact")
    phi = np.linspace(-1.5, 1.5, 61)
    st, up, dn = motion.state(phi), motion.state(phi + 1e-6), motion.state(phi - 1e-6)
    assert np.max(np.abs((up.turn - dn.turn) / 2e-6 - st.turn_rate)) < 1e-7
    assert np.max(np.abs((up.origin - dn.origin) / 2e-6 - st.origin_rate)) < 1e-6


@pytest.mark.parametrize("name", sorted(_all_generators()))
def test_small_displacement_forms_keep_dv_dphi_minus_w(name):
    wg = _all_generators()[name]
    phi = np.linspace(-math.pi, math.pi, 200001)
    d = wg.deformation(phi)
    assert np.max(np.abs(np.gradient(d.v, phi)[1:-1] + d.w[1:-1])) < 1e-8


@pytest.mark.parametrize("make", [
    lambda w0: CosineCam(w0, 45.0), lambda w0: FourForceRing(w0, math.radians(25), 45.0),
    lambda w0: EllipticalCam(w0, 4.0, 45.0)], ids=["cosine", "four-force", "elliptical-cam"])
def test_the_two_readings_agree_to_second_order(make):
    phi = np.linspace(-math.pi / 2, math.pi / 2, 181)
    ratios = []
    for w0 in (0.36, 0.18, 0.09, 0.045):
        wg = make(w0)
        exact = HarmonicMotion(wg, 45.0, 260, 262, kinematics="exact").state(phi)
        paper = HarmonicMotion(wg, 45.0, 260, 262).state(phi)
        ratios.append(np.max(np.abs(exact.origin - paper.origin)) / (w0 * w0 / 45.0))
    assert 0.1 < ratios[0] < 10
    assert np.max(np.abs(np.array(ratios) / ratios[-1] - 1)) < 0.05


def test_exact_reading_of_a_small_displacement_form_keeps_the_major_vertex():
    wg = FourForceRing(0.36, math.radians(25), 45.0)
    pose = wg.exact_pose(np.array([0.0]))
    assert pose.radius[0] == pytest.approx(45.36, abs=1e-12) and abs(pose.angle[0]) < 1e-15


@pytest.mark.parametrize("beta_deg, minor, curvature, where_deg", [
    (10.0, -0.937068, 3.3806, 10.0), (22.5, -1.006149, 2.9036, 90.0), (25.0, -1.028034, 3.0378, 90.0),
    (30.0, -1.087944, 3.4327, 90.0), (35.0, -1.196653, 4.2123, 90.0)])
def test_four_force_ring_matches_the_references_table(beta_deg, minor, curvature, where_deg):
    from strainwave.drive.rim import wave_generator_figures
    motion = HarmonicMotion(FourForceRing(1.0, math.radians(beta_deg), 45.0), 45.0, 260, 262)
    g = wave_generator_figures(motion)
    assert g["minor_axis_deformation_mm"] == pytest.approx(minor, abs=1e-6)
    assert g["max_curvature_change_r2_per_w0"] == pytest.approx(curvature, abs=1e-4)
    folded = g["max_curvature_change_phi_deg"] % 180        # the ring's symmetry: phi, 180 - phi, ...
    assert min(folded, 180 - folded) == pytest.approx(where_deg, abs=1e-3)


@pytest.mark.parametrize("make", [
    lambda w0, r: FourForceRing(w0, math.radians(25), r),
    lambda w0, r: TwoRoller(w0, 0.0, r),
    lambda w0, r: CosineCam(w0, r),
    lambda w0, r: FourierDeformation((1.0, 0.12, -0.03), w0, r),
], ids=["four-force", "two-roller", "cosine", "fourier"])
def test_joint_state_equals_each_motions_own_state(make):
    # The sensitivity runs' motions (r and w_0 changed) are evaluated jointly in the envelope solve:
    # every point must get exactly its own motion's state (for the ring in either range and on the fold).
    from strainwave.drive.kinematics import joint_state
    beta = math.radians(25)
    motions = [HarmonicMotion(make(w0, r), r, 200, 202) for r, w0 in
               ((40.0, 0.5), (40.04, 0.5), (40.0, 0.5005), (39.96, 0.4995))]
    rng = np.random.default_rng(5)
    phi = np.concatenate([rng.uniform(-math.pi, math.pi, 200), [0.0, beta, -beta, math.pi / 2]])
    member = rng.integers(0, len(motions), phi.size)
    state = joint_state(motions, phi, member)
    assert state is not None
    for m, motion in enumerate(motions):
        own = motion.state(phi[member == m])
        for field in ("turn", "turn_rate", "origin", "origin_rate"):
            np.testing.assert_array_equal(getattr(state, field)[member == m], getattr(own, field))


def test_motions_of_different_generators_or_readings_share_no_state():
    from strainwave.drive.kinematics import joint_state
    beta = math.radians(25)
    motions = [HarmonicMotion(FourForceRing(w0, beta, r), r, 200, 202) for r, w0 in ((40.0, 0.5), (40.04, 0.5))]
    phi = np.linspace(-1.0, 1.0, 11)
    member = np.arange(11) % 2
    assert joint_state(motions, phi, member) is not None
    # Rings of different beta, or another reading, share no evaluation.
    other = HarmonicMotion(FourForceRing(0.5, math.radians(30), 40.0), 40.0, 200, 202)
    assert joint_state(motions + [other], phi, member) is None
    exact = HarmonicMotion(FourForceRing(0.5, beta, 40.0), 40.0, 200, 202, kinematics="exact")
    assert joint_state(motions + [exact], phi, member) is None
    # A two-roller beside a ring, a cosine cam beside a ring, Fourier series of other orders.
    assert joint_state(motions + [HarmonicMotion(TwoRoller(0.5, 0.0, 40.0), 40.0, 200, 202)], phi, member) is None
    assert joint_state([HarmonicMotion(CosineCam(0.5, 40.0), 40.0, 200, 202)] + motions, phi, member) is None
    series = [HarmonicMotion(FourierDeformation(c, 0.5, 40.0), 40.0, 200, 202) for c in ((1.0, 0.1), (1.0, 0.0))]
    assert joint_state(series, phi, member) is None
    # A generator type without a joint evaluation (the base's default: an exact-curve cam) shares none,
    # even with its own kind.
    cams = [HarmonicMotion(EllipticalCam(w0, 0.0, 40.0), 40.0, 200, 202) for w0 in (0.5, 0.5005)]
    assert joint_state(cams, phi, member) is None
