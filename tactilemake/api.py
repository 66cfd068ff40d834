"""The Python API the command line sits on: build, validate, clean, and the pieces they use.

    from tactilemake import api
    report = api.build(Path("museum"), ["specs/madonna.yaml"], jobs=2)
    print(report.summary())

Errors a user can fix are :class:`tactilemake.core.errors.TactileError`. Importing this module
is cheap: a no-op build loads neither pydantic nor doit.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import IO, TYPE_CHECKING

from tactilemake.core.errors import SpecError, TactileError
from tactilemake.engine.report import BuildReport

if TYPE_CHECKING:
    from tactilemake.engine.plan import PlannedTask
    from tactilemake.recipes import RecipeSet
    from tactilemake.speclang.model import SpecFile

DEFAULT_TARGET = "specs"


def spec_paths(project: Path, targets: list[str] | tuple[str, ...] = ()) -> list[Path]:
    """The spec files ``targets`` name (files, or folders: the specs directly in them)."""
    found: list[Path] = []
    for target in targets or [DEFAULT_TARGET]:
        path = Path(target)
        # Like make -C and git -C: relative targets are relative to the project directory.
        path = path if path.is_absolute() else project / path
        if path.is_dir():
            # The specs directly in the folder: its subfolders hold their drawings.
            found.extend(sorted(p for p in path.iterdir() if p.suffix in (".yaml", ".yml") and p.is_file()))
        elif path.is_file():
            found.append(path)
        else:
            raise SpecError(target, [(None, "", "no such spec file or folder")])
    unique = list(dict.fromkeys(p.resolve() for p in found))
    if not unique:
        raise SpecError(" ".join(targets or [DEFAULT_TARGET]), [(None, "", "no *.yaml specs found")])
    return unique


def load(project: Path, targets: list[str] | tuple[str, ...] = ()) -> tuple[list[SpecFile], RecipeSet]:
    """The validated specs ``targets`` name, and the recipes in force."""
    from tactilemake.engine.project import load_specs

    return load_specs(project, spec_paths(project, targets))


def plan(specs: list[SpecFile], recipes: RecipeSet) -> list[PlannedTask]:
    """Every task that builds the specs' outputs, upstream first."""
    from tactilemake.engine.plan import plan_spec

    return [t for spec in specs for t in plan_spec(spec, recipes)]


def build(
    project: Path, targets: list[str] | tuple[str, ...] = (), *, jobs: int = 1, stream: IO[str] | None = None
) -> BuildReport:
    """Bring every output of the specs up to date; return what happened to each task."""
    from tactilemake.engine import stamp

    paths = spec_paths(project, targets)
    done = stamp.still_built(project, paths)
    if done is not None:  # nothing changed since the last complete build
        return BuildReport.all_up_to_date(done)

    from tactilemake.engine import paths as out_paths
    from tactilemake.engine.project import load_specs
    from tactilemake.engine.runner import remove_unplanned, run_tasks, written_files

    # Signatures of the inputs first: an edit saved during the build must not count as built.
    before = stamp.snapshot(project, paths, [])
    specs, recipes = load_specs(project, paths)
    tasks = plan(specs, recipes)
    out = str(out_paths.out_root(project))
    files = [f for t in tasks for f in t.file_dep if not f.startswith(out)]
    before.update({f: sig for f, sig in stamp.snapshot(project, [], files).items() if f not in before})
    remove_unplanned(project, [s.name for s in specs], tasks)
    report = run_tasks(tasks, project, jobs=max(1, jobs), stream=stream or sys.stdout)
    if report.ok:
        # doit's own state too: if it is damaged or reset, the next build goes through doit.
        after = [str(out_paths.state_file(project))]
        stamp.record(project, paths, before, after, written_files(tasks), [t.name for t in tasks])
    return report


def validate(project: Path, targets: list[str] | tuple[str, ...] = ()) -> list[SpecFile]:
    """Load the specs and run the checks that read their input files; build nothing."""
    from tactilemake.engine.project import input_problems

    specs, recipes = load(project, targets)
    errors = []
    for spec in specs:
        problems = input_problems(spec, recipes)
        if problems:
            errors.append(str(SpecError(spec.shown, problems)))
    if errors:
        raise TactileError("\n".join(errors))
    return specs


def clean(project: Path, targets: list[str] | tuple[str, ...] = ()) -> list[Path]:
    """Delete what the specs built (out/<spec>/); return the folders removed."""
    import shutil

    from tactilemake.engine import paths, stamp
    from tactilemake.engine.runner import forget

    specs, recipes = load(project, targets)
    forget(plan(specs, recipes), project)
    stamp.forget(project)
    removed = []
    for spec in specs:
        folder = paths.spec_dir(project, spec.name)
        if folder.exists():
            shutil.rmtree(folder)
            removed.append(folder)
    return removed
