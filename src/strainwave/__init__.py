"""strainwave: tooth profiles of strain wave gears (harmonic drives), designed and verified.

The method of Zheng et al., "The design for the basic rack tooth profile of the harmonic gear drive
with double-circular-arc": a basic rack (:mod:`.rack`) generates the flexspline tooth (:mod:`.generation`,
Eq. 1); the wave generator (:mod:`.wave_generator`, Eq. 2-3) deforms the flexspline and moves its teeth
(:mod:`.kinematics`, Eq. 4); the circular spline is the envelope of the moving flexspline tooth
(:mod:`.envelope`, :mod:`.circular_spline`, Eq. 5); :mod:`.contact` and :mod:`.checks` judge the
pair, and :mod:`.pipeline` runs it all. :mod:`.sweep` is the independent brute-force check.
"""

__version__ = "0.1.0"
