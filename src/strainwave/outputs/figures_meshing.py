"""Fig. 7, Fig. 8, the clearance and the wave generator: the deformed FS in mesh (every tooth in its
CS space), one tooth at phi = 0 and at the meshing start, the clearance of both flanks along phi,
and w, v, mu and the curvature change of the wave generator (Eq. 2-4 or the exact curve)."""

from __future__ import annotations

import math
import textwrap

import numpy as np
from matplotlib.figure import Figure

from strainwave.outputs.exports_csv import cs_points, fs_points
from strainwave.outputs.figure_common import (CS_COLOUR, FS_OUTLINE_COLOUR, LABEL_BOX, PART_COLOURS, UM, chain_outline,
                                              circle_arc, merged_handles, new_figure, part_colour, place_rows,
                                              plot_rows, states_at, tooth_frame_rows, turn_rows)
from strainwave.text import fixed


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
    cs_name = ev.design.drive.mating_spline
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
        why = ("major axis", f"in contact {intervals[-1][0]:.1f}-{intervals[-1][1]:.1f}°" if len(intervals) > 1
               else "half way to the meshing start", f"meshing start {start:.2f}°") if np.isfinite(start) else ("", "", "")
    else:
        why = ("",) * len(zoom_deg)
    fig = new_figure(13.0, 8.0)
    grid = fig.add_gridspec(2, len(zoom_deg), height_ratios=[1, 1.05])
    ax = fig.add_subplot(grid[0, :])
    for k, rows in cs_quarter.items():
        for p, _n, name in rows:
            # Rasterised: 130 outlines at export resolution would make the SVG megabytes.
            ax.plot(np.degrees(np.arctan2(p[:, 0], p[:, 1])), np.hypot(p[:, 0], p[:, 1]), color=CS_COLOUR, lw=0.8,
                    gid=f"cs space {k}", rasterized=True)
    for k, rows in placed.items():
        outline = chain_outline(rows)
        ax.plot(np.degrees(np.arctan2(outline[:, 0], outline[:, 1])), np.hypot(outline[:, 0], outline[:, 1]),
                color=FS_OUTLINE_COLOUR, lw=0.8, gid=f"fs tooth {k}", rasterized=True)
    ax.plot([], [], color=CS_COLOUR, lw=0.8, label=cs_name)
    ax.plot([], [], color=FS_OUTLINE_COLOUR, lw=0.8, label="FS teeth (whole outline)")
    ax.set_xlim(-1.0, 91.0)
    d = ev.design.drive
    ax.set_ylim(ev.fs.root_radius - d.max_radial_deformation - 0.05, float(ev.wall.radius(0.0)) + 0.05)
    ax.set_xlabel(f"polar angle θ in the {cs_name} frame (deg), from the major axis at φ = 0")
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
                    axz.plot(p[:, 0], p[:, 1], color=part_colour(name), lw=1.4, gid=f"fs tooth {k}:{name}")
        pitch = 2 * math.pi / zg * float(ev.wall.radius(0.0))
        rc = float(ev.wall.radius(0.0))
        axz.set_xlim(-1.3 * pitch, 1.3 * pitch)
        # Below the FS roots (rc - 1.25 at most) room for the panel's legend.
        axz.set_ylim(rc - 1.72, rc + 0.05)
        axz.set_aspect("equal", adjustable="box")
        axz.plot([], [], color=CS_COLOUR, lw=1.2, label=cs_name)
        for name in dict.fromkeys(name for _p, _n, name in placed[k0]):
            axz.plot([], [], color=part_colour(name), lw=1.4, label=name)
        axz.legend(loc="lower center", fontsize=7, ncols=3, handlelength=1.2, columnspacing=0.8, borderpad=0.3,
                   framealpha=0.9)
        fs_angle = math.degrees(phi) + 360.0 * k0 / zr
        reason = f" ({why[j]})" if why[j] else ""
        axz.set_title(f"FS tooth {k0} at φ = {fs_angle:.1f}°{reason}", fontsize=9)
        axz.set_xlabel(f"x (mm), {cs_name} space upright")
        if j == 0:
            axz.set_ylabel("y (mm)")
    fig.suptitle(f"Fig. 7  A quarter of the FS ({zr // 4 + 1} teeth) meshing with the {cs_name} at wave-generator "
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
    cs_name = d.mating_spline
    fig = new_figure(12.0, 5.2)
    axes = np.atleast_1d(fig.subplots(1, len(phis)))
    r_root = float(ev.wall.radius(0.0))
    half = math.pi / d.circular_spline_teeth
    for ax, phi, state in zip(axes, phis, states_at(ev.motion, phis)):
        for k in (-1, 0, 1):   # the space and the CS teeth either side of it
            for p, _n, name in turn_rows(cs, 2 * k * half):
                ax.plot(p[:, 0], p[:, 1], color=CS_COLOUR, lw=2.4, gid=f"cs:{name}" if k == 0 else "cs neighbour")
        ax.plot([], [], color=CS_COLOUR, lw=2.4, label=cs_name)
        plot_rows(ax, place_rows(fs_tooth, state), "fs", width=1.3)
        clearance = float(ev.tooth_clearance(phi)[0])
        circle_arc(ax, d.cs_tip_radius, -2.2 * half, 2.2 * half, f"{cs_name} tip circle $r_{{aG}}$ = {d.cs_tip_radius:.4f}",
                    color="0.4", lw=0.6, ls=":")
        ax.set_xlim(-2.0 * half * r_root, 2.0 * half * r_root)
        ax.set_ylim(r_root - 1.2, r_root + 0.05)
        ax.set_aspect("equal")
        ax.set_xlabel("$x_g$ (mm)")
        ax.set_ylabel("$y_g$ (mm)")
        what = "major axis" if phi == 0.0 else "meshing start"
        ax.set_title(f"φ = {math.degrees(phi):.2f}° ({what}): clearance {abs(clearance) * UM:.2f} µm", fontsize=10)
    fig.legend(*merged_handles(*axes), loc="outside lower center", fontsize=8, ncols=5)
    fig.suptitle(f"Fig. 8  One FS tooth (coloured by part) in its {cs_name} space (black)")
    return fig


# ------------------------------------------------------------------------------- beyond the paper

def clearance_figure(ev) -> Figure:
    """Clearance (backlash) of the right and left flank over the quarter wave, contact shaded: the
    nearest-point distance between the FS outline and the CS (exact everywhere, not the first-order
    estimate the near-contact figures use, which agrees with it near contact)."""
    mesh = ev.meshing
    right, left = ev.nearest_clearance()
    tol = ev.design.analysis.near_contact_tolerance
    deg = np.degrees(mesh.phi)
    fig = new_figure(11.0, 7.0)
    ax_all, ax_zoom = fig.subplots(2, 1, sharex=True)
    for ax, scale, unit in ((ax_all, 1.0, "mm"), (ax_zoom, UM, "µm")):
        for a, b in mesh.contact_intervals:
            ax.axvspan(math.degrees(a), math.degrees(b), color="#ffd27f", alpha=0.45, lw=0)
        ax.plot(deg, np.minimum(right, left) * scale, color="0.75", lw=4.0, label="tooth: smaller of the two",
                gid="clearance")
        ax.plot(deg, right * scale, color=PART_COLOURS["FS addendum"], lw=1.1,
                label="right flank (at +φ)", gid="clearance right")
        ax.plot(deg, left * scale, color=PART_COLOURS["FS dedendum"], lw=1.1,
                label="left flank (at -φ, mirrored)", gid="clearance left")
        ax.axhline(tol * scale, color="0.4", lw=0.8, ls="--",
                   label=f"near-contact band {tol * UM:g} µm (backlash view; no check uses it)")
        if np.isfinite(mesh.meshing_start):
            ax.axvline(math.degrees(mesh.meshing_start), color="k", lw=0.8, ls=":")
        ax.set_ylabel(f"clearance, nearest point ({unit})")
    ax_zoom.set_ylim(-0.5 * tol * UM, 8 * tol * UM)
    for ax in (ax_all, ax_zoom):
        ax.fill_between([], [], color="#ffd27f", alpha=0.45, label="conjugate contact (on the envelope)")
    if np.isfinite(mesh.meshing_start):
        ax_zoom.text(math.degrees(mesh.meshing_start), 7.5 * tol * UM,
                     f" meshing start {math.degrees(mesh.meshing_start):.2f}°", fontsize=8, va="top", bbox=LABEL_BOX)
    ax_all.legend(loc="upper left", fontsize=8)
    ax_zoom.legend(loc="center right", fontsize=7, framealpha=0.9)
    ax_all.set_title(f"contact on {ev.figures['contact_percent']:.1f} % of the quarter wave; "
                     f"smallest clearance {fixed(mesh.min_clearance * UM, 4)} µm")
    ax_zoom.set_title("zoom near contact")
    ax_zoom.set_xlabel("wave-generator angle φ of the FS tooth (deg)")
    ax_zoom.set_xlim(0.0, 90.0)
    fig.suptitle(f"Clearance between the FS tooth and the {ev.design.drive.mating_spline} "
                 "along the quarter wave")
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
    reading = ("exact reading: arc length on the exact curve" if motion.kinematics == "exact" else
               "exact deformed normal" if motion.exact_normal else "paper's reading, μ = -(dw/dφ)/r")
    # Two lines, the description wrapped: on one line the longer descriptions ran off both edges.
    fig.suptitle(textwrap.fill(f"Wave generator: {wg.description()}", 90)
                 + f"\n$w_0$ = {w0:g} mm, r = {r:g} mm; {reading}")
    return fig
