"""A starting design from the drive data alone, by the paper's selection rules; the design-file writer.

The paper ("The selection of the main tooth profile parameters") gives ranges, not values. Each rule
and the value :func:`suggest_design` takes from it:

* working depth h_n = (1.4-1.6) m, "as big as possible": **1.6 m** (the paper's example);
* pressure angle a_0 = 15-17 deg for ratios 100-150 and 17-20 deg for ratios 50-100: the **middle of
  the range** (16 or 18.5 deg). The paper says nothing outside 50-150; the trend (a higher ratio
  wants a lower a_0) is continued by taking the nearer end: **15 deg above 150, 20 deg below 50**;
* convex radius rho_a = (1.4-1.6) m: **1.5 m**; concave radius rho_f = (1.00-1.05) rho_a:
  **1.025 rho_a** (the middles);
* centre offset l_a = (0.70-0.75) m: **0.725 m**. l_a, rho_a, e_a and a_0 are tied by the tangency of
  the convex arc to the flank line (docs/readings.md, "The rack"), so e_a is *derived*:
  ``e_a = (rho_a - (l_a + S_a/2) cos a_0) / sin a_0``, and checked against its range 0.1-0.3 m;
  l_a itself is left out of the file (derived on loading);
* centre shift e_f = (0.1-0.3) m with rounds R_a, R_f > 0.4 m: the value **nearest the middle
  (0.2 m)** whose full root round keeps a 15 % margin over 0.4 m (a larger e_f shrinks the root round);
* rounds: left out, i.e. **full rounds**, as in the paper's example (0.153 mm = its full rounds);
* addendum h_a and dedendum h_f: the paper gives no rule. h_f = h_n/2 + 0.2903 m, the example's
  (h_f = 0.3925 mm with h_n = 0.576 mm, m = 0.36 mm), so the concave arc covers the FS working flank.
  h_a = h_n/2 + 0.2 m, the clearance of the FS root below the CS tip: a little less than the
  example's 0.2208 m, because on the paper's drive the double-conjugate band (see
  :mod:`strainwave.design.optimise`) then keeps the full tip round above 0.4 m, and with 0.2208 m it does not;
* w_0 = m (Z_G - Z_R)/2 by default (the FS pitch point reaches the CS pitch circle);
* neutral radius r, if a rim thickness s is given instead: the middle of the rim under the teeth,
  ``r = r2 - h_a - s/2`` (the FS root circle is r2 - h_a).

:func:`write_design` writes any :class:`~strainwave.design.model.Design` as a design file, with an
optional comment on each key; the file loads back with :func:`~strainwave.design.files.load_design` to an
equal design (angles are stored in degrees; every design this module or the optimiser makes is
itself built from degrees, through :func:`~strainwave.design.files.design_from_dict`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path


from strainwave.design.advice import KNIFE_EDGE_SHARE
from strainwave.geometry.brent import brent_root
from strainwave.design.files import AnalysisSettings, Design, design_from_dict
from strainwave.drive.generators import generator_module
from strainwave.errors import DesignError
from strainwave.geometry.rack import full_round_root

#: Rack addendum and dedendum beyond h_n/2, in modules (see the module docstring).
ADDENDUM_CLEARANCE_MODULES = 0.2
DEDENDUM_CLEARANCE_MODULES = (0.3925 - 0.576 / 2) / 0.36
#: Decimals (mm) of the lengths a suggestion or an optimised design is written with (1 nm).
LENGTH_DIGITS = 6
#: Margin kept over the paper's round rule R > 0.4 m when choosing e_f: half as much again as the
#: knife-edge share of the design's warnings, so that the file written (lengths rounded to 1 nm) does not
#: pass that rule on a knife edge (a margin of exactly 10 % did, once rounded).
ROUND_MARGIN = 1.0 + 1.5 * KNIFE_EDGE_SHARE
_KEEPS = f"keeps {100 * (ROUND_MARGIN - 1):.0f} % over"


@dataclass(frozen=True)
class Suggestion:
    """A suggested design and, for each design-file key (``"rack.convex_radius"``), where it came from."""

    design: Design
    comments: dict


def pressure_angle_rule(ratio: float) -> tuple[float, str]:
    """a_0 (deg) for a reduction ratio Z_R / (Z_G - Z_R), and the reason (paper's ranges)."""
    if 100 <= ratio <= 150:
        return 16.0, f"middle of the paper's 15-17 deg for ratios 100-150 (ratio {ratio:.4g})"
    if 50 <= ratio < 100:
        return 18.5, f"middle of the paper's 17-20 deg for ratios 50-100 (ratio {ratio:.4g})"
    if ratio > 150:
        return 15.0, (f"ratio {ratio:.4g} is above the paper's 50-150: its trend continued, the low end "
                      "15 deg of the 100-150 range")
    return 20.0, (f"ratio {ratio:.4g} is below the paper's 50-150: its trend continued, the high end "
                  "20 deg of the 50-100 range")


def _concave_shift(m, a0, h_f, rho_f) -> tuple[float, str]:
    """e_f nearest 0.2 m in 0.1-0.3 m whose full root round is >= ROUND_MARGIN * 0.4 m."""
    half_pitch, half_thickness = math.pi * m / 2, math.pi * m / 4
    target = ROUND_MARGIN * 0.4 * m

    def full_root(e_f):
        l_f = (rho_f - e_f * math.sin(a0)) / math.cos(a0) + half_thickness
        return full_round_root(h_f, l_f, e_f, rho_f, half_pitch)

    if full_root(0.2 * m) >= target:
        return 0.2 * m, f"middle of the paper's 0.1-0.3 m; its full root round {_KEEPS} 0.4 m"
    if full_root(0.1 * m) < target:
        return 0.1 * m, ("low end of the paper's 0.1-0.3 m; even here the full root round is below "
                         f"{ROUND_MARGIN:g} x 0.4 m")
    e_f = brent_root(lambda e: full_root(e) - target, 0.1 * m, 0.2 * m, xtol=1e-12)
    return e_f, (f"{e_f / m:.4f} m: nearest the middle of the paper's 0.1-0.3 m at which the full root round "
                 f"{_KEEPS} the rule R_f > 0.4 m")


def neutral_radius_from_rim(flexspline_teeth: int, module: float, addendum: float, rim_thickness: float) -> float:
    """r = r2 - h_a - s/2: the middle of the FS rim under the tooth roots (mm)."""
    return module * flexspline_teeth / 2 - addendum - rim_thickness / 2


def suggest_design(flexspline_teeth: int, circular_spline_teeth: int, module: float,
                   neutral_radius: float | None = None, rim_thickness: float | None = None,
                   max_radial_deformation: float | None = None, working_depth: float | None = None,
                   wave_generator: str = "four-force", beta_deg: float | None = None,
                   name: str | None = None) -> Suggestion:
    """The starting design by the paper's selection rules (module docstring); raise DesignError if the
    drive data are inconsistent (the same rules as a design file)."""
    if (neutral_radius is None) == (rim_thickness is None):
        raise DesignError("drive.neutral_radius", "give exactly one of the neutral radius r and the rim thickness")
    m = float(module)
    if not (m > 0 and math.isfinite(m)):
        raise DesignError("drive.module", f"must be positive, got {module}")
    if flexspline_teeth <= 0 or circular_spline_teeth <= flexspline_teeth:
        raise DesignError("drive.circular_spline_teeth",
                          f"need 0 < Z_R < Z_G, got Z_R = {flexspline_teeth}, Z_G = {circular_spline_teeth}")
    ratio = flexspline_teeth / (circular_spline_teeth - flexspline_teeth)
    c = {}
    if working_depth is None:
        working_depth = 1.6 * m
        c["drive.working_depth"] = "h_n = 1.6 m: top of the paper's 1.4-1.6 m, 'as big as possible'"
    else:
        c["drive.working_depth"] = "h_n, given"
    if max_radial_deformation is None:
        max_radial_deformation = m * (circular_spline_teeth - flexspline_teeth) / 2
        c["drive.max_radial_deformation"] = "w_0 = m (Z_G - Z_R)/2: the FS pitch point reaches the CS pitch circle"
    else:
        c["drive.max_radial_deformation"] = "w_0, given"
    h_a = working_depth / 2 + ADDENDUM_CLEARANCE_MODULES * m
    h_f = working_depth / 2 + DEDENDUM_CLEARANCE_MODULES * m
    if neutral_radius is None:
        if not rim_thickness > 0:
            raise DesignError("--rim-thickness", f"the rim thickness must be positive, got {rim_thickness}")
        neutral_radius = neutral_radius_from_rim(flexspline_teeth, m, h_a, rim_thickness)
        if not neutral_radius > 0:
            raise DesignError("--rim-thickness", f"s = {rim_thickness:g} mm is thicker than the FS itself: "
                              f"r = r2 - h_a - s/2 = {neutral_radius:.4g} mm; give a rim under "
                              f"{2 * (m * flexspline_teeth / 2 - h_a):.4g} mm")
        c["drive.neutral_radius"] = (f"r = r2 - h_a - s/2 with rim thickness s = {rim_thickness:g} mm: "
                                     "middle of the rim under the FS roots")
    else:
        c["drive.neutral_radius"] = "r, given (undeformed FS neutral curve)"
    c["drive.flexspline_teeth"] = "Z_R"
    c["drive.circular_spline_teeth"] = f"Z_G; ratio Z_R/(Z_G - Z_R) = {ratio:.4g}"
    c["drive.module"] = "m"

    a0_deg, c["rack.pressure_angle_deg"] = pressure_angle_rule(ratio)
    a0 = math.radians(a0_deg)
    rho_a = 1.5 * m
    rho_f = 1.025 * rho_a
    l_a = 0.725 * m
    e_a = (rho_a - (l_a + math.pi * m / 4) * math.cos(a0)) / math.sin(a0)
    e_f, c["rack.concave_center_shift"] = _concave_shift(m, a0, h_f, rho_f)
    c["rack.convex_radius"] = "rho_a = 1.5 m: middle of the paper's 1.4-1.6 m"
    c["rack.concave_radius"] = "rho_f = 1.025 rho_a: middle of the paper's 1.00-1.05 rho_a"
    in_range = "inside" if 0.1 <= e_a / m <= 0.3 else "OUTSIDE"
    c["rack.convex_center_shift"] = (f"e_a = {e_a / m:.4f} m from tangency with l_a = 0.725 m (middle of the "
                                     f"paper's 0.70-0.75 m); {in_range} its 0.1-0.3 m")
    c["rack.addendum"] = (f"h_a = h_n/2 + {ADDENDUM_CLEARANCE_MODULES:.4g} m: FS root clearance (the paper's "
                          "example has 0.2208 m; 0.2 m leaves room for R_a > 0.4 m at the paper's h_n = 1.6 m)")
    c["rack.dedendum"] = f"h_f = h_n/2 + {DEDENDUM_CLEARANCE_MODULES:.4f} m (the paper's example clearance)"
    c["rack.type"] = "l_a, l_f derived from tangency; R_a, R_f full rounds (the paper's 0.153 mm are)"

    wg = {"type": wave_generator}
    if wave_generator == "four-force":
        wg["beta_deg"] = 25.0 if beta_deg is None else float(beta_deg)
        c["wave_generator.beta_deg"] = ("beta, given" if beta_deg is not None else
                                        "beta = 25 deg: the paper's least FS stress")
    elif beta_deg is not None:
        raise DesignError("wave_generator.beta_deg", "only the four-force ring takes beta")
    c["wave_generator.type"] = {"four-force": "four-force ring (the paper's)", "two-roller": "ring on two rollers",
                                "cosine": "cosine cam", "elliptical-cam": "elliptical cam, neutral curve = the ellipse"
                                }.get(wave_generator, wave_generator)
    data = {
        "name": name or f"suggest-{flexspline_teeth}-{circular_spline_teeth}-m{m:g}",
        "drive": {"flexspline_teeth": flexspline_teeth, "circular_spline_teeth": circular_spline_teeth,
                  "module": m, "neutral_radius": float(neutral_radius),
                  "max_radial_deformation": float(max_radial_deformation), "working_depth": float(working_depth),
                  **({} if rim_thickness is None else {"rim_thickness": float(rim_thickness)})},
        "wave_generator": wg,
        # Lengths to the nanometre: far below anything the checks resolve, and a readable file.
        "rack": {"type": "double-circular-arc", "pressure_angle_deg": a0_deg,
                 **{k: round(v, LENGTH_DIGITS) for k, v in (
                     ("addendum", h_a), ("dedendum", h_f), ("convex_radius", rho_a), ("concave_radius", rho_f),
                     ("convex_center_shift", e_a), ("concave_center_shift", e_f))}},
    }
    return Suggestion(design_from_dict(data), c)


def design_to_dict(design: Design) -> dict:
    """The design-file dict of ``design`` (the inverse of :func:`~strainwave.design.files.design_from_dict`)."""
    d, wg, r, a = design.drive, design.wave_generator, design.tooth, design.analysis
    out = {"name": design.name,
           **({"derived_from": design.origin} if design.origin else {}),
           "drive": {k: getattr(d, k) for k in ("flexspline_teeth", "circular_spline_teeth", "module",
                                                "neutral_radius", "max_radial_deformation", "working_depth")},
           "wave_generator": {"type": wg.type, **wg.file_keys()}}
    if wg.deformation_of(d.neutral_radius) is not None:
        del out["drive"]["max_radial_deformation"]          # the generator sets w_0
    if d.rim_thickness is not None:
        out["drive"]["rim_thickness"] = d.rim_thickness
    if d.dynamic_spline:
        out["drive"]["dynamic_spline"] = True
    out[design.family.section] = design.family.to_table(r)
    if design.circular_spline is not None:
        out["circular_spline"] = {"type": "imported", "file": design.circular_spline.path}
    if a != AnalysisSettings():
        out["analysis"] = {"gap_limit_modules": a.gap_limit_modules, "near_contact_tolerance": a.near_contact_tolerance,
                           "conjugate_tolerance": a.conjugate_tolerance,
                           "containment_tolerance": a.containment_tolerance,
                           "interference_tolerance": a.interference_tolerance,
                           "normal": "exact" if a.exact_normal else "linear"}
        if a.kinematics is not None:
            out["analysis"]["kinematics"] = a.kinematics
        if (a.kinematics or generator_module(wg.type).DEFAULT_KINEMATICS) == "exact":
            del out["analysis"]["normal"]
    if design.material is not None:
        out["material"] = {"youngs_modulus": design.material.youngs_modulus}
    return out


def write_design(design: Design, path: str | Path, comments: dict | None = None,
                 header: tuple[str, ...] = (), data: dict | None = None) -> Path:
    """Write ``design`` as a TOML design file; ``comments`` maps ``"section.key"`` to a trailing comment.

    ``data`` is the design-file dict to write when the caller has one (the browser designer's, with
    every section the user gave, as-built ones included); default :func:`design_to_dict`. Lengths in
    mm, angles in degrees. The file loads back to an equal design (checked here, so a writer bug can
    never silently hand the user a different design).
    """
    import tomlkit      # here, not at import: the design summary's JSON needs design_to_dict only
    comments = comments or {}
    data = design_to_dict(design) if data is None else data
    doc = tomlkit.document()
    for line in header:
        doc.add(tomlkit.comment(line))
    doc.add("name", data.get("name", design.name))
    if data.get("derived_from"):
        doc.add("derived_from", data["derived_from"])
    for section in [s for s, table in data.items() if isinstance(table, dict)]:
        table = tomlkit.table()
        for key, value in data[section].items():
            item = tomlkit.item(value)
            note = comments.get(f"{section}.{key}")
            if note:
                item.comment(note)
            table.add(key, item)
        doc.add(tomlkit.nl())
        doc.add(section, table)
    path = Path(path)
    text = tomlkit.dumps(doc)
    back = design_from_dict(tomlkit.parse(text).unwrap(), name_default=path.stem, base_dir=path.parent)
    if back != design:
        raise AssertionError(f"the design file writer does not round-trip {design.name}")
    path.write_text(text, encoding="utf-8")
    return path
