"""Typed intermediate results that save themselves into a folder and load back.

An artifact is a frozen dataclass. It knows its own file names: a JSON file named after the
artifact (``areas.json``) holding its schema version, the key of the task that made it and its
small fields, and ``.npy`` files for its arrays. Stages declare the artifact types they read and
make; the planner connects them by type, never by the name of the stage that made one.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, ClassVar, TypeVar

from tactilemake.core.files import read_json, read_npy, write_json, write_npy

A = TypeVar("A", bound="Artifact")


class ArtifactError(ValueError):
    """A saved artifact is missing, damaged or of another schema version."""


@dataclasses.dataclass(frozen=True)
class Artifact:
    """Base of the artifact types.

    Subclasses set ``name`` (the stem of their JSON file), ``schema`` (bumped whenever the
    saved form changes) and ``arrays`` (their array fields, each saved as ``<field>.npy``), and
    implement :meth:`to_json` and :meth:`from_json` for everything else.
    """

    name: ClassVar[str]
    schema: ClassVar[int] = 1
    arrays: ClassVar[tuple[str, ...]] = ()

    #: Inputs hash of the task that made it (set by engine.execute.run_job when it saves the artifact).
    key: str = dataclasses.field(default="", kw_only=True)

    @classmethod
    def files(cls) -> tuple[str, ...]:
        """Every file the artifact writes into its folder."""
        return (*(f"{a}.npy" for a in cls.arrays), f"{cls.name}.json")

    def to_json(self) -> dict[str, Any]:
        """The fields other than ``arrays`` and ``key``, as JSON data."""
        raise NotImplementedError

    @classmethod
    def from_json(cls: type[A], data: dict[str, Any], arrays: dict[str, Any]) -> A:
        raise NotImplementedError

    def save(self, folder: Path) -> None:
        """Write the arrays first and the JSON file last: a folder whose JSON file is there is whole."""
        for a in self.arrays:
            write_npy(folder / f"{a}.npy", getattr(self, a))
        write_json(folder / f"{self.name}.json", {"schema": self.schema, "key": self.key, **self.to_json()})

    @classmethod
    def load(cls: type[A], folder: Path) -> A:
        path = folder / f"{cls.name}.json"
        try:
            data = read_json(path)
            if not isinstance(data, dict) or data.get("schema") != cls.schema:
                raise ArtifactError(f"{path} holds another schema than {cls.schema}")
            key = data.pop("key")
            data.pop("schema")
            arrays = {a: read_npy(folder / f"{a}.npy") for a in cls.arrays}
            return dataclasses.replace(cls.from_json(data, arrays), key=key)
        except ArtifactError:
            raise
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise ArtifactError(f"{folder}: cannot load the {cls.name} artifact ({exc})") from exc
