"""Other designs: regression cases kept as JSON, and a seeded stability sweep over wide ranges.

Regression files in tests/regression/ hold the key figures of a few designs as computed and checked
when they were written (the paper example against its published figures, the others against the
brute-force sweep); a change of the method that moves them by more than the convergence tolerances
fails here. Regenerate one deliberately with ``python tests/test_designs.py NAME``.
"""

import json
import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from strainwave.design.files import design_from_dict, paper_example
from strainwave.errors import DesignError, GeometryError
from strainwave.design.pipeline import evaluate
from strainwave.geometry.rack import StraightRackParams
from strainwave.meshing.swept_boundary import swept_wall
from strainwave.drive.generators.cosine import CosineSpec

HERE = Path(__file__).resolve().parent / "regression"
KEYS_MM = ["fs_tip_thickness_mm", "gap_addendum_outside_mm", "gap_dedendum_outside_mm",
           "gap_addendum_outside_with_tip_corner_mm",
           "max_clearance_in_meshing_zone_mm", "min_clearance_mm", "cs_root_radius_mm"]
KEYS_DEG = ["meshing_start_deg", "meshing_start_smooth_deg"]


def cases():
    base = paper_example()
    return {
        "paper-90": base,
        "paper-90-cosine": replace(base, name="paper-90-cosine", wave_generator=CosineSpec()),
        "paper-90-involute": replace(base, name="paper-90-involute",
                                     tooth=StraightRackParams(0.36, math.radians(20), 0.3675, 0.3925)),
    }


def figures_of(design):
    f = evaluate(design, sensitivity=False).figures
    return {k: f[k] for k in KEYS_MM + KEYS_DEG + ["contact_percent", "edge_contact", "interference"]}


@pytest.mark.parametrize("name", sorted(cases()))
def test_regression_case(name):
    stored = json.loads((HERE / f"{name}.json").read_text())
    now = figures_of(cases()[name])
    for k in KEYS_MM:
        if stored[k] is None:
            assert now[k] != now[k], k
        else:
            assert abs(now[k] - stored[k]) <= 1e-6, k
    for k in KEYS_DEG:
        assert abs(now[k] - stored[k]) <= 1e-4, k          # conjugate contact: ends solved to 1e-6 deg
    assert abs(now["contact_percent"] - stored["contact_percent"]) <= 1e-4 / 90 * 100 * 4
    assert now["edge_contact"] == stored["edge_contact"] and now["interference"] == stored["interference"]


def test_cosine_wall_agrees_with_brute_force():
    ev = evaluate(cases()["paper-90-cosine"], sensitivity=False)
    theta = np.linspace(0.0, ev.cs_tip_theta, 40)
    assert np.max(np.abs(ev.wall.radius(theta) - swept_wall(ev.fs, ev.motion, theta))) < 2e-8


CASES = Path(__file__).resolve().parent / "cases"


def test_corner_formed_cs_is_edge_contact():
    # A drive (found by the review's random sweep) whose CS tooth is formed from its tip circle almost
    # to its root by the FS tip corner: the clearest edge contact there is.
    from strainwave.design.files import load_design
    ev = evaluate(load_design(CASES / "corner-formed-cs.toml"), sensitivity=False)
    corner = [r for r in ev.composition if r["source"] == "FS tip corner"]
    assert max(r["r_max_mm"] - r["r_min_mm"] for r in corner) > 0.3
    assert ev.figures["edge_contact"] is True and ev.figures["edge_contact_radial_extent_mm"] > 0.3
    assert not {c.name: c for c in ev.checks}["no edge contact"].passed


def test_a_cs_that_never_reaches_its_tip_circle_is_refused():
    from strainwave.design.files import load_design
    with pytest.raises(DesignError) as err:
        evaluate(load_design(CASES / "pointed-cs.toml"), sensitivity=False)
    assert err.value.key == "drive.working_depth" and "pointed" in str(err.value)


def test_a_ring_beyond_its_equations_is_refused():
    base = paper_example()
    data = {"name": "b", "drive": {k: getattr(base.drive, k) for k in base.drive.__dataclass_fields__},
            "wave_generator": {"type": "four-force", "beta_deg": 43.9},
            "rack": {"type": "involute", "pressure_angle_deg": 20.0, "addendum": 0.3675, "dedendum": 0.3925}}
    with pytest.raises(DesignError) as err:
        design_from_dict(data)
    assert err.value.key == "wave_generator.beta_deg"
    data["wave_generator"]["beta_deg"] = 40.0
    assert design_from_dict(data).wave_generator.beta == pytest.approx(math.radians(40.0))
    data["drive"]["neutral_radius"] = 46.5                 # inside the FS teeth (root at 46.4325)
    with pytest.raises(DesignError) as err:
        design_from_dict(data)
    assert err.value.key == "drive.neutral_radius"


