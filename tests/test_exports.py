"""Manufacturing outputs: DXF / SVG read back against the computed profiles, CMM lists, hob, cutter."""

import csv
import math
import re
import xml.etree.ElementTree as ET

import ezdxf
import numpy as np
import pytest
from matplotlib.path import Path as PolygonPath
from scipy.spatial import cKDTree

from strainwave.outputs import exports as X
from strainwave.meshing.circular_spline import CSWall, WallPiece
from strainwave.meshing.hermite import Hermite
from strainwave.cli.main import main
from strainwave.design.files import paper_example
from strainwave.geometry.curves import rotate
from strainwave.drive.kinematics import to_cs
from strainwave.design.pipeline import evaluate
from strainwave.errors import GeometryError

TOL = X.DrawingOptions().chord_tolerance


@pytest.fixture(scope="module")
def ev():
    return evaluate(paper_example(), sensitivity=False)


@pytest.fixture(scope="module")
def cutter(ev):
    d = ev.design.drive
    return X.shaper_cutter(ev.wall, ev.cs_tip_theta, d.circular_spline_teeth, d.module)


@pytest.fixture(scope="module")
def outlines(ev, cutter):
    return {
        "fs": X.fs_outline(ev.fs, ev.design.drive.flexspline_teeth),
        "cs": X.cs_outline(ev),
        "rack": X.rack_outline(ev.rack),
        "hob-axial": X.hob_axial_outline(ev.rack, math.radians(4.0)),
        "cutter": X.cutter_outline(cutter),
    }


@pytest.fixture(scope="module")
def contours(outlines):
    return {k: X.trace(o) for k, o in outlines.items()}


@pytest.fixture(scope="module")
def dxf_files(tmp_path_factory, contours, ev):
    folder = tmp_path_factory.mktemp("dxf")
    paths = {}
    for part, c in contours.items():
        paths[part] = folder / f"{part}.dxf"
        X.write_dxf(paths[part], [c], ev.rack)
    return paths


def exact_points(outline, k=0, spacing=2e-5):
    """The computed profile of period k, densely: chords of 2e-5 mm deviate from it by < 1e-9 mm."""
    p = X.cmm_points(outline, spacing, "one").points            # period 0, placed in the part frame
    return rotate(p, k * outline.turn) + [k * outline.step * outline.stretch, 0.0]


def distance_to_polyline(points, poly):
    """Distance of each point to the polyline through ``poly`` (nearest vertex's two spans)."""
    keep = np.concatenate([[True], np.linalg.norm(np.diff(poly, axis=0), axis=1) > 1e-12])
    poly = poly[keep]                                       # joints of periods are listed twice
    tree = cKDTree(poly)
    _, nearest = tree.query(points, k=min(4, len(poly)))    # a few: spacing along the polyline varies
    best = np.full(len(points), np.inf)
    for i in np.atleast_2d(nearest.T):
        for j0 in (i - 1, i):
            j0 = np.clip(j0, 0, len(poly) - 2)
            a, b = poly[j0], poly[j0 + 1]
            d = b - a
            t = np.clip(np.sum((points - a) * d, axis=1) / np.maximum(np.sum(d * d, axis=1), 1e-300), 0, 1)
            best = np.minimum(best, np.linalg.norm(points - a - t[:, None] * d, axis=1))
    return best


def sample_spans(spans, step=2e-4):
    """Points along (start, end, bulge) spans, arcs sampled exactly."""
    out = []
    for p0, p1, bulge in spans:
        p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
        n = max(2, int(np.linalg.norm(p1 - p0) / step) + 2)
        if bulge == 0:
            s = np.linspace(0, 1, n)[:, None]
            out.append(p0 + s * (p1 - p0))
            continue
        c, a0, a1, r = ezdxf.math.bulge_to_arc(tuple(p0), tuple(p1), bulge)
        if a1 < a0:
            a1 += 2 * math.pi
        a = np.linspace(a0, a1, n)
        arc = np.column_stack([c.x + r * np.cos(a), c.y + r * np.sin(a)])
        out.append(arc if bulge > 0 else arc[::-1])           # bulge_to_arc runs counter-clockwise
    return np.concatenate(out)


def lwpolyline_spans(entity):
    pts = np.array([(x, y) for x, y, *_ in entity.get_points("xy")])
    bulges = [b for *_, b in entity.get_points("xyb")]
    n = len(pts)
    return [(pts[i], pts[(i + 1) % n], bulges[i]) for i in range(n)]


