"""The bad-input corpus: every kind of bad input a user has tried, and what must be said about it.

Tables only (tests/test_bad_inputs.py runs them). Add a row whenever a key or option is added:

* DESIGN_KEYS: every design-file key with a good value; test_bad_inputs gives each its generic bad
  values (wrong type, NaN, infinities, huge and negative numbers) and requires one DesignError,
  naming the key where the value has the wrong type.
* DESIGN_CASES: (id, changes to the paper's example as {"section.key": value, None removes}, the key
  the message must name, a word it must contain).
* CLI_CASES: (id, argv with {ex} for the example and {tmp} for a scratch folder, a word the one-line
  message must contain); each must exit 2 before any evaluation starts.
"""

import math

#: Every design-file key, with a value that is good for the paper's example.
DESIGN_KEYS = {
    "name": "paper-90",
    "drive.flexspline_teeth": 260,
    "drive.circular_spline_teeth": 262,
    "drive.module": 0.36,
    "drive.neutral_radius": 45.0,
    "drive.max_radial_deformation": 0.36,
    "drive.working_depth": 0.576,
    "wave_generator.type": "four-force",
    "wave_generator.beta_deg": 25.0,
    "rack.type": "double-circular-arc",
    "rack.pressure_angle_deg": 16.5,
    "rack.addendum": 0.3675,
    "rack.dedendum": 0.3925,
    "rack.convex_radius": 0.5426,
    "rack.concave_radius": 0.5555,
    "rack.convex_center_shift": 0.0747,
    "rack.concave_center_shift": 0.0470,
    "rack.convex_center_offset": 0.2610,
    "rack.concave_center_offset": 0.8482,
    "rack.tip_fillet_radius": 0.1530,
    "rack.root_fillet_radius": 0.1530,
    "analysis.gap_limit_modules": 0.01,
    "analysis.contact_tolerance": 1e-3,
    "analysis.containment_tolerance": 1e-3,
    "analysis.interference_tolerance": 1e-4,
    "analysis.normal": "linear",
}

#: Values wrong for any key of a kind: (value, whether it is of the wrong type).
GENERIC_BAD = {
    int: [(2.5, True), ("12", True), (True, True), (10 ** 400, False), (-3, False), (0, False)],
    float: [("0.5", True), (True, True), (math.nan, False), (math.inf, False), (-math.inf, False),
            (1e300, False), (-1e300, False), (10 ** 400, False)],
    str: [(1, True), (["a"], True), ("no-such-choice", False)],
}
#: Keys where a generic value is in fact good (a name is any string).
GENERIC_GOOD = {("name", repr("no-such-choice"))}

DESIGN_CASES = [
    ("teeth 10**400", {"drive.flexspline_teeth": 10 ** 400}, "drive.flexspline_teeth", "at most"),
    ("every length x 1e300", {k: v * 1e300 for k, v in DESIGN_KEYS.items()
                              if isinstance(v, float) and not k.endswith("_deg") and k.startswith(("drive", "rack"))},
     "drive.module", "at most"),
    ("module 360 mm", {"drive.module": 360.0}, "drive.module", "memory"),
    ("beta 45 deg", {"wave_generator.beta_deg": 45.0}, "wave_generator.beta_deg", "40.8"),
    ("beta 89.75 deg", {"wave_generator.beta_deg": 89.75}, "wave_generator.beta_deg", "40.8"),
    ("beta 43.9 deg", {"wave_generator.beta_deg": 43.9}, "wave_generator.beta_deg", "major axis"),
    ("contact tolerance 1e6 mm", {"analysis.contact_tolerance": 1e6}, "analysis.contact_tolerance", "meaningless"),
    ("containment tolerance 1 mm", {"analysis.containment_tolerance": 1.0}, "analysis.containment_tolerance",
     "meaningless"),
    ("interference tolerance 1e-12 mm", {"analysis.interference_tolerance": 1e-12},
     "analysis.interference_tolerance", "noise"),
    ("gap limit 1e300 modules", {"analysis.gap_limit_modules": 1e300}, "analysis.gap_limit_modules", "meaningless"),
    ("normal 'curved'", {"analysis.normal": "curved"}, "analysis.normal", "exact"),
    ("convex radius 1e300", {"rack.convex_radius": 1e300}, "rack.convex_radius", "at most"),
    ("centre shift -1e300", {"rack.convex_center_shift": -1e300}, "rack.convex_center_shift", "at most"),
    ("odd tooth difference", {"drive.circular_spline_teeth": 263}, "drive.circular_spline_teeth", "even"),
    ("Z_G below Z_R", {"drive.circular_spline_teeth": 258}, "drive.circular_spline_teeth", "positive even"),
    ("neutral radius outside the rim", {"drive.neutral_radius": 46.5}, "drive.neutral_radius", "root circle"),
    ("pressure angle 45 deg", {"rack.pressure_angle_deg": 45.0}, "rack.pressure_angle_deg", "45"),
    ("offset off tangency", {"rack.convex_center_offset": 0.3}, "rack.convex_center_offset", "tangent"),
    ("round over the full round", {"rack.tip_fillet_radius": 0.2}, "rack.tip_fillet_radius", "full round"),
    ("cosine with beta", {"wave_generator.type": "cosine"}, "wave_generator.beta_deg", "four-force"),
    ("unknown table", {"colour.red": 1}, "colour", "unknown"),
    ("unknown key", {"drive.colour": 1}, "drive.colour", "unknown"),
    ("missing drive key", {"drive.module": None}, "drive.module", "missing"),
]