def random_design(rng):
    """A drive and rack drawn over ranges wider than the paper's recommendations."""
    m = float(rng.uniform(0.2, 0.6))
    zr = int(rng.integers(80, 400)) // 2 * 2
    diff = 2 if rng.random() < 0.75 else 4
    zg = zr + diff
    r2 = m * zr / 2
    rho_a = float(rng.uniform(1.2, 1.8)) * m
    return {
        "name": "random",
        "drive": {"flexspline_teeth": zr, "circular_spline_teeth": zg, "module": m,
                  "neutral_radius": r2 - float(rng.uniform(2.5, 8)) * m,
                  "max_radial_deformation": m * diff / 2 * float(rng.uniform(0.9, 1.15)),
                  "working_depth": float(rng.uniform(1.3, 1.7)) * m},
        "wave_generator": {"type": "four-force", "beta_deg": float(rng.uniform(15, 40.5))} if rng.random() < 0.7
        else {"type": "cosine"},
        "rack": {"type": "double-circular-arc", "pressure_angle_deg": float(rng.uniform(12, 22)),
                 "addendum": float(rng.uniform(0.9, 1.1)) * m, "dedendum": float(rng.uniform(1.0, 1.2)) * m,
                 "convex_radius": rho_a, "concave_radius": rho_a * float(rng.uniform(1.0, 1.06)),
                 "convex_center_shift": float(rng.uniform(0.05, 0.35)) * m,
                 "concave_center_shift": float(rng.uniform(0.05, 0.35)) * m},
    }


def test_stability_sweep_never_crashes():
    rng = np.random.default_rng(20261214)
    outcomes = {"ok": 0, "rejected": 0}
    for _ in range(24):
        data = random_design(rng)
        try:
            ev = evaluate(design_from_dict(data), sensitivity=False)
        except (DesignError, GeometryError) as exc:
            assert str(exc)                       # a reason a user can read
            outcomes["rejected"] += 1
            continue
        f = ev.figures
        assert 0 < f["fs_tip_thickness_mm"] < 2 * data["drive"]["module"]
        assert abs(f["min_clearance_mm"]) < 1e-5   # the zero-backlash envelope touches, never interferes
        assert not ev.wall.overhang
        # A CS stretch of more than 0.01 m formed by the FS tip corner below the root zone is edge contact.
        m = data["drive"]["module"]
        deep = f["cs_root_radius_mm"] - 0.01 * m
        corner = [r for r in ev.composition if r["source"] == "FS tip corner" and r["r_min_mm"] < deep - 0.01 * m]
        if corner:
            assert f["edge_contact"], corner
        outcomes["ok"] += 1
    assert outcomes["ok"] >= 12, outcomes


if __name__ == "__main__":
    for name in sys.argv[1:] or sorted(cases()):
        f = figures_of(cases()[name])
        clean = {k: (None if isinstance(v, float) and v != v else v) for k, v in f.items()}
        (HERE / f"{name}.json").write_text(json.dumps(clean, indent=2) + "\n")
        print("wrote", name)


def test_verdicts_do_not_depend_on_the_grid():
    # A seeded sweep of random valid designs: every check's verdict is the same at the default accuracy
    # and on grids twice as fine (the figures they judge are exact, not sampled).
    from strainwave.design.pipeline import Accuracy
    rng = np.random.default_rng(20261216)
    judged = 0
    while judged < 6:
        try:
            design = design_from_dict(random_design(rng))
            coarse = evaluate(design, sensitivity=False)
        except (DesignError, GeometryError):
            continue
        fine = evaluate(design, Accuracy().refined(2), sensitivity=False)
        for a, b in zip(coarse.checks, fine.checks):
            assert a.passed == b.passed, (design.name, a.id, a.value, b.value)
            if isinstance(a.margin, float):
                assert abs(a.margin - b.margin) <= max(2e-6, 1e-3 * abs(a.margin)), (a.id, a.margin, b.margin)
        judged += 1


@pytest.mark.parametrize("changes, key, words", [
    # w_0 far above m (Z_G - Z_R)/2: the FS root fillet's envelope ends above r_aG and the wall jumps
    # below it (the tip corner's path).
    ({"max_radial_deformation": 0.5}, "drive.max_radial_deformation", "steps from R"),
    # r far inside r2: the wall stays above r_aG over the whole CS tooth (a pointed tooth).
    ({"neutral_radius": 30.0}, "drive.working_depth", "never comes down"),
])
def test_a_cs_wall_that_misses_its_tip_circle_names_the_cause(changes, key, words):
    import re
    design = paper_example()
    design = replace(design, drive=replace(design.drive, **changes))
    with pytest.raises(DesignError) as err:
        evaluate(design, sensitivity=False)
    message = str(err.value)
    assert err.value.key == key and words in message
    r_tip = design.drive.cs_tip_radius
    radii = [float(x) for x in re.findall(r"R ([0-9.]+) to ([0-9.]+) mm", message)[0]] if "steps" in message else []
    # The numbers say what the words say: the step straddles r_aG.
    assert not radii or radii[0] > r_tip > radii[1]