def near(points, centre_angle, half_width):
    """Points within ``half_width`` rad of polar angle ``centre_angle`` (from +y towards +x)."""
    a = np.arctan2(points[:, 0], points[:, 1]) - centre_angle
    return points[np.abs((a + math.pi) % (2 * math.pi) - math.pi) < half_width]


@pytest.mark.parametrize("part", X.PARTS)
def test_dxf_reads_back_and_audits_clean(dxf_files, part):
    doc = ezdxf.readfile(dxf_files[part])
    auditor = doc.audit()
    assert not auditor.has_errors, [e.message for e in auditor.errors]
    assert doc.header["$INSUNITS"] == 4                      # millimetres
    assert X.layer_name(part) in doc.layers
    kinds = {e.dxftype() for e in doc.modelspace().query(f'*[layer=="{X.layer_name(part)}"]')}
    expected = {"fs": {"LWPOLYLINE"}, "cs": {"LWPOLYLINE"}, "cutter": {"LWPOLYLINE"},
                "rack": {"LINE", "ARC"}, "hob-axial": {"LINE", "ELLIPSE"}}[part]
    assert kinds == expected


@pytest.mark.parametrize("part", ["fs", "cs", "cutter"])
def test_dxf_gear_is_one_closed_polyline(dxf_files, contours, part):
    contour = contours[part]
    assert 0 < contour.deviation <= TOL
    (poly,) = ezdxf.readfile(dxf_files[part]).modelspace().query(f'LWPOLYLINE[layer=="{X.layer_name(part)}"]')
    assert poly.closed and len(poly) == len(contour.vertices)


def test_rack_dxf_is_exact_lines_and_arcs(dxf_files, outlines):
    msp = ezdxf.readfile(dxf_files["rack"]).modelspace()
    pts = []
    for e in msp.query('LINE ARC[layer=="RACK"]'):
        if e.dxftype() == "LINE":
            s = np.linspace(0, 1, 50)[:, None]
            a, b = np.array(e.dxf.start)[:2], np.array(e.dxf.end)[:2]
            pts.append(a + s * (b - a))
        else:
            pts.append(np.array([tuple(v)[:2] for v in e.flattening(1e-6)]))
    pts = np.concatenate(pts)
    outline = outlines["rack"]
    exact = np.concatenate([exact_points(outline, k) for k in range(outline.first, outline.first + outline.count)])
    assert distance_to_polyline(pts, exact).max() < 1e-8
    dims = msp.query('DIMENSION[layer=="RACK_DIMENSIONS"]')
    measured = sorted(round(d.get_measurement(), 6) for d in dims if d.dimtype in (0, 32, 160))
    assert round(math.pi * 0.36, 6) in measured and 0.3675 in measured and 0.3925 in measured


def test_hob_axial_section_is_the_stretched_rack(dxf_files, outlines, ev):
    lead = math.radians(4.0)
    msp = ezdxf.readfile(dxf_files["hob-axial"]).modelspace()
    pts = np.concatenate([np.array([tuple(v)[:2] for v in e.flattening(1e-7)])
                          for e in msp.query('ELLIPSE LINE[layer=="HOB_AXIAL"]') if e.dxftype() == "ELLIPSE"])
    rack = outlines["rack"]
    exact = np.concatenate([exact_points(rack, k) for k in range(rack.first, rack.first + rack.count)])
    exact = exact * [1 / math.cos(lead), 1.0]
    assert distance_to_polyline(pts, exact).max() < 1e-7
    # Axial pitch and axial pressure angle.
    c = X.trace(outlines["hob-axial"])
    assert outlines["hob-axial"].step * outlines["hob-axial"].stretch == pytest.approx(ev.rack.pitch / math.cos(lead))
    flank = ev.rack.segment("flank line")
    d = np.array(flank.direction) * [1 / math.cos(lead), 1.0]
    a0 = ev.rack.params.pressure_angle
    assert math.atan2(abs(d[0]), abs(d[1])) == pytest.approx(math.atan(math.tan(a0) / math.cos(lead)), abs=1e-12)
    assert c.deviation < 1e-7             # only the 31 nm root land merged into the rounds


