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

:data:`FIGURES` lists them in report order as (file stem, function). They live in three modules by
figure group, :mod:`~strainwave.outputs.figures_tooth` (Fig. 1, 4), :mod:`~strainwave.outputs.figures_envelope`
(Fig. 5, 6, composition) and :mod:`~strainwave.outputs.figures_meshing` (Fig. 7, 8, clearance, wave
generator), over :mod:`~strainwave.outputs.figure_common` (colours, names, placing rows); the
exaggerated-deviation view is :mod:`~strainwave.outputs.deviation_figure`.

Frames and angles are those of the core (docs/readings.md, "Frames and senses"): polar angles theta and
phi are measured from the y axis towards x; CS space k's axis sits at theta = 2 pi k / Z_G and the FS
tooth k meshing with it is at phi + 2 pi k / Z_R.
"""

from __future__ import annotations

from strainwave.outputs.figures_envelope import composition_figure, double_envelope_figure, envelope_figure
from strainwave.outputs.figures_meshing import (clearance_figure, quarter_meshing_figure, relative_position_figure,
                                               wave_generator_figure)
from strainwave.outputs.deviation_figure import deviation_figure
from strainwave.outputs.figures_tooth import generation_figure, rack_figure
from strainwave.outputs.spline_names import dynamic_spline_note

#: Every figure in report order: (file stem, function of the evaluation).
FIGURES = (
    ("fig1_rack", rack_figure),
    ("fig4_generation", generation_figure),
    ("fig5_envelopes", envelope_figure),
    ("fig6_double_envelopes", double_envelope_figure),
    ("fig7_quarter_meshing", quarter_meshing_figure),
    ("fig8_relative_position", relative_position_figure),
    ("clearance", clearance_figure),
    ("cs_composition", composition_figure),
    ("deviations", deviation_figure),
    ("wave_generator", wave_generator_figure),
)

#: Figures that draw the generating rack: a tooth given directly (no rack) has none.
RACK_FIGURES = ("fig1_rack", "fig4_generation")
#: Figures that draw no mating spline (the rack, the generation of the FS, the wave generator).
NO_MATING_SPLINE = ("fig1_rack", "fig4_generation", "wave_generator")


def figures_for(has_rack: bool) -> tuple:
    """The (name, function) pairs of FIGURES that apply: the rack's only where a rack generates the FS."""
    return tuple((name, f) for name, f in FIGURES if has_rack or name not in RACK_FIGURES)


def draw(name: str, function, ev):
    """Figure ``name`` of ``ev`` drawn by ``function``; one of a pancake's dynamic spline says under its
    title which spline its "DS" is (:func:`~strainwave.outputs.spline_names.dynamic_spline_note`)."""
    fig = function(ev)
    note = dynamic_spline_note(ev.design.drive)
    if note and name not in NO_MATING_SPLINE:
        fig.suptitle(f"{fig.get_suptitle()}\n{note}")
    return fig
