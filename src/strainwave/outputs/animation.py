"""Animation of the meshing over one turn of the wave generator (GIF, or MP4 where ffmpeg is found).

The CS is held still, as in a drive with the CS fixed to the housing. FS tooth k (k = -K..K around
tooth 0) is at wave-generator angle phi_k = psi + 2 pi k / Z_R against CS space k, whose axis is turned
by 2 pi k / Z_G (the placing of Fig. 7, :func:`strainwave.outputs.figures_meshing.quarter_meshing_figure`). Over one turn
psi = 0..360 deg the major axis passes the window at space 0 twice (psi = 0 and 180 deg, the two waves),
and the FS drifts by Z_G - Z_R CS pitches against the CS, so the teeth drawn are those of the window
widened by that drift on both sides: every FS tooth in view is drawn in every frame. The left panel
shows where the wave generator stands (its deformation exaggerated), the right panel zooms on the teeth
around space 0, the major-axis region.
"""

from __future__ import annotations

import math
import shutil
import sys
from pathlib import Path

import numpy as np
from matplotlib.animation import FFMpegWriter, PillowWriter

from strainwave.outputs.exports_csv import cs_points, fs_points
from strainwave.outputs.figure_common import (CS_COLOUR, FS_OUTLINE_COLOUR, LABEL_BOX, chain_outline, new_figure,
                                              place_rows, states_at, tooth_frame_rows, turn_rows)

#: Frames over one turn: 4 deg steps keep a GIF of the example near a megabyte.
DEFAULT_FRAMES = 90


def writer_for(path: Path, fps: int):
    """PillowWriter for .gif; FFMpegWriter for .mp4, which needs ffmpeg on PATH."""
    if path.suffix.lower() == ".mp4":
        if shutil.which("ffmpeg") is None:
            raise RuntimeError("writing MP4 needs ffmpeg on PATH; write a .gif instead")
        return FFMpegWriter(fps=fps)
    return PillowWriter(fps=fps)


def default_suffix() -> str:
    """'.mp4' when ffmpeg is on PATH, else '.gif'."""
    return ".mp4" if shutil.which("ffmpeg") else ".gif"


def drawn_teeth(ev, neighbours: int) -> np.ndarray:
    """The FS teeth k drawn in every frame: the window's 2 ``neighbours`` + 1 teeth widened on both
    sides by the Z_G - Z_R pitches the FS drifts over a turn (and one more for the teeth half in view)."""
    drift = ev.design.drive.circular_spline_teeth - ev.design.drive.flexspline_teeth
    return np.arange(-neighbours - drift - 1, neighbours + drift + 2)


def fs_outlines(ev, psi: float, teeth, fs_tooth) -> list[np.ndarray]:
    """Outlines (CS frame, mm) of the FS ``teeth`` k at wave-generator turn ``psi`` (rad)."""
    d = ev.design.drive
    phi_k = psi + 2 * math.pi * np.asarray(teeth) / d.flexspline_teeth
    return [chain_outline(place_rows(fs_tooth, state, 2 * math.pi * k / d.circular_spline_teeth))
            for k, state in zip(teeth, states_at(ev.motion, phi_k))]