def parse_svg_path(d):
    """(start, end, rx, ry, large, sweep) spans of an M/L/A/Z path as written by svg_path_data."""
    tokens = re.findall(r"[MLAZ]|-?\d+\.\d+|\d", d)
    spans, i, cur, start = [], 0, None, None
    while i < len(tokens):
        t = tokens[i]
        if t == "M":
            cur = start = np.array([float(tokens[i + 1]), float(tokens[i + 2])]); i += 3
        elif t == "L":
            nxt = np.array([float(tokens[i + 1]), float(tokens[i + 2])])
            spans.append((cur, nxt, 0.0)); cur = nxt; i += 3
        elif t == "A":
            rx, ry, _, large, sweep = (float(tokens[i + k]) for k in range(1, 6))
            nxt = np.array([float(tokens[i + 6]), float(tokens[i + 7])])
            assert rx == pytest.approx(ry, rel=1e-6)
            half = np.linalg.norm(nxt - cur) / 2
            theta = 2 * math.asin(min(1.0, half / rx))            # swept angle of the arc
            theta = 2 * math.pi - theta if large else theta
            spans.append((cur, nxt, math.tan(theta / 4) * (1 if sweep else -1))); cur = nxt; i += 8
        else:
            spans.append((cur, start, 0.0)); i += 1
    return spans


@pytest.mark.parametrize("part", ["fs", "cs", "rack"])
def test_svg_is_valid_and_reproduces_the_profile(tmp_path, outlines, contours, part):
    path = tmp_path / f"{part}.svg"
    X.write_svg(path, [contours[part]])
    root = ET.parse(path).getroot()
    assert root.tag.endswith("svg") and root.get("width").endswith("mm")
    (p,) = root.iter("{http://www.w3.org/2000/svg}path")
    assert p.get("id") == part
    drawn = sample_spans(parse_svg_path(p.get("d")))
    outline = outlines[part]
    exact = np.concatenate([exact_points(outline, k) for k in (-1, 0, 1)])
    if outline.turn:
        drawn = near(drawn, 0.0, 0.8 * outline.turn / 2)
    else:
        drawn = drawn[np.abs(drawn[:, 0]) < outline.step / 2]
    # Coordinates are written to 1 nm.
    assert distance_to_polyline(drawn, exact).max() <= TOL + 2e-6


@pytest.mark.parametrize("part", ["fs", "cs", "cutter"])
def test_cmm_points_unit_outward_normals_at_spacing(tmp_path, outlines, contours, part):
    outline = outlines[part]
    spacing = 0.005
    path = tmp_path / f"{part}.csv"
    X.write_cmm_csv(path, X.cmm_points(outline, spacing, "all" if part == "cutter" else "one"))
    with path.open() as fh:
        rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    p = np.array([[float(r["x_mm"]), float(r["y_mm"])] for r in rows])
    n = np.array([[float(r["nx"]), float(r["ny"])] for r in rows])
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-11)
    assert {r["flank"] for r in rows} == ({"left", "right"} if part == "cutter" else {"left", "right", "tip"})
    assert {int(r["index"]) for r in rows} == (set(range(outline.count)) if part == "cutter" else {0})
    # Outward: a step along the normal leaves the material. The FS and cutter material is inside their
    # closed contour, the CS material outside it.
    polygon = PolygonPath(contours[part].vertices)
    eps = 5e-4
    inside_out = polygon.contains_points(p + eps * n)
    inside_in = polygon.contains_points(p - eps * n)
    material_outside = part == "cs"
    assert np.all(inside_out == material_outside) and np.all(inside_in != material_outside)
    # Spacing along each segment, and the points lie on the profile.
    same = [a["segment"] == b["segment"] and a["index"] == b["index"] for a, b in zip(rows[:-1], rows[1:])]
    steps = np.linalg.norm(np.diff(p, axis=0), axis=1)[np.array(same)]
    assert steps.max() <= spacing + 1e-9
    first = p[[int(r["index"]) == 0 for r in rows]]
    assert distance_to_polyline(first, exact_points(outline, 0)).max() < 1e-8


def test_cmm_spacing_holds_on_the_stretched_hob_axial_section():
    # The axial section is the normal one stretched along x by 1 / cos(lead): the spacing must hold
    # where the points are written. On the involute rack's tip round it came out 0.0100109 mm at a
    # 0.01 mm spacing when the steps were chosen on the unstretched profile.
    from strainwave.design.files import load_design
    from pathlib import Path
    ev = evaluate(load_design(Path(__file__).resolve().parents[1] / "examples" / "paper-90-involute.toml"),
                  sensitivity=False)
    for lead_deg in (4.0, 20.0):
        pts = X.cmm_points(X.hob_axial_outline(ev.rack, math.radians(lead_deg)), 0.01)
        same = (pts.segment[1:] == pts.segment[:-1]) & (pts.index[1:] == pts.index[:-1])
        steps = np.linalg.norm(np.diff(pts.points, axis=0), axis=1)[same]
        assert 0.009 < steps.max() <= 0.01 + 1e-12


