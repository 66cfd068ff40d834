"""What a build did, task by task (standard library only: the no-op path uses it too)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass
class TaskReport:
    name: str
    status: str  # "run" | "up-to-date" | "failed"
    seconds: float
    message: str = ""


@dataclass
class BuildReport:
    tasks: list[TaskReport] = field(default_factory=list)

    def count(self, status: str) -> int:
        return sum(1 for t in self.tasks if t.status == status)

    @property
    def ok(self) -> bool:
        return self.count("failed") == 0

    def summary(self) -> str:
        return (
            f"built {self.count('run')}, up to date {self.count('up-to-date')}, failed {self.count('failed')}"
        )

    def as_json(self) -> dict[str, Any]:
        return {
            "tasks": [
                {"name": t.name, "status": t.status, "seconds": round(t.seconds, 3)} for t in self.tasks
            ]
        }

    @classmethod
    def all_up_to_date(cls, names: list[str]) -> BuildReport:
        return cls([TaskReport(n, "up-to-date", 0.0) for n in names])
