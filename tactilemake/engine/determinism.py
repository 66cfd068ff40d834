"""The determinism gate: the same spec and inputs must give the same bytes, on any machine.

``tactilemake verify-determinism [--sample N]`` copies each sampled exhibit's inputs (its spec,
the files it names, the recipes) into two scratch projects and builds each in a process of its
own, at once, with another ``PYTHONHASHSEED`` and no shared cache, then compares the sha256 of
every file the builds wrote under ``out/<spec>/`` (outputs, intermediates and receipts). The
sample is the first N specs in the order of the sha256 of their paths, so it is the same on every
run and spread over the project. A shared cache relies on this: its first writer wins, and a
stage that is not deterministic would make machines disagree.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from tactilemake.core.digest import file_digest
from tactilemake.engine import paths
from tactilemake.engine.distribute import bundle

SEEDS = ("1", "2")


@dataclass
class Verdict:
    specs: list[str] = field(default_factory=list)  # project-relative spec files compared
    files: int = 0  # files compared
    differ: list[str] = field(default_factory=list)  # "spec: file" that differ or exist once
    failed: list[str] = field(default_factory=list)  # "spec: why" for builds that failed

    @property
    def ok(self) -> bool:
        return not self.differ and not self.failed


def sample_specs(specs: list[Any], count: int) -> list[Any]:
    order = sorted(specs, key=lambda s: hashlib.sha256(s.shown.encode()).hexdigest())
    return order[: max(0, count)]


def _tree(root: Path) -> dict[str, str]:
    return {str(p.relative_to(root)): file_digest(p) for p in sorted(root.rglob("*")) if p.is_file()}


def differences(a: dict[str, str], b: dict[str, str]) -> list[str]:
    """The files (relative path -> sha256 in each build) whose bytes differ or that one build lacks."""
    return sorted(name for name in set(a) | set(b) if a.get(name) != b.get(name))


def verify(project: Path, specs: list[Any], tasks: list[Any], *, sample: int, stream: IO[str]) -> Verdict:
    verdict = Verdict()
    with tempfile.TemporaryDirectory(prefix="tactilemake-determinism-") as tmp:
        for spec in sample_specs(specs, sample):
            inputs = [f for t in tasks if t.job.spec == spec.name for f in t.job.files]
            files = bundle(project, spec.path, inputs)
            runs = []
            for seed in SEEDS:
                root = Path(tmp) / f"{spec.name}-{seed}"
                for rel, src in files.items():
                    (root / rel).parent.mkdir(parents=True, exist_ok=True)
                    shutil.copyfile(src, root / rel)
                env = {**os.environ, "PYTHONHASHSEED": seed}
                env.pop("TACTILEMAKE_CACHE_CONFIG", None)
                cmd = [
                    sys.executable,
                    "-m",
                    "tactilemake",
                    "-C",
                    str(root),
                    "build",
                    spec.shown,
                    "--no-cache",
                ]
                runs.append(
                    (root, subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT))
                )
            trees = []
            for root, proc in runs:
                said, _ = proc.communicate()
                if proc.returncode != 0:
                    last = said.decode(errors="replace").strip().splitlines()[-1:] or ["(nothing said)"]
                    verdict.failed.append(f"{spec.shown}: the build failed ({last[0]})")
                trees.append(_tree(paths.spec_dir(root, spec.name)))
            verdict.specs.append(spec.shown)
            a, b = trees
            differ = differences(a, b)
            verdict.files += len(set(a) | set(b))
            verdict.differ += [f"{spec.shown}: out/{spec.name}/{name}" for name in differ]
            stream.write(
                f"{spec.shown}: {len(set(a) | set(b))} files, {'DIFFERENT' if differ else 'identical'}\n"
            )
            stream.flush()
    return verdict
