"""The suggested FS relief across the face width, fitted per face (asbuilt/coning.py, docs/asbuilt.md)."""

import json
from dataclasses import replace

import numpy as np
import pytest

from strainwave.asbuilt.analysis import analyse
from strainwave.asbuilt.coning import relief_per_face
from strainwave.cli.main import main
from strainwave.design.asbuilt_files import Face
from strainwave.design.files import load_design

MAIN = 45.0
EDGES = (40.0, 50.0)


def test_per_face_fits_are_the_least_squares_of_that_face_alone():
    # Uneven sections, more at the front, arbitrary reliefs (some zero): each face's coefficient is
    # np.linalg.lstsq's on that face's points only, its misfit and edge relief follow from it.
    z = np.array([40.0, 41.3, 43.7, MAIN, 46.1, 47.5, 48.2, 49.4, 50.0])
    relief = np.array([12.0, 0.0, 3.1, 0.0, 2.2, 9.7, 0.0, 21.5, 30.4])
    fit = relief_per_face(z, relief, np.zeros(z.size, bool), MAIN, EDGES)
    for face, on, edge in (("rear", z < MAIN, EDGES[0]), ("front", z > MAIN, EDGES[1])):
        u, r = np.abs(z[on] - MAIN), relief[on]
        assert fit[f"{face}_section_count"] == on.sum() and fit[f"{face}_needs_relief"]
        for shape, power, key in (("linear", 1, "slope_um_per_mm"), ("parabolic", 2, "coefficient_um_per_mm2")):
            x = u**power
            c = np.linalg.lstsq(x[:, None], r, rcond=None)[0][0]
            assert fit[f"{face}_{shape}_{key}"] == pytest.approx(c, rel=1e-12)
            assert fit[f"{face}_{shape}_edge_relief_um"] == pytest.approx(c * abs(edge - MAIN) ** power, rel=1e-12)
            assert fit[f"{face}_{shape}_max_misfit_um"] == pytest.approx(np.max(np.abs(c * x - r)), rel=1e-12)


def test_straight_rear_and_crowned_front_are_recovered_exactly():
    # Relief exactly 3.5 um/mm at the rear and 0.9 um/mm^2 at the front: each face's own shape fits
    # to rounding (misfit 0), the other shape does not.
    z = np.array([40.0, 42.5, 43.75, MAIN, 46.0, 47.5, 50.0])
    u = np.abs(z - MAIN)
    relief = np.where(z < MAIN, 3.5 * u, 0.9 * u**2)
    fit = relief_per_face(z, relief, np.zeros(z.size, bool), MAIN, EDGES)
    assert fit["rear_linear_slope_um_per_mm"] == pytest.approx(3.5, abs=1e-12)
    assert fit["rear_linear_edge_relief_um"] == pytest.approx(17.5, abs=1e-12)
    assert fit["rear_linear_max_misfit_um"] < 1e-12
    assert fit["front_parabolic_coefficient_um_per_mm2"] == pytest.approx(0.9, abs=1e-12)
    assert fit["front_parabolic_edge_relief_um"] == pytest.approx(22.5, abs=1e-12)
    assert fit["front_parabolic_max_misfit_um"] < 1e-12
    assert fit["rear_parabolic_max_misfit_um"] > 1.0 and fit["front_linear_max_misfit_um"] > 1.0


def test_a_face_needing_nothing_or_without_sections_gets_zero_and_says_so():
    z = np.array([MAIN, 47.5, 50.0])   # main at the rear edge: no rear section
    fit = relief_per_face(z, [0.0, 0.0, 0.0], [False, False, True], MAIN, (MAIN, 50.0))
    assert fit["rear_section_count"] == 0 and not fit["rear_needs_relief"] and not fit["rear_contact_lost"]
    assert fit["front_section_count"] == 2 and not fit["front_needs_relief"] and fit["front_contact_lost"]
    assert all(v == 0.0 for k, v in fit.items() if k.endswith(("_um", "_um_per_mm", "_um_per_mm2")))


