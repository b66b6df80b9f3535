"""The paper's design checks, and the figures they are judged on.

The criteria (paper, "The design for the basic rack tooth profile", a-f, and the optimisation loop):

* FS tip thickness (arc thickness on the FS tip circle) >= 0.2 m;
* meshing area > 30 %: the meshing start over 90 deg (docs/readings.md, "Meshing area");
* the CS addendum enveloped by the FS addendum (E_A) contains the one enveloped by the FS dedendum
  (E_D), and the largest gap between them is within a limit: the paper prints 0.001 m, which its own
  example (0.0027 mm = 0.0075 m) breaks, so the limit is a setting read as 0.01 m by default
  (docs/readings.md, misprint 5);
* no interference and no edge contact (the FS tip corner forming part of the CS tooth);
* transition (round) radii R_a, R_f > 0.4 m;
* no undercut of the generated FS tooth.

The paper's recommended parameter ranges are warnings, never failures (docs/readings.md: they are a
starting box, not a law). The double-envelope gap (meshing/double_envelope.py) is ill-conditioned, so it
is reported with its sensitivity to the neutral radius r and the deformation w_0 (+-0.1 %).
"""

from __future__ import annotations

import math
from dataclasses import dataclass



@dataclass(frozen=True)
class Check:
    """One design criterion, judged on a number.

    ``id`` is stable (JSON consumers key on it); ``value`` is the figure and ``limit`` the number it is
    held against, both in ``unit``; ``margin`` is how far the value is from flipping the verdict, in the
    same unit (positive inside, negative outside; None where the criterion has no continuous measure);
    ``rule`` says the criterion in words for people. A check that does not apply to the design (a
    tooth family without the parts it judges, an imported CS) has the rule ``"n/a"`` and ``note``
    saying why; it is held as passed, so that "every check passes" keeps its meaning, and shown as
    n/a (``applicable``).
    """

    id: str
    name: str
    value: object
    limit: float | None
    margin: float | None
    passed: bool
    rule: str
    unit: str = ""
    note: str = ""

    @property
    def applicable(self) -> bool:
        return self.rule != NOT_APPLICABLE

    @property
    def verdict(self) -> str:
        """How a person reads it: "pass", "FAIL" or "n/a"."""
        return "n/a" if not self.applicable else "pass" if self.passed else "FAIL"

    def as_dict(self) -> dict:
        return {"id": self.id, "name": self.name, "value": self.value, "limit": self.limit,
                "margin": self.margin, "unit": self.unit, "passed": bool(self.passed),
                "applicable": self.applicable, "rule": self.rule, "note": self.note}


#: The rule of a check that does not apply to the design.
NOT_APPLICABLE = "n/a"


def not_applicable(id: str, name: str, unit: str, note: str) -> Check:
    """A check that does not apply to the design, ``note`` saying why: held as passed, shown as n/a."""
    return Check(id, name, None, None, None, True, NOT_APPLICABLE, unit, note)


def at_least(id: str, name: str, value: float, limit: float, unit: str, rule: str, strict: bool = False) -> Check:
    """A check value >= limit (> with ``strict``); margin value - limit."""
    ok = value > limit if strict else value >= limit
    return Check(id, name, value, limit, value - limit, bool(ok), rule, unit)


def at_most(id: str, name: str, value: float, limit: float, unit: str, rule: str) -> Check:
    """A check value <= limit; margin limit - value."""
    return Check(id, name, value, limit, limit - value, bool(value <= limit), rule, unit)


def recommended_ranges(design, rack_derived: dict) -> list[str]:
    """The paper's recommended ranges ("The selection of the main tooth profile parameters"), as warnings."""
    out = []
    d, rack = design.drive, design.tooth
    m = d.module

    def check(label, value, lo, hi, unit, why):
        if not (lo - 1e-12 <= value <= hi + 1e-12):
            out.append(f"{label} = {value:.4g}{unit} is outside the paper's recommended {lo:.4g}-{hi:.4g}{unit} ({why})")

    check("h_n / m", d.working_depth / m, 1.4, 1.6, "", "working depth")
    ratio = d.ratio
    if not hasattr(rack, "pressure_angle"):       # a tooth without a rack: the paper's ranges are the rack's
        return out
    a0 = math.degrees(rack.pressure_angle)
    if 100 <= ratio <= 150:
        check("a_0", a0, 15, 17, " deg", f"ratio {ratio:.0f} in 100-150")
    elif 50 <= ratio < 100:
        check("a_0", a0, 17, 20, " deg", f"ratio {ratio:.0f} in 50-100")
    else:
        out.append(f"ratio {ratio:.0f} is outside the paper's 50-150; it recommends no pressure angle there")
    if getattr(rack, "type", "") == "double-circular-arc":
        check("rho_a / m", rack.convex_radius / m, 1.4, 1.6, "", "convex radius")
        check("rho_f / rho_a", rack.concave_radius / rack.convex_radius, 1.0, 1.05, "", "concave radius")
        # The paper's 0.70-0.75 m is for "l"; it fits l_a and not l_f as its own example measures it
        # (docs/readings.md, misprint 6), so l_f is not held to it.
        check("l_a / m", rack_derived["convex_center_offset_exact_mm"] / m, 0.70, 0.75, "", "convex centre offset")
        check("e_a / m", rack.convex_center_shift / m, 0.1, 0.3, "", "convex centre shift")
        check("e_f / m", rack.concave_center_shift / m, 0.1, 0.3, "", "concave centre shift")
    return out
