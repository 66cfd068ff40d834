"""The Python API the command line sits on: build, validate, clean, and the pieces they use.

    from tactilemake import api
    report = api.build(Path("museum"), ["specs/madonna.yaml"], jobs=2)
    print(report.summary())

Errors a user can fix are :class:`tactilemake.core.errors.TactileError`. Importing this module
is cheap: a no-op build loads neither pydantic nor doit.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path
from typing import IO, TYPE_CHECKING

from tactilemake.core.errors import SpecError, SpecErrors, TactileError
from tactilemake.engine.report import BuildReport, Remark

if TYPE_CHECKING:
    from tactilemake.engine.plan import PlannedTask
    from tactilemake.recipes import RecipeSet
    from tactilemake.speclang.model import SpecFile

DEFAULT_TARGET = "specs"
#: A task name on the command line: ``<spec>:<stage>`` or ``<spec>:<stage>@<output>``.
TASK_NAME = re.compile(r"[a-z0-9][a-z0-9_-]*:[^\s/:]+")


def split_targets(project: Path, targets: list[str] | tuple[str, ...]) -> tuple[list[str], list[str]]:
    """``targets`` as (spec files and folders, task names). A target is a task name if it looks
    like one (``madonna:nest``) and no file of that name exists."""
    paths, names = [], []
    for target in targets:
        path = Path(target)
        if TASK_NAME.fullmatch(target) and not (path if path.is_absolute() else project / path).exists():
            names.append(target)
        else:
            paths.append(target)
    return paths, names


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


def select(tasks: list[PlannedTask], names: list[str]) -> list[PlannedTask]:
    """The tasks ``names`` name and every task they need, upstream first.

    ``<spec>:<stage>`` names the stage's task and its variants (``<spec>:<stage>@<output>``).
    An unknown name is a :class:`TactileError` that lists the known ones.
    """
    import difflib

    by_name = {t.name: t for t in tasks}
    wanted: set[str] = set()
    for name in names:
        found = [t for t in by_name if t == name or t.startswith(f"{name}@")]
        if not found:
            close = difflib.get_close_matches(name, list(by_name), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise TactileError(f"{name}: no such task{hint}; the tasks are: {', '.join(by_name)}")
        wanted.update(found)
    todo = list(wanted)
    while todo:
        for up in by_name[todo.pop()].upstream:
            if up not in wanted:
                wanted.add(up)
                todo.append(up)
    return [t for t in tasks if t.name in wanted]


def plan_targets(project: Path, targets: list[str] | tuple[str, ...] = ()) -> list[PlannedTask]:
    """The tasks of the specs ``targets`` name, or of the task names among them and what they need."""
    paths, names = split_targets(project, targets)
    tasks = plan(*load(project, paths))
    return select(tasks, names) if names else tasks


def build(
    project: Path,
    targets: list[str] | tuple[str, ...] = (),
    *,
    jobs: int = 1,
    stream: IO[str] | None = None,
    cache: bool = True,
    executor: str = "doit",
    address: str = "",
) -> BuildReport:
    """Bring every output of the specs up to date; return what happened to each task.

    ``targets`` are spec files and folders (default: specs/), or task names (``madonna:nest``):
    then only those tasks of the specs in specs/ (or in the folders given) and the tasks they
    need are brought up to date. One build of a project runs at a time: a second one waits for
    the first (see :mod:`tactilemake.engine.lock`). ``jobs`` is capped by the task count and
    the processors.

    With a shared cache in the project's configuration (docs/cache.md) and ``cache`` true, every
    task first looks for its result there and publishes what it computes (if the configuration
    lets it write). ``executor`` "local" or "dask" first builds each spec as one task of a pool of
    ``jobs`` exhibit builds or of a Dask cluster (``address``, or a LocalCluster), through the
    cache, and then takes their results from it (:mod:`tactilemake.engine.distribute`).
    """
    import os

    from tactilemake.engine import stamp

    if jobs < 1:
        raise TactileError(f"-j/--jobs must be at least 1, got {jobs}")
    spec_targets, names = split_targets(project, targets)
    paths = spec_paths(project, spec_targets)
    done = None if names else stamp.still_built(project, paths)
    if done is not None:  # nothing changed since the last complete build
        return _still_built(done, stream or sys.stdout)

    from tactilemake.engine import paths as out_paths
    from tactilemake.engine import receipts
    from tactilemake.engine.lock import project_lock
    from tactilemake.engine.project import load_specs
    from tactilemake.engine.runner import remove_unplanned, run_tasks, written_files

    # Signatures of the inputs first: an edit saved during the build must not count as built.
    before = stamp.snapshot(project, paths, [])
    specs, recipes = load_specs(project, paths)  # a spec with mistakes stops here, out/ untouched
    tasks = plan(specs, recipes)
    shared, config = _shared_cache(project) if cache else (None, None)
    chosen = select(tasks, names) if names else tasks
    out = str(out_paths.out_root(project))
    files = [f for t in tasks for f in t.file_dep if not f.startswith(out)]
    before.update({f: sig for f, sig in stamp.snapshot(project, [], files).items() if f not in before})
    with project_lock(project):
        done = (
            None if names else stamp.still_built(project, paths)
        )  # the build we waited for may have done it
        if done is not None:
            return _still_built(done, stream or sys.stdout)
        folders = [Path(t.job.receipt).parent for t in tasks]
        folders += [Path(target.rstrip("/")) for t in tasks for target in t.targets if target.endswith("/")]
        receipts.check_no_links(project, [Path(t.job.out) for t in tasks] + folders)
        remove_unplanned(project, [s.name for s in specs], tasks)  # the whole plan, even for a few tasks
        elsewhere: list[dict] = []
        if executor != "doit":
            from tactilemake.engine.distribute import distributed_build

            wanted = {t.job.spec for t in chosen}
            elsewhere = distributed_build(
                project,
                [s for s in specs if s.name in wanted],
                chosen,
                shared,
                executor=executor,
                workers=jobs,
                address=address,
                dask=config.dask if config is not None else _no_dask(),
                stream=stream or sys.stdout,
            )
        jobs = max(1, min(jobs, len(chosen), os.cpu_count() or 1))
        with _term_as_interrupt():
            report = run_tasks(chosen, project, jobs=jobs, stream=stream or sys.stdout, cache=shared)
        if shared is not None and shared.write:
            _record_times(shared, specs, tasks, report)
        if elsewhere:
            _check_taken(elsewhere, report, stream or sys.stdout)
        for spec in specs:  # folders whose files an earlier build wrote and this one took back
            receipts.remove_empty_dirs(out_paths.spec_dir(project, spec.name))
        from tactilemake.engine.site import index_path, write_site

        write_site(project, specs, report)  # out/index.html, the build report (docs/report.md)
        if report.ok and not names:
            # doit's own state and the report page too: if either is damaged or gone, the next
            # build goes through doit (and writes the page again).
            after = [str(out_paths.state_file(project)), str(index_path(project))]
            said = [(r.task, r.level, r.file, r.text) for r in report.remarks if r.level == "warning"]
            stamp.record(project, paths, before, after, written_files(tasks), [t.name for t in tasks], said)
    return report


def _shared_cache(project: Path):
    """The project's shared cache configuration (None: no cache) and its whole configuration;
    the cache is opened here, so a missing extra or a bad URL stops the build before any task."""
    from tactilemake.engine.cache import stage_cache
    from tactilemake.engine.config import load_config

    config = load_config(project)
    if config.cache is not None:
        stage_cache(config.cache)
    return config.cache, config


def _no_dask():
    from tactilemake.engine.config import DaskConfig

    return DaskConfig()


def _record_times(shared, specs: list[SpecFile], tasks: list[PlannedTask], report: BuildReport) -> None:
    """The seconds each fully built spec's stages took, for balancing CI shards (engine.shard)."""
    from tactilemake.engine.cache import stage_cache

    status = {t.name: t.status for t in report.tasks}
    seconds: dict[str, float] = {}
    for spec in specs:
        mine = [t.name for t in tasks if t.job.spec == spec.name]
        if mine and all(status.get(n) in ("run", "cached") for n in mine):
            seconds[spec.shown] = sum(report.stage_seconds.get(n, 0.0) for n in mine)
    import contextlib

    with contextlib.suppress(Exception):  # advisory only: shards then balance by the records they find
        stage_cache(shared).record_times(seconds)


