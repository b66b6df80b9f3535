"""What the browser's form is built from: the design file's sections, keys, symbols, units and ranges.

The keys and their kinds come from the design-file parser (:mod:`strainwave.design.files`), so a key
added there appears in the page with a generic label before anyone describes it here. ``PARAMS``
adds the symbol (docs/glossary.md), the unit, the rule the parser enforces (the allowed range, as
text) and a slider range for the keys where a range makes sense. Slider ranges are typical design
ranges, not limits: the field accepts any value and the parser alone decides what is allowed.
Lengths are mm, angles degrees (the ``*_deg`` keys), like the design file.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from strainwave.design import files
from strainwave.design import limits as L
from strainwave.design.asbuilt_files import ASBUILT_SECTIONS, section_keys


@dataclass(frozen=True)
class Param:
    label: str
    symbol: str = ""
    unit: str = ""
    rule: str = ""                     #: the allowed range as the parser enforces it
    slider: tuple | None = None        #: (low, high, step) in units of ``basis``
    basis: str = ""                    #: "" absolute; "module": times m; "fs_root": r2 - h_a plus
                                       #: multiples of m; "nominal": times m (Z_G - Z_R)/2;
                                       #: "fs_teeth": Z_R plus
    optional_note: str = ""            #: what happens when the key is left out
    choices: tuple = ()                #: allowed strings of a text key
    derived: str = ""                  #: rack.derived entry shown when the key is left out
    prefer_derived: bool = False       #: the page leaves the key out of a loaded design (it only
                                       #: restates what the other keys fix)


LENGTH = f"> 0, at most {L.MAX_LENGTH_MODULES:g} m"
TOLERANCE = f"{L.MIN_TOLERANCE_MM:g} mm to {L.MAX_TOLERANCE_MODULES:g} m"

FACE = f"> 0, at most {L.MAX_FACE_RADII:g} FS pitch radii; b and the cup length go together"
ASBUILT_LENGTH = f"|value| at most {L.MAX_LENGTH_MODULES:g} m"
PHASE = f"-{L.MAX_PHASE_DEG:g} to {L.MAX_PHASE_DEG:g} deg, from the major axis"
THINNING = "allowance minus the thickness error below π m / 4"

#: Sections in design-file order, with the heading the page shows.
SECTIONS = (("drive", "Drive"), ("wave_generator", "Wave generator"),
            ("rack", "Tooth definition (family: basic rack or FS tooth)"), ("analysis", "Analysis"),
            ("material", "FS material (rim stress, load sharing)"),
            ("modification", "As built: modifications (the live figures use the modified pair)"),
            ("errors", "As built: manufacturing and assembly errors (read by strainwave analyse)"),
            ("load", "As built: load (read by strainwave analyse)"))
#: Sections a design may leave out: the page writes one only while a key in it is given.
OPTIONAL_TABLES = ("material", *ASBUILT_SECTIONS)

PARAMS: dict[str, Param] = {
    "drive.flexspline_teeth": Param("FS teeth", "Z_R", "", f"integer, 1 to {L.MAX_TEETH}; Z_G follows, keeping Z_G - Z_R", (60, 600, 2)),
    "drive.circular_spline_teeth": Param("CS teeth", "Z_G", "", f"Z_G - Z_R positive and even, Z_G <= {L.MAX_TEETH}", (2, 8, 2),
                                         "fs_teeth"),
    "drive.module": Param("module", "m", "mm", f"0 < m <= {L.MAX_MODULE_MM:g}", (0.1, 2.0, 0.01)),
    "drive.neutral_radius": Param("neutral radius", "r", "mm", "0 < r < r2 - h_a (inside the FS root)",
                                  (-8.0, -0.3, 0.01), "fs_root"),
    "drive.max_radial_deformation": Param("max radial deformation", "w_0", "mm", LENGTH,
                                          (0.7, 1.3, 0.005), "nominal", "m (Z_G - Z_R)/2 when left out"),
    "drive.working_depth": Param("working depth", "h_n", "mm", LENGTH + " (paper: 1.4-1.6 m)", (1.2, 2.0, 0.01), "module"),
    "drive.rim_thickness": Param("FS rim thickness", "s", "mm", "0 < s < r", (1.0, 12.0, 0.05), "module",
                                 "none (no rim stress)"),
    "drive.dynamic_spline": Param("pancake drive: dynamic spline (Z_D = Z_R) beside the CS",
                                  optional_note="no dynamic spline (a cup or hat FS) when left out"),
    "wave_generator.type": Param("wave generator", choices=("four-force", "cosine")),
    "wave_generator.beta_deg": Param("force angle", "β", "deg", "0 < β < 90, ring valid up to about 40.8",
                                     (10.0, 40.0, 0.1)),
    "rack.type": Param("tooth family", choices=("double-circular-arc", "involute")),
    "rack.pressure_angle_deg": Param("pressure angle", "a_0", "deg", "1 <= a_0 < 45 (paper: 15-20 by ratio)",
                                     (10.0, 25.0, 0.1)),
    "rack.shape_factor": Param("S-curve shape factor", "κ", "", "> 0 (1: the cycloid); S-tooth needs Z_G - Z_R = 2",
                               (0.5, 1.5, 0.01), optional_note="w_0 / m when left out"),
    "rack.addendum": Param("addendum", "h_a", "mm", "> 0", (0.6, 1.4, 0.005), "module"),
    "rack.dedendum": Param("dedendum", "h_f", "mm", "> 0", (0.6, 1.5, 0.005), "module"),
    "rack.convex_radius": Param("convex arc radius", "ρ_a", "mm", "> 0", (0.8, 2.5, 0.005), "module"),
    "rack.concave_radius": Param("concave arc radius", "ρ_f", "mm", "> 0", (0.8, 2.5, 0.005), "module"),
    "rack.convex_center_shift": Param("convex centre shift", "e_a", "mm", "any", (0.0, 0.5, 0.002), "module"),
    "rack.concave_center_shift": Param("concave centre shift", "e_f", "mm", "any", (0.0, 0.5, 0.002), "module"),
    "rack.convex_center_offset": Param("convex centre offset", "l_a", "mm", "> 0, tangent to the flank line",
                                       (0.3, 3.0, 0.005), "module", "derived from tangency when left out",
                                       derived="convex_center_offset_exact_mm", prefer_derived=True),
    "rack.concave_center_offset": Param("concave centre offset", "l_f", "mm", "> 0, tangent to the flank line",
                                        (0.3, 4.0, 0.005), "module", "derived from tangency when left out",
                                        derived="concave_center_offset_exact_mm", prefer_derived=True),
    "rack.tip_fillet_radius": Param("tip round radius", "R_a", "mm", "> 0, at most the full round",
                                    (0.2, 0.8, 0.005), "module", "full round when left out",
                                    derived="tip_full_round_mm"),
    "rack.root_fillet_radius": Param("root round radius", "R_f", "mm", "> 0, at most the full round",
                                     (0.2, 0.8, 0.005), "module", "full round when left out",
                                     derived="root_full_round_mm"),
    "analysis.gap_limit_modules": Param("double-envelope gap limit", "", "m", f"0 < limit <= {L.MAX_GAP_LIMIT_MODULES:g} m",
                                        optional_note="0.01 m when left out"),
    "analysis.near_contact_tolerance": Param("near-contact tolerance", "", "mm", TOLERANCE,
                                             optional_note="0.001 mm when left out"),
    "analysis.containment_tolerance": Param("containment tolerance", "", "mm", TOLERANCE,
                                            optional_note="5e-05 mm when left out"),
    "analysis.interference_tolerance": Param("interference tolerance", "", "mm", TOLERANCE,
                                             optional_note="0.0001 mm when left out"),
    "analysis.normal": Param("FS normal", choices=("linear", "exact"),
                             optional_note="linear (the paper's μ = -w'/r) when left out"),
    "analysis.kinematics": Param("kinematic reading", choices=("paper", "exact"),
                                 optional_note="exact for elliptical-cam and measured, paper for the others"),
    "drive.face_width": Param("face width", "b", "mm", FACE, (5.0, 60.0, 0.5), "module",
                              "no coning (one section) when left out"),
    "drive.cup_length": Param("cup length (diaphragm to the teeth's rear face)", "", "mm", FACE,
                              (20.0, 300.0, 1.0), "module", "no coning when left out"),
    "drive.main_section": Param("main section z_main (from the diaphragm)", "", "mm",
                                "on the face: cup length to cup length + b", optional_note="mid-face when left out"),
    "modification.root_clearance": Param("CS root clearance at the major axis", "", "mm", "0 to 0.1 m",
                                         (0.0, 0.1, 0.0005), "module", "0 (the enveloped CS root)"),
    "modification.fs_thickness_allowance": Param("FS tooth thinning on r2", "", "mm", "≥ 0, " + THINNING,
                                                 (0.0, 0.05, 0.0002), "module", "0"),
    "modification.cs_thickness_allowance": Param("CS tooth thinning on r_G", "", "mm", "≥ 0, " + THINNING,
                                                 (0.0, 0.05, 0.0002), "module", "0"),
    "modification.tip_relief": Param("FS tip relief (normal to the flank)", "", "mm", "0 to 0.1 m",
                                     (0.0, 0.1, 0.0005), "module", "0 (no relief)"),
    "modification.tip_relief_height": Param("tip relief height (radial, below the FS tip)", "", "mm",
                                            "> 0, below the working depth h_n", (0.05, 1.5, 0.005), "module",
                                            "h_n / 4 when left out"),
    "errors.cam_amplitude": Param("cam error (of w₀)", "", "mm", ASBUILT_LENGTH + ", below w_0 / 2",
                                  (-0.02, 0.02, 0.0002), "module", "0"),
    "errors.wg_runout": Param("wave-generator runout (turns with the cam)", "", "mm", "≥ 0; with the other two offsets below w_0 / 2",
                              (0.0, 0.05, 0.0002), "module", "0"),
    "errors.wg_runout_phase_deg": Param("phase of the wave-generator runout", "", "deg", PHASE, (-180.0, 180.0, 1.0), optional_note="0"),
    "errors.cs_runout": Param("CS runout (fixed)", "", "mm", "≥ 0; with the other two offsets below w_0 / 2", (0.0, 0.05, 0.0002), "module", "0"),
    "errors.cs_runout_phase_deg": Param("phase of the CS runout", "", "deg", PHASE, (-180.0, 180.0, 1.0), optional_note="0"),
    "errors.misalignment": Param("wave-generator axis offset from the CS axis", "", "mm", "≥ 0; with the other two offsets below w_0 / 2",
                                 (0.0, 0.05, 0.0002), "module", "0"),
    "errors.misalignment_phase_deg": Param("phase of the axis offset", "", "deg", PHASE, (-180.0, 180.0, 1.0), optional_note="0"),
    "errors.fs_thickness": Param("FS tooth-thickness error on r2 (+ thicker)", "", "mm", THINNING,
                                 (-0.02, 0.02, 0.0002), "module", "0"),
    "errors.cs_thickness": Param("CS tooth-thickness error on r_G (+ thicker)", "", "mm", THINNING,
                                 (-0.02, 0.02, 0.0002), "module", "0"),
    "load.torque_nm": Param("output torque", "T", "N m", f"0 to {L.LOAD_BOUNDS['torque_nm'][1]:g} N m",
                            optional_note="0 (unloaded)"),
    "load.engaged_clearance": Param("engaged within (along the line of action)", "", "mm", "> 0",
                                    (0.001, 0.05, 0.0005), "module", "0.002 mm when left out"),
    "load.poisson_ratio": Param("FS Poisson's ratio", "ν", "", "0 ≤ ν < 0.5", (0.2, 0.45, 0.01),
                                optional_note="0.3 when left out"),
    "load.tooth_stiffness": Param("mesh stiffness per tooth", "", "N/mm",
                                  f"> 0, at most {L.LOAD_BOUNDS['tooth_stiffness'][1]:g} N/mm",
                                  optional_note="computed from the FS tooth when left out"),
    "material.youngs_modulus": Param("Young's modulus", "E", "MPa", f"> 0, at most {files.MAX_YOUNGS_MODULUS:g} MPa",
                                     (150000.0, 220000.0, 1000.0), optional_note="none (no rim stress)"),
}

#: A buildable first table for a tooth family or wave generator the page switches to, in units of
#: the module m or of w_0 (or absolute): the examples' own values (examples/paper-90-common-tangent.toml,
#: -s-tooth.toml, -s-tooth-curve.toml, -fourier.toml) divided by their m = w_0 = 0.36 mm. Optional keys they leave out
#: take the type's default; the table the user gave that type earlier in the session is used instead.
STARTING = {
    "double-circular-arc-common-tangent": ("module", {
        "addendum": 0.8, "dedendum": 0.9, "convex_radius": 1.370348972, "convex_center_offset": 0.663679611,
        "convex_center_shift": 0.310703111, "concave_radius": 1.569651028,
        "concave_center_offset": 0.659891306, "concave_center_shift": 0.268781222}),
    "s-tooth": ("module", {"addendum": 0.9, "dedendum": 0.9}),
    "s-tooth-curve": ("module", {"dedendum": 0.9}),
    "fourier": ("w0", {"coefficients": [0.9875, 0.0125]}),
    "four-force": ("", {"beta_deg": 25.0}),
}


def _significant(x: float) -> float:
    """``x`` to the 9 significant digits the tables carry: a product's float tail (0.49332562992)
    would fill the field with noise."""
    return float(f"{x:.9g}")


def starting(data: dict) -> dict[str, dict]:
    """{type: first table values} for ``data``'s module and w_0 (left out where ``data`` lacks them)."""
    drive = data.get("drive", {}) if isinstance(data, dict) else {}
    m = _number(drive, "module")
    zr, zg = _number(drive, "flexspline_teeth"), _number(drive, "circular_spline_teeth")
    w0 = _number(drive, "max_radial_deformation")
    if w0 is None and None not in (m, zr, zg):
        w0 = m * (zg - zr) / 2
    out = {}
    for type_name, (basis, values) in STARTING.items():
        scale = {"module": m, "w0": w0, "": 1.0}[basis]
        if scale is None:
            continue
        out[type_name] = {k: [_significant(x * scale) for x in v] if isinstance(v, list) else _significant(v * scale)
                          for k, v in values.items()}
    return out


