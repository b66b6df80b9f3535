"""A tooth's two contacts coupled through its cantilever and rim (asbuilt.load.compliance_matrix) and
the load sharing over such teeth (asbuilt.load.share_steps), against closed forms and a brute-force
solve; on the as-built example against the uncoupled springs they replace."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from strainwave.asbuilt.load import compliance_matrix, contact_compliance
from uncoupled import share, share_teeth

E, NU, B, P, S_R = 206000.0, 0.3, 10.0, 1.131, 2.865
E1B = E / (1 - NU**2) * B


def _rectangular(s=0.5, y0=1.6, h=0.4):
    y = np.linspace(y0, y0 + h, 4001)
    return np.column_stack([np.full(y.size, s / 2), y])


def test_a_rectangular_tooths_influence_coefficients_are_the_cantilevers_closed_form():
    """Transverse unit loads at heights a <= b above the root of a prismatic Timoshenko cantilever: the
    deflection at b under a load at a is a^2 (3 b - a) / (6 E' I) + a / (k G' A) (Maxwell-Betti: the same
    at a under b), plus O'Donnell's foundation rotation and the rim's, both bilinear in the two heights;
    the Hertz approach only on the diagonal. Along the tooth (n_y) the compression min(a, b) / (E' A)."""
    s, y0 = 0.5, 1.6
    flank = _rectangular(s, y0)
    points = np.array([[s / 2, y0 + 0.15], [s / 2, y0 + 0.4]])
    c = compliance_matrix(flank, points, [[1.0, 0.0], [1.0, 0.0]], B, E, NU, P, S_R)
    a, b = points[:, 1] - y0
    cross = (2 * a**2 * (3 * b - a) / s**3 + 2.4 * (1 + NU) * a / s + 16.67 * a * b / (math.pi * s**2)) / E1B
    assert c["tooth"][0, 1] == pytest.approx(cross, rel=1e-6)
    assert c["tooth"][1, 0] == pytest.approx(cross, rel=1e-6)
    assert c["rim"][0, 1] == pytest.approx(3 * P * points[0, 1] * points[1, 1] / (2 * E1B * S_R**3), rel=1e-12)
    assert c["contact"][0, 1] == 0 and c["contact"][1, 1] == contact_compliance(B, E, NU)
    # The diagonal is each contact's compliance alone, as the uncoupled springs had it.
    for i in range(2):
        alone = compliance_matrix(flank, points[i:i + 1], [[1.0, 0.0]], B, E, NU, P, S_R)
        assert c["total"][i, i] == pytest.approx(alone["total"][0, 0], rel=1e-12)
    # Along the tooth only: the compression of the section below both, nothing else (no moment).
    along = compliance_matrix(flank, points, [[0.0, 1.0], [0.0, 1.0]], B, E, NU, P, S_R)
    assert along["tooth"][0, 1] == pytest.approx(a / s / E1B, rel=1e-6)
    assert along["rim"][0, 1] == 0


def test_a_tapered_tooths_influence_coefficient_is_the_double_integral_of_the_curvature():
    """Brute force: the deflection line of a tapered cantilever under a unit transverse load at q, by
    integrating M / (E' I) twice from the built-in root, read at p (and the other way round), plus the
    shear and foundation terms; the matrix is symmetric and positive definite."""
    y = np.linspace(1.5, 2.1, 6001)
    x = 0.35 - 0.12 * (y - 1.5)
    flank = np.column_stack([x, y])
    points = np.array([[np.interp(1.7, y, x), 1.7], [np.interp(2.05, y, x), 2.05]])
    normals = np.array([[0.94, 0.34], [0.9, 0.44]])
    normals /= np.hypot(*normals.T)[:, None]
    c = compliance_matrix(flank, points, normals, B, E, NU, P, S_R)
    inertia = (2 * x) ** 3 / 12

    def deflection(p_y, q_y):
        curvature = np.maximum(0.0, q_y - y) / inertia
        slope = np.concatenate([[0.0], np.cumsum((curvature[1:] + curvature[:-1]) / 2 * np.diff(y))])
        line = np.concatenate([[0.0], np.cumsum((slope[1:] + slope[:-1]) / 2 * np.diff(y))])
        below = y <= min(p_y, q_y)
        shear = np.trapezoid(2.4 * (1 + NU) / (2 * x[below]), y[below])
        found = 16.67 * (p_y - y[0]) * (q_y - y[0]) / (math.pi * (2 * x[0]) ** 2)
        return np.interp(p_y, y, line) + shear + found

    for i, j in ((0, 1), (1, 0)):
        bent = normals[i, 0] * normals[j, 0] * deflection(points[i, 1], points[j, 1])
        below = y <= min(points[:, 1])
        squeezed = normals[i, 1] * normals[j, 1] * np.trapezoid(1 / (2 * x[below]), y[below])
        assert c["tooth"][i, j] == pytest.approx((bent + squeezed) / E1B, rel=1e-5)
    assert c["total"][0, 1] == pytest.approx(c["total"][1, 0], rel=1e-12)
    assert np.all(np.linalg.eigvalsh(c["total"]) > 0)


def test_two_contacts_at_one_point_are_the_tooth_carrying_their_sum():
    """Two contacts at the same point closing together: the structure (cantilever and rim) carries their
    sum and their Hertz contacts are in parallel, one spring of 1 / (C_b + C_h / 2); the uncoupled springs
    were twice 1 / (C_b + C_h), about 1.5 times as stiff here."""
    flank = _rectangular()
    point, normal = np.array([0.25, 1.9]), np.array([0.94, 0.34])
    c = compliance_matrix(flank, [point, point], [normal, normal], B, E, NU, P, S_R)
    structure = c["tooth"] + c["rim"]
    assert np.allclose(structure, structure[0, 0], rtol=1e-12, atol=0)
    c_b, c_h = structure[0, 0], contact_compliance(B, E, NU)
    L, T = 40.0, 2000.0
    two = share_teeth([[0.0, 0.0]], [[L, L]], c["total"][None], T)
    one = share([0.0], [L], 1 / (c_b + c_h / 2), T)
    assert two.force.sum() == pytest.approx(one.force[0], rel=1e-12)
    assert two.force[0, 0] == pytest.approx(two.force[0, 1], rel=1e-12)
    assert two.turn == pytest.approx(one.turn, rel=1e-12)
    assert two.stiffness == pytest.approx(one.stiffness, rel=1e-12)
    uncoupled = share([0.0, 0.0], [L, L], 1 / (c_b + c_h), T)
    assert uncoupled.stiffness / two.stiffness == pytest.approx(2 * (c_b + c_h / 2) / (c_b + c_h), rel=1e-12)
    assert uncoupled.stiffness / two.stiffness > 1.3


def _brute_force(delta, lever, compliance, torque):
    """Each tooth's forces at a turn by projected Gauss-Seidel on min f.C f / 2 - u.f, f >= 0 (the
    complementarity of the contacts), iterated to 1e-15; the turn by Brent's method on sum L.f = T."""
    present = np.isfinite(delta)

    def forces(turn):
        out = np.zeros(delta.shape)
        for j in range(delta.shape[0]):
            on = np.nonzero(present[j])[0]
            C, u = compliance[j][np.ix_(on, on)], lever[j, on] * (turn - delta[j, on])
            f = np.zeros(on.size)
            for _ in range(10000):
                before = f.copy()
                for i in range(on.size):
                    f[i] = max(0.0, (u[i] - C[i] @ f + C[i, i] * f[i]) / C[i, i])
                if np.max(np.abs(f - before)) <= 1e-15 * max(1.0, np.max(f)):
                    break
            out[j, on] = f
        return out

    def torque_at(turn):
        return float(np.sum(np.nan_to_num(lever) * forces(turn))) - torque

    turn = brentq(torque_at, np.nanmin(delta), np.nanmax(delta) + 1.0, xtol=1e-17, rtol=1e-15)
    h = 1e-9
    return turn, forces(turn), (torque_at(turn + h) - torque_at(turn - h)) / (2 * h)


def test_the_coupled_sharing_is_the_brute_force_solve_of_each_tooths_contacts():
    """Random teeth, two contacts each (some with one), coupled up to rho 0.9 (the as-built example: 0.36-0.81):
    the exact piecewise-linear solve against a brute-force complementarity solve; some second contacts
    are lifted off by the first's deflection, some carry."""
    rng = np.random.default_rng(7)
    n = 24
    delta = rng.uniform(0, 2e-5, (n, 2))
    delta[:, 1] = delta[:, 0] + rng.uniform(-4e-6, 8e-6, n)
    delta[rng.random(n) < 0.25, 1] = np.nan
    lever = rng.uniform(38.0, 45.0, (n, 2))
    c11, c22 = rng.uniform(1.2e-6, 3.3e-6, n), rng.uniform(1.2e-6, 3.3e-6, n)
    c12 = rng.uniform(0.3, 0.9, n) * np.sqrt(c11 * c22)
    compliance = np.stack([np.column_stack([c11, c12]), np.column_stack([c12, c22])], axis=1)
    torque = 50e3
    s = share_teeth(delta, lever, compliance, torque)
    turn, forces, slope = _brute_force(delta, lever, compliance, torque)
    assert s.turn == pytest.approx(turn, rel=1e-9)
    assert np.allclose(s.force, forces, rtol=0, atol=1e-8 * forces.max())
    assert s.stiffness == pytest.approx(slope, rel=1e-5)
    two = np.all(s.force > 0, axis=1)
    lifted = np.isfinite(delta[:, 1]) & (delta[:, 1] < s.turn) & (s.force[:, 1] == 0)
    assert two.any() and lifted.any()


def test_a_sharing_without_a_loaded_second_contact_is_the_uncoupled_one():
    """Where each tooth's second contact stays open, the coupled sharing is the springs of the first
    contacts alone (k = 1 / C_11), to rounding."""
    delta = np.array([[0.0, 1e-3], [2e-6, np.nan], [5e-6, 2e-3]])
    lever = np.full((3, 2), 42.0)
    compliance = np.array([[[2e-6, 1e-6], [1e-6, 3e-6]]] * 3)
    coupled = share_teeth(delta, lever, compliance, 3e3)
    alone = share(delta[:, 0], lever[:, 0], 1 / compliance[:, 0, 0], 3e3)
    assert coupled.turn == pytest.approx(alone.turn, rel=1e-12)
    assert np.allclose(coupled.force[:, 0], alone.force, rtol=1e-12, atol=0)
    assert not coupled.force[:, 1].any()
    assert coupled.stiffness == pytest.approx(alone.stiffness, rel=1e-12)


@pytest.fixture(scope="module")
def as_built():
    """The as-built example at its 50 N m and at 500 N m, with its contacts' springs (analysis._springs)."""
    from strainwave.asbuilt.analysis import _gear, _springs, analyse
    from strainwave.design.files import load_design
    design = load_design("examples/paper-90-as-built.toml")
    results = {t: analyse(design, torque_nm=t, sections=1, steps=4) for t in (50.0, 500.0)}
    result = results[50.0]
    gear = _gear(design, result.pair, design.drive.max_radial_deformation + design.errors.cam_amplitude)
    springs = _springs(design, result.pair, gear, result.turn.table, result.pair.fs, design.material.youngs_modulus)
    return design, results, springs


def _rows(design, result, springs, contacts=2):
    """Each generator step's closings, levers and compliance matrices of the teeth's first ``contacts``."""
    from strainwave.asbuilt.turn import table_index
    d, turn = design.drive, result.turn
    index = table_index(d, turn.psi.size // d.circular_spline_teeth)
    for row in range(turn.psi.size):
        i = index[row]
        closing = turn.plus[row][:, None] + np.column_stack([np.zeros(d.flexspline_teeth), springs["later"][i, 1:]])
        lever = np.column_stack([turn.lever_plus[row], springs["lever"][i, 1:]])
        yield closing[:, :contacts], lever[:, :contacts], springs["compliance"][i, :contacts, :contacts]


def test_on_the_as_built_example_the_coupled_teeth_are_the_uncoupled_springs_where_one_contact_carries(as_built):
    """Each generator step of the as-built example, the coupled sharing against the uncoupled springs it
    replaces (each contact 1 / C_ii): identical where the springs load no second contact; where they do,
    the coupled mesh is softer (the first contact's load bends the tooth away from the second, coupled
    by 0.36-0.81 here), winding up further, and loads fewer teeth at two points."""
    design, results, springs = as_built
    T = 50e3
    same = softer = 0
    for closing, lever, compliance in _rows(design, results[50.0], springs):
        coupled = share_teeth(closing, lever, compliance, T)
        k = 1 / np.diagonal(compliance, axis1=1, axis2=2)
        springs_alone = share(closing.ravel(), lever.ravel(), np.nan_to_num(k.ravel()), T)
        force = springs_alone.force.reshape(closing.shape)
        if not force[:, 1].any():
            assert np.allclose(coupled.force, force, rtol=1e-9, atol=1e-9)
            assert coupled.stiffness == pytest.approx(springs_alone.stiffness, rel=1e-12)
            same += 1
        else:
            # Softer: it winds up further under the torque (the tangent dT/dDelta there may be higher,
            # with more teeth reached).
            assert coupled.turn > springs_alone.turn
            assert np.count_nonzero(coupled.force[:, 1]) <= np.count_nonzero(force[:, 1])
            softer += 1
    assert same > 100 and softer > 100


def test_the_as_built_examples_load_figures_with_coupled_teeth(as_built):
    """(Mesh stiffness 1359.5 -> 1361.2 N m/arcmin where an FS tip corner's contact on the CS flank ends
    once the runout takes the corner inside the CS tip circle, offsets.offset_closings: the model's
    tooth closings the exact solve did not find, 3 at 4 steps, are gone.) Before (uncoupled springs): peak tooth 416.60 N at phi 2.77 deg on two contacts, mesh stiffness
    1641.5 N m/arcmin, at most 3 teeth at two points, root stress 198.2 MPa. Coupled: the tooth at 2.77
    deg sheds its FS addendum contact, the peak is the FS tip corner at 62.31 deg (362.72 N, one contact),
    the mesh 5.9 % softer; each contact's own stiffness alone is unchanged (3.056e5-8.256e5 N/mm). With
    the ring offset over each flank's candidate contacts (asbuilt/offsets.py: the teeth at the major
    axis close up to 4 arcsec earlier, as the exact solves find), the peak is the tooth at 2.08 deg on
    two contacts, 513.42 N (498.88 N on its FS dedendum), mesh stiffness 1382.0 N m/arcmin, at most 3
    teeth at two points, root stress 210.1 MPa, contact stiffness 3.056e5-1.133e6 N/mm. With a sample
    inside the CS carrying where it entered with a lever (asbuilt/carrying.py), the FS tip corner beside
    the CS tip corner closes the positions at phi 62.52-62.71 deg (lever 34.7 mm/rad) and carries at steps
    where contacts of larger lever did: the loaded contacts' mean lever 38.30 -> 38.13 mm/rad and the
    mesh stiffness, sum k L^2, 1382.0 -> 1359.5 N m/arcmin; the rest as before. With the tip corner's margin
    bounding its contact under the offset (asbuilt/levers.py) 1361.2 N m/arcmin; the coupling of the teeth
    loaded at two points up to 0.531 (docs/asbuilt.md: 0.53)."""
    ld = as_built[1][50.0].load
    assert ld["peak_tooth_load_n"] == pytest.approx(513.42, rel=1e-3)
    assert ld["peak_tooth_phi_deg"] == pytest.approx(2.08, abs=0.01) and ld["peak_tooth_contacts_loaded"] == 2
    assert ld["mesh_stiffness_n_m_per_arcmin"] == pytest.approx(1361.2, rel=1e-3)
    assert ld["teeth_loaded_at_two_points_max"] == 3
    assert ld["root_stress_mpa"] == pytest.approx(210.1, rel=1e-3)
    assert ld["loaded_contact_stiffness_min_n_per_mm"] == pytest.approx(3.056e5, rel=1e-3)
    assert ld["loaded_contact_stiffness_max_n_per_mm"] == pytest.approx(1.1332e6, rel=1e-3)
    assert ld["two_point_coupling_max"] == pytest.approx(0.5306, rel=1e-3)


def test_a_third_contact_that_would_close_is_said_to_be_left_out(as_built):
    """At 500 N m a few teeth of the as-built example touch at a third point that their deflection under
    the two contacts does not lift clear: the figures say so (at 50 N m one tooth, by 0.064 um, since
    the ring offset follows each flank's candidate contacts; none before), and a sharing over all three
    contacts loads third points among those flagged and no other."""
    from strainwave.cli.analyse import load_lines
    design, results, springs = as_built
    assert results[50.0].load["teeth_with_third_contact_closing_max"] == 1
    assert results[50.0].load["third_contact_overlap_max_um"] == pytest.approx(0.0643, rel=1e-2)
    assert results[50.0].load["third_contact_note"].startswith("a tooth touches at a third point")
    assert results[500.0].load["third_contact_note"].startswith("up to 3 teeth at a generator angle touch")
    ld = results[500.0].load
    assert ld["teeth_with_third_contact_closing_max"] == 3
    assert ld["third_contact_overlap_max_um"] == pytest.approx(1.0523, rel=1e-3)
    assert "leaves it out" in ld["third_contact_note"] and any("third point" in line for line in load_lines(results[500.0], 500.0))
    flagged = 0
    for (closing, lever, compliance), (closing3, lever3, compliance3) in zip(
            _rows(design, results[500.0], springs), _rows(design, results[500.0], springs, 3)):
        two = share_teeth(closing, lever, compliance, 500e3)
        gap = lever3[:, 2] * (two.turn - closing3[:, 2]) - np.einsum("jc,jc->j", np.nan_to_num(compliance3[:, 2, :2]), two.force)
        closes = np.nan_to_num(gap, nan=-1.0) > 0
        if closes.any():
            three = share_teeth(closing3, lever3, compliance3, 500e3)
            # First order: the third point's load stiffens the mesh and the turn drops, so not every
            # flagged point carries; none carries unflagged.
            assert np.any(three.force[closes, 2] > 0) and not np.any(three.force[~closes, 2] > 0)
            flagged += 1
    assert flagged > 0


def test_the_printed_load_figures_say_the_cs_tooth_is_rigid_and_compare_normal_loads(as_built):
    """The CS tooth's bending is not modelled: said where the stiffness is printed. The uniform estimate
    printed beside the normal peak load was pi T / (r_G Z_R) = 12.81 N, a force along the CS pitch circle;
    along the normal it is pi T / (Z_R L), L the loaded contacts' mean lever over the turn (r_G cos alpha
    in the twin)."""
    from strainwave.cli.analyse import load_lines
    design, results, springs = as_built
    result = results[50.0]
    ld = result.load
    text = "\n".join(load_lines(result, None))
    assert "the CS tooth is rigid here" in text and "the CS tooth is rigid here" in ld["stiffness_note"]
    assert "uniform_estimate_n" not in ld
    T, r, z = 50e3, design.drive.cs_pitch_radius, design.drive.flexspline_teeth
    loaded = [lever[share_teeth(closing, lever, compliance, T).force > 0]
              for closing, lever, compliance in _rows(design, result, springs)]
    L = ld["loaded_contact_lever_mean_mm_per_rad"]
    assert L == pytest.approx(np.concatenate(loaded).mean(), rel=1e-12)
    assert ld["uniform_estimate_normal_n"] == pytest.approx(math.pi * T / (z * L), rel=1e-12)
    # 38.16 mm/rad: the loaded contacts lie off the pitch circle (r_G 47.16 mm).
    assert 0.75 * r < L < r
    assert f"pi T/(Z_R L) = {ld['uniform_estimate_normal_n']:.2f} N" in text and "{" not in text


@pytest.mark.parametrize("c12, rule", [(np.nan, "not finite"), (2.0, "not positive definite")])
def test_a_compliance_with_no_unique_sharing_is_refused(c12, rule):
    # Two contacts of one tooth, C = [[1, c12], [c12, 1]] (mm/N, scaled): NaN coupling or |c12| > 1.
    from strainwave.errors import GeometryError
    compliance = np.array([[[1.0, c12], [c12, 1.0]]]) * 1e-6
    with pytest.raises(GeometryError, match=rule):
        share_teeth([[0.0, 1e-6]], [[40.0, 40.0]], compliance, 1e3)
    # An absent second contact's entries are not read: the first alone carries T.
    alone = share_teeth([[0.0, np.nan]], [[40.0, np.nan]], compliance, 1e3)
    assert alone.force[0, 0] == pytest.approx(1e3 / 40.0, rel=1e-12) and alone.force[0, 1] == 0
