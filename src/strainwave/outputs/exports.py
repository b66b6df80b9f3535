"""Manufacturing outputs of one design: DXF and SVG drawings, CMM point lists, the hob's profiles, the
CS shaper cutter -- the stable entry point; the work is done in :mod:`strainwave.outputs.drawings`:

* :mod:`~strainwave.outputs.drawings.outlines` one period of each part as exact segments, and the frames;
* :mod:`~strainwave.outputs.drawings.chords` contours of vertices and bulges within the chord tolerance;
* :mod:`~strainwave.outputs.drawings.cutter` the CS shaper cutter and its round trip;
* :mod:`~strainwave.outputs.drawings.dxf`, :mod:`~strainwave.outputs.drawings.svg` the writers;
* :mod:`~strainwave.outputs.drawings.cmm` CMM point lists with unit normals out of the material.
"""

from strainwave.outputs.drawings.chords import Contour, chord_parameters, trace
from strainwave.outputs.drawings.cmm import CMMPoints, cmm_points, write_cmm_csv
from strainwave.outputs.drawings.cutter import (RoundTrip, ShaperCutter, cutter_motion,
                                                cutter_outline, regenerate, shaper_cutter, shaping_motion)
from strainwave.outputs.drawings.dxf import layer_name, write_dxf
from strainwave.outputs.drawings.options import PARTS, CutterOptions, DrawingOptions
from strainwave.outputs.drawings.outlines import (EvenRadius, InvertedRadius, PartOutline, Piece,
                                                  PolarSegment, cs_outline, cs_tip_land, cs_wall_segments,
                                                  fs_outline, hob_axial_outline, rack_outline)
from strainwave.outputs.drawings.svg import svg_path_data, write_svg

__all__ = ["CMMPoints", "Contour", "CutterOptions", "DrawingOptions", "EvenRadius", "InvertedRadius", "PARTS",
           "PartOutline", "Piece", "PolarSegment", "RoundTrip", "ShaperCutter", "chord_parameters", "cmm_points",
           "cs_outline", "cs_tip_land", "cs_wall_segments", "cutter_motion", "cutter_outline", "fs_outline",
           "hob_axial_outline", "layer_name", "rack_outline", "regenerate", "shaper_cutter", "shaping_motion",
           "svg_path_data", "trace", "write_cmm_csv", "write_dxf", "write_svg"]