@pytest.fixture(scope="module")
def s_tooth_cup():
    """The S-tooth example as a cup (the as-built example's face: b 10 mm, cup 40 mm, main at 45)."""
    d = load_design("examples/paper-90-s-tooth.toml")
    return replace(d, face=Face(face_width=10.0, cup_length=40.0))


def test_s_tooth_cup_relief_is_all_at_the_front(s_tooth_cup):
    # The rear sections lose contact and need no relief; the front's interference is the excess
    # deformation w0 (z - z_main) / z_main: 0.36 / 45 mm/mm = 8 um/mm, 40 um at the front edge. The
    # fit over both faces together gave 4.000 um/mm (20 um at each edge, the rear included).
    r = analyse(s_tooth_cup, torque_nm=0.0, sections=5, steps=1)
    fit = r.figures["relief"]
    assert [s["contact_lost"] for s in r.sections] == [True, True, False, False, False]
    assert not fit["rear_needs_relief"] and fit["rear_contact_lost"]
    assert fit["rear_linear_edge_relief_um"] == fit["rear_parabolic_edge_relief_um"] == 0.0
    assert fit["front_needs_relief"] and not fit["front_contact_lost"]
    assert fit["front_linear_slope_um_per_mm"] == pytest.approx(8.0, abs=0.01)
    assert fit["front_linear_edge_relief_um"] == pytest.approx(40.0, abs=0.05)
    assert fit["front_linear_max_misfit_um"] < 0.01
    front = [s for s in r.sections if s["z_mm"] > 45.0]
    u = np.array([s["z_mm"] - 45.0 for s in front])
    c = np.linalg.lstsq(u[:, None] ** 2, [s["suggested_relief_um"] for s in front], rcond=None)[0][0]
    assert fit["front_parabolic_coefficient_um_per_mm2"] == pytest.approx(c, rel=1e-12)


def test_analyse_prints_and_writes_the_relief_per_face(tmp_path, capsys):
    text = open("examples/paper-90-s-tooth.toml").read().replace(
        "working_depth = 0.576\n", "working_depth = 0.576\nface_width = 10.0\ncup_length = 40.0\n")
    (tmp_path / "cup.toml").write_text(text)
    out_json = tmp_path / "a.json"
    assert main(["analyse", str(tmp_path / "cup.toml"), "--sections", "5", "--steps", "1", "--torque", "0",
                 "--json", str(out_json)]) == 0
    out = capsys.readouterr().out
    assert "rear face  (edge z 40.00 mm, 2 sections): none needed (0); contact lost there" in out
    assert "front face (edge z 50.00 mm, 2 sections): linear 8.000 um/mm (40.00" in out
    fit = json.loads(out_json.read_text())["figures"]["relief"]
    assert "linear_um_per_mm" not in fit and "parabolic_um_per_mm2" not in fit
    assert fit["front_linear_slope_um_per_mm"] == pytest.approx(8.0, abs=0.01)


def test_a_face_with_one_section_says_both_fits_pass_through_it():
    """At the default 3 sections each face has one, and both fits pass through it (misfit 0 by
    construction): said so, not "1 sections"."""
    from strainwave.cli.analyse import relief_line
    r = {"rear_edge_z_mm": 40.0, "rear_section_count": 1, "rear_contact_lost": False, "rear_needs_relief": True,
         "rear_linear_slope_um_per_mm": 7.792, "rear_linear_edge_relief_um": 38.962, "rear_linear_max_misfit_um": 0.0,
         "rear_parabolic_coefficient_um_per_mm2": 1.5585, "rear_parabolic_edge_relief_um": 38.962,
         "rear_parabolic_max_misfit_um": 0.0}
    line = relief_line(r, "rear")
    assert "(edge z 40.00 mm, 1 section, which both fits pass through): linear 7.792 um/mm" in line
    assert "sections" not in line
