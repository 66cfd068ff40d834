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


class SpecErrors(TactileError):
    """The problems of several spec files, reported at once: one :class:`SpecError` per file."""

    def __init__(self, errors: list[SpecError]):
        self.errors = errors
        super().__init__("\n".join(str(e) for e in errors))


class StageError(TactileError):
    """A stage could not run on its inputs (bad image, unsolvable geometry...)."""

    def __init__(self, task: str, message: str):
        self.task = task
        super().__init__(f"{task}: {message}")


class InputProblem(ValueError):
    """Raised by a pure stage or a reader when an input is unusable, said in the stage's own terms.

    Stages know areas, drawings and relations, not spec fields; the task layer turns a problem
    into the spec field and line it came from (see :func:`tactilemake.tasks.base.spec_field`).
    """

    def __init__(self, message: str):
        self.message = message
        super().__init__(message)


class AreaProblem(InputProblem):
    """About one named area (``part``: one of its settings, such as ``min_layer``)."""

    def __init__(self, area: str, message: str, part: str = ""):
        self.area = area
        self.part = part
        super().__init__(message)


class DrawingProblem(InputProblem):
    """About the source drawing or image as a whole."""


class ScaleProblem(InputProblem):
    """About the size of the source on the object (its width in mm against its pixels)."""


class RelationProblem(InputProblem):
    """About depth relation ``index`` of the spec, or the relations as a whole (None)."""

    def __init__(self, index: int | None, message: str):
        self.index = index
        super().__init__(message)
