"""Fig. 5, Fig. 6 and the CS composition: FS positions in the CS frame with every envelope branch
(Eq. 5) and the CS profile, the double envelopes E_A / E_D and their signed gap, and which FS part
forms which stretch of the CS profile."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from strainwave.outputs.exports_csv import cs_points, fs_points
from strainwave.outputs.figure_common import (CS_COLOUR, LABEL_BOX, PART_COLOURS, POSITION_COLOUR, UM, chain_outline,
                                              change_label, circle_arc, merged_handles, new_figure, part_colour,
                                              place_rows, plot_rows, states_at, tooth_frame_rows)


# --------------------------------------------------------------------------------------- Fig. 5

def envelope_figure(ev, position_step_deg: float = 3.0) -> Figure:
    """Fig. 5: FS positions in the CS frame (Eq. 5), every envelope branch, and the CS profile.

    The CS profile is the outer boundary of the swept region (docs/readings.md, "CS profile"); branches
    inside it are the inside envelopes, cut away.
    """
    cs_name = ev.design.drive.mating_spline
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
            a.plot(b.point[:, 0], b.point[:, 1], color=part_colour(b.source), lw=1.1, gid=f"branch:{b.source}")
            # The left flank at +phi is the right flank's mirror at -phi: it envelopes the left wall.
            a.plot(-b.point[:, 0], b.point[:, 1], color=part_colour(b.source), lw=1.1, gid=f"branch mirrored:{b.source}")
    ax.plot([], [], color=POSITION_COLOUR, lw=0.8, label=f"FS tooth every {position_step_deg:g}° of φ")
    for source in dict.fromkeys(b.source for b in ev.branches):
        ax.plot([], [], color=part_colour(source), lw=1.2, label=f"envelope of {source}")
    ax.plot([], [], color=CS_COLOUR, lw=3.0, label=f"{cs_name} profile (outer boundary)")
    d = ev.design.drive
    half = math.pi / d.circular_spline_teeth
    for a in (ax, ax_zoom):
        # r_aG across the space only: beyond the tip corners it would lie on the CS tip land.
        circle_arc(a, d.cs_tip_radius, -ev.cs_tip_theta, ev.cs_tip_theta, "_nolegend_", color="0.4", lw=0.6, ls=":")
        circle_arc(a, d.cs_pitch_radius, -2 * half, 2 * half, "_nolegend_", color="k", lw=0.6, ls="-.")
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
    # The gap zone may reach below the CS tip circle (E_D there lies in the space): zoom where the wall is.
    r_zoom = min(max(float(np.mean(zr)), d.cs_tip_radius), r_root)
    th = ev.wall.theta_at_radius(r_zoom) if np.all(np.isfinite(zr)) else half
    cx, cy = r_zoom * math.sin(th), r_zoom * math.cos(th)
    span = 0.6 * max(zr[1] - zr[0], 0.1) + 0.05
    ax_zoom.set_xlim(cx - span, cx + span)
    ax_zoom.set_ylim(cy - span, cy + span)
    ax.text(0.0, d.cs_tip_radius, f"{cs_name} tip circle $r_{{aG}}$ = {d.cs_tip_radius:.4f}", fontsize=8, ha="center",
            va="top", color="0.2", bbox=LABEL_BOX)
    ax.text(0.96 * w, d.cs_pitch_radius, f"pitch circle $r_G$ = {d.cs_pitch_radius:g}", fontsize=8, ha="right",
            va="bottom", bbox=LABEL_BOX)
    handles, labels = merged_handles(ax)
    (x0, x1), (y0, y1) = ax_zoom.get_xlim(), ax_zoom.get_ylim()
    in_zoom = {b.source for b in ev.branches
               if np.any((b.point[:, 0] > x0) & (b.point[:, 0] < x1) & (b.point[:, 1] > y0) & (b.point[:, 1] < y1))}
    near = [(h, lab) for h, lab in zip(handles, labels)
            if lab.removeprefix("envelope of ") in in_zoom or lab.startswith((f"{cs_name} profile", "FS tooth"))]
    tip_circle, = ax_zoom.plot([], [], color="0.4", lw=0.6, ls=":")
    near.append((tip_circle, f"{cs_name} tip circle $r_{{aG}}$ = {d.cs_tip_radius:.4f}"))
    ax_zoom.legend(*zip(*near), loc="lower left", fontsize=7, framealpha=0.9)
    fig.legend(*merged_handles(ax), loc="outside lower center", fontsize=8, ncols=5)
    ax.set_title(f"FS tooth moving through the {cs_name} space, φ in [-90°, 90°]")
    ax_zoom.set_title(f"zoom on the {cs_name} addendum (right wall)")
    fig.suptitle(f"Fig. 5  The {cs_name} profile enveloped by the moving FS tooth (Eq. 5)")
    return fig


# --------------------------------------------------------------------------------------- Fig. 6

def double_envelope_figure(ev) -> Figure:
    """Fig. 6: E_A (envelope of the FS addendum) and E_D (of the FS dedendum) on the CS addendum.

    Left: both curves in the CS frame; right: their signed normal gap (um) against R, positive where
    E_A lies outside E_D (further into the CS material).
    """
    gap = ev.gap
    d = ev.design.drive
    cs_name = d.mating_spline
    fig = new_figure(12.0, 5.8)
    checks = {c.id: c for c in ev.checks}
    judged = all(checks[k].applicable for k in ("ea_contains_ed", "double_envelope_gap") if k in checks)
    if gap.theta.size == 0:
        why = (f"E_A and E_D do not both reach the {cs_name} addendum zone" if judged else
               checks["ea_contains_ed"].note.removeprefix("not applicable: "))
        why = why[:1].upper() + why[1:]
        ax = fig.add_subplot()
        ax.set_axis_off()
        ax.text(0.5, 0.5, why, ha="center", va="center", wrap=True, transform=ax.transAxes)
        fig.suptitle("Fig. 6  Double envelopes: none to compare")
        return fig
    ax, ax_gap = fig.subplots(1, 2)
    s, c = np.sin(gap.theta), np.cos(gap.theta)
    ax.plot(gap.radius_a * s, gap.radius_a * c, color=PART_COLOURS["FS addendum"], lw=2.5,
            label="$E_A$: enveloped by the FS addendum", gid="E_A")
    ax.plot(gap.radius_d * s, gap.radius_d * c, color=PART_COLOURS["FS dedendum"], lw=1.2, ls="--",
            label="$E_D$: enveloped by the FS dedendum", gid="E_D")
    for p, _n, name in cs_points(ev):
        ax.plot(p[:, 0], p[:, 1], color=CS_COLOUR, lw=0.7, gid=f"cs:{name}")
    ax.plot([], [], color=CS_COLOUR, lw=0.7, label=f"{cs_name} profile")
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
    apart = max(gap.addendum_outside, gap.dedendum_outside) * UM
    ax.set_title(f"$E_A$ and $E_D$ within {apart:.3g} µm (nearest points)")
    R = 0.5 * (gap.radius_a + gap.radius_d)
    # The curve is the first-order distance along each ray; the markers are the exact nearest-point
    # extremes the figures and checks report, which may stand off the curve where the envelopes are
    # steep (near r_G, by a few tenths of a micrometre on the example).
    ax_gap.plot(R, gap.distance * UM, color="k", lw=1.5, gid="gap",
                label="$E_A - E_D$ along the rays (first order)")
    ax_gap.axhline(0.0, color="0.5", lw=0.8)
    ax_gap.fill_between(R, 0, gap.distance * UM, where=gap.distance > 0, color=PART_COLOURS["FS addendum"],
                        alpha=0.25, label="$E_A$ outside $E_D$")
    ax_gap.fill_between(R, 0, gap.distance * UM, where=gap.distance < 0, color=PART_COLOURS["FS dedendum"],
                        alpha=0.25, label="$E_D$ outside $E_A$")
    # The limits: E_A may lie outside E_D by the gap limit, E_D outside E_A by the containment
    # tolerance; beyond either the check fails, and that side is drawn as a violation. A family whose
    # checks do not judge the double envelopes (n/a) shows the gap without limits.
    analysis = ev.design.analysis
    upper, lower = analysis.gap_limit_modules * d.module * UM, -analysis.containment_tolerance * UM
    if judged:
        ax_gap.axhline(upper, color="#ff7f0e", lw=1.0, ls="--", gid="gap limit",
                       label=f"gap limit {analysis.gap_limit_modules:g} m_n = {upper:.2f} µm ($E_A$ + tip corner)")
        ax_gap.axhline(lower, color="#b22222", lw=1.0, ls="--", gid="containment limit",
                       label=f"containment tolerance {-lower:g} µm")
        over = gap.distance * UM
        ax_gap.fill_between(R, lower, over, where=over < lower, color="#b22222", alpha=0.6, gid="violation",
                            label="violation (check fails)")
        ax_gap.fill_between(R, upper, over, where=over > upper, color="#b22222", alpha=0.6)
    ax_gap.plot([gap.addendum_outside_radius], [gap.addendum_outside * UM], "v",
                color=PART_COLOURS["FS addendum"], label=f"$E_A$ outside $E_D$: exact largest {gap.addendum_outside * UM:.3f} µm")
    corner = ev.figures["gap_addendum_outside_with_tip_corner_mm"]
    if math.isfinite(corner) and corner > gap.addendum_outside:
        ax_gap.plot([ev.figures["gap_addendum_outside_with_tip_corner_radius_mm"]], [corner * UM], "v", mfc="none",
                    color=PART_COLOURS["FS addendum"], gid="corner extreme",
                    label=f"$E_A$ + tip corner outside $E_D$: {corner * UM:.3f} µm (gap check)")
    ax_gap.plot([gap.dedendum_outside_radius], [-gap.dedendum_outside * UM], "^",
                color=PART_COLOURS["FS dedendum"], label=f"$E_D$ outside $E_A$: exact largest {gap.dedendum_outside * UM:.3f} µm")
    ax_gap.axvline(d.cs_tip_radius, color="0.5", lw=0.6, ls=":")
    if judged:
        ax_gap.set_ylim(min(ax_gap.get_ylim()[0], 1.3 * lower), max(ax_gap.get_ylim()[1], 1.15 * upper))
    ax_gap.text(d.cs_tip_radius, ax_gap.get_ylim()[1], " $r_{aG}$", fontsize=8, va="top", bbox=LABEL_BOX)
    lines = [sensitivity_heading(gap, ev.gap_sensitivity)]
    for key, g in ev.gap_sensitivity.items():
        lines.append(f"  {change_label(key)}: {g['gap_addendum_outside_mm'] * UM:.3f} / {g['gap_dedendum_outside_mm'] * UM:.3f}")
    ax_gap.set_xlabel("R (mm), distance from the common centre")
    ax_gap.set_ylabel("signed gap (µm)")
    # Legend and sensitivity box below the panel, off the curve and its markers.
    ax_gap.legend(loc="upper left", bbox_to_anchor=(0.0, -0.16), fontsize=7, ncols=2, borderaxespad=0.0)
    ax.text(0.0, -0.16, "\n".join(lines), transform=ax.transAxes, fontsize=7, va="top", ha="left",
            bbox=dict(facecolor="white", edgecolor="0.7", alpha=0.9))
    ax_gap.set_title(f"signed gap along the {cs_name} addendum" + ("" if judged else " (n/a: not judged)"))
    fig.suptitle(f"Fig. 6  Double envelopes on the {cs_name} addendum" + (": $E_A$ should contain $E_D$" if judged else ""))
    return fig


#: A ±0.1 % change of r or w_0 that moves a gap by more than this share of its size (or of 0.1 um,
#: for a gap near zero) makes the gap ill-conditioned: its micrometres are not a property of the design.
ILL_CONDITIONED_SHARE = 0.25


def sensitivity_heading(gap, sensitivity: dict) -> str:
    """The heading of Fig. 6's sensitivity box: whether the ±0.1 % runs move the gaps by more than
    :data:`ILL_CONDITIONED_SHARE` of their size (the paper's example: 0.57 um to 0.3-1.2 um), or not
    (a gap of 43 um moved by under 1 um). A run that finds no gap where the design has one (NaN: E_A or
    E_D no longer reaches the addendum zone) is the worst case, ill-conditioned, not a run that moved
    nothing."""
    if not sensitivity:
        return "no sensitivity runs (out / in, µm)"
    moved = 0.0
    for nominal, key in ((gap.addendum_outside, "gap_addendum_outside_mm"), (gap.dedendum_outside, "gap_dedendum_outside_mm")):
        if not math.isfinite(nominal):
            continue                    # no gap of this kind to move
        runs = [g[key] for g in sensitivity.values()]
        if not all(math.isfinite(v) for v in runs):
            return "ill-conditioned (a ±0.1 % run finds no gap); with ±0.1 % of (out / in, µm):"
        scale = max(abs(nominal), 1e-4)
        moved = max(moved, max(abs(v - nominal) / scale for v in runs))
    state = "ill-conditioned" if moved > ILL_CONDITIONED_SHARE else "well-conditioned"
    return f"{state} (moved by up to {100 * moved:.0f} %); with ±0.1 % of (out / in, µm):"



def composition_figure(ev) -> Figure:
    """The CS profile coloured by the FS part that forms it, and the phi at which each point is formed."""
    cs = cs_points(ev)
    d = ev.design.drive
    cs_name = d.mating_spline
    fig = new_figure(12.0, 6.0)
    ax, ax_phi = fig.subplots(1, 2)
    plot_rows(ax, cs, "cs", width=2.5)
    half = math.pi / d.circular_spline_teeth
    for radius, name in ((d.cs_tip_radius, "$r_{aG}$"), (d.cs_pitch_radius, "$r_G$")):
        circle_arc(ax, radius, -half, half, "_nolegend_", color="0.5", lw=0.6, ls=":")
        # Labels on the space's axis, where no profile runs (r_aG's below its circle).
        ax.text(0.0, radius, f"{name} = {radius:.4f}", fontsize=8, ha="center", bbox=LABEL_BOX,
                va="top" if radius == d.cs_tip_radius else "bottom")
    ax.set_aspect("equal")
    ax.set_xlabel("$x_g$ (mm)")
    ax.set_ylabel("$y_g$ (mm)")
    ax.legend(loc="upper left", fontsize=8, title="formed by", title_fontsize=8)
    ax.set_title(f"one {cs_name} space, tooth axis to tooth axis")
    for p, _n, name in cs:
        if name == f"{cs_name} tip land":
            continue
        theta = np.arctan2(p[:, 0], p[:, 1])
        right = theta >= 0
        ax_phi.plot(np.degrees(ev.wall.phi(theta[right])), np.hypot(p[right, 0], p[right, 1]), ".",
                    ms=2, color=part_colour(name), gid=f"formed:{name}")
    for radius, name in ((d.cs_tip_radius, "$r_{aG}$"), (d.cs_pitch_radius, "$r_G$")):
        ax_phi.axhline(radius, color="0.5", lw=0.6, ls=":")
        ax_phi.text(ax_phi.get_xlim()[1], radius, f"{name} = {radius:.4f}", fontsize=8, ha="right", bbox=LABEL_BOX,
                    va="top" if radius == d.cs_tip_radius else "bottom")
    ax_phi.set_xlabel("φ at which the point of the right wall is formed (deg)")
    ax_phi.set_ylabel("R (mm)")
    ax_phi.set_title(f"where along the motion each {cs_name} point is made")
    fig.suptitle(f"Composition of the {cs_name} profile: which FS part forms which zone")
    return fig
