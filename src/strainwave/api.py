"""The Python API: load a design, change it by its design-file keys, evaluate it, read the results.

::

    >>> import strainwave
    >>> design = strainwave.load(strainwave.example_path())
    >>> result = strainwave.evaluate(design.with_values({"rack.pressure_angle_deg": 17.0}))
    >>> result.figures["meshing_start_deg"], result.passed

A :class:`Design` is the design-file data (a dict in the design file's schema, lengths mm, angles
degrees in ``*_deg`` keys) together with the validated design built from it; a :class:`Result` is one
evaluation with its figures and checks as plain data (:meth:`Result.to_dict` is the JSON that
``strainwave design --json`` writes), its profiles as NumPy arrays, its figures as matplotlib objects
and its exports to paths or file objects. docs/api.md is the worked example.

Bad input raises :class:`~strainwave.errors.DesignError` (naming the design-file key and the rule);
a well-formed design whose geometry cannot be built raises :class:`~strainwave.errors.GeometryError`.
No equations here: see :mod:`strainwave.design.pipeline`.
"""

from __future__ import annotations

import copy
import io
import json
import tempfile
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, Mapping

import numpy as np

from strainwave.design import files
from strainwave.design.results import InputSource, dict_source, evaluation_dict, file_source
from strainwave.errors import DesignError

#: File formats :meth:`Result.export` writes.
EXPORT_FORMATS = ("dxf", "svg", "csv")
#: Profiles :meth:`Result.profile` returns (the ones ``strainwave design --out`` writes as CSV).
PROFILE_PARTS = ("rack", "fs", "cs")

if TYPE_CHECKING:
    from matplotlib.figure import Figure

PathOrFile = str | Path | IO


@dataclass(frozen=True)
class Design:
    """A design: its design-file data and the validated design built from it.

    Build one with :func:`load`; change it with :meth:`with_values`. ``data`` is the design file as a
    dict (treat it as read-only; :meth:`with_values` returns a new design), ``spec`` the validated
    :class:`strainwave.design.files.Design` the pipeline runs on, ``source`` where it came from.
    """

    data: dict
    spec: files.Design
    source: InputSource

    @property
    def name(self) -> str:
        """The design's name (the file's ``name`` key, else the file name without suffix)."""
        return self.spec.name

    def value(self, key: str) -> Any:
        """The design-file value of ``key`` ("section.key" or a top-level key such as "name"); None if unset."""
        section, _, name = key.rpartition(".")
        table = self.data.get(section, {}) if section else self.data
        return table.get(name) if isinstance(table, dict) else None

    def with_values(self, values: Mapping[str, Any]) -> "Design":
        """A new design with the design-file keys in ``values`` set (or removed, where a value is None).

        Keys are the design file's, ``"section.key"`` (``"rack.pressure_angle_deg"``,
        ``"drive.module"``) or ``"name"``, with the file's units (mm, degrees). The result is validated
        like a file: a bad key or value raises :class:`~strainwave.errors.DesignError` naming it.
        """
        data = copy.deepcopy(self.data)
        for key, value in values.items():
            if not isinstance(key, str) or not key:
                raise DesignError(str(key), "a design-file key is a string such as \"rack.pressure_angle_deg\"")
            section, _, name = key.rpartition(".")
            if section:
                table = data.setdefault(section, {})
                if not isinstance(table, dict):
                    raise DesignError(section, f"[{section}] must be a table")
            else:
                table = data
            if value is None:
                table.pop(name, None)
            else:
                table[name] = value
        return _design_of(data, dict_source(data, self.source.path), self.spec.name)

    def to_toml(self) -> str:
        """The design as design-file text (TOML)."""
        import tomlkit
        return tomlkit.dumps(self.data)