def test_cmm_frames_agree_with_the_profile_csv(ev, outlines):
    """The CMM FS / CS frames are the documented ones of exports_csv (same origin and axes)."""
    from strainwave.outputs.exports_csv import cs_points, fs_points
    for part, rows in (("fs", fs_points(ev.fs, 0.001)), ("cs", cs_points(ev, 0.001))):
        ref = np.concatenate([r[0] for r in rows])
        pts = X.cmm_points(outlines[part], 0.01).points
        near_ref = pts[np.abs(np.arctan2(pts[:, 0], pts[:, 1])) < math.pi / ev.design.drive.circular_spline_teeth]
        assert distance_to_polyline(near_ref, ref).max() < 2e-5


def test_motions_of_cutter_and_cs_are_inverse():
    inverse, forward = X.cutter_motion(262, 60, 0.36), X.shaping_motion(262, 60, 0.36)
    psi = np.linspace(-0.3, 0.3, 7)
    p = np.array([0.3, 47.1])
    in_cutter = to_cs(np.broadcast_to(p, psi.shape + (2,)), inverse.state(psi))
    back = to_cs(in_cutter, forward.state(psi * 262 / 60))
    assert np.allclose(back, p, atol=1e-12)
    # Rates: d/dpsi of the mapped point by finite differences.
    h = 1e-6
    st = inverse.state(np.array([0.1 - h, 0.1 + h]))
    assert np.allclose(np.diff(st.origin, axis=0)[0] / (2 * h), inverse.state(np.array([0.1])).origin_rate[0], atol=1e-6)


def test_cutter_round_trip_within_a_micrometre(ev, cutter):
    trip = X.regenerate(cutter, ev.wall, ev.cs_tip_theta)
    assert abs(trip.deviation) <= 1e-4                       # 0.1 um on the working flank
    assert abs(trip.wall_deviation) <= 1e-3                  # 1 um everywhere, root groove included
    assert trip.flank_range[0] == pytest.approx(ev.design.drive.cs_tip_radius)
    d = ev.design.drive
    assert cutter.tip_radius == pytest.approx(cutter.pitch_radius + d.working_depth / 2, abs=1e-9)
    assert cutter.root_radius == pytest.approx(cutter.pitch_radius - d.working_depth / 2, abs=1e-9)


def test_cutter_of_a_thin_tipped_cs_reaches_its_space_axis_on_the_tip_land():
    # The S-tooth's CS tip land is 0.014 mm wide: the cutter's root across its space axis is the whole
    # land's image, not the last sliver of the CS tip corner's path (which stood 0.018 mm proud).
    from strainwave.design.files import load_design
    from pathlib import Path
    design = load_design(Path(__file__).resolve().parents[1] / "examples" / "paper-90-s-tooth.toml")
    ev = evaluate(design, sensitivity=False)
    d = ev.design.drive
    cutter = X.shaper_cutter(ev.wall, ev.cs_tip_theta, d.circular_spline_teeth, d.module)
    assert cutter.segments[-1].name == "cutter (CS tip land)"
    assert cutter.boundary.largest_jump == 0.0
    assert cutter.root_radius == pytest.approx(cutter.pitch_radius - d.working_depth / 2, abs=1e-9)
    contour = X.trace(X.cutter_outline(cutter))
    assert contour.deviation <= TOL