def _check_taken(elsewhere: list[dict], report: BuildReport, stream: IO[str]) -> None:
    """After ``--executor``: every task an exhibit build finished must have come from the cache."""
    done = {name for r in elsewhere for name, status in r.get("tasks", {}).items() if status != "failed"}
    again = [t.name for t in report.tasks if t.status == "run" and t.name in done]
    if again:
        shown = ", ".join(again[:5]) + (f" and {len(again) - 5} more" if len(again) > 5 else "")
        report.remarks.append(
            Remark(
                again[0],
                "warning",
                "",
                f"{len(again)} tasks the exhibit builds had finished ran again here ({shown}): their results "
                "did not reach this machine through the shared cache; do the workers use the same cache?",
            )
        )
        stream.write(f"warning: {report.remarks[-1].text}\n")


def _still_built(done: tuple[list[str], list[tuple[str, str, str, str]]], stream: IO[str]) -> BuildReport:
    """The report of a no-op build: every task up to date, their warnings said again."""
    report = BuildReport.all_up_to_date(done[0], [Remark(*said) for said in done[1]])
    for remark in report.remarks:
        stream.write(remark.line() + "\n")
    return report


def _term_as_interrupt():
    """SIGTERM (a CI job cancelled) stops the build as Ctrl-C does: doit saves what finished."""
    import contextlib
    import signal
    import threading

    @contextlib.contextmanager
    def handler():
        if threading.current_thread() is not threading.main_thread():
            yield
            return

        def stop(signum, frame):
            raise KeyboardInterrupt

        old = signal.signal(signal.SIGTERM, stop)
        try:
            yield
        finally:
            signal.signal(signal.SIGTERM, old)

    return handler()


