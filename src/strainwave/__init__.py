"""strainwave: tooth profiles of strain wave gears (harmonic drives), designed and verified.

The method of Zheng et al., "The design for the basic rack tooth profile of the harmonic gear drive
with double-circular-arc", one subpackage per stage, imports running one way (top to bottom):

* :mod:`strainwave.cli`: the command line;
* :mod:`strainwave.outputs`: figures, report, drawings and point lists;
* :mod:`strainwave.design`: design files, the evaluation of one design (:mod:`.design.pipeline`),
  suggested designs and the optimiser;
* :mod:`strainwave.meshing`: the envelope of the moving FS tooth (Eq. 5), the CS wall, contact,
  the checks, and the brute-force swept boundary that checks the envelope;
* :mod:`strainwave.drive`: the wave generators (Eq. 2-3) and the kinematics (Eq. 4);
* :mod:`strainwave.geometry`: curves, the basic rack (Fig. 1) and the FS tooth it generates (Eq. 1).
"""

__version__ = "0.1.0"
