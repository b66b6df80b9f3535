"""Warnings a designer must see beside the checks: a check that passes on a knife edge, a root
clearance of about zero, and FS addendum contact that hangs on a fragile gap. The design summary,
the JSON, the report and the web page all show them (they are part of ``Evaluation.warnings``).

Plain text, as the summary writes it (um, deg). No equations here; the thresholds are engineering
judgements, named and stated in each warning:
a margin under :data:`KNIFE_EDGE_SHARE` of its limit; a root clearance under
:data:`ROOT_CLEARANCE_MODULES` modules (ISO 53 basic racks give 0.25 m); a 0.1 % change of r or w_0
that takes half of E_A's lead over E_D or more (docs/readings.md, "The exact reading of a
small-displacement generator").
"""

from __future__ import annotations

import math

#: A check passes on a knife edge when its margin is below this share of its limit.
KNIFE_EDGE_SHARE = 0.1
#: Root clearance below this many modules is reported (ISO 53 basic racks give 0.25 m).
ROOT_CLEARANCE_MODULES = 0.05
#: A root clearance (mm) within this of zero is the FS tip touching the CS root (an enveloped CS's root is
#: the FS tip land's sweep: its clearance on the axis comes out within nanometres of zero); below it, the
#: tip runs into the root.
TOUCHING_MM = 1e-5


def knife_edges(checks) -> list[str]:
    """Checks that pass with a margin under :data:`KNIFE_EDGE_SHARE` of their limit."""
    out = []
    for c in checks:
        margin, limit = c.margin, c.limit
        numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (margin, limit))
        if c.passed and c.applicable and numeric and limit and abs(margin) < KNIFE_EDGE_SHARE * abs(limit):
            out.append(f"{c.name} passes on a knife edge: margin {margin:.3g} {c.unit} against a limit of "
                       f"{limit:.3g} {c.unit} (under {KNIFE_EDGE_SHARE:.0%} of it).")
    return out


def root_clearance_warning(c: float, drive) -> list[str]:
    """The FS tip touching the CS root at the major axis, when the root clearance ``c`` (mm, radially
    from the FS tip at r + w_0 to the CS wall on the axis: meshing.modification.major_axis_clearances)
    is under :data:`ROOT_CLEARANCE_MODULES` modules. The wall's deepest point is not the one: on an
    enveloped CS the FS tip land forms the whole root, touching it off the axis too (it lies 5 nm
    deeper 0.19 deg off the axis on the example, where the tip land tilts)."""
    m = drive.module
    if c >= ROOT_CLEARANCE_MODULES * m:
        return []
    cs = drive.mating_spline        # "CS", or "DS" seen from a pancake drive's dynamic spline
    reach = drive.fs_tip_radius + drive.max_radial_deformation
    if c <= -TOUCHING_MM:
        where = (f"the FS tip (r_aR + w0 = {reach:.4f} mm) runs {-c * 1e3:.3f} um into the {cs} root, which leaves no "
                 "room for errors or lubricant")
    elif c < TOUCHING_MM:
        where = (f"the {cs} root is where the FS tip reaches (r_aR + w0 = {reach:.4f} mm), so the FS tip touches the "
                 f"{cs} root with no room for errors or lubricant")
    else:
        where = (f"the FS tip (r_aR + w0 = {reach:.4f} mm) clears the {cs} root by less than "
                 f"{ROOT_CLEARANCE_MODULES:g} m_n, little room for errors or lubricant")
    return [f"Root clearance {c * 1e3:.3f} um ({c / m:.3g} m_n) at the major axis: {where}; [modification] "
            f"root_clearance deepens the {cs} root by up to 0.1 m_n = {0.1 * m:.3f} mm (docs/asbuilt.md; general "
            "gearing leaves about 0.25 m_n)."]


def fragile_addendum_contact(addendum_outside: float, sensitivity: dict, meshing_start_deg: float) -> list[str]:
    """The contact the FS addendum's envelope makes exists only where E_A stands outside E_D; when a
    0.1 % change of r or w0 takes half of that lead or more, micrometre changes of the motion can bury
    E_A under E_D. A run that finds no gap (NaN: E_A no longer reaches the addendum zone) is the worst
    case, not a reason to say nothing."""
    runs = [g["gap_addendum_outside_mm"] for g in sensitivity.values()]
    if not (runs and addendum_outside > 0):
        return []
    if all(math.isfinite(v) for v in runs):
        worst = min(runs)
        if addendum_outside - worst < 0.5 * addendum_outside:
            return []
        brings = f"brings that to {worst * 1e3:.3f} um"
    else:
        brings = "leaves no double envelope in the addendum zone"
    return [f"The FS addendum's contact hangs on E_A standing outside E_D by {addendum_outside * 1e3:.3f} um; a 0.1 % "
            f"change of r or w0 {brings}, so the meshing start ({meshing_start_deg:.2f} deg) "
            "and the contact share may collapse under micrometre changes of the motion or the profiles "
            "(docs/readings.md, the exact reading of the paper's ring)."]


def design_warnings(checks, figures: dict, drive, addendum_outside: float, sensitivity: dict,
                    root_clearance: float) -> list[str]:
    """Every warning of this module, in the order a designer acts on them (``root_clearance``: see
    :func:`root_clearance_warning`)."""
    return (knife_edges(checks) + root_clearance_warning(root_clearance, drive)
            + fragile_addendum_contact(addendum_outside, sensitivity, figures["meshing_start_deg"]))