CLI_CASES = [
    ("optimise --seed -1", ["optimise", "{ex}", "-o", "{tmp}/o.toml", "--seed", "-1"], "--seed"),
    ("optimise --seed 2**40", ["optimise", "{ex}", "-o", "{tmp}/o.toml", "--seed", str(2 ** 40)], "--seed"),
    ("optimise --weight-area nan", ["optimise", "{ex}", "-o", "{tmp}/o.toml", "--weight-area", "nan"],
     "--weight-area"),
    ("optimise --weight-gap -1", ["optimise", "{ex}", "-o", "{tmp}/o.toml", "--weight-gap", "-1"], "--weight-gap"),
    ("optimise --weight-contact inf", ["optimise", "{ex}", "-o", "{tmp}/o.toml", "--weight-contact", "inf"],
     "--weight-contact"),
    ("optimise --max-evaluations 10", ["optimise", "{ex}", "-o", "{tmp}/o.toml", "--max-evaluations", "10"],
     "--max-evaluations"),
    ("optimise --max-evaluations 1e9", ["optimise", "{ex}", "-o", "{tmp}/o.toml", "--max-evaluations", "1000000000"],
     "--max-evaluations"),
    ("optimise into a missing folder", ["optimise", "{ex}", "-o", "{tmp}/nodir/best.toml"], "does not exist"),
    ("optimise over its input", ["optimise", "{tmp}/mine.toml", "-o", "{tmp}/mine.toml"], "is the input"),
    ("plot --dpi 20000", ["plot", "--out", "{tmp}/p", "--dpi", "20000"], "--dpi"),
    ("plot --dpi 0", ["plot", "--out", "{tmp}/p", "--dpi", "0"], "--dpi"),
    ("plot --frames 100000", ["plot", "--animate", "--out", "{tmp}/p", "--frames", "100000"], "--frames"),
    ("plot into a file", ["plot", "--out", "{tmp}/mine.toml"], "not a folder"),
    ("export csv spacing 1e-7", ["export", "--format", "csv", "--part", "cs", "--teeth", "all", "--spacing", "1e-7",
                                 "--out", "{tmp}/cs.csv"], "--spacing"),
    ("export csv too many points", ["export", "--format", "csv", "--part", "cs", "--teeth", "all", "--spacing",
                                    "0.0002", "--out", "{tmp}/cs.csv"], "cmm points"),
    ("export --pitches 1000000", ["export", "--pitches", "1000000", "--out", "{tmp}/x"], "--pitches"),
    ("export --pitches 0", ["export", "--pitches", "0", "--out", "{tmp}/x"], "--pitches"),
    ("export --chord-tolerance 0", ["export", "--chord-tolerance", "0", "--out", "{tmp}/x"], "--chord-tolerance"),
    ("export --chord-tolerance 1e-9", ["export", "--chord-tolerance", "1e-9", "--out", "{tmp}/x"],
     "--chord-tolerance"),
    ("export --chord-tolerance nan", ["export", "--chord-tolerance", "nan", "--out", "{tmp}/x"], "--chord-tolerance"),
    ("export --lead-angle-deg 89", ["export", "--part", "hob-axial", "--lead-angle-deg", "89", "--out", "{tmp}/x"],
     "--lead-angle-deg"),
    ("export --cutter-teeth 2", ["export", "--part", "cutter", "--cutter-teeth", "2", "--out", "{tmp}/x"],
     "--cutter-teeth"),
    ("export suffix and format differ", ["export", "--format", "dxf", "--out", "{tmp}/x.svg"], "does not end"),
    ("design --json into a missing folder", ["design", "--json", "{tmp}/nodir/x.json"], "does not exist"),
    ("design --json over a folder", ["design", "--json", "{tmp}"], "is a folder"),
    ("design --json over a file", ["design", "--json", "{tmp}/mine.toml"], "exists"),
    ("design --out into a file", ["design", "--out", "{tmp}/mine.toml"], "is a file"),
    ("design file missing", ["design", "{tmp}/none.toml"], "does not exist"),
    ("design file is a folder", ["design", "{tmp}"], "folder"),
    ("report into a missing folder", ["report", "-o", "{tmp}/nodir/r.html"], "does not exist"),
    ("suggest --module nan", ["suggest", "--flexspline-teeth", "260", "--circular-spline-teeth", "262", "--module",
                              "nan", "--neutral-radius", "45", "-o", "{tmp}/s.toml"], "--module"),
    ("suggest --module 1e300", ["suggest", "--flexspline-teeth", "260", "--circular-spline-teeth", "262", "--module",
                                "1e300", "--neutral-radius", "45", "-o", "{tmp}/s.toml"], "--module"),
    ("suggest --working-depth inf", ["suggest", "--flexspline-teeth", "260", "--circular-spline-teeth", "262",
                                     "--module", "0.36", "--neutral-radius", "45", "--working-depth", "inf", "-o",
                                     "{tmp}/s.toml"], "--working-depth"),
    ("suggest --flexspline-teeth 10**400", ["suggest", "--flexspline-teeth", str(10 ** 400), "--circular-spline-teeth",
                                            "262", "--module", "0.36", "--neutral-radius", "45", "-o",
                                            "{tmp}/s.toml"], "--flexspline-teeth"),
    ("unknown option", ["design", "--colour", "red"], "unrecognized"),
]