def validate(project: Path, targets: list[str] | tuple[str, ...] = ()) -> tuple[list[SpecFile], list[Remark]]:
    """Load the specs and run the checks that read their input files; build nothing.

    Returns the specs and what a build would warn about them before any height is solved: the
    remarks of the stages that read only input files (``areas``: unnamed areas, with seeds to
    paste into the spec), recorded by the last build on the same inputs or found here.
    """
    from tactilemake.engine.project import input_problems, source_remarks

    specs, recipes = load(project, targets)
    errors = []
    for spec in specs:
        problems = input_problems(spec, recipes)
        if problems:
            errors.append(SpecError(spec.shown, problems))
    if errors:
        raise SpecErrors(errors)
    return specs, source_remarks(project, plan(specs, recipes))


def report(project: Path, targets: list[str] | tuple[str, ...] = ()) -> Path:
    """Write out/index.html again from what out/ holds, building nothing; returns its path. The
    specs (default: specs/) give the exhibits' titles and outputs."""
    from tactilemake.engine import paths, receipts
    from tactilemake.engine.lock import project_lock
    from tactilemake.engine.site import write_site

    specs, _ = load(project, targets)
    with project_lock(project):
        receipts.check_no_links(project, [paths.out_root(project)])  # as a build refuses a linked out/
        return write_site(project, specs)


