"""What a build did, task by task, what the tasks said, and the same as JSON for CI.

Standard library only: the no-op path uses it too.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

#: A problem as ``build --json`` gives it: where in which spec, and what (file, line, field may be None).
ProblemJSON = dict[str, Any]


@dataclass(frozen=True)
class Remark:
    """A warning or a note a task gave about its spec."""

    task: str
    level: str  # "warning" | "note"
    file: str  # the spec file, as shown in messages
    text: str

    def line(self) -> str:
        """As printed: ``warning: specs/madonna.yaml: ...``."""
        return f"{self.level}: {self.file}: {self.text}"

    def as_json(self) -> dict[str, str]:
        return {"task": self.task, "file": self.file, "message": self.text}

    @classmethod
    def parse(cls, task: str, file: str, line: str) -> Remark:
        """The remark a task returned as ``line`` (see :meth:`line`)."""
        level, _, rest = line.partition(": ")
        if level not in ("warning", "note"):
            level, rest = "warning", line
        return cls(task, level, file, rest.removeprefix(f"{file}: "))


@dataclass
class TaskReport:
    name: str
    status: str  # "run" | "cached" (taken from the shared cache) | "up-to-date" | "failed"
    seconds: float
    message: str = ""
    #: The spec problems a failure points at (see :func:`problem_json`).
    problems: list[ProblemJSON] = field(default_factory=list)

    def as_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"name": self.name, "status": self.status, "seconds": round(self.seconds, 3)}
        if self.status == "failed":
            out.update(message=self.message, problems=self.problems)
        return out


@dataclass
class BuildReport:
    tasks: list[TaskReport] = field(default_factory=list)
    #: What the tasks said, in the order they said it; an up-to-date task says it again.
    remarks: list[Remark] = field(default_factory=list)
    #: Seconds each task's stage took to compute (for a cached task: when it was computed).
    stage_seconds: dict[str, float] = field(default_factory=dict)

    def count(self, status: str) -> int:
        return sum(1 for t in self.tasks if t.status == status)

    @property
    def ok(self) -> bool:
        return self.count("failed") == 0

    def summary(self) -> str:
        cached = f", from cache {self.count('cached')}" if self.count("cached") else ""
        return (
            f"built {self.count('run')}{cached}, up to date {self.count('up-to-date')}, "
            f"failed {self.count('failed')}"
        )

    def as_json(self) -> dict[str, Any]:
        """The report ``build --json`` prints (see README.md, "Build reports for CI")."""
        return {
            "ok": self.ok,
            "summary": self.summary(),
            "tasks": [t.as_json() for t in self.tasks],
            "warnings": [r.as_json() for r in self.remarks if r.level == "warning"],
            "notes": [r.as_json() for r in self.remarks if r.level == "note"],
            "errors": [],
        }

    @classmethod
    def all_up_to_date(cls, names: list[str], remarks: list[Remark] | None = None) -> BuildReport:
        return cls([TaskReport(n, "up-to-date", 0.0) for n in names], list(remarks or ()))


def problem_json(file: str | None, line: int | None, field: str, message: str) -> ProblemJSON:
    return {"file": file, "line": line, "field": field or None, "message": message}


def error_problems(exc: BaseException) -> list[ProblemJSON]:
    """The problems of an error that stopped a command: one per spec problem, or its text."""
    from tactilemake.core.errors import SpecError, SpecErrors

    if isinstance(exc, SpecErrors):
        return [p for e in exc.errors for p in error_problems(e)]
    if isinstance(exc, SpecError):
        return [problem_json(exc.path, line, f, message) for line, f, message in exc.problems]
    return [problem_json(None, None, "", str(exc))]


def stopped_json(problems: list[ProblemJSON]) -> dict[str, Any]:
    """``build --json`` for a build that stopped before or outside its tasks (a spec error)."""
    return {"ok": False, "summary": None, "tasks": [], "warnings": [], "notes": [], "errors": problems}
