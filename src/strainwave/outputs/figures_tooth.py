"""Fig. 1 and Fig. 4: the basic rack in frame K, and the rack generating the FS tooth (Eq. 1) with its
meshing curve, the FS parts coloured by the rack segment that generates them."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from strainwave.geometry.curves import rotate
from strainwave.geometry.generation import FS_PART
from strainwave.outputs.exports_csv import fs_points, rack_points
from strainwave.outputs.figure_common import (DISPLAY_NAMES, LABEL_BOX, POSITION_COLOUR, chain_outline, circle_arc,
                                              merged_handles, new_figure, part_colour, plot_rows)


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
    plot_rows(ax, rows[half:] + rows[:half], "rack",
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
        colour = part_colour(seg.name)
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
        plot_rows(ax, fs_rows, "fs", width=2.2, labels=made_by)
    # Right: rack at phi_2 = 0 and the path of contact, right and left flank.
    for shift in (-t, 0.0, t):
        pts = rack_in_fs_frame(rack_outline + np.array([shift, 0.0]), 0.0, t / 2, r2)
        ax_curve.plot(pts[:, 0], pts[:, 1], color=POSITION_COLOUR, lw=1.0)
    for seg in fs.flank:
        curve = meshing_curve(seg, np.linspace(seg.u_start, seg.u_end, 200))
        for sign in (1, -1):
            ax_curve.plot(sign * curve[:, 0], curve[:, 1], color=part_colour(seg.name), lw=1.2, ls="--",
                          gid=f"meshing curve:{seg.name}")
    ax_curve.plot([], [], color="k", ls="--", lw=1.2, label="meshing curve (path of contact)")
    ax_curve.plot([0.0], [r2], "k*", ms=9, label="pitch point")
    half_angle = 1.2 * t / r2
    for ax in (ax_roll, ax_curve):
        circle_arc(ax, r2, -half_angle, half_angle, f"pitch circle $r_2$ = {r2:.4g}", color="k", lw=0.8, ls="-.")
        circle_arc(ax, fs.tip_radius, -half_angle, half_angle, f"tip circle $r_{{aR}}$ = {fs.tip_radius:.4f}",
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
    fig.legend(*merged_handles(ax_roll, ax_curve), loc="outside lower center", fontsize=8, ncols=5)
    fig.suptitle("Fig. 4  The rack generates the FS tooth (Eq. 1): colours name the FS part and the rack "
                 "segment that makes it")
    return fig
