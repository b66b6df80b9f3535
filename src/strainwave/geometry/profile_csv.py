"""Reading a profile given as points: a CSV with a header row naming ``x_mm`` and ``y_mm`` and
optionally ``nx``, ``ny`` (unit normals out of the part's material) and ``segment`` (the part of the
profile), the columns strainwave itself writes (``strainwave design --out``, and the CMM point list of
``strainwave export --format csv``, whose other columns are ignored). Lines whose first character
other than a blank is ``#`` are comments (the CMM list's header of frame, units and spacing); a problem's line number is the file's.
Every problem is one :class:`~strainwave.errors.DesignError` naming the design-file key that named the
file.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from strainwave.errors import DesignError


@dataclass(frozen=True)
class ProfilePoints:
    """Points (mm) in file order, their normals (None when the file has none) and segment names."""

    path: str
    points: tuple            #: ((x, y), ...)
    normals: tuple | None    #: ((nx, ny), ...)
    segments: tuple | None   #: names, one a point

    def arrays(self) -> tuple[np.ndarray, np.ndarray | None]:
        return np.array(self.points, dtype=float), None if self.normals is None else np.array(self.normals)


def read_profile(path: str, base_dir: Path | None, key: str) -> ProfilePoints:
    """Read the CSV at ``path`` (relative to ``base_dir``); ``key`` is the design-file key naming it."""
    full = Path(path) if base_dir is None or Path(path).is_absolute() else Path(base_dir) / path
    try:
        with full.open(newline="", encoding="utf-8-sig") as fh:
            # Comments and blank lines dropped before the csv reader sees them, each row keeping its line
            # number (a row is one line: no quoted field spans two in these files).
            numbered = [(n, text) for n, text in enumerate(fh, 1)
                        if text.strip() and not text.lstrip().startswith("#")]
        rows = list(csv.DictReader(text for _, text in numbered))
    except FileNotFoundError:
        raise DesignError(key, f"the profile file {full} does not exist") from None
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise DesignError(key, f"cannot read the profile file {full}: {exc}") from None
    if not rows or not {"x_mm", "y_mm"} <= set(rows[0]):
        raise DesignError(key, f"{full} needs a header row with x_mm and y_mm (optionally nx, ny, segment) "
                               "and at least one point")
    with_normals = {"nx", "ny"} <= set(rows[0])
    points, normals = [], []
    # The file's line of each row: the header is the first line that is not a comment.
    for (line, _), row in zip(numbered[1:], rows):
        try:
            values = [float(row[c]) for c in (("x_mm", "y_mm", "nx", "ny") if with_normals else ("x_mm", "y_mm"))]
        except (TypeError, ValueError):
            raise DesignError(key, f"{full} line {line}: not a number in {row}") from None
        if not all(math.isfinite(v) for v in values):
            raise DesignError(key, f"{full} line {line}: values must be finite")
        points.append((values[0], values[1]))
        if with_normals:
            norm = math.hypot(values[2], values[3])
            if not abs(norm - 1.0) < 1e-6:
                raise DesignError(key, f"{full} line {line}: the normal ({values[2]}, {values[3]}) is not a unit vector")
            normals.append((values[2] / norm, values[3] / norm))
    if len(points) < 4:
        raise DesignError(key, f"{full} has {len(points)} points; a profile needs at least 4")
    segments = tuple(row.get("segment") or "" for row in rows) if "segment" in rows[0] else None
    return ProfilePoints(str(full), tuple(points), tuple(normals) if with_normals else None, segments)
