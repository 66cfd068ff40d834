"""A Job: everything one task's action needs, as plain picklable data."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tactilemake import __version__


def digest(data: Any) -> str:
    """sha256 of canonical JSON."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return hashlib.sha256(text.encode()).hexdigest()


def file_digest(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


@dataclass(frozen=True)
class Job:
    task: str  # "madonna:areas"
    stage: str
    spec: str  # spec name
    spec_file: str  # as shown in messages
    lines: dict[str, int]  # spec field -> line, to point errors back into the spec
    params: dict[str, Any]
    values: Any  # the spec values the stage reads
    files: tuple[str, ...]  # absolute input files named by the spec
    inputs: dict[str, str]  # upstream stage -> its folder (absolute)
    out: str  # this task's folder (absolute)
    config_key: str  # hash of this stage's and its upstream stages' configuration
    format: str | None = None  # the file format the recipe asks of a writer
    kind: str = ""  # the output kind (recipe) this task was planned for

    @property
    def out_dir(self) -> Path:
        return Path(self.out)

    def input_dir(self, stage: str) -> Path:
        return Path(self.inputs[stage])

    def key(self, upstream_keys: list[str] = (), file_digests: list[str] = ()) -> str:
        """Hash of everything the output depends on: configuration and input contents."""
        return digest([__version__, self.config_key, list(upstream_keys), list(file_digests)])

    def metadata(self, key: str) -> dict[str, str]:
        return {
            "spec": self.spec,
            "task": self.task,
            "generator": f"tactilemake {__version__}",
            "inputs-sha256": key,
        }