def _wave_generators() -> tuple[dict, dict, set]:
    """{type: keys} of every wave generator, their kinds, and the keys some generator may leave out."""
    try:
        from strainwave.drive.generators import registry    # wave generators as plug-ins
    except ImportError:                                     # the parser's own two generators
        return ({"four-force": ("type", "beta_deg"), "cosine": ("type",)}, {"type": str, **files._WG_KEYS},
                set())
    modules = registry()
    kinds = {"type": str}
    for m in modules.values():
        kinds.update(m.KEYS)
    optional = {k for m in modules.values() for k in m.KEYS if k not in m.REQUIRED}
    return {t: ("type", *m.KEYS) for t, m in modules.items()}, kinds, optional


def _generators_setting_w0() -> list[str]:
    """The wave generators whose own data set w_0 (a Fourier series, a measured curve): with one of them
    [drive] max_radial_deformation is left out (the parser refuses a different value)."""
    try:
        from strainwave.drive.generators import registry
        from strainwave.drive.generators.base import GeneratorSpec
    except ImportError:
        return []
    return [t for t, m in registry().items()
            if any(isinstance(c, type) and issubclass(c, GeneratorSpec) and c.deformation_of is not GeneratorSpec.deformation_of
                   for c in vars(m).values())]


def _tooth_families() -> dict[str, tuple[str, dict, set]]:
    """{type: (section, {key: kind}, optional keys)} of every tooth family."""
    try:
        from strainwave.geometry.families import FAMILIES    # tooth families as plug-ins
    except ImportError:                                     # the parser's own two racks
        return {"double-circular-arc": ("rack", files._RACK_ARC, set(files._RACK_ARC_OPTIONAL)),
                "involute": ("rack", files._RACK_STRAIGHT, set(files._RACK_STRAIGHT_OPTIONAL))}
    return {t: (f.section, {"type": str, **f.keys}, set(f.optional)) for t, f in FAMILIES.items()}


