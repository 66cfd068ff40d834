"""One error base for everything tactilemake reports to a user."""

from __future__ import annotations


class TactileError(Exception):
    """A problem the user can fix; the CLI prints it without a traceback and exits 1."""


class SpecError(TactileError):
    """Problems in one spec or recipe file, each pointing at a line and a field.

    ``problems`` holds ``(line, field, message)`` tuples; ``line`` may be None.
    """

    def __init__(self, path: str, problems: list[tuple[int | None, str, str]]):
        self.path = path
        self.problems = sorted(problems, key=lambda p: (p[0] or 0, p[1]))
        super().__init__(self._format())

    def _format(self) -> str:
        lines = []
        for line, field, message in self.problems:
            where = f"{self.path}:{line}" if line else self.path
            lines.append(f"{where}: {field}: {message}" if field else f"{where}: {message}")
        return "\n".join(lines)


class StageError(TactileError):
    """A stage could not run on its inputs (bad image, unsolvable geometry...)."""

    def __init__(self, task: str, message: str):
        self.task = task
        super().__init__(f"{task}: {message}")


class InputError(ValueError):
    """Raised by a pure stage when an input that came from the spec is unusable.

    ``field`` is the spec field it came from (``areas.sky``), so the build can
    point back into the spec file.
    """

    def __init__(self, field: str, message: str):
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}")
