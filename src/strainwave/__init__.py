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

The Python API (:mod:`strainwave.api`, docs/api.md) is re-exported here and imported on first use,
so ``import strainwave`` stays light: :func:`load`, :func:`with_values`, :func:`evaluate`,
:func:`to_dict`, :func:`example_path`, :func:`schema` and the classes :class:`Design`,
:class:`Result` and :class:`Profile`.
"""

from __future__ import annotations

from typing import Any

__version__ = "0.1.0"

_API = ("Design", "Profile", "Result", "evaluate", "example_path", "load", "schema", "to_dict", "with_values")
__all__ = ["__version__", *_API]


def __getattr__(name: str) -> Any:
    """Import :mod:`strainwave.api` when one of its entry points is first used."""
    if name in _API:
        from strainwave import api
        return getattr(api, name)
    raise AttributeError(f"module 'strainwave' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(list(globals()) + list(_API))
