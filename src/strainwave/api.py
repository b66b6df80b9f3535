"""The Python API: load a design, change it by its design-file keys, evaluate it, read the results.

::

    >>> import strainwave
    >>> design = strainwave.load(strainwave.example_path())
    >>> result = strainwave.evaluate(design.with_values({"drive.max_radial_deformation": 0.35}))
    >>> result.figures["meshing_start_deg"], result.passed

A :class:`Design` is the design-file data (a dict in the design file's schema, lengths mm, angles
degrees in ``*_deg`` keys) and the path of its design file, with the validated design and the
provenance derived from the two whenever a Design is made (``dataclasses.replace`` included), so that
they never disagree; a :class:`Result` is one evaluation with its figures and checks as plain data
(:meth:`Result.to_dict` is the JSON that ``strainwave design --json`` writes), its profiles as NumPy
arrays, its figures as matplotlib objects and its exports to paths or file objects. docs/api.md is
the worked example.

Bad input raises :class:`~strainwave.errors.DesignError` (naming the design-file key, or the
argument, and the rule); a well-formed design whose geometry cannot be built raises
:class:`~strainwave.errors.GeometryError` at :func:`evaluate`.
No equations here: see :mod:`strainwave.design.pipeline`.
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import tempfile
from dataclasses import InitVar, dataclass, field
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, Iterator, Mapping

import numpy as np

from strainwave.design import files
from strainwave.design.results import InputSource, dict_source, evaluation_dict, file_source
from strainwave.errors import DesignError, GeometryError, OptionError

#: Profiles :meth:`Result.profile` returns (the ones ``strainwave design --out`` writes as CSV).
PROFILE_PARTS = ("rack", "fs", "cs")
#: The splines a Design's FS may mesh with (:attr:`Design.spline`).
SPLINES = ("circular", "dynamic")

if TYPE_CHECKING:
    from matplotlib.figure import Figure

PathOrFile = str | Path | IO


@dataclass(frozen=True)
class Design:
    """A design: its design-file data, its design file's path, and what is derived from the two.

    Build one with :func:`load`; change it with :meth:`with_values`. ``data`` is the design file as a
    dict (a copy of the one given; treat it as read-only: :meth:`with_values` returns a new design),
    ``path`` the design file relative file names in ``data`` are read from (None: the working
    folder). Derived whenever a Design is made, ``dataclasses.replace`` included: ``spec``, the
    validated :class:`strainwave.design.files.Design` the pipeline runs on, and ``source``, the
    provenance (the file's bytes where ``data`` is the file's table, else the data). ``read`` is the
    read of ``path`` that ``data`` came from (:func:`load` passes its own); None reads ``path`` once
    to compare. Either way the comparison and the hash come from one read of the file.
    ``spline`` is the spline the FS meshes with in the evaluation: "circular" (the CS), or "dynamic",
    a pancake drive's dynamic spline (as ``--spline dynamic``; :meth:`dynamic_spline`).
    A bad key or value raises :class:`~strainwave.errors.DesignError` naming it, as a design file does.
    """

    data: dict
    path: Path | None = None
    read: InitVar[files.DesignFile | None] = None
    spline: str = "circular"
    spec: files.Design = field(init=False, repr=False, compare=False)
    source: InputSource = field(init=False, repr=False, compare=False)
    #: The read of ``path`` the source was taken from (None: none was, or it failed).
    _read: files.DesignFile | None = field(init=False, repr=False, compare=False)

    def __post_init__(self, read: files.DesignFile | None) -> None:
        if not isinstance(self.data, dict):
            raise DesignError("data", f"must be a dict in the design-file schema, got {self.data!r}")
        if self.path is not None and not isinstance(self.path, (str, Path)):
            raise DesignError("path", f"must be the design file's path (str or pathlib.Path) or None, "
                                      f"got {self.path!r}")
        path = None if self.path is None else Path(self.path)
        if read is not None and not (isinstance(read, files.DesignFile) and read.path == path):
            raise DesignError("read", f"must be a read of path ({path}) by strainwave.design.files.read_design_file "
                                      f"or None, got {read!r}")
        data = copy.deepcopy(self.data)     # the caller's dict, changed later, cannot change this design
        spec = files.design_from_dict(data, name_default="design" if path is None else path.stem,
                                      base_dir=None if path is None else path.parent)
        _check_tooth(spec)
        if self.spline not in SPLINES:
            raise DesignError("spline", f"must be one of {', '.join(SPLINES)}, got {self.spline!r}")
        if self.spline == "dynamic":
            from strainwave.design.pancake import dynamic_spline_design
            spec = dynamic_spline_design(spec, "spline")
        read = _read_of(path, read)
        source = file_source(read) if read is not None and read.table == data else dict_source(data, path)
        for name, value in (("data", data), ("path", path), ("spec", spec), ("source", source), ("_read", read)):
            object.__setattr__(self, name, value)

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
        if not isinstance(values, Mapping):
            raise DesignError("values", f"must be a dict of design-file keys to values, got {values!r}")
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
        return Design(data, self.path, spline=self.spline)

    def dynamic_spline(self) -> "Design":
        """The same design meshing with its pancake drive's dynamic spline (Z_D = Z_R): what
        ``strainwave design --spline dynamic`` evaluates, its input the same read of the file as this
        design's; DesignError if the drive has none."""
        return Design(self.data, self.path, self._read, spline="dynamic")

    def to_toml(self) -> str:
        """The design as design-file text (TOML)."""
        import tomlkit
        return tomlkit.dumps(self.data)


