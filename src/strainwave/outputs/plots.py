"""Figures of every stage of the method, drawn from one :class:`~strainwave.design.pipeline.Evaluation`.

One pure function per figure; each takes the evaluation (and options) and returns a
:class:`matplotlib.figure.Figure` on the Agg canvas, without touching pyplot's global state. Every
profile is drawn from the arrays the evaluation (or the CSV export, :mod:`strainwave.outputs.exports_csv`)
holds, never from a grid of its own, so tests can compare the plotted data with the computed
profiles; each such line carries a ``gid`` (``"rack:<segment>"``, ``"fs:<part>"``, ``"cs:<part>"``,
``"branch:<part>"``, ``"E_A"``, ``"E_D"``, ``"gap"``, ``"clearance"`` ...) that names what it shows.

The figures (paper numbers where the paper has one):

* :func:`rack_figure` (Fig. 1) the basic rack in frame K with its parameters;
* :func:`generation_figure` (Fig. 4) the rack rolling on the FS pitch circle (Eq. 1) and the meshing
  curve, the FS parts coloured by the rack segment that generates them;
* :func:`envelope_figure` (Fig. 5) FS positions in the CS frame (Eq. 5), every envelope branch and the
  CS profile, the outer boundary of the swept region;
* :func:`double_envelope_figure` (Fig. 6) E_A and E_D on the CS addendum and their signed gap vs R;
* :func:`quarter_meshing_figure` (Fig. 7) a quarter of the deformed FS in mesh, every tooth in place;
* :func:`relative_position_figure` (Fig. 8) one FS tooth in its CS space at phi = 0 and at the
  meshing start;
* :func:`clearance_figure` the clearance of both flanks along phi, contact intervals shaded;
* :func:`composition_figure` which FS part forms which stretch of the CS profile;
* :func:`wave_generator_figure` w, v and mu of the wave generator (Eq. 2-4) against phi.

:data:`FIGURES` lists them in report order as (file stem, function).

Frames and angles are those of the core (docs/readings.md, "Frames and senses"): polar angles theta and
phi are measured from the y axis towards x; CS space k's axis sits at theta = 2 pi k / Z_G and the FS
tooth k meshing with it is at phi + 2 pi k / Z_R.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from strainwave.geometry.curves import rotate
from strainwave.outputs.exports_csv import cs_points, fs_points, rack_points
from strainwave.geometry.generation import FS_PART
from strainwave.drive.kinematics import to_cs

#: One colour per FS part; a rack segment takes the colour of the FS part it generates (FS_PART),
#: a CS stretch that of the FS part that forms it, so one colour follows a profile part through
#: every stage.
PART_COLOURS = {
    "FS root land": "#8c564b",
    "FS root fillet": "#9467bd",
    "FS dedendum": "#1f77b4",
    "FS involute": "#2ca02c",
    "FS addendum": "#d62728",
    "FS tip round": "#ff7f0e",
    "FS tip land": "#e377c2",
    "FS tip corner": "#17becf",
    "CS tip land": "#7f7f7f",
}
#: One name per part in every figure: the FS top the rack's root land generates is the FS tip land.
DISPLAY_NAMES = {"FS top land": "FS tip land"}
POSITION_COLOUR = "#b0b0b0"   # FS / rack positions drawn for context
LABEL_BOX = dict(boxstyle="round,pad=0.15", facecolor="white", edgecolor="none", alpha=0.85)  # text over lines
CS_COLOUR = "black"
UM = 1e3                      # mm -> micrometre


def new_figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _colour(part: str) -> str:
    fs_part = FS_PART.get(part, part)
    return PART_COLOURS.get(part, PART_COLOURS.get(DISPLAY_NAMES.get(fs_part, fs_part), "black"))


def _plot_rows(ax, rows, prefix: str, width: float = 2.0, label: bool = True, labels=None, **kw) -> None:
    """Draw (points, normals, name) rows, one line per row, coloured by part; label each part once.

    ``labels`` maps a part name to its legend text (default: the name).
    """
    labels = labels or {}
    seen = {line.get_gid() for line in ax.get_lines()}
    for points, _normals, name in rows:
        gid = f"{prefix}:{name}"
        lab = labels.get(name, name) if label and gid not in seen else "_nolegend_"
        seen.add(gid)
        ax.plot(points[:, 0], points[:, 1], color=_colour(name), lw=width, label=lab, gid=gid, **kw)


def _circle_arc(ax, radius: float, theta_lo: float, theta_hi: float, label: str, **kw) -> None:
    """Arc of a circle about the common centre between polar angles theta (from y towards x)."""
    t = np.linspace(theta_lo, theta_hi, 200)
    ax.plot(radius * np.sin(t), radius * np.cos(t), label=label, **kw)


def tooth_frame_rows(rows, neutral_radius: float):
    """fs_points rows (frame 2, origin at the FS centre) moved into the tooth frame r (y_r = y_2 - r)."""
    shift = np.array([0.0, neutral_radius])
    return [(p - shift, n, name) for p, n, name in rows]


def place_rows(rows, state, space_angle: float = 0.0, frame_turn: float = 0.0):
    """Tooth-frame rows placed in the CS frame at a motion state, then turned about the centre.

    ``space_angle`` is the CS space's axis (2 pi k / Z_G) the tooth meshes with, ``frame_turn`` a further
    turn of the whole view; both from y towards x.
    """
    return [(rotate(to_cs(p, state), space_angle + frame_turn), None, name) for p, _n, name in rows]


def chain_outline(rows) -> np.ndarray:
    """The rows' points chained into one polyline, growing at whichever end the nearest row fits.

    Chaining by nearness, not by list order, because fs_points does not run its rows end to end
    (its left half runs tip -> root), and plain concatenation would draw chords across the tooth.
    """
    rest = [p for p, _n, _name in rows]
    chain = [rest.pop(0)]
    while rest:
        head, tail = chain[0][0], chain[-1][-1]
        # (distance, row, at the tail?, reversed?) for every way a remaining row can join the chain.
        joins = [(np.hypot(*(q[j] - end)), i, at_tail, j == (0 if at_tail else -1))
                 for i, q in enumerate(rest) for at_tail, end in ((True, tail), (False, head)) for j in (0, -1)]
        _d, i, at_tail, in_order = min(joins, key=lambda j: j[0])
        q = rest.pop(i)
        q = q if in_order else q[::-1]
        if at_tail:
            chain.append(q)
        else:
            chain.insert(0, q)
    return np.concatenate(chain)


def states_at(motion, phis):
    """One MotionState per phi. Evaluated on an array: FourForceRing.deformation rejects a scalar phi."""
    st = motion.state(np.atleast_1d(np.asarray(phis, dtype=float)))
    return [type(st)(st.turn[i], st.turn_rate[i], st.origin[i], st.origin_rate[i]) for i in range(len(st.turn))]


def turn_rows(rows, angle: float):
    return [(rotate(p, angle), None, name) for p, _n, name in rows]


def _merged_handles(*axes):
    """Legend handles and labels of several axes, each label once (for one legend of the figure)."""
    out = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            out.setdefault(label, handle)
    return list(out.values()), list(out.keys())


# --------------------------------------------------------------------------------------- Fig. 1

def rack_figure(ev) -> Figure:
    """Fig. 1: the basic rack tooth in frame K (mm), its segments and parameters annotated."""
    rack = ev.rack
    p = rack.params
    der = rack.derived
    t = rack.pitch
    fig = new_figure(9.0, 6.0)
    ax = fig.add_subplot()
    rows = rack_points(rack)
    for shift in (-t, t):   # the neighbouring teeth, for context
        ax.plot(*chain_outline(rows).T + np.array([[shift], [0.0]]), color=POSITION_COLOUR, lw=1)
    # Right half first, so that the legend runs from tip to root like the rack's segments.
    half = len(rows) // 2
    _plot_rows(ax, rows[half:] + rows[:half], "rack",
               labels={s.name: f"{s.name} \u2192 {DISPLAY_NAMES.get(FS_PART[s.name], FS_PART[s.name])}"
                       for s in rack.segments})
    ha, hf = p.addendum, p.dedendum
    x_lo, x_hi = -0.75 * t, 0.9 * t
    ax.axhline(0.0, color="k", lw=0.8, ls="-.")
    ax.text(0.6 * t, 0.005, "pitch line Y = 0", va="bottom", fontsize=8, bbox=LABEL_BOX)
    for y, name in ((ha, "h_a"), (-hf, "h_f")):
        ax.axhline(y, color="0.5", lw=0.6, ls=":")
    xa = -0.62 * t
    ax.annotate("", (xa, ha), (xa, 0), arrowprops=dict(arrowstyle="<->", lw=0.8))
    ax.text(xa, ha / 2, f" $h_a$ = {ha:.4g}", fontsize=8, va="center", bbox=LABEL_BOX)
    ax.annotate("", (xa, -hf), (xa, 0), arrowprops=dict(arrowstyle="<->", lw=0.8))
    ax.text(xa, -hf / 2, f" $h_f$ = {hf:.4g}", fontsize=8, va="center", bbox=LABEL_BOX)
    # S_a on the pitch line and t below the root.
    sa = der["tooth_thickness_mm"]
    ax.annotate("", (-sa / 2, 0.0), (sa / 2, 0.0), arrowprops=dict(arrowstyle="<->", lw=0.8, color="0.3"))
    ax.text(0.0, -0.03, f"$S_a$ = π m / 2 = {sa:.4f}", ha="center", va="top", fontsize=8, bbox=LABEL_BOX)
    y_t = -hf - 0.06
    ax.annotate("", (-t / 2, y_t), (t / 2, y_t), arrowprops=dict(arrowstyle="<->", lw=0.8, color="0.3"))
    ax.text(0.0, y_t - 0.01, f"t = π m = {t:.4f}", ha="center", va="top", fontsize=8)
    # Pressure angle a_0 at the pitch point, between the flank line and the Y axis (racks with a flank line).
    a0 = getattr(p, "pressure_angle", None)
    if a0 is not None:
        px, py = der.get("pitch_point_mm", (sa / 2, 0.0))
        d = 0.22
        ax.plot([px - d * math.sin(a0), px + d * math.sin(a0)], [py + d * math.cos(a0), py - d * math.cos(a0)],
                color="0.3", lw=0.8, ls="--")
        ax.plot([px, px], [py - d, py + d], color="0.3", lw=0.8, ls="--")
        arc_t = np.linspace(math.pi / 2, math.pi / 2 + a0, 30)
        ax.plot(px + 0.15 * np.cos(arc_t), py + 0.15 * np.sin(arc_t), color="0.3", lw=0.8)
        ax.text(px + 0.01, py + 0.17, f"$α_0$ = {math.degrees(a0):.4g}°", fontsize=8, ha="left")
    # Arc centres and radii (double-circular-arc rack only).
    for seg in rack.segments:
        if not hasattr(seg, "center") or seg.name not in ("convex arc", "concave arc", "tip round", "root round"):
            continue
        cx, cy = seg.center
        u_mid = 0.5 * (seg.u_start + seg.u_end)
        ex, ey = seg.point(u_mid)
        colour = _colour(seg.name)
        ax.plot([cx], [cy], "+", color=colour, ms=8, mew=1.5)
        ax.plot([cx, ex], [cy, ey], color=colour, lw=0.7, ls="--")
        symbol = {"convex arc": "ρ_a", "concave arc": "ρ_f", "tip round": "R_a", "root round": "R_f"}[seg.name]
        ax.text(0.5 * (cx + ex), 0.5 * (cy + ey), f" ${symbol}$ = {seg.radius:.4g}", fontsize=8, color=colour,
                bbox=LABEL_BOX)
        if seg.name == "convex arc":
            ax.text(cx, cy - 0.02, f"$(-l_a, -e_a)$ = ({cx:.4f}, {cy:.4f})", fontsize=8, ha="center",
                    va="top", color=colour, bbox=LABEL_BOX)
        elif seg.name == "concave arc":
            ax.text(cx, cy + 0.02, f"$(l_f, e_f)$ = ({cx:.4f}, {cy:.4f})", fontsize=8, ha="center",
                    va="bottom", color=colour, bbox=LABEL_BOX)
            x_hi = max(x_hi, cx + 0.1)
    ax.axvline(0.0, color="0.6", lw=0.6, ls=":")
    ax.axvline(t / 2, color="0.6", lw=0.6, ls=":")
    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(-hf - 0.16, ha + 0.12)
    ax.set_aspect("equal")
    ax.set_xlabel("X (mm)")
    ax.set_ylabel("Y (mm)")
    ax.set_title(f"Fig. 1  Basic rack ({p.type}), m = {p.module} mm: tooth axis X = 0, space axis X = t/2")
    ax.legend(loc="upper right", fontsize=8, title="rack segment \u2192 FS part it generates", title_fontsize=8)
    return fig


# --------------------------------------------------------------------------------------- Fig. 4

def rack_in_fs_frame(points_k, roll: float, half_pitch: float, pitch_radius: float):
    """Rack points of frame K placed in FS frame 2 when the FS has turned by phi_2 = ``roll`` (Eq. 1).

    K -> frame 1 is the half turn x1 = t/2 - X, y1 = -Y; frame 1 -> 2 is Eq. 1 with L = r2 phi_2.
    """
    p1 = np.stack([half_pitch - points_k[..., 0], -points_k[..., 1]], axis=-1)
    p2 = rotate(p1, roll)
    p2[..., 0] += pitch_radius * (math.sin(roll) - roll * math.cos(roll))
    p2[..., 1] += pitch_radius * (math.cos(roll) + roll * math.sin(roll))
    return p2


def meshing_curve(segment, u):
    """Contact points of an FS segment with the rack in the fixed generating frame (frame 2 at phi_2 = 0).

    The rack point at ``u`` touches the FS once the rack has moved by L = r2 phi_2 along the pitch line;
    the contact point is then at (x1 - L, y1 + r2): the path of contact, the paper's meshing curve.
    """
    pk = segment.rack_segment.point(u)
    x1, y1 = segment.half_pitch - pk[:, 0], -pk[:, 1]
    move = segment.pitch_radius * segment.roll_angle(u)
    return np.stack([x1 - move, y1 + segment.pitch_radius], axis=-1)


def generation_figure(ev, positions: int = 9) -> Figure:
    """Fig. 4: the rack generating the FS tooth (Eq. 1), in FS frame 2 (origin at the FS centre).

    Left: ``positions`` rack positions along the pitch line enveloping the FS tooth. Right: the
    meshing curve (the path of contact in the fixed frame) with the rack and FS at phi_2 = 0.
    The tooth drawn is the one the rack generates, before any [modification].
    """
    fs = (ev.ideal or ev).fs
    rack = ev.rack
    t = rack.pitch
    r2 = fs.pitch_radius
    fig = new_figure(12.0, 4.8)
    ax_roll, ax_curve = fig.subplots(1, 2)
    fs_rows = fs_points(fs)
    rack_rows = rack_points(rack)
    rack_outline = chain_outline(rack_rows)
    rolls = np.concatenate([seg.roll_angle(np.array([seg.u_start, seg.u_end])) for seg in fs.flank])
    roll_max = float(np.nanmax(np.abs(rolls)))
    # The two rack teeth either side of the FS tooth (X = 0 and t), each position in its own shade
    # (light to dark as phi_2 grows) so that the positions stand apart.
    from matplotlib import colormaps
    shades = colormaps["Greys"](np.linspace(0.3, 0.85, positions))
    # A roll three times the generating one, so that the positions stand apart (stated in the title).
    wide = 3.0 * roll_max
    for roll, shade in zip(np.linspace(-wide, wide, positions), shades):
        for shift in (0.0, t):
            pts = rack_in_fs_frame(rack_outline + np.array([shift, 0.0]), roll, t / 2, r2)
            ax_roll.plot(pts[:, 0], pts[:, 1], color=shade, lw=0.8, gid="rack position")
    made_by = {seg.name: f"{DISPLAY_NAMES.get(seg.name, seg.name)} \u2190 rack {seg.rack_segment.name}"
               for seg in fs.flank}
    for ax in (ax_roll, ax_curve):
        _plot_rows(ax, fs_rows, "fs", width=2.2, labels=made_by)
    # Right: rack at phi_2 = 0 and the path of contact, right and left flank.
    for shift in (-t, 0.0, t):
        pts = rack_in_fs_frame(rack_outline + np.array([shift, 0.0]), 0.0, t / 2, r2)
        ax_curve.plot(pts[:, 0], pts[:, 1], color=POSITION_COLOUR, lw=1.0)
    for seg in fs.flank:
        curve = meshing_curve(seg, np.linspace(seg.u_start, seg.u_end, 200))
        for sign in (1, -1):
            ax_curve.plot(sign * curve[:, 0], curve[:, 1], color=_colour(seg.name), lw=1.2, ls="--",
                          gid=f"meshing curve:{seg.name}")
    ax_curve.plot([], [], color="k", ls="--", lw=1.2, label="meshing curve (path of contact)")
    ax_curve.plot([0.0], [r2], "k*", ms=9, label="pitch point")
    half_angle = 1.2 * t / r2
    for ax in (ax_roll, ax_curve):
        _circle_arc(ax, r2, -half_angle, half_angle, f"pitch circle $r_2$ = {r2:.4g}", color="k", lw=0.8, ls="-.")
        _circle_arc(ax, fs.tip_radius, -half_angle, half_angle, f"tip circle $r_{{aR}}$ = {fs.tip_radius:.4f}",
                    color="0.4", lw=0.6, ls=":")
        ax.set_xlim(-0.95 * t, 0.95 * t)
        ax.set_ylim(fs.root_radius - 0.12, fs.tip_radius + 0.2)
        ax.set_aspect("equal")
        ax.set_xlabel("$x_2$ (mm)")
        ax.set_ylabel("$y_2$ (mm), from the FS centre")
    step = 2 * math.degrees(wide) / max(positions - 1, 1)
    ax_roll.set_title(f"rack rolling on $r_2$: $φ_2$ within ±{math.degrees(wide):.2f}° (3× the generating "
                      f"±{math.degrees(roll_max):.2f}°), {step:.2f}° apart", fontsize=10)
    ax_curve.set_title("meshing curve: contact points in the fixed frame")
    ax_roll.plot([], [], color=POSITION_COLOUR, lw=0.7, label=f"rack, {positions} positions")
    fig.legend(*_merged_handles(ax_roll, ax_curve), loc="outside lower center", fontsize=8, ncols=5)
    fig.suptitle("Fig. 4  The rack generates the FS tooth (Eq. 1): colours name the FS part and the rack "
                 "segment that makes it")
    return fig


# --------------------------------------------------------------------------------------- Fig. 5

def envelope_figure(ev, position_step_deg: float = 3.0) -> Figure:
    """Fig. 5: FS positions in the CS frame (Eq. 5), every envelope branch, and the CS profile.

    The CS profile is the outer boundary of the swept region (docs/readings.md, "CS profile"); branches
    inside it are the inside envelopes, cut away.
    """
    fs_tooth = tooth_frame_rows(fs_points(ev.fs), ev.fs.neutral_radius)
    fig = new_figure(12.0, 6.8)
    ax, ax_zoom = fig.subplots(1, 2, width_ratios=[1.25, 1])
    phis = np.radians(np.arange(-90.0, 90.0 + 1e-9, position_step_deg))
    for state in states_at(ev.motion, phis):
        placed = place_rows(fs_tooth, state)
        outline = chain_outline(placed)
        for a in (ax, ax_zoom):
            a.plot(outline[:, 0], outline[:, 1], color=POSITION_COLOUR, lw=0.5, gid="fs position")
    cs = cs_points(ev)
    for a in (ax, ax_zoom):
        # The CS under the branches, so one sees which branch forms it.
        for p, _n, _name in cs:
            a.plot(p[:, 0], p[:, 1], color=CS_COLOUR, lw=3.0, gid=f"cs:{_name}")
        for b in ev.branches:
            a.plot(b.point[:, 0], b.point[:, 1], color=_colour(b.source), lw=1.1, gid=f"branch:{b.source}")
            # The left flank at +phi is the right flank's mirror at -phi: it envelopes the left wall.
            a.plot(-b.point[:, 0], b.point[:, 1], color=_colour(b.source), lw=1.1, gid=f"branch mirrored:{b.source}")
    ax.plot([], [], color=POSITION_COLOUR, lw=0.8, label=f"FS tooth every {position_step_deg:g}° of φ")
    for source in dict.fromkeys(b.source for b in ev.branches):
        ax.plot([], [], color=_colour(source), lw=1.2, label=f"envelope of {source}")
    ax.plot([], [], color=CS_COLOUR, lw=3.0, label="CS profile (outer boundary)")
    d = ev.design.drive
    half = math.pi / d.circular_spline_teeth
    for a in (ax, ax_zoom):
        # r_aG across the space only: beyond the tip corners it would lie on the CS tip land.
        _circle_arc(a, d.cs_tip_radius, -ev.cs_tip_theta, ev.cs_tip_theta, "_nolegend_", color="0.4", lw=0.6, ls=":")
        _circle_arc(a, d.cs_pitch_radius, -2 * half, 2 * half, "_nolegend_", color="k", lw=0.6, ls="-.")
        a.set_xlabel("$x_g$ (mm)")
        a.set_ylabel("$y_g$ (mm), from the common centre")
        a.set_aspect("equal")
    r_root = float(ev.wall.radius(0.0))
    w = 1.6 * half * r_root
    ax.set_xlim(-w, w)
    ax.set_ylim(r_root - 1.45, r_root + 0.08)
    # Zoom on the CS addendum where the envelopes of the FS addendum and dedendum meet.
    zr = np.asarray(ev.gap.radius_range) if np.all(np.isfinite(ev.gap.radius_range)) else \
        np.array([d.cs_tip_radius, d.cs_pitch_radius])
    th = ev.wall.theta_at_radius(float(np.mean(zr))) if np.all(np.isfinite(zr)) else half
    cx, cy = np.mean(zr) * math.sin(th), np.mean(zr) * math.cos(th)
    span = 0.6 * max(zr[1] - zr[0], 0.1) + 0.05
    ax_zoom.set_xlim(cx - span, cx + span)
    ax_zoom.set_ylim(cy - span, cy + span)
    ax.text(0.0, d.cs_tip_radius, "$r_{aG}$", fontsize=8, ha="center", va="top", color="0.3", bbox=LABEL_BOX)
    ax.text(0.96 * w, d.cs_pitch_radius, f"pitch circle $r_G$ = {d.cs_pitch_radius:g}", fontsize=8, ha="right",
            va="bottom", bbox=LABEL_BOX)
    handles, labels = _merged_handles(ax)
    near = [(h, lab) for h, lab in zip(handles, labels) if any(k in lab for k in ("addendum", "dedendum", "tip corner", "CS profile", "FS tooth"))]
    ax_zoom.legend(*zip(*near), loc="lower left", fontsize=7, framealpha=0.9)
    fig.legend(*_merged_handles(ax), loc="outside lower center", fontsize=8, ncols=5)
    ax.set_title("FS tooth moving through the CS space, φ in [-90°, 90°]")
    ax_zoom.set_title("zoom on the CS addendum (right wall)")
    fig.suptitle("Fig. 5  The CS profile enveloped by the moving FS tooth (Eq. 5)")
    return fig


# --------------------------------------------------------------------------------------- Fig. 6

def double_envelope_figure(ev) -> Figure:
    """Fig. 6: E_A (envelope of the FS addendum) and E_D (of the FS dedendum) on the CS addendum.

    Left: both curves in the CS frame; right: their signed normal gap (um) against R, positive where
    E_A lies outside E_D (further into the CS material).
    """
    gap = ev.gap
    d = ev.design.drive
    fig = new_figure(12.0, 5.8)
    ax, ax_gap = fig.subplots(1, 2)
    if gap.theta.size == 0:
        for a in (ax, ax_gap):
            a.text(0.5, 0.5, "E_A and E_D do not both reach the CS addendum zone", ha="center",
                   transform=a.transAxes)
        fig.suptitle("Fig. 6  Double envelopes: none to compare")
        return fig
    s, c = np.sin(gap.theta), np.cos(gap.theta)
    ax.plot(gap.radius_a * s, gap.radius_a * c, color=PART_COLOURS["FS addendum"], lw=2.5,
            label="$E_A$: enveloped by the FS addendum", gid="E_A")
    ax.plot(gap.radius_d * s, gap.radius_d * c, color=PART_COLOURS["FS dedendum"], lw=1.2, ls="--",
            label="$E_D$: enveloped by the FS dedendum", gid="E_D")
    for p, _n, name in cs_points(ev):
        ax.plot(p[:, 0], p[:, 1], color=CS_COLOUR, lw=0.7, gid=f"cs:{name}")
    ax.plot([], [], color=CS_COLOUR, lw=0.7, label="CS profile")
    th = np.linspace(gap.theta.min() - 0.2 * np.ptp(gap.theta), gap.theta.max() + 0.2 * np.ptp(gap.theta), 50)
    for radius, name in ((d.cs_tip_radius, "$r_{aG}$"), (d.cs_pitch_radius, "$r_G$")):
        ax.plot(radius * np.sin(th), radius * np.cos(th), color="0.5", lw=0.6, ls=":")
        ax.text(radius * math.sin(th[-1]), radius * math.cos(th[-1]), f" {name}", fontsize=8, va="center",
                clip_on=True, bbox=LABEL_BOX)
    pad = 0.03
    ax.set_xlim(min(gap.radius_a.min() * s.min(), gap.radius_d.min() * s.min()) - pad,
                max(gap.radius_a.max() * s.max(), gap.radius_d.max() * s.max()) + pad)
    ax.set_ylim(gap.radius_range[0] - pad, gap.radius_range[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("$x_g$ (mm)")
    ax.set_ylabel("$y_g$ (mm)")
    ax.legend(loc="lower left", fontsize=8)
    ax.set_title("the two envelopes coincide to micrometres")
    R = 0.5 * (gap.radius_a + gap.radius_d)
    ax_gap.plot(R, gap.distance * UM, color="k", lw=1.5, gid="gap", label="$E_A - E_D$ (normal distance)")
    ax_gap.axhline(0.0, color="0.5", lw=0.8)
    ax_gap.fill_between(R, 0, gap.distance * UM, where=gap.distance > 0, color=PART_COLOURS["FS addendum"],
                        alpha=0.25, label="$E_A$ outside $E_D$")
    ax_gap.fill_between(R, 0, gap.distance * UM, where=gap.distance < 0, color=PART_COLOURS["FS dedendum"],
                        alpha=0.25, label="$E_D$ outside $E_A$")
    # The limits: E_A may lie outside E_D by the gap limit, E_D outside E_A by the containment
    # tolerance; beyond either the check fails, and that side is drawn as a violation.
    analysis = ev.design.analysis
    upper, lower = analysis.gap_limit_modules * d.module * UM, -analysis.containment_tolerance * UM
    ax_gap.axhline(upper, color="#ff7f0e", lw=1.0, ls="--", gid="gap limit",
                   label=f"gap limit {analysis.gap_limit_modules:g} m = {upper:.2f} µm")
    ax_gap.axhline(lower, color="#b22222", lw=1.0, ls="--", gid="containment limit",
                   label=f"containment tolerance {-lower:g} µm")
    over = gap.distance * UM
    ax_gap.fill_between(R, lower, over, where=over < lower, color="#b22222", alpha=0.6, gid="violation",
                        label="violation (check fails)")
    ax_gap.fill_between(R, upper, over, where=over > upper, color="#b22222", alpha=0.6)
    ax_gap.plot([gap.addendum_outside_radius], [gap.addendum_outside * UM], "v",
                color=PART_COLOURS["FS addendum"], label=f"max {gap.addendum_outside * UM:.3f} µm")
    ax_gap.plot([gap.dedendum_outside_radius], [-gap.dedendum_outside * UM], "^",
                color=PART_COLOURS["FS dedendum"], label=f"max {gap.dedendum_outside * UM:.3f} µm")
    ax_gap.axvline(d.cs_tip_radius, color="0.5", lw=0.6, ls=":")
    ax_gap.set_ylim(min(ax_gap.get_ylim()[0], 1.3 * lower), max(ax_gap.get_ylim()[1], 1.15 * upper))
    ax_gap.text(d.cs_tip_radius, ax_gap.get_ylim()[1], " $r_{aG}$", fontsize=8, va="top", bbox=LABEL_BOX)
    lines = ["ill-conditioned; with ±0.1 % of (out / in, µm):"]
    for key, g in ev.gap_sensitivity.items():
        lines.append(f"  {key}: {g['gap_addendum_outside_mm'] * UM:.3f} / {g['gap_dedendum_outside_mm'] * UM:.3f}")
    ax_gap.set_xlabel("R (mm), distance from the common centre")
    ax_gap.set_ylabel("signed gap (µm)")
    # Legend and sensitivity box below the panel, off the curve and its markers.
    ax_gap.legend(loc="upper left", bbox_to_anchor=(0.0, -0.16), fontsize=7, ncols=2, borderaxespad=0.0)
    ax.text(0.0, -0.16, "\n".join(lines), transform=ax.transAxes, fontsize=7, va="top", ha="left",
            bbox=dict(facecolor="white", edgecolor="0.7", alpha=0.9))
    ax_gap.set_title("signed gap along the CS addendum")
    fig.suptitle("Fig. 6  Double envelopes on the CS addendum: $E_A$ should contain $E_D$")
    return fig


# --------------------------------------------------------------------------------------- Fig. 7

def _tooth_numbers(ev):
    d = ev.design.drive
    quarter = d.flexspline_teeth // 4
    # Two teeth beyond each end of the quarter, so that every zoom has its neighbours.
    return np.arange(-2, quarter + 3), d.flexspline_teeth, d.circular_spline_teeth


def quarter_meshing_figure(ev, phi: float = 0.0, zoom_deg: tuple | None = None) -> Figure:
    """Fig. 7: a quarter of the deformed FS in mesh with the CS at wave-generator angle ``phi`` (rad).

    FS tooth k is at phi + 2 pi k / Z_R relative to CS space k, whose axis is turned by 2 pi k / Z_G.
    Top: the quarter unrolled (polar angle theta against R). Bottom: true-scale zooms at the FS teeth
    nearest ``zoom_deg`` (default: the major axis, inside the second contact zone, the meshing start).
    """
    ks, zr, zg = _tooth_numbers(ev)
    fs_tooth = tooth_frame_rows(fs_points(ev.fs), ev.fs.neutral_radius)
    cs = cs_points(ev)
    fs_phi = phi + 2 * math.pi * ks / zr
    placed = {k: place_rows(fs_tooth, state, 2 * math.pi * k / zg)
              for k, state in zip(ks, states_at(ev.motion, fs_phi))}
    cs_quarter = {k: turn_rows(cs, 2 * math.pi * k / zg) for k in range(-2, zg // 4 + 3)}
    if zoom_deg is None:
        start = ev.figures["meshing_start_deg"]
        intervals = ev.figures["contact_intervals_deg"]
        middle = 0.5 * sum(intervals[-1]) if len(intervals) > 1 else 0.5 * start
        zoom_deg = (0.0, middle, start) if np.isfinite(start) else (0.0, 30.0, 60.0)
    fig = new_figure(13.0, 7.5)
    grid = fig.add_gridspec(2, len(zoom_deg), height_ratios=[1, 0.9])
    ax = fig.add_subplot(grid[0, :])
    for k, rows in cs_quarter.items():
        for p, _n, name in rows:
            # Rasterised: 130 outlines at export resolution would make the SVG megabytes.
            ax.plot(np.degrees(np.arctan2(p[:, 0], p[:, 1])), np.hypot(p[:, 0], p[:, 1]), color=CS_COLOUR, lw=0.8,
                    gid=f"cs space {k}", rasterized=True)
    for k, rows in placed.items():
        outline = chain_outline(rows)
        ax.plot(np.degrees(np.arctan2(outline[:, 0], outline[:, 1])), np.hypot(outline[:, 0], outline[:, 1]),
                color=PART_COLOURS["FS addendum"], lw=0.8, gid=f"fs tooth {k}", rasterized=True)
    ax.plot([], [], color=CS_COLOUR, lw=0.8, label="CS")
    ax.plot([], [], color=PART_COLOURS["FS addendum"], lw=0.8, label="FS teeth")
    ax.set_xlim(-1.0, 91.0)
    d = ev.design.drive
    ax.set_ylim(ev.fs.root_radius - d.max_radial_deformation - 0.05, float(ev.wall.radius(0.0)) + 0.05)
    ax.set_xlabel("polar angle θ in the CS frame (deg), from the major axis at φ = 0")
    ax.set_ylabel("R (mm)")
    ax.legend(loc="lower left", fontsize=8)
    ax.set_title("the quarter unrolled (θ stretched): teeth engage fully at the major axis, leave it towards 90°")
    for j, target in enumerate(zoom_deg):
        axz = fig.add_subplot(grid[1, j])
        k0 = int(round(math.radians(target - math.degrees(phi)) * zr / (2 * math.pi)))
        k0 = int(np.clip(k0, ks.min() + 1, ks.max() - 1))
        view = -2 * math.pi * k0 / zg   # turn CS space k0 upright
        for k in range(k0 - 2, k0 + 3):
            if k in cs_quarter:
                for p, _n, name in turn_rows(cs_quarter[k], view):
                    axz.plot(p[:, 0], p[:, 1], color=CS_COLOUR, lw=1.2, gid=f"cs space {k}")
            if k in placed:
                for p, _n, name in turn_rows(placed[k], view):
                    axz.plot(p[:, 0], p[:, 1], color=_colour(name), lw=1.4, gid=f"fs tooth {k}:{name}")
        pitch = 2 * math.pi / zg * float(ev.wall.radius(0.0))
        rc = float(ev.wall.radius(0.0))
        axz.set_xlim(-1.3 * pitch, 1.3 * pitch)
        axz.set_ylim(rc - 1.25, rc + 0.05)
        axz.set_aspect("equal", adjustable="box")
        fs_angle = math.degrees(phi) + 360.0 * k0 / zr
        axz.set_title(f"FS tooth {k0}: φ = {fs_angle:.1f}°", fontsize=9)
        axz.set_xlabel("x (mm), CS space upright")
        if j == 0:
            axz.set_ylabel("y (mm)")
    fig.suptitle(f"Fig. 7  A quarter of the FS ({zr // 4 + 1} teeth) meshing with the CS at wave-generator "
                 f"angle φ = {math.degrees(phi):.1f}°, every tooth at its true place")
    return fig


# --------------------------------------------------------------------------------------- Fig. 8

def relative_position_figure(ev) -> Figure:
    """Fig. 8: one FS tooth and its CS space at phi = 0 and at the meshing start, with the clearance."""
    start = ev.meshing.meshing_start
    phis = [0.0] + ([start] if np.isfinite(start) else [])
    fs_tooth = tooth_frame_rows(fs_points(ev.fs), ev.fs.neutral_radius)
    cs = cs_points(ev)
    d = ev.design.drive
    fig = new_figure(12.0, 5.2)
    axes = np.atleast_1d(fig.subplots(1, len(phis)))
    r_root = float(ev.wall.radius(0.0))
    half = math.pi / d.circular_spline_teeth
    for ax, phi, state in zip(axes, phis, states_at(ev.motion, phis)):
        for k in (-1, 0, 1):   # the space and the CS teeth either side of it
            for p, _n, name in turn_rows(cs, 2 * k * half):
                ax.plot(p[:, 0], p[:, 1], color=CS_COLOUR, lw=2.4, gid=f"cs:{name}" if k == 0 else "cs neighbour")
        ax.plot([], [], color=CS_COLOUR, lw=2.4, label="CS")
        _plot_rows(ax, place_rows(fs_tooth, state), "fs", width=1.3)
        clearance = float(ev.tooth_clearance(phi)[0])
        _circle_arc(ax, d.cs_tip_radius, -2.2 * half, 2.2 * half, f"CS tip circle $r_{{aG}}$ = {d.cs_tip_radius:.4f}",
                    color="0.4", lw=0.6, ls=":")
        ax.set_xlim(-2.0 * half * r_root, 2.0 * half * r_root)
        ax.set_ylim(r_root - 1.2, r_root + 0.05)
        ax.set_aspect("equal")
        ax.set_xlabel("$x_g$ (mm)")
        ax.set_ylabel("$y_g$ (mm)")
        what = "major axis" if phi == 0.0 else "meshing start"
        ax.set_title(f"φ = {math.degrees(phi):.2f}° ({what}): clearance {abs(clearance) * UM:.2f} µm", fontsize=10)
    fig.legend(*_merged_handles(*axes), loc="outside lower center", fontsize=8, ncols=5)
    fig.suptitle("Fig. 8  One FS tooth (coloured by part) in its CS space (black)")
    return fig


# ------------------------------------------------------------------------------- beyond the paper

def clearance_figure(ev) -> Figure:
    """Clearance (backlash) of the right and left flank over the quarter wave, contact shaded."""
    mesh = ev.meshing
    tol = ev.design.analysis.near_contact_tolerance
    deg = np.degrees(mesh.phi)
    fig = new_figure(11.0, 7.0)
    ax_all, ax_zoom = fig.subplots(2, 1, sharex=True)
    for ax, scale, unit in ((ax_all, 1.0, "mm"), (ax_zoom, UM, "µm")):
        for a, b in mesh.contact_intervals:
            ax.axvspan(math.degrees(a), math.degrees(b), color="#ffd27f", alpha=0.45, lw=0)
        ax.plot(deg, mesh.clearance * scale, color="0.75", lw=4.0, label="tooth: smaller of the two", gid="clearance")
        ax.plot(deg, mesh.right.clearance * scale, color=PART_COLOURS["FS addendum"], lw=1.1,
                label="right flank (at +φ)", gid="clearance right")
        ax.plot(deg, mesh.left.clearance * scale, color=PART_COLOURS["FS dedendum"], lw=1.1,
                label="left flank (at -φ, mirrored)", gid="clearance left")
        ax.axhline(tol * scale, color="0.4", lw=0.8, ls="--", label=f"contact tolerance {tol * UM:g} µm")
        if np.isfinite(mesh.meshing_start):
            ax.axvline(math.degrees(mesh.meshing_start), color="k", lw=0.8, ls=":")
        ax.set_ylabel(f"clearance ({unit})")
    ax_zoom.set_ylim(-0.5 * tol * UM, 8 * tol * UM)
    ax_all.fill_between([], [], color="#ffd27f", alpha=0.45, label="contact intervals")
    if np.isfinite(mesh.meshing_start):
        ax_zoom.text(math.degrees(mesh.meshing_start), 7.5 * tol * UM,
                     f" meshing start {math.degrees(mesh.meshing_start):.2f}°", fontsize=8, va="top")
    ax_all.legend(loc="upper left", fontsize=8)
    ax_all.set_title(f"contact on {ev.figures['contact_percent']:.1f} % of the quarter wave; "
                     f"smallest clearance {mesh.min_clearance * UM:.4f} µm")
    ax_zoom.set_title("zoom near contact")
    ax_zoom.set_xlabel("wave-generator angle φ of the FS tooth (deg)")
    ax_zoom.set_xlim(0.0, 90.0)
    fig.suptitle("Clearance between the FS tooth and the CS along the quarter wave")
    return fig


def composition_figure(ev) -> Figure:
    """The CS profile coloured by the FS part that forms it, and the phi at which each point is formed."""
    cs = cs_points(ev)
    d = ev.design.drive
    fig = new_figure(12.0, 6.0)
    ax, ax_phi = fig.subplots(1, 2)
    _plot_rows(ax, cs, "cs", width=2.5)
    half = math.pi / d.circular_spline_teeth
    for radius, name in ((d.cs_tip_radius, "$r_{aG}$"), (d.cs_pitch_radius, "$r_G$")):
        _circle_arc(ax, radius, -half, half, "_nolegend_", color="0.5", lw=0.6, ls=":")
        ax.text(radius * math.sin(half), radius * math.cos(half), f" {name}", fontsize=8, va="center")
    ax.set_aspect("equal")
    ax.set_xlabel("$x_g$ (mm)")
    ax.set_ylabel("$y_g$ (mm)")
    ax.legend(loc="lower center", fontsize=8, title="formed by", title_fontsize=8)
    ax.set_title("one CS space, tooth axis to tooth axis")
    for p, _n, name in cs:
        if name == "CS tip land":
            continue
        theta = np.arctan2(p[:, 0], p[:, 1])
        right = theta >= 0
        ax_phi.plot(np.degrees(ev.wall.phi(theta[right])), np.hypot(p[right, 0], p[right, 1]), ".",
                    ms=2, color=_colour(name), gid=f"formed:{name}")
    ax_phi.axhline(d.cs_tip_radius, color="0.5", lw=0.6, ls=":")
    ax_phi.text(ax_phi.get_xlim()[1], d.cs_tip_radius, " $r_{aG}$", fontsize=8, va="bottom", ha="right")
    ax_phi.set_xlabel("φ at which the point of the right wall is formed (deg)")
    ax_phi.set_ylabel("R (mm)")
    ax_phi.set_title("where along the motion each CS point is made")
    fig.suptitle("Composition of the CS profile: which FS part forms which zone")
    return fig


def wave_generator_figure(ev) -> Figure:
    """The wave generator's w, v, normal rotation mu and curvature change against phi over one turn, in
    the design's kinematic reading, beside the cosine cam of the same w_0 (small-displacement form)."""
    from strainwave.drive.generators.cosine import CosineCam
    from strainwave.drive.kinematics import HarmonicMotion
    motion = ev.motion
    wg = motion.wave_generator
    step = ev.accuracy.contact_phi_step_deg
    phi = np.radians(np.arange(0.0, 360.0 + step / 2, step))
    shape = motion.wave(phi)
    w0, r = wg.max_radial_deformation, motion.neutral_radius
    cosine = None
    if wg.name != "cosine":
        cosine = HarmonicMotion(CosineCam(w0, r), r, motion.flexspline_teeth, motion.circular_spline_teeth).wave(phi)
    fig = new_figure(10.0, 9.0)
    axes = fig.subplots(4, 1, sharex=True)
    deg = np.degrees(phi)
    rows = (("w", shape.w, 1.0, "w (mm)\nradial", "#1f77b4"), ("v", shape.v, 1.0, "v (mm)\ntangential", "#2ca02c"),
            ("mu", shape.mu, 180 * 60 / math.pi, "μ (arcmin)\nnormal rotation", "#d62728"),
            ("dkappa", shape.curvature_change, r * r / w0, "$r^2 Δκ / w_0$\ncurvature change", "#9467bd"))
    for ax, (gid, values, scale, label, colour) in zip(axes, rows):
        ax.plot(deg, values * scale, color=colour, gid=gid, label=wg.name)
        if cosine is not None:
            ax.plot(deg, getattr(cosine, {"dkappa": "curvature_change"}.get(gid, gid)) * scale, color="0.5",
                    lw=0.8, ls=":", label="cosine cam of the same $w_0$")
        ax.set_ylabel(label)
        ax.axhline(0.0, color="0.6", lw=0.6)
        for x in range(0, 361, 90):
            ax.axvline(x, color="0.85", lw=0.6)
        if wg.name == "four-force":
            for x in wg.curve_breaks:
                ax.axvline(math.degrees(x), color="#ff7f0e", lw=0.8, ls="--")
    if wg.name == "four-force":
        axes[0].plot([], [], color="#ff7f0e", lw=0.8, ls="--", label=f"forces at ±β = {math.degrees(wg.beta):.4g}°")
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("φ (deg), from the major axis")
    axes[-1].set_xlim(0.0, 360.0)
    reading = ("exact reading (arc length on the exact curve)" if motion.kinematics == "exact" else
               "exact deformed normal" if motion.exact_normal else "paper's reading, μ = -(dw/dφ)/r")
    fig.suptitle(f"Wave generator: {wg.description()}, $w_0$ = {w0:g} mm, r = {r:g} mm ({reading})")
    return fig


#: Every figure in report order: (file stem, function of the evaluation).
def _deviation_view(ev) -> Figure:
    """The exaggerated-deviation view (:mod:`strainwave.outputs.deviation_figure`, which draws with this module)."""
    from strainwave.outputs.deviation_figure import deviation_figure
    return deviation_figure(ev)


FIGURES = (
    ("fig1_rack", rack_figure),
    ("fig4_generation", generation_figure),
    ("fig5_envelopes", envelope_figure),
    ("fig6_double_envelopes", double_envelope_figure),
    ("fig7_quarter_meshing", quarter_meshing_figure),
    ("fig8_relative_position", relative_position_figure),
    ("clearance", clearance_figure),
    ("cs_composition", composition_figure),
    ("deviations", _deviation_view),
    ("wave_generator", wave_generator_figure),
)

#: Figures that draw the generating rack: a tooth given directly (no rack) has none.
RACK_FIGURES = ("fig1_rack", "fig4_generation")


def figures_for(has_rack: bool) -> tuple:
    """The (name, function) pairs of FIGURES that apply: the rack's only where a rack generates the FS."""
    return tuple((name, f) for name, f in FIGURES if has_rack or name not in RACK_FIGURES)
