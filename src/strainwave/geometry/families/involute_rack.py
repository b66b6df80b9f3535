"""The straight-sided (involute) basic rack as a tooth family: it generates an involute FS tooth
(Eq. 1) of base radius r2 cos a_0, the classic harmonic-drive tooth at 20 or 30 deg.

Free parameters of the optimiser: a_0 (15-35 deg), h_a and h_f (0.7-1.2 m); the rounds full.
"""

from __future__ import annotations

import math

from strainwave.geometry.families.base import Family, FreeParameter, degrees, require_positive, require_rim
from strainwave.geometry.families.double_arc_rack import build_rack_shape
from strainwave.geometry.rack import StraightRackParams, check_rack_values

KEYS = {"type": str, "pressure_angle_deg": float, "addendum": float, "dedendum": float,
        "tip_fillet_radius": float, "root_fillet_radius": float}
OPTIONAL = frozenset({"tip_fillet_radius", "root_fillet_radius"})


def parse(r: dict, drive, base_dir=None) -> StraightRackParams:
    require_positive("rack", r, ["addendum", "dedendum", "tip_fillet_radius", "root_fillet_radius"])
    require_rim(drive, r["addendum"], "h_a")
    p = StraightRackParams(drive.module, math.radians(r["pressure_angle_deg"]), r["addendum"],
                           r["dedendum"], r.get("tip_fillet_radius"), r.get("root_fillet_radius"))
    check_rack_values(p)            # 1 <= a_0 < 45 deg and the rest, where the file is read
    return p


def to_table(p: StraightRackParams) -> dict:
    out = {"type": p.type, "pressure_angle_deg": degrees(p.pressure_angle), "addendum": p.addendum,
           "dedendum": p.dedendum}
    for k in ("tip_fillet_radius", "root_fillet_radius"):
        if getattr(p, k) is not None:
            out[k] = getattr(p, k)
    return out


def free_parameters(p, drive) -> tuple:
    m = drive.module
    return (FreeParameter("pressure_angle_deg", "a_0", 15.0, 35.0, "deg"),
            FreeParameter("addendum", "h_a", 0.7 * m, 1.2 * m),
            FreeParameter("dedendum", "h_f", 0.7 * m, 1.2 * m))


FAMILY = Family("involute", "rack", "straight-sided basic rack generating an involute FS tooth",
                KEYS, OPTIONAL, parse, to_table, build_rack_shape, free_parameters)