def _kinds() -> dict[str, tuple[dict, set]]:
    """Every section's keys with their kinds and optional keys, from the parser's tables."""
    _types, wg_kinds, wg_optional = _wave_generators()
    out = {"drive": (files._DRIVE_KEYS, set(files._DRIVE_OPTIONAL)),
           "wave_generator": (wg_kinds, wg_optional),
           "analysis": (files._ANALYSIS_KEYS, set(files._ANALYSIS_KEYS)),
           "material": (files._MATERIAL_KEYS, set(files._MATERIAL_KEYS)),
           **{name: (dict.fromkeys(section_keys(cls), float), set(section_keys(cls)))
              for name, cls in ASBUILT_SECTIONS.items()}}
    for section, kinds, optional in _tooth_families().values():
        known, known_optional = out.get(section, ({}, set()))
        out[section] = ({**known, **kinds}, known_optional | optional)
    return out


def _generic(key: str, kind) -> Param:
    """A key the parser knows but PARAMS does not describe yet."""
    unit = "deg" if key.endswith("_deg") else ("mm" if kind is float else "")
    return Param(key.removesuffix("_deg").replace("_", " "), unit=unit)


def _keys(section: str, kinds: dict, optional: set, choices: tuple = ()) -> list[dict]:
    keys = []
    for key, kind in kinds.items():
        param = PARAMS.get(f"{section}.{key}")
        if param is None and f"rack.{key}" in PARAMS:
            # A directly given FS tooth names its dimensions as the rack does: same symbol and unit.
            rack = PARAMS[f"rack.{key}"]
            param = Param(rack.label, rack.symbol, rack.unit)
        param = param or _generic(key, kind)
        if key == "type" and choices:
            param = Param(param.label, choices=choices)
        keys.append({"key": key, "kind": {int: "int", float: "float", str: "str", list: "list", bool: "bool"}[kind],
                     "optional": key in optional, "section": section, **asdict(param)})
    return keys


