"""Input files that a stage's own spec fields name (``painting``, correction layers): the same
checks the spec language makes of the source's files, as a stage's ``check`` problems."""

from __future__ import annotations

from pathlib import Path
from typing import Any


def file_problem(spec: Any, rel: str, suffixes: tuple[str, ...]) -> str | None:
    """What is wrong with a file written in the spec (relative, inside the project, there, of an
    accepted suffix), or None."""
    if Path(rel).is_absolute():
        return f"{rel!r} is absolute; write it relative to the spec file"
    full = spec.resolve(rel)
    project = Path(spec.project).resolve()
    if not full.is_relative_to(project):
        return f"{rel!r} escapes the project directory {str(project)!r}; keep inputs inside the project"
    shown = str(full.relative_to(project))
    if not full.is_file():
        return f"file not found: {shown}"
    if full.suffix.lower() not in suffixes:
        return (
            f"{shown} is a {full.suffix or 'file without extension'}; expected one of: {', '.join(suffixes)}"
        )
    return None


def shown(job: Any, path: str) -> str:
    """A file as messages show it: relative to the project."""
    p = Path(path)
    return str(p.relative_to(job.project)) if job.project and p.is_relative_to(job.project) else str(p)


def field_error(job: Any, field: str, message: str) -> Exception:
    """A problem with one spec field found while a task runs: the spec's file, line and field."""
    from tactilemake.core.errors import SpecError
    from tactilemake.speclang.yamlfile import nearest_line

    return SpecError(job.spec_file, [(nearest_line(job.lines, field), field, message)])
