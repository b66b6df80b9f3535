"""Former home of the wave generators, kept so that older imports keep working.

The generators are now one module each in :mod:`strainwave.drive.generators` (four_force, two_roller,
cosine, elliptical_cam, fourier, measured) and the normal rotation of the paper's reading is in
:mod:`strainwave.drive.kinematics`; import them from there.
"""

from strainwave.drive.generators.base import Deformation  # noqa: F401
from strainwave.drive.generators.cosine import CosineCam  # noqa: F401
from strainwave.drive.generators.four_force import FourForceRing  # noqa: F401
from strainwave.drive.kinematics import normal_rotation, theta  # noqa: F401