def clean(project: Path, targets: list[str] | tuple[str, ...] = ()) -> tuple[list[Path], list[Path]]:
    """Delete what the specs built: every file their receipts list. Returns the folders emptied
    and removed, and the files left because no build of theirs wrote them."""
    from tactilemake.engine import paths, receipts, stamp
    from tactilemake.engine.lock import project_lock
    from tactilemake.engine.remarks import record_path
    from tactilemake.engine.runner import forget

    specs, recipes = load(project, targets)
    removed, left = [], []
    with project_lock(project):
        forget(plan(specs, recipes), project)
        stamp.forget(project)
        for spec in specs:
            folder = paths.spec_dir(project, spec.name)
            if not folder.exists() and not folder.is_symlink():
                continue
            if folder.is_symlink():
                raise TactileError(
                    f"{folder.relative_to(project)} is a symbolic link; clean deletes nothing through it"
                )
            mine = folder / ".build" / receipts.FOLDER
            for receipt in sorted(mine.glob("*.json")) if mine.is_dir() and not mine.is_symlink() else []:
                data = receipts.read(receipt)
                if data is not None:
                    receipts.forget_files(project, data)
                receipt.unlink()
            record = record_path(project, spec.name)
            if record.is_file() and not record.is_symlink():
                record.unlink()
            receipts.remove_empty_dirs(folder)
            if folder.exists():
                left += sorted(p for p in folder.rglob("*") if not p.is_dir())
            else:
                removed.append(folder)
    return removed, left


def shard_specs(
    project: Path, targets: list[str] | tuple[str, ...], shard: tuple[int, int]
) -> tuple[list[Path], dict]:
    """The spec files of shard ``(i, N)`` among those ``targets`` name, and what the shard's
    manifest records of the assignment (see :mod:`tactilemake.engine.shard`)."""
    import os

    from tactilemake.engine.shard import assign, assignment_digest

    paths, names = split_targets(project, targets)
    if names:
        raise TactileError("--shard takes spec files and folders, not task names")
    found = spec_paths(project, paths)
    rel = [os.path.relpath(p, project) for p in found]
    config, _ = _shared_cache(project)
    seconds: dict[str, float] = {}
    if config is not None:
        from tactilemake.engine.cache import stage_cache

        try:
            seconds = stage_cache(config).times(rel)
        except Exception:  # no records: every shard falls back to the stable hash alike
            seconds = {}
    index, count = shard
    where = assign(rel, seconds, count)
    mine = [p for p, r in zip(found, rel, strict=True) if where[r] == index]
    info = {
        "index": index,
        "count": count,
        "assignment": assignment_digest(rel, seconds, count),
        "specs": rel,
    }
    return mine, info


def build_manifest(project: Path, paths: list[Path], shard: dict | None = None) -> dict:
    """The build manifest of the specs at ``paths``: per spec file, the output files its last
    build wrote, by sha256 (from the receipts of its writer tasks)."""
    import os

    from tactilemake.engine import receipts
    from tactilemake.engine.project import load_specs
    from tactilemake.engine.shard import manifest
    from tactilemake.tasks.catalog import catalog

    exhibits: dict[str, dict] = {}
    if paths:
        specs, recipes = load_specs(project, paths)
        stages = catalog()
        tasks = plan(specs, recipes)
        for spec in specs:
            files: dict[str, str] = {}
            for task in tasks:
                if task.job.spec == spec.name and stages[task.job.stage].MAKES is None:
                    data = receipts.read(Path(task.job.receipt))
                    if data is not None and data["config"]:
                        files.update(data["files"])
            exhibits[os.path.relpath(spec.path, project)] = {
                "name": spec.name,
                "files": dict(sorted(files.items())),
            }
    return manifest(project, exhibits, shard)


def verify_determinism(
    project: Path,
    targets: list[str] | tuple[str, ...] = (),
    *,
    sample: int = 3,
    stream: IO[str] | None = None,
):
    """Build a sample of the specs twice, in separate processes with different hash seeds and
    no shared cache, and compare every file; see :mod:`tactilemake.engine.determinism`."""
    from tactilemake.engine.determinism import verify

    specs, recipes = load(project, targets)
    return verify(project, specs, plan(specs, recipes), sample=sample, stream=stream or sys.stdout)