def describe() -> dict:
    """The form's description: groups in design-file order, each with its keys (kind, optional, the
    Param fields) and, where a ``type`` picks the keys, the keys of each type (``variants``) and the
    section each type's table sits in (``type_sections``: a tooth family is a [rack] or a
    [flexspline_tooth]) and the type the parser takes when the table names none (``type_default``)."""
    kinds = _kinds()
    wg_variants = _wave_generators()[0]
    families = _tooth_families()
    out = []
    for group, heading in SECTIONS:
        if group == "rack":
            sections = list(dict.fromkeys(sec for sec, _k, _o in families.values()))
            keys = [k for sec in sections for k in _keys(sec, *kinds[sec], tuple(families))]
            out.append({"section": group, "heading": heading, "keys": keys,
                        "variants": {t: list(k) for t, (_s, k, _o) in families.items()},
                        "type_sections": {t: sec for t, (sec, _k, _o) in families.items()},
                        "type_default": "double-circular-arc", "optional_table": False})
            continue
        variants = wg_variants if group == "wave_generator" else {}
        out.append({"section": group, "heading": heading, "keys": _keys(group, *kinds[group], tuple(variants)),
                    "variants": {t: list(k) for t, k in variants.items()},
                    "sets_deformation": _generators_setting_w0() if group == "wave_generator" else [],
                    "type_sections": {t: group for t in variants},
                    "type_default": "four-force" if variants else None,
                    "optional_table": group in OPTIONAL_TABLES})
    return {"sections": out}