def _check_tooth(spec: files.Design) -> None:
    """Apply the rules the tooth family's build checks (a rack's tangency and rounds, an FS tooth that
    keeps a tip land on its tip circle) now rather than at :func:`evaluate`, as DesignErrors."""
    try:
        # The family's own build, as design.pipeline.build_tooth calls it (without loading the pipeline).
        spec.family.build(spec.tooth, spec.drive, spec.drive.neutral_radius, True)
    except GeometryError:
        pass        # a well-formed design whose geometry fails: evaluate() raises it (docs/api.md)


def _read_of(path: Path | None, read: files.DesignFile | None) -> files.DesignFile | None:
    """``read``, else ``path`` read now (None: no path, or the file is gone or unreadable: then only the
    data says what the design is). The provenance is the file's bytes where the data is the table of
    this one read, so the hash is of the bytes the table was parsed from."""
    if read is not None or path is None:
        return read
    try:
        return files.read_design_file(path)
    except DesignError:
        return None


def load(path_or_dict: str | Path | Mapping[str, Any]) -> Design:
    """Read a design: a design-file path (TOML) or a dict in the design-file schema.

    Raises :class:`~strainwave.errors.DesignError` naming the key and the rule on the first problem.
    """
    if isinstance(path_or_dict, Mapping):
        return Design(dict(path_or_dict))
    if not isinstance(path_or_dict, (str, Path)):
        raise DesignError("path_or_dict", "must be a design file's path (str or pathlib.Path) or a dict in the "
                                          f"design-file schema, got {path_or_dict!r}")
    read = files.read_design_file(path_or_dict)
    return Design(read.table, read.path, read)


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
    accuracy = Accuracy() if accuracy is None else accuracy
    if not isinstance(accuracy, Accuracy):
        raise DesignError("accuracy", "must be a strainwave.design.pipeline.Accuracy: None or Accuracy() the default "
                                      "grids, Accuracy().refined(2) every grid twice as fine; got "
                                      f"{accuracy!r}")
    if not isinstance(sensitivity, bool):
        raise DesignError("sensitivity", f"must be True or False, got {sensitivity!r}")
    return Result(design, run(design.spec, accuracy, sensitivity=sensitivity))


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


def _check_target(target: Any) -> None:
    """Refuse a ``target`` that is neither a path nor an open file object, naming the argument."""
    if not isinstance(target, (str, Path)) and not callable(getattr(target, "write", None)):
        raise DesignError("target", f"must be a path (str or pathlib.Path) or an open file object, got {target!r}")


def _open_text(target: PathOrFile) -> Any:
    """A context writing text to ``target``: a path (opened here) or an open file object (left open)."""
    _check_target(target)
    if isinstance(target, (str, Path)):
        return open(target, "w", encoding="utf-8", newline="")
    return contextlib.nullcontext(target)