def meshing_animation(ev, path: Path, frames: int = DEFAULT_FRAMES, neighbours: int = 3, fps: int = 15,
                      dpi: int = 80, progress=None) -> Path:
    """Write the animation of ``ev`` to ``path`` (.gif or .mp4) and return the path.

    ``neighbours`` FS teeth and CS spaces either side of space 0 are drawn; ``progress(i, n)`` is called
    after each frame.
    """
    d = ev.design.drive
    zg = d.circular_spline_teeth
    fs_tooth = tooth_frame_rows(fs_points(ev.fs), ev.fs.neutral_radius)
    cs = cs_points(ev)
    ks = np.arange(-neighbours, neighbours + 1)
    fs_ks = drawn_teeth(ev, neighbours)
    fig = new_figure(11.0, 4.0)
    ax_wg, ax = fig.subplots(1, 2, width_ratios=[1, 2.4])
    # Still parts: the CS spaces of the window and the CS pitch circle of the overview.
    for k in ks:
        for p, _n, _name in turn_rows(cs, 2 * math.pi * k / zg):
            ax.plot(p[:, 0], p[:, 1], color=CS_COLOUR, lw=1.6)
    r_root = float(ev.wall.radius(0.0))
    pitch = 2 * math.pi / zg * r_root
    ax.set_xlim(-(neighbours - 0.6) * pitch, (neighbours - 0.6) * pitch)
    ax.set_ylim(r_root - 1.3, r_root + 0.08)
    ax.set_aspect("equal")
    ax.set_xlabel("$x_g$ (mm)")
    ax.set_ylabel("$y_g$ (mm)")
    fs_lines = [ax.plot([], [], color=FS_OUTLINE_COLOUR, lw=1.4)[0] for _ in fs_ks]
    ax.plot([], [], color=CS_COLOUR, lw=1.6, label=f"{d.mating_spline} (held still)")
    ax.plot([], [], color=FS_OUTLINE_COLOUR, lw=1.4, label="FS teeth")
    ax.legend(loc="upper right", bbox_to_anchor=(1.0, -0.1), fontsize=7, ncols=2, frameon=False)
    title = ax.set_title("")
    # Overview: the deformed neutral curve, deformation exaggerated so that its shape shows.
    t = np.linspace(0.0, 2 * math.pi, 361)
    # w in the design's kinematic reading (the paper's small-displacement form or the exact curve).
    w = ev.motion.wave(t).w
    scale = 0.25 / max(float(np.max(np.abs(w))) / d.neutral_radius, 1e-12)
    ax_wg.plot(np.sin(t), np.cos(t), color=CS_COLOUR, lw=1.0, label="undeformed")
    neutral, = ax_wg.plot([], [], color=FS_OUTLINE_COLOUR, lw=1.4, label="FS neutral curve")
    axis_line, = ax_wg.plot([], [], color="#1f77b4", lw=1.2, ls="--", label="major axis")
    ax_wg.plot([0.0], [1.0], "s", color="#ff7f0e", ms=8)
    ax_wg.text(0.0, 1.12, "window", ha="center", fontsize=8, color="#ff7f0e", bbox=LABEL_BOX)
    ax_wg.set_xlim(-1.45, 1.45)
    ax_wg.set_ylim(-1.45, 1.45)
    ax_wg.set_aspect("equal")
    ax_wg.set_axis_off()
    ax_wg.legend(loc="lower center", bbox_to_anchor=(0.5, -0.12), fontsize=7, ncols=3, frameon=False,
                 handlelength=1.2, columnspacing=0.8)
    ax_wg.set_title(f"wave generator (deformation ×{scale:.0f})", fontsize=9)
    psis = np.linspace(0.0, 2 * math.pi, frames, endpoint=False)
    writer = writer_for(path, fps)
    with writer.saving(fig, str(path), dpi):
        for i, psi in enumerate(psis):
            for line, outline in zip(fs_lines, fs_outlines(ev, psi, fs_ks, fs_tooth)):
                line.set_data(outline[:, 0], outline[:, 1])
            # Major axis in the CS frame: tooth 0 sits at gamma(psi) there and at phi = psi from the axis.
            gamma = float(ev.motion.polar(np.array([psi]))[1][0])
            axis = gamma - psi
            rho = 1.0 + scale * np.interp(np.mod(t - axis, 2 * math.pi), t, w) / d.neutral_radius
            neutral.set_data(0.92 * rho * np.sin(t), 0.92 * rho * np.cos(t))
            axis_line.set_data([-1.3 * math.sin(axis), 1.3 * math.sin(axis)],
                               [-1.3 * math.cos(axis), 1.3 * math.cos(axis)])
            title.set_text(f"wave generator turn ψ = {math.degrees(psi):5.1f}°: FS tooth 0 at φ = ψ")
            writer.grab_frame()
            if progress is not None:
                progress(i + 1, frames)
    return path


def stderr_progress(label: str):
    """A progress callback that rewrites one line on stderr."""
    def report(i: int, n: int) -> None:
        end = "\n" if i == n else ""
        print(f"\r{label}: frame {i}/{n}", end=end, file=sys.stderr, flush=True)
    return report
