"""What each task said, kept beside its receipt, so that an up-to-date task says it again.

A warning printed once, by the build that ran the task, is lost to every later CI log; so after
each task succeeds, its warnings and notes are recorded in ``out/<spec>/.build/remarks.json``
together with the receipt they belong to (its configuration key and inputs hash). An up-to-date
task repeats the remarks of a record that matches its receipt. A task whose receipt holds but
whose record is missing or belongs to another run (a build killed between the two writes) is
made to run again before doit checks it (:func:`rerun_unrecorded`), so what it says is never
lost. Standard library only.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from tactilemake.core.files import write_text
from tactilemake.engine import paths, receipts

FILE = "remarks.json"


def record_path(project: Path, spec: str) -> Path:
    """out/<spec>/.build/remarks.json."""
    return paths.spec_dir(project, spec) / ".build" / FILE


def receipt_id(receipt: Path) -> list[str] | None:
    """What identifies the run a complete receipt records; None if there is no complete one."""
    data = receipts.read(receipt)
    if data is None or not data["config"] or data.get("pending"):
        return None
    return [data["config"], str(data.get("key", ""))]


class Records:
    """The remarks records of a project's specs, read once, written after each change."""

    def __init__(self, project: Path):
        self.project = project
        self._specs: dict[str, dict[str, Any]] = {}

    def _of(self, spec: str) -> dict[str, Any]:
        if spec not in self._specs:
            try:
                data = json.loads(record_path(self.project, spec).read_text(encoding="utf-8"))
            except (OSError, ValueError):
                data = {}
            self._specs[spec] = data if isinstance(data, dict) else {}
        return self._specs[spec]

    def get(self, spec: str, task: str, receipt: Path) -> list[tuple[str, str]] | None:
        """The (level, text) remarks of ``task``'s last run if they belong to its receipt, else None."""
        rid = receipt_id(receipt)
        return None if rid is None else self.said(spec, task, rid)

    def said(self, spec: str, task: str, rid: list[str]) -> list[tuple[str, str]] | None:
        """The (level, text) remarks of ``task``'s run identified by ``rid`` (see :func:`receipt_id`)."""
        entry = self._of(spec).get(task)
        if not isinstance(entry, dict) or entry.get("receipt") != rid:
            return None
        said = entry.get("remarks")
        if not isinstance(said, list) or not all(
            isinstance(r, list) and len(r) == 2 and all(isinstance(x, str) for x in r) for r in said
        ):
            return None
        return [(level, text) for level, text in said]

    def put(self, spec: str, task: str, receipt: Path, said: list[tuple[str, str]]) -> None:
        """Record what ``task`` said in the run its receipt (just written) records."""
        rid = receipt_id(receipt)
        if rid is None:
            return
        entry = {"receipt": rid, "remarks": [list(r) for r in said]}
        records = self._of(spec)
        if records.get(task) == entry:
            return
        records[task] = entry
        write_text(record_path(self.project, spec), json.dumps(records, indent=1, sort_keys=True) + "\n")

    def keep_only(self, spec: str, tasks: set[str]) -> None:
        """Forget the records of tasks no longer planned."""
        records = self._of(spec)
        gone = [t for t in records if t not in tasks]
        if gone:
            for t in gone:
                del records[t]
            write_text(record_path(self.project, spec), json.dumps(records, indent=1, sort_keys=True) + "\n")


def rerun_unrecorded(project: Path, tasks: list[tuple[str, str, Path]], records: Records) -> None:
    """Make tasks whose complete receipt has no matching remarks record run again.

    ``tasks`` holds (spec name, task name, receipt path). The receipt is rewritten as pending,
    with the files it lists, so it stays the owner of those files (see :mod:`receipts`).
    """
    for spec, task, receipt in tasks:
        if receipt_id(receipt) is not None and records.get(spec, task, receipt) is None:
            data = receipts.read(receipt)
            receipts.write_pending(receipt, data, [], project)
