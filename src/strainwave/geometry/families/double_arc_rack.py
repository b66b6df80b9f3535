"""The founding paper's double-circular-arc basic rack (Zheng et al., Fig. 1) as a tooth family.

The rack itself is :mod:`strainwave.geometry.rack`; the FS tooth is generated from it by the
normal-line method (Eq. 1, :mod:`strainwave.geometry.generation`). Free parameters of the optimiser:
a_0, rho_a, rho_f, e_a, e_f in the paper's recommended box (its "selection of the main tooth profile
parameters"), the offsets derived from tangency and the rounds left full.
"""

from __future__ import annotations

import math

from strainwave.geometry.families.base import Family, FreeParameter, ToothShape, degrees, require_positive, require_rim
from strainwave.geometry.generation import generate_fs
from strainwave.geometry.rack import DoubleArcRackParams, build_rack, check_rack_values

KEYS = {
    "type": str, "pressure_angle_deg": float, "addendum": float, "dedendum": float,
    "convex_radius": float, "concave_radius": float, "convex_center_shift": float,
    "concave_center_shift": float, "convex_center_offset": float, "concave_center_offset": float,
    "tip_fillet_radius": float, "root_fillet_radius": float,
}
OPTIONAL = frozenset({"convex_center_offset", "concave_center_offset", "tip_fillet_radius", "root_fillet_radius"})


def parse(r: dict, drive, base_dir=None) -> DoubleArcRackParams:
    require_positive("rack", r, ["addendum", "dedendum", "convex_radius", "concave_radius",
                                 "convex_center_offset", "concave_center_offset", "tip_fillet_radius",
                                 "root_fillet_radius"])
    require_rim(drive, r["addendum"], "h_a")
    p = DoubleArcRackParams(
        drive.module, math.radians(r["pressure_angle_deg"]), r["addendum"], r["dedendum"],
        r["convex_radius"], r["concave_radius"], r["convex_center_shift"], r["concave_center_shift"],
        r.get("convex_center_offset"), r.get("concave_center_offset"), r.get("tip_fillet_radius"),
        r.get("root_fillet_radius"))
    check_rack_values(p)            # 1 <= a_0 < 45 deg and the rest, where the file is read
    return p


def to_table(p: DoubleArcRackParams) -> dict:
    out = {"type": p.type, "pressure_angle_deg": degrees(p.pressure_angle), "addendum": p.addendum,
           "dedendum": p.dedendum}
    for k in ("convex_radius", "concave_radius", "convex_center_shift", "concave_center_shift",
              "convex_center_offset", "concave_center_offset", "tip_fillet_radius", "root_fillet_radius"):
        if getattr(p, k) is not None:
            out[k] = getattr(p, k)
    return out


def build_rack_shape(p, drive, neutral_radius: float, check_undercut: bool = True, rack=None) -> ToothShape:
    """The rack (built unless given) and the FS tooth it generates; shared by every rack family."""
    rack = build_rack(p) if rack is None else rack
    # The double-arc rack's e_f thins the FS tip (the paper's loop lowers it for a thicker tip); the
    # other racks have no such value, and their tip circle (h_n) is what a pointed tooth reaches past.
    thinning = "rack.concave_center_shift" if p.type == "double-circular-arc" else "drive.working_depth"
    fs = generate_fs(rack, drive.flexspline_teeth, neutral_radius, drive.fs_tip_radius, check_undercut, thinning)
    rounds = tuple((name, rack.derived[key]) for name, key in (("tip round R_a", "tip_fillet_radius_mm"),
                                                                ("root round R_f", "root_fillet_radius_mm"))
                   if key in rack.derived)
    return ToothShape(fs, rack, rack.derived, rounds, p.type == "double-circular-arc")


def free_parameters(p, drive) -> tuple:
    m = drive.module
    return (FreeParameter("pressure_angle_deg", "a_0", 15.0, 20.0),
            FreeParameter("convex_radius", "rho_a", 1.4 * m, 1.6 * m),
            FreeParameter("concave_radius", "rho_f", 1.4 * m, 1.68 * m),
            FreeParameter("convex_center_shift", "e_a", 0.1 * m, 0.3 * m),
            FreeParameter("concave_center_shift", "e_f", 0.1 * m, 0.3 * m))


FAMILY = Family("double-circular-arc", "rack",
                "double-circular-arc basic rack (Zheng et al., Fig. 1), FS by the normal-line method",
                KEYS, OPTIONAL, parse, to_table, build_rack_shape, free_parameters)