def _design_of(data: dict, source: InputSource, name_default: str) -> Design:
    from strainwave.geometry.rack import build_rack
    # File names in the data (a measured curve, an imported profile) are relative to the design file's folder.
    base_dir = Path(source.path).parent if source.path is not None else None
    spec = files.design_from_dict(data, name_default=name_default, base_dir=base_dir)
    build_rack(spec.rack)       # the rack's own rules (tangency, full rounds) now, not at evaluate()
    return Design(data, spec, source)


def load(path_or_dict: str | Path | Mapping[str, Any]) -> Design:
    """Read a design: a design-file path (TOML) or a dict in the design-file schema.

    Raises :class:`~strainwave.errors.DesignError` naming the key and the rule on the first problem.
    """
    if isinstance(path_or_dict, Mapping):
        data = copy.deepcopy(dict(path_or_dict))
        return _design_of(data, dict_source(data), "design")
    path = Path(path_or_dict)
    spec = files.load_design(path)
    data = tomllib.loads(files.read_design_text(path))
    return Design(data, spec, file_source(path))


def example_path() -> Path:
    """Path of the shipped paper example (the "90 type" drive), a design file to start from."""
    return files.example_path()


def with_values(design: Design, values: Mapping[str, Any]) -> Design:
    """``design.with_values(values)``: a new design with design-file keys changed (see :meth:`Design.with_values`)."""
    return design.with_values(values)


def evaluate(design: Design | str | Path | Mapping[str, Any], accuracy: Any = None,
             sensitivity: bool = True) -> "Result":
    """Evaluate a design (a :class:`Design`, or anything :func:`load` reads): rack, FS, CS and every check.

    ``accuracy`` is a :class:`strainwave.design.pipeline.Accuracy` (None: the default grids, which
    are what ``strainwave design`` uses); ``sensitivity=False`` skips the gap's sensitivity runs.
    """
    from strainwave.design.pipeline import Accuracy
    from strainwave.design.pipeline import evaluate as run
    if not isinstance(design, Design):
        design = load(design)
    ev = run(design.spec, Accuracy() if accuracy is None else accuracy, sensitivity=sensitivity)
    return Result(design, ev)


def to_dict(result: "Result") -> dict:
    """``result.to_dict()``: the result as the JSON ``strainwave design --json`` writes."""
    return result.to_dict()


@dataclass(frozen=True)
class Profile:
    """Points of one profile with unit normals out of the part's material (mm, in the part's frame;
    README, "Frames"): ``points`` and ``normals`` are (n, 2) arrays, ``segments`` names each point's part."""

    part: str
    points: np.ndarray
    normals: np.ndarray
    segments: np.ndarray


def _open_target(target: PathOrFile, binary: bool) -> Any:
    """A context writing to ``target``: a path (opened here) or an open file object (left open)."""
    if isinstance(target, (str, Path)):
        return open(target, "wb" if binary else "w", **({} if binary else {"encoding": "utf-8", "newline": ""}))
    return _Borrowed(target)


class _Borrowed:
    def __init__(self, fh: IO) -> None:
        self.fh = fh

    def __enter__(self) -> IO:
        return self.fh

    def __exit__(self, *exc: object) -> None:
        return None