def test_a_step_in_the_cutter_outline_is_bridged_and_the_round_trip_holds():
    # The README's workflow drive, optimised: where the winning envelope of the cutter's outline ends,
    # the nearest-point boundary steps by 14 nm to the next. A straight span bridges it (out of the
    # cutter, like its neighbours), the outline traces within the chord tolerance and the CS
    # regenerated from the cutter so drawn is still within 0.1 um of the designed one.
    from strainwave.design.files import load_design
    from strainwave.outputs.drawings.cutter import STEP_BRIDGED
    from pathlib import Path
    ev = evaluate(load_design(Path(__file__).parent / "cases" / "cutter-step.toml"), sensitivity=False)
    d = ev.design.drive
    cutter = X.shaper_cutter(ev.wall, ev.cs_tip_theta, d.circular_spline_teeth, d.module)
    assert 1e-6 < cutter.largest_step <= STEP_BRIDGED
    steps = [s for s in cutter.segments if s.name.startswith("cutter step")]
    assert steps and max(s.length for s in steps) == cutter.largest_step
    for a, b in zip(cutter.segments[:-1], cutter.segments[1:]):
        assert np.linalg.norm(a.point(a.u_end) - b.point(b.u_start)) < 1e-12
    for s in steps:
        i = cutter.segments.index(s)
        before, after = cutter.segments[i - 1], cutter.segments[i + 1]
        # The material (the cutter) on the same side of the direction of travel as on its neighbours.
        for nb, u in ((before, before.u_end), (after, after.u_start)):
            t, n = nb.tangent(u), nb.normal(u)
            ts, ns = s.tangent(0.0), s.normal(0.0)
            assert np.sign(t[0] * n[1] - t[1] * n[0]) == np.sign(ts[0] * ns[1] - ts[1] * ns[0])
    assert X.trace(X.cutter_outline(cutter)).deviation <= TOL
    trip = X.regenerate(cutter, ev.wall, ev.cs_tip_theta)
    assert abs(trip.deviation) <= 1e-4


def test_a_cutter_outline_step_beyond_a_straight_span_is_an_error():
    from strainwave.geometry.curves import Line
    from strainwave.outputs.drawings.cutter import STEP_BRIDGED, _bridged
    a = Line("a", (0.0, 15.0), (1.0, 0.0), 1.0, 1.0)
    near = Line("b", (1.0, 15.0 + 0.5 * STEP_BRIDGED), (1.0, 0.0), 1.0, 1.0)
    far = Line("b", (1.0, 15.0 + 2 * STEP_BRIDGED), (1.0, 0.0), 1.0, 1.0)
    segs, step = _bridged([a, near])
    assert len(segs) == 3 and step == pytest.approx(0.5 * STEP_BRIDGED) and segs[1].normal_sign == 1.0
    assert _bridged([a, Line("c", (1.0, 15.0), (1.0, 0.0), 1.0, 1.0)]) == ([a, Line("c", (1.0, 15.0), (1.0, 0.0), 1.0, 1.0)], 0.0)
    with pytest.raises(GeometryError, match="steps by 1.000 um"):
        _bridged([a, far])


def involute_internal_gear(teeth, module, alpha, addendum, dedendum):
    """The right wall of space 0 of a standard internal involute gear as a CSWall, and its tip theta."""
    rp = module * teeth / 2
    rb = rp * math.cos(alpha)
    inv = lambda a: np.tan(a) - a                                           # noqa: E731
    theta_of = lambda R: math.pi / (2 * teeth) + inv(alpha) - inv(np.arccos(rb / R))  # noqa: E731
    r_tip, r_root = rp - addendum, rp + dedendum
    R = np.linspace(r_root, r_tip, 600)
    a = np.arccos(rb / R)
    dtheta_dR = -np.tan(a) ** 2 * rb / (R**2 * np.sin(a))
    th = theta_of(R)
    flank = Hermite(th, R, 1 / dtheta_dR)
    th0 = float(th[0])
    land = Hermite(np.array([0.0, th0]), np.array([r_root, r_root]), np.zeros(2))
    pieces = (WallPiece("root land", 0.0, th0, land, np.array([0.0, th0]), np.zeros(2)),
              WallPiece("involute", th0, float(th[-1]), flank, th, np.zeros_like(th)))
    return CSWall(pieces, r_tip, False, 0.0), float(th[-1])


def test_cutter_of_an_involute_internal_gear_is_an_involute_pinion():
    teeth, m, alpha, z = 100, 1.0, math.radians(20), 30
    wall, tip_theta = involute_internal_gear(teeth, m, alpha, 1.0, 1.25)
    options = X.CutterOptions(teeth=z, u_spacing=0.01)
    cutter = X.shaper_cutter(wall, tip_theta, teeth, m, options)
    flank = [s for s in cutter.segments if s.name == "cutter (CS wall (involute))"]
    assert len(flank) == 1
    s = flank[0]
    theta = np.linspace(s.u_start, s.u_end, 200)
    R = s.radius(theta)
    rb = m * z / 2 * math.cos(alpha)
    expected = math.pi / (2 * z) + (math.tan(alpha) - alpha) - (np.tan(np.arccos(rb / R)) - np.arccos(rb / R))
    assert np.max(np.abs(theta - expected) * R) < 1e-7
    # The involute flank spans the working depth around the pitch circle: tooth thickness pi m / 2.
    assert R.min() < m * z / 2 < R.max()
    # Generated back, the involute flank is reproduced; the designed gear's sharp root corner is not
    # (the cutter's tip corner rounds it with a trochoid), so the comparison stops 0.3 m short of it.
    trip = X.regenerate(cutter, wall, tip_theta, options, root_zone=0.3)
    assert abs(trip.deviation) < 1e-6
    assert trip.wall_deviation < -1e-3