def _number(section: dict, key: str) -> float | None:
    value = section.get(key) if isinstance(section, dict) else None
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def sliders(data: dict) -> dict[str, list]:
    """Concrete slider ranges [low, high, step] for ``data`` (a design-file dict, perhaps invalid).

    A range that needs a value ``data`` lacks (the module, say) is left out; the page keeps its last.
    """
    drive, rack = data.get("drive", {}), data.get("rack", {})
    m = _number(drive, "module")
    zr, zg = _number(drive, "flexspline_teeth"), _number(drive, "circular_spline_teeth")
    h_a = _number(rack, "addendum")
    out = {}
    for name, p in PARAMS.items():
        if p.slider is None:
            continue
        lo, hi, step = p.slider
        if p.basis == "":
            scale, offset = 1.0, 0.0
        elif p.basis == "fs_teeth":
            if zr is None:
                continue
            scale, offset = 1.0, zr
        elif m is None:
            continue
        elif p.basis == "module":
            scale, offset = m, 0.0
        elif p.basis == "fs_root":
            if zr is None or h_a is None:
                continue
            scale, offset = m, m * zr / 2 - h_a
        else:
            if zr is None or zg is None or zg <= zr:
                continue
            scale, offset = m * (zg - zr) / 2, 0.0
        step = _nice(step * scale)
        out[name] = [_on_grid(offset + lo * scale, step), _on_grid(offset + hi * scale, step), step]
    return out


def _nice(step: float) -> float:
    """The 1-2-5 step nearest below ``step`` (so slider values read as short decimals)."""
    power = 10.0 ** math.floor(math.log10(step))
    return max(f for f in (1.0, 2.0, 5.0) if f * power <= step * (1 + 1e-9)) * power


def _on_grid(value: float, step: float) -> float:
    return round(round(value / step) * step, 12)
