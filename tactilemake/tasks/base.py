"""The stage interface, and what one task's run gets: a Job (plain data, made by the planner)
and a TaskContext (made where the task runs).

A stage is a module that declares, at module level:

    NAME         the stage name recipes use ("heights")
    DOC          one line describing the stage (the doit task's doc)
    READS        the artifact types it reads, in the order ``run`` takes them
    MAKES        the artifact type it makes (None for a writer of output files)
    TARGETS      a writer's files and folders ("sheets/"), relative to its output folder
    FORMATS      the formats a writer can be asked for (first: the default)
    Params       its frozen parameter model (pydantic), with units in the names
    SPEC_FIELDS  top-level spec fields it reads, name -> (type, default); see speclang.areas
    REQUIRES     spec fields (declared by any stage) a spec must give when an output uses it
    values(spec) the spec values it depends on (they enter its configuration key)
    files(spec)  input files named by the spec (absolute); their contents decide with the key
    check(spec)  problems that need the whole spec but no input file: [(field, where, message)],
                 ``where`` being the field whose line the message points at
    run(ctx, params, *inputs) -> the artifact it makes, or None

plus, optionally, ``validate(spec)`` for checks that read the input files (``tactilemake
validate``). A module missing something gets the defaults of :data:`DEFAULTS`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any, Protocol

from tactilemake import __version__
from tactilemake.core.artifact import Artifact
from tactilemake.core.digest import digest
from tactilemake.core.errors import (
    AreaProblem,
    DrawingProblem,
    InputProblem,
    RelationProblem,
    ScaleProblem,
    StageError,
)
from tactilemake.core.files import write_bytes


class Stage(Protocol):
    """What the planner needs of a stage module (see the module docstring)."""

    NAME: str
    DOC: str
    READS: tuple[type[Artifact], ...]
    MAKES: type[Artifact] | None
    TARGETS: tuple[str, ...]
    FORMATS: tuple[str, ...]
    Params: type[Any]
    SPEC_FIELDS: dict[str, tuple[Any, Any]]
    REQUIRES: tuple[str, ...]

    def values(self, spec: Any) -> Any: ...
    def files(self, spec: Any) -> list[Path]: ...
    def check(self, spec: Any) -> list[tuple[str, str, str]]: ...
    def validate(self, spec: Any) -> list[InputProblem]: ...
    def run(self, ctx: TaskContext, params: Any, /, *inputs: Any) -> Artifact | None: ...


def _none(spec: Any) -> None:
    return None


def _nothing(spec: Any) -> list[Any]:
    return []


#: What a stage module may leave out.
DEFAULTS: dict[str, Any] = {
    "READS": (),
    "MAKES": None,
    "TARGETS": (),
    "FORMATS": (),
    "SPEC_FIELDS": {},
    "REQUIRES": (),
    "values": _none,
    "files": _nothing,
    "check": _nothing,
    "validate": _nothing,
}


def complete(module: ModuleType) -> Stage:
    """Fill in the defaults a stage module left out."""
    for key, value in DEFAULTS.items():
        if not hasattr(module, key):
            setattr(module, key, value)
    return module  # type: ignore[return-value]


@dataclass(frozen=True)
class Job:
    """Everything one task's run needs, as plain picklable data."""

    task: str  # "madonna:areas"
    stage: str
    spec: str  # spec name
    spec_file: str  # as shown in messages
    lines: dict[str, int]  # spec field -> line, to point errors back into the spec
    params: Any  # the stage's Params instance
    values: Any  # the spec values the stage reads
    files: tuple[str, ...]  # absolute input files named by the spec
    inputs: tuple[str, ...]  # folders of the artifacts it reads, in READS order (absolute)
    out: str  # this task's folder (absolute)
    config_key: str  # hash of this task's own configuration: code, parameters, values, file names
    format: str | None = None  # the file format the recipe asks of a writer
    kind: str = ""  # the output kind (recipe) this task was planned for
    drawing_field: str = "source"  # the spec field a DrawingProblem points at
    project: str = ""  # the project directory (absolute)
    receipt: str = ""  # where the task records what it wrote (see tactilemake.engine.receipts)
    #: Every file the run reads, absolute: the spec's input files, then the files of each artifact
    #: read, each with the receipt of the task that wrote it ("" for a file the spec names).
    reads: tuple[tuple[str, str], ...] = ()

    def key(self, inputs: Mapping[str, str] | None = None) -> str:
        """The inputs hash: this task's configuration and the content of every file it reads
        (``inputs``: project-relative path -> sha256). Upstream configuration does not enter it,
        so equal inputs give equal outputs, byte for byte."""
        return digest([__version__, self.config_key, dict(inputs or {})])


@dataclass
class TaskContext:
    """A running task: its job, the inputs hash, and the remarks and files it writes."""

    job: Job
    key: str  # inputs hash: configuration, code and every input's content
    remarks: list[tuple[str, str]] = field(default_factory=list)  # ("warning" | "note", text)
    written: list[str] = field(default_factory=list)  # files written, relative to the folder
    #: Called with each file's relative path before it is written (the engine records it, so a
    #: build killed right after the write still knows the file is its own).
    before_write: Callable[[str], None] | None = None

    @property
    def out(self) -> Path:
        return Path(self.job.out)

    @property
    def values(self) -> Any:
        return self.job.values

    def metadata(self) -> dict[str, str]:
        """What every output file records: the artwork (``title``, ``artist``, ``year`` of a
        writer's :func:`identity_values`, left out when the spec gives none) and the build that
        made it. The writers in ``io`` put the artwork where each format keeps it."""
        work = self.job.values if isinstance(self.job.values, dict) else {}
        return {
            **{k: str(work[k]) for k in ("title", "artist", "year") if work.get(k) is not None},
            "spec": self.job.spec,
            "task": self.job.task,
            "generator": f"tactilemake {__version__}",
            "inputs-sha256": self.key,
        }

    def warn(self, text: str) -> None:
        self.remarks.append(("warning", text))

    def note(self, text: str) -> None:
        self.remarks.append(("note", text))

    def write_text(self, rel: str, text: str) -> None:
        self.write_bytes(rel, text.encode("utf-8"))

    def write_bytes(self, rel: str, data: bytes) -> None:
        """Write one output file, after checking it parses as what its name says."""
        from tactilemake.io.verify import check_file

        try:
            check_file(rel, data)
        except ValueError as exc:
            raise StageError(self.job.task, f"{exc}; not written. This is a bug, please report it") from None
        if self.before_write is not None:
            self.before_write(rel)
        write_bytes(self.out / rel, data)
        self.written.append(rel)


def identity_values(spec: Any) -> dict[str, Any]:
    """The exhibit's identity, which every writer puts into its files (a writer's ``values``)."""
    m = spec.model
    return {"name": m.name, "title": m.title, "artist": m.artist, "year": m.year}


def spec_field(problem: InputProblem, drawing_field: str = "source") -> str:
    """The spec field an input problem comes from; ``drawing_field`` is the source's drawing."""
    field = getattr(problem, "field", None)  # a task's own problem that names its field
    if isinstance(field, str):
        return field
    if isinstance(problem, AreaProblem):
        return f"areas.{problem.area}" + (f".{problem.part}" if problem.part else "")
    if isinstance(problem, RelationProblem):
        return "depth" if problem.index is None else f"depth[{problem.index}]"
    if isinstance(problem, ScaleProblem):
        return "width_mm"
    if isinstance(problem, DrawingProblem):
        return drawing_field
    return ""
