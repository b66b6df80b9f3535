"""What every figure shares: one colour and one name per part, the label box, a figure on the Agg
canvas, and placing tooth-frame profile rows in the CS frame at a motion state (Eq. 5's
P_g = Rot(Phi) p_r + o, :mod:`strainwave.drive.kinematics`).

Angles from the y axis towards x, as in the core (docs/readings.md, "Frames and senses").
"""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from strainwave.drive.kinematics import to_cs
from strainwave.geometry.curves import rotate
from strainwave.geometry.generation import FS_PART

#: One colour per FS part; a rack segment takes the colour of the FS part it generates (FS_PART),
#: a CS stretch that of the FS part that forms it, so one colour follows a profile part through
#: every stage.
PART_COLOURS = {
    "FS root land": "#8c564b",
    "FS root fillet": "#9467bd",
    "FS dedendum": "#1f77b4",
    "FS involute": "#2ca02c",
    "FS flank line": "#bcbd22",       # the common-tangent family's straight flank (as the involute's place)
    "FS imported flank": "#8a6d00",
    "FS addendum": "#d62728",
    "FS tip round": "#ff7f0e",
    "FS tip land": "#e377c2",
    "FS tip corner": "#17becf",
    "CS tip land": "#7f7f7f",
    "DS tip land": "#7f7f7f",         # a pancake's dynamic spline (design.pancake): the CS's grey
}
#: One name per part in every figure: the FS top the rack's root land generates is the FS tip land.
DISPLAY_NAMES = {"FS top land": "FS tip land"}
POSITION_COLOUR = "#b0b0b0"   # FS / rack positions drawn for context
LABEL_BOX = dict(boxstyle="round,pad=0.15", facecolor="white", edgecolor="none", alpha=0.85)  # text over lines
CS_COLOUR = "black"
FS_OUTLINE_COLOUR = "#8a6d00"  # a whole FS tooth drawn in one colour (no part has it)
UM = 1e3                      # mm -> micrometre


def new_figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def part_colour(part: str) -> str:
    fs_part = FS_PART.get(part, part)
    return PART_COLOURS.get(part, PART_COLOURS.get(DISPLAY_NAMES.get(fs_part, fs_part), "black"))


def plot_rows(ax, rows, prefix: str, width: float = 2.0, label: bool = True, labels=None, **kw) -> None:
    """Draw (points, normals, name) rows, one line per row, coloured by part; label each part once.

    ``labels`` maps a part name to its legend text (default: the name).
    """
    labels = labels or {}
    seen = {line.get_gid() for line in ax.get_lines()}
    for points, _normals, name in rows:
        gid = f"{prefix}:{name}"
        lab = labels.get(name, name) if label and gid not in seen else "_nolegend_"
        seen.add(gid)
        ax.plot(points[:, 0], points[:, 1], color=part_colour(name), lw=width, label=lab, gid=gid, **kw)


def circle_arc(ax, radius: float, theta_lo: float, theta_hi: float, label: str, **kw) -> None:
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


def merged_handles(*axes):
    """Legend handles and labels of several axes, each label once (for one legend of the figure)."""
    out = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            out.setdefault(label, handle)
    return list(out.values()), list(out.keys())


#: The sensitivity runs' parameters as a designer names them.
CHANGED_NAMES = {"neutral_radius": "neutral radius r", "max_radial_deformation": "max. radial deformation w0"}


def change_label(key: str) -> str:
    """"neutral_radius-0.1%" -> "neutral radius r − 0.1 %"."""
    name, sign, amount = key.partition("-") if "-" in key else key.partition("+")
    return f"{CHANGED_NAMES.get(name, name)} {'−' if sign == '-' else '+'} {amount.removesuffix('%')} %" if sign else key