@dataclass(frozen=True)
class Result:
    """One evaluated design. ``evaluation`` is the pipeline's full
    :class:`~strainwave.design.pipeline.Evaluation` (every stage's arrays) for deeper use.

    Made by :func:`evaluate`. The figures, checks and profiles are read from ``evaluation``, the name
    and provenance from ``design``: a Result whose evaluation is not of its design (as
    ``dataclasses.replace(result, design=other)`` would make, the old figures under the new design's
    name) raises :class:`~strainwave.errors.DesignError`; evaluate the other design instead.
    """

    design: Design
    evaluation: Any

    def __post_init__(self) -> None:
        from strainwave.design.pipeline import Evaluation
        if not isinstance(self.design, Design):
            raise DesignError("design", f"must be a strainwave.Design, got {self.design!r}")
        if not isinstance(self.evaluation, Evaluation):
            raise DesignError("evaluation", "must be a strainwave.design.pipeline.Evaluation (strainwave.evaluate "
                                            f"makes a Result), got {type(self.evaluation).__name__}")
        evaluated = self.evaluation.design
        if evaluated is not self.design.spec and evaluated != self.design.spec:
            raise DesignError("design", f"must be the design its evaluation is of ({evaluated.name}), got "
                                        f"{self.design.name!r} with other values: a Result's figures are its "
                                        "evaluation's; strainwave.evaluate(design) gives the Result of another design")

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
        (``command`` is the command line recorded; None from Python), less the ``dynamic_spline``
        evaluation the command adds for a pancake drive. Layout: :func:`schema`."""
        return evaluation_dict(self.evaluation, self.design.source, command)

    def write_json(self, target: PathOrFile, command: list[str] | None = None) -> None:
        """Write :meth:`to_dict` as JSON to a path or an open text file."""
        with _open_text(target) as fh:
            fh.write(json.dumps(self.to_dict(command), indent=2) + "\n")

    def profile(self, part: str, spacing: float = 0.002) -> Profile:
        """The rack ("rack", where a rack generates the FS), FS tooth ("fs") or CS space ("cs") profile as
        arrays, points no more than ``spacing`` mm apart (the CSV ``strainwave design --out`` writes);
        ``spacing`` within export's bounds (:func:`strainwave.outputs.export_rules.check_spacing`: 1e-4 mm
        to 0.1 m_n), refused in export's words."""
        from strainwave.outputs import exports_csv as C
        from strainwave.outputs import export_rules as rules
        with _as_design_error():
            rules.check_choice("part", part, PROFILE_PARTS)
            if part == "rack":
                rules.require_rack(self.design.spec, "part", part)
            rules.check_kind("spacing", spacing, float)
            rules.check_spacing(spacing, self.design.spec.drive.module)
        ev = self.evaluation
        rows = {"rack": lambda: C.rack_points(ev.rack, spacing), "fs": lambda: C.fs_points(ev.fs, spacing),
                "cs": lambda: C.cs_points(ev, spacing)}[part]()
        return Profile(part, np.concatenate([p for p, _, _ in rows]), np.concatenate([n for _, n, _ in rows]),
                       np.concatenate([[name] * len(p) for p, _, name in rows]))

    def figure_names(self) -> list[str]:
        """Names of the figures :meth:`figure` draws for this design (the file stems ``strainwave plot``
        writes): the rack's (fig1_rack, fig4_generation) only where a rack generates the FS."""
        from strainwave.outputs.plots import figures_for
        return [name for name, _ in figures_for(self.evaluation.rack is not None)]

    def figure(self, name: str) -> "Figure":
        """The figure ``name`` (one of :meth:`figure_names`) as a matplotlib ``Figure``, as ``strainwave plot`` draws it."""
        from strainwave.outputs.plots import FIGURES, RACK_FIGURES, draw
        drawers = dict(FIGURES)
        if not isinstance(name, str) or name not in drawers:
            raise DesignError("figure", f"must be one of {', '.join(self.figure_names())}, got {name!r}")
        if name in RACK_FIGURES:
            from strainwave.outputs.export_rules import require_rack
            with _as_design_error():
                require_rack(self.design.spec, "figure", name)
        return draw(name, drawers[name], self.evaluation)

    def report_html(self) -> str:
        """The self-contained HTML report ``strainwave report`` writes, its provenance the design's
        input (path and SHA-256, as in :meth:`to_dict`) and no command line."""
        from strainwave.outputs.report import report_html
        return report_html(self.evaluation, source=self.design.source)

    def export(self, target: PathOrFile, part: str = "fs", format: str = "dxf", **options: Any) -> None:
        """Write one part's drawing (``format`` "dxf" or "svg") or CMM points ("csv") to a path or an
        open file object (binary or text), as ``strainwave export --part PART --format FORMAT`` does.

        ``part`` is one of "fs", "cs", "cutter", and "rack" and "hob-axial" where a rack generates the
        FS. ``options`` are the export command's, by their option names, with its bounds
        (:data:`strainwave.outputs.export_rules.OPTIONS`): ``chord_tolerance`` (mm), ``spacing`` (mm,
        csv), ``teeth`` ("one"/"all", csv), ``pitches``, ``lead_angle_deg``, ``cutter_teeth``, ``splines``
        (True: the FS, CS and cutter of a DXF as SPLINE entities, as ``--splines``). A bad one raises
        :class:`~strainwave.errors.DesignError` naming it, before anything is written.
        """
        from strainwave.outputs.export_parts import write_part
        from strainwave.outputs.export_rules import check_suffix
        _check_target(target)
        with _as_design_error():          # write_part checks every option before it writes
            if isinstance(target, (str, Path)):
                check_suffix("target", target, format)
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


@contextlib.contextmanager
def _as_design_error() -> Iterator[None]:
    """An export rule's refusal (:mod:`strainwave.outputs.export_rules`) raised as a DesignError naming
    the Python argument (``lead_angle_deg``, where the command line says ``--lead-angle-deg``)."""
    try:
        yield
    except OptionError as exc:
        raise DesignError(exc.option, exc.rule) from None


def schema() -> dict:
    """The JSON Schema of :meth:`Result.to_dict` (shipped as ``strainwave/data/result.schema.json``)."""
    from strainwave.design.results import load_schema
    return load_schema()


__all__ = ["Design", "Profile", "Result", "evaluate", "example_path", "load", "schema", "to_dict", "with_values"]
