"""Two-roller wave generator: the ring under two opposite radial forces on the major axis.

It is Eq. 2 at beta = 0 (Resal's ring; Gravagno, Mucino, Pennestri, MMT 2016, eq. 18, with theta =
pi/2 - phi): w = k [sin phi + (pi/2 - phi) cos phi - 4/pi], k = w_0 / (pi/2 - 4/pi), on [0, pi/2],
continued by the ring's symmetry (:class:`~strainwave.drive.generators.four_force.FourForceRing`).
Its minor axis moves in by 0.918277 w_0 and its largest curvature change, R^2 |Delta kappa| = 4.2790 w_0
at the rollers, is 1.43 times the cosine cam's 3 w_0 (references.md section 1.1, table, beta = 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from strainwave.drive.generators.base import GeneratorSpec
from strainwave.drive.generators.four_force import FourForceRing

TYPE = "two-roller"
KEYS: dict = {}
REQUIRED: set = set()
DEFAULT_KINEMATICS = "paper"


@dataclass(frozen=True)
class TwoRoller(FourForceRing):
    """The four-force ring at beta = 0 (fields as FourForceRing, beta = 0)."""

    name: ClassVar[str] = "two-roller"

    @property
    def curve_breaks(self) -> tuple:
        return (0.0, math.pi)

    def description(self) -> str:
        return "two-roller (ring under two forces on the major axis)"


@dataclass(frozen=True)
class TwoRollerSpec(GeneratorSpec):
    type: ClassVar[str] = TYPE

    def build(self, neutral_radius: float, w0: float) -> TwoRoller:
        return TwoRoller(w0, 0.0, neutral_radius)


def spec_from_table(values: dict, base_dir) -> TwoRollerSpec:
    return TwoRollerSpec()