def test_export_command(tmp_path, capsys):
    out = tmp_path / "cs.dxf"
    assert main(["export", "--part", "cs", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "largest chord deviation" in text and "KiB" in text
    assert main(["export", "--part", "cs", "--out", str(out)]) == 2
    assert "--force" in capsys.readouterr().err
    assert main(["export", "--part", "cs", "--out", str(out), "--force", "--chord-tolerance", "0.002"]) == 0
    assert main(["export", "--format", "svg", "--out", str(tmp_path / "x.svg")]) == 2
    assert main(["export", "--format", "csv", "--part", "rack", "--teeth", "all", "--out", str(tmp_path / "csv")]) == 0
    assert (tmp_path / "csv" / "rack.csv").exists()


# --------------------------------------------------------------------------------------------------
# Every exported entity of every tooth against the computed profile (DXF and SVG)
# --------------------------------------------------------------------------------------------------

def entity_runs(entities, sagitta=1e-7):
    """Ordered point runs along the drawn entities (chords subdivided, curves flattened to
    ``sagitta``); a run breaks where consecutive entities do not join."""
    runs, cur = [], []
    for e in entities:
        kind = e.dxftype()
        if kind == "LWPOLYLINE":
            pts = sample_spans(lwpolyline_spans(e) if e.closed else lwpolyline_spans(e)[:-1], step=5e-3)
        elif kind == "LINE":
            a, b = np.array(e.dxf.start)[:2], np.array(e.dxf.end)[:2]
            pts = a + np.linspace(0, 1, 33)[:, None] * (b - a)
        elif kind == "SPLINE":
            # The B-spline as written in the file (knots, control points, degree), evaluated densely.
            from scipy.interpolate import BSpline
            knots, control = np.asarray(e.knots), np.asarray(e.control_points)[:, :2]
            curve = BSpline(knots, control, e.dxf.degree)
            pts = curve(np.linspace(knots[e.dxf.degree], knots[-e.dxf.degree - 1], 400))
        else:
            pts = np.array([tuple(v)[:2] for v in e.flattening(sagitta)])
        if cur and np.linalg.norm(cur[-1][-1] - pts[-1]) < np.linalg.norm(cur[-1][-1] - pts[0]):
            pts = pts[::-1]                       # an ARC runs counter-clockwise whichever way it is traversed
        if cur and np.linalg.norm(cur[-1][-1] - pts[0]) > 1e-6:
            runs.append(np.concatenate(cur))
            cur = []
        cur.append(pts)
    runs.append(np.concatenate(cur))
    return runs


def fold(points, outline):
    """Each point moved from its period (the nearest period axis) to period 0, and that period."""
    if outline.turn:
        k = np.round(np.arctan2(points[:, 0], points[:, 1]) / outline.turn).astype(int)
        a = -k * outline.turn                               # rotate(p, a) turns from +y towards +x
        c, s = np.cos(a), np.sin(a)
        x, y = points[:, 0], points[:, 1]
        return np.column_stack([c * x + s * y, -s * x + c * y]), k % outline.count
    k = np.round(points[:, 0] / (outline.step * outline.stretch)).astype(int)
    return points - np.column_stack([k * outline.step * outline.stretch, 0 * k]), k


def check_every_period(runs, outline, tolerance):
    """Largest distance drawing -> profile (every drawn point folded into period 0) and profile ->
    drawing (the profile of every period against the whole drawing)."""
    fine, coarse = exact_points(outline, 0, spacing=1e-4), exact_points(outline, 0, spacing=2e-3)

    def placed(points, k):
        return rotate(points, k * outline.turn) + [k * outline.step * outline.stretch, 0.0]

    exact = np.concatenate([placed(fine, k) for k in (-1, 0, 1)])
    drawn = np.concatenate(runs)
    folded, k = fold(drawn, outline)
    periods = range(outline.first, outline.first + outline.count)
    assert set(np.unique(k)) == {p % outline.count if outline.turn else p for p in periods}
    worst_drawn = distance_to_polyline(folded, exact).max()
    profile = np.concatenate([placed(coarse, p) for p in periods])
    # A closed run also wraps around its start (the nearest-vertex search sees both spans there).
    runs = [np.concatenate([r[-50:], r, r[:50]]) if np.linalg.norm(r[0] - r[-1]) < 1e-9 else r for r in runs]
    worst_profile = np.min([distance_to_polyline(profile, run) for run in runs], axis=0).max()
    assert worst_drawn <= tolerance + 2e-7, worst_drawn
    assert worst_profile <= tolerance + 2e-7, worst_profile
    return worst_drawn, worst_profile


@pytest.mark.parametrize("part", X.PARTS)
def test_every_dxf_entity_of_every_tooth_on_the_profile(dxf_files, outlines, part):
    msp = ezdxf.readfile(dxf_files[part]).modelspace()
    entities = list(msp.query(f'*[layer=="{X.layer_name(part)}"]'))
    check_every_period(entity_runs(entities), outlines[part], TOL)


@pytest.mark.parametrize("part", X.PARTS)
def test_every_svg_span_of_every_tooth_on_the_profile(tmp_path, outlines, contours, part):
    path = tmp_path / f"{part}.svg"
    X.write_svg(path, [contours[part]])
    outline = outlines[part]
    if outline.stretch != 1.0:
        pytest.skip("the SVG writes the hob's ellipses as A commands with rx != ry; the DXF test covers them")
    (p,) = ET.parse(path).getroot().iter("{http://www.w3.org/2000/svg}path")
    spans = parse_svg_path(p.get("d"))
    # Coordinates are written to 1 nm.
    check_every_period([sample_spans(spans, step=5e-3)], outline, TOL + 2e-6)


def test_rack_root_rounds_are_arcs_on_every_tooth(contours, ev):
    """The rack's full-round roots: every tooth writes both halves of its root round as arcs."""
    c = contours["rack"]
    r = ev.rack.segment("root round").radius
    arcs = [abs(b) for b in c.bulges if b != 0.0]
    # Per tooth: two tip rounds, two convex, two concave arcs and one root round (both halves merged
    # with the 31 nm root land between them into one arc), on every tooth.
    assert len(arcs) >= 7 * X.rack_outline(ev.rack).count - 1
    root = [i for i, (p0, p1, b) in enumerate(c.spans()) if b != 0 and min(p0[1], p1[1]) < -ev.rack.params.dedendum + 0.05]
    assert len(root) >= 2 * X.rack_outline(ev.rack).count - 2
    assert r > 0


@pytest.fixture(scope="module")
def spline_files(tmp_path_factory, outlines, ev):
    from strainwave.outputs.drawings.splines import spline_contour
    folder = tmp_path_factory.mktemp("splines")
    out = {}
    for part in ("fs", "cs"):
        out[part] = folder / f"{part}.dxf"
        X.write_dxf(out[part], [spline_contour(outlines[part])], ev.rack)
    return out


@pytest.mark.parametrize("part", ["fs", "cs"])
def test_spline_entities_of_every_tooth_on_the_profile(spline_files, outlines, part):
    msp = ezdxf.readfile(spline_files[part]).modelspace()
    entities = list(msp.query(f'*[layer=="{X.layer_name(part)}"]'))
    assert {e.dxftype() for e in entities} >= {"SPLINE"}
    check_every_period(entity_runs(entities, sagitta=1e-7), outlines[part], TOL)


def test_drawing_extents_title_block_and_linetype_scale(dxf_files, ev):
    doc = ezdxf.readfile(dxf_files["fs"])
    lo, hi = np.array(doc.header["$EXTMIN"])[:2], np.array(doc.header["$EXTMAX"])[:2]
    (circle,) = doc.modelspace().query('CIRCLE[layer=="FS_PITCH"]')
    assert np.all(lo <= -circle.dxf.radius) and hi[1] >= circle.dxf.radius and hi[0] >= circle.dxf.radius
    texts = [e.dxf.text for e in doc.modelspace().query('TEXT[layer=="TITLE"]')]
    assert any("flexspline" in t for t in texts) and any("units mm" in t and "print at" in t for t in texts)
    assert any(t.startswith("frame: origin FS centre") for t in texts)
    for e in doc.modelspace().query("TEXT"):                    # the title block lies inside the extents
        assert np.all(np.array(e.dxf.insert)[:2] >= lo) and np.all(np.array(e.dxf.insert)[:2] <= hi)
    # About 12 mm of CENTER pattern on the print (1:1 for the FS): 5.08 mm * ltscale.
    assert 5.08 * circle.dxf.ltscale == pytest.approx(12.0)
    rack = ezdxf.readfile(dxf_files["rack"])
    (pitch,) = rack.modelspace().query('LINE[layer=="RACK_PITCH"]')
    assert 5.08 * pitch.dxf.ltscale == pytest.approx(12.0 / 20.0)            # printed at 20:1


@pytest.mark.parametrize("part", ["rack", "hob-axial"])
def test_angle_dimension_reads_the_pressure_angle(dxf_files, ev, part):
    (dim,) = [d for d in ezdxf.readfile(dxf_files[part]).modelspace().query("DIMENSION") if d.dimtype % 32 == 5]
    a0 = ev.rack.params.pressure_angle
    expected = a0 if part == "rack" else math.atan(math.tan(a0) / math.cos(math.radians(4.0)))
    assert dim.get_measurement() == pytest.approx(math.degrees(expected), abs=1e-9)


def test_no_span_shorter_than_the_tolerance_allows(contours):
    """Spans shorter than the chord tolerance remain only where merging would leave the tolerance
    (kinks of the CS wall); the rack's 31 nm root land is gone into its rounds."""
    for part, c in contours.items():
        shortest = min(float(np.linalg.norm(b - a)) for a, b, _ in c.spans())
        assert shortest >= (TOL if part in ("rack", "hob-axial", "fs") else 0.5 * TOL), (part, shortest)


def test_all_parts_in_one_dxf_lie_apart(tmp_path, contours, ev):
    path = tmp_path / "all.dxf"
    X.write_dxf(path, [contours[p] for p in X.PARTS], ev.rack)
    doc = ezdxf.readfile(path)
    boxes = []
    for ref in doc.modelspace().query("INSERT"):
        pts = np.array([tuple(v)[:2] for e in ref.virtual_entities() if e.dxftype() == "LWPOLYLINE"
                        for v in e.vertices_in_wcs()] + [tuple(e.dxf.start)[:2] for e in ref.virtual_entities()
                                                        if e.dxftype() == "LINE"])
        boxes.append((pts.min(axis=0), pts.max(axis=0)))
    assert len(boxes) == len(X.PARTS)
    for (lo1, hi1), (lo2, hi2) in zip(boxes[:-1], boxes[1:]):
        assert hi1[0] < lo2[0]                                       # side by side, apart
    lo, hi = np.array(doc.header["$EXTMIN"])[:2], np.array(doc.header["$EXTMAX"])[:2]
    assert all(np.all(b[0] >= lo - 1e-9) and np.all(b[1] <= hi + 1e-9) for b in boxes)


def test_cmm_csv_header_block(tmp_path, capsys):
    out = tmp_path / "csv"
    assert main(["export", "--format", "csv", "--part", "fs", "--out", str(out), "--spacing", "0.02"]) == 0
    lines = (out / "fs.csv").read_text().splitlines()
    header = dict(line[2:].split(": ", 1) for line in lines if line.startswith("# "))
    assert header["design"] == "paper-90" and header["part"].startswith("fs")
    assert header["frame"].startswith("origin FS centre") and header["units"].startswith("mm")
    assert header["spacing"].startswith("<= 0.02 mm")
    assert lines[len(header)].startswith("point,index,flank")


@pytest.mark.parametrize("name", ["paper-90", "paper-90-s-tooth", "paper-90-common-tangent", "paper-90-involute"])
def test_profile_points_keep_their_spacing_along_the_arc(name):
    """Points were spread evenly in each segment's parameter, so a generated root fillet (fast in u
    near its end) had steps of 16.7 um at the promised 2 um; now even in arc length, every step at most
    the spacing and no more points than that needs."""
    from pathlib import Path
    from strainwave.design.files import load_design
    from strainwave.design.pipeline import evaluate
    from strainwave.outputs.exports_csv import cs_points, fs_points
    ev = evaluate(load_design(Path(__file__).resolve().parents[1] / "examples" / f"{name}.toml"), sensitivity=False)
    for rows in (fs_points(ev.fs), cs_points(ev)):
        for p, _n, part in rows:
            steps = np.hypot(*np.diff(p, axis=0).T)
            assert steps.max() <= 0.002 * (1 + 1e-3), (part, steps.max())
            if steps.size > 3:                     # the fewest steps of at most 2 um: one less would not do
                assert steps.sum() > 0.002 * (steps.size - 1) * (1 - 1e-3), (part, steps.size, steps.sum())