@dataclass(frozen=True)
class Result:
    """One evaluated design. ``evaluation`` is the pipeline's full
    :class:`~strainwave.design.pipeline.Evaluation` (every stage's arrays) for deeper use."""

    design: Design
    evaluation: Any

    @property
    def figures(self) -> dict:
        """The named figures as plain data (units in the names; null/None where not applicable)."""
        return self.to_dict()["figures"]

    @property
    def checks(self) -> list[dict]:
        """The checks as plain data: dicts with name, value, limit, passed, note (and whatever the
        check records beside them)."""
        return self.to_dict()["checks"]

    @property
    def passed(self) -> bool:
        """Every check holds."""
        return bool(self.evaluation.passed)

    @property
    def warnings(self) -> list[str]:
        """Warnings about the design (recommended ranges left, wall irregularities...)."""
        return list(self.evaluation.warnings)

    def to_dict(self, command: list[str] | None = None) -> dict:
        """Everything machine-readable, exactly the JSON ``strainwave design --json`` writes
        (``command`` is the command line recorded; None from Python). Layout: :func:`schema`."""
        return evaluation_dict(self.evaluation, self.design.source, command)

    def write_json(self, target: PathOrFile, command: list[str] | None = None) -> None:
        """Write :meth:`to_dict` as JSON to a path or an open text file."""
        with _open_target(target, binary=False) as fh:
            fh.write(json.dumps(self.to_dict(command), indent=2) + "\n")

    def profile(self, part: str, spacing: float = 0.002) -> Profile:
        """The rack ("rack"), FS tooth ("fs") or CS space ("cs") profile as arrays, points no more than
        ``spacing`` mm apart (the CSV ``strainwave design --out`` writes)."""
        from strainwave.outputs import exports_csv as C
        if part not in PROFILE_PARTS:
            raise DesignError("part", f"must be one of {', '.join(PROFILE_PARTS)}, got {part!r}")
        if not spacing > 0:
            raise DesignError("spacing", f"must be a positive length in mm, got {spacing}")
        ev = self.evaluation
        rows = {"rack": lambda: C.rack_points(ev.rack, spacing), "fs": lambda: C.fs_points(ev.fs, spacing),
                "cs": lambda: C.cs_points(ev, spacing)}[part]()
        return Profile(part, np.concatenate([p for p, _, _ in rows]), np.concatenate([n for _, n, _ in rows]),
                       np.concatenate([[name] * len(p) for p, _, name in rows]))

    @staticmethod
    def figure_names() -> list[str]:
        """Names of the figures :meth:`figure` draws (the file stems ``strainwave plot`` writes)."""
        from strainwave.outputs.plots import FIGURES
        return [name for name, _ in FIGURES]

    def figure(self, name: str) -> "Figure":
        """The figure ``name`` (one of :meth:`figure_names`) as a matplotlib ``Figure``."""
        from strainwave.outputs.plots import FIGURES
        drawers = dict(FIGURES)
        if name not in drawers:
            raise DesignError("figure", f"must be one of {', '.join(drawers)}, got {name!r}")
        return drawers[name](self.evaluation)

    def report_html(self) -> str:
        """The self-contained HTML report ``strainwave report`` writes."""
        from strainwave.outputs.report import report_html
        return report_html(self.evaluation)

    def export(self, target: PathOrFile, part: str = "fs", format: str = "dxf", **options: Any) -> None:
        """Write one part's drawing (``format`` "dxf" or "svg") or CMM points ("csv") to a path or an
        open file object (binary or text), as ``strainwave export --part PART --format FORMAT`` does.

        ``options`` are the export command's, by their option names: ``chord_tolerance`` (mm),
        ``spacing`` (mm, csv), ``teeth`` ("one"/"all", csv), ``pitches``, ``lead_angle_deg``,
        ``cutter_teeth``.
        """
        from strainwave.cli.export import write_part
        if format not in EXPORT_FORMATS:
            raise DesignError("format", f"must be one of {', '.join(EXPORT_FORMATS)}, got {format!r}")
        if isinstance(target, (str, Path)):
            write_part(self.evaluation, Path(target), part, format, **options)
            return
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / f"{part}.{format}"
            write_part(self.evaluation, path, part, format, **options)
            data = path.read_bytes()
        if isinstance(target, io.TextIOBase):
            target.write(data.decode("utf-8"))
        else:
            target.write(data)


def schema() -> dict:
    """The JSON Schema of :meth:`Result.to_dict` (shipped as ``strainwave/data/result.schema.json``)."""
    from strainwave.design.results import load_schema
    return load_schema()


__all__ = ["Design", "Profile", "Result", "evaluate", "example_path", "load", "schema", "to_dict", "with_values"]
