"""Run planned tasks with doit and report them: a line per task, a bar, a summary."""

from __future__ import annotations

import contextlib
import io
import os
import sys
import time
from pathlib import Path
from typing import IO, Any

from tactilemake.core.errors import TactileError
from tactilemake.engine import paths, receipts
from tactilemake.engine.plan import PlannedTask, to_doit
from tactilemake.engine.remarks import Records, rerun_unrecorded
from tactilemake.engine.report import BuildReport, Remark, TaskReport, problem_json


class Reporter:
    """doit reporter: records every task and what it said; prints each as it finishes.

    A task that runs has its warnings and notes recorded beside its receipt (see
    :mod:`tactilemake.engine.remarks`); an up-to-date task prints the warnings of its last run
    again.
    """

    def __init__(
        self,
        stream: IO[str],
        total: int,
        tasks: list[PlannedTask] | None = None,
        records: Records | None = None,
    ):
        self.stream = stream
        self.total = total
        self.report = BuildReport()
        self.jobs = {t.name: t.job for t in tasks or ()}
        self.records = records
        self._start: dict[str, float] = {}
        self._bar: Any = None
        self._bar_task: Any = None

    # doit calls these ------------------------------------------------------------------------------
    def initialize(self, tasks, selected_tasks):
        pass

    def get_status(self, task):
        pass

    def execute_task(self, task):
        self._start[task.name] = time.perf_counter()
        if self._bar is None and self.stream.isatty():
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

            self._bar = Progress(
                TextColumn("building"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("{task.description}"),
                transient=True,
            )
            self._bar.start()
            self._bar_task = self._bar.add_task("", total=self.total, completed=len(self.report.tasks))
        if self._bar is not None:
            self._bar.update(self._bar_task, description=task.name)

    def add_success(self, task):
        values = task.values if isinstance(task.values, dict) else {}
        self._done(task.name, "cached" if values.get("cache") == "hit" else "run")
        if isinstance(values.get("stage_seconds"), int | float):
            self.report.stage_seconds[task.name] = float(values["stage_seconds"])
        job = self.jobs.get(task.name)
        said = [Remark.parse(task.name, job.spec_file if job else "", line) for line in self._said(task)]
        self._tell(said)
        if job is not None and self.records is not None:
            try:
                self.records.put(job.spec, task.name, Path(job.receipt), [(r.level, r.text) for r in said])
            except OSError as exc:  # the next build runs the task again, to say it again
                self.say(f"{task.name}: its warnings could not be recorded ({exc.strerror}); it runs again")

    @staticmethod
    def _said(task) -> list[str]:
        said = (task.values or {}).get("warnings", ())
        return [s for s in said if isinstance(s, str)] if isinstance(said, list | tuple) else []

    def add_failure(self, task, fail):
        from doit.exceptions import TaskFailed

        message = fail.message if isinstance(fail, TaskFailed) else fail.get_msg()
        problems = getattr(fail, "problems", None)
        job = self.jobs.get(task.name)
        found = [problem_json(job.spec_file if job else None, *p) for p in problems or ()]
        self._done(task.name, "failed", message, found)

    def skip_uptodate(self, task):
        self.report.tasks.append(TaskReport(task.name, "up-to-date", 0.0))
        job = self.jobs.get(task.name)
        if job is not None and self.records is not None:
            # Warnings again, for every CI log; a note is said once, by the run that made it.
            said = self.records.get(job.spec, task.name, Path(job.receipt)) or []
            self._tell([Remark(task.name, lv, job.spec_file, text) for lv, text in said if lv == "warning"])
        self._advance()

    def _tell(self, said: list[Remark]) -> None:
        for remark in said:
            self.report.remarks.append(remark)
            self.say(remark.line())

    def skip_ignore(self, task):
        pass

    def cleanup_error(self, exception):
        self.say(f"cleanup error: {exception.get_msg()}")

    def runtime_error(self, msg):
        self.say(f"error: {msg}")

    def teardown_task(self, task):
        pass

    def complete_run(self):
        if self._bar is not None:
            self._bar.stop()

    # ---------------------------------------------------------------------------------------------
    def _done(self, name: str, status: str, message: str = "", problems: list | None = None) -> None:
        seconds = time.perf_counter() - self._start.pop(name, time.perf_counter())
        self.report.tasks.append(TaskReport(name, status, seconds, message, problems or []))
        word = {"run": "built ", "cached": "cached"}.get(status, "FAILED")
        self.say(f"{word} {name} ({seconds:.2f} s)")
        if message:
            self.say(message.rstrip())
        self._advance()

    def _advance(self) -> None:
        if self._bar is not None:
            self._bar.update(self._bar_task, completed=len(self.report.tasks))

    def say(self, text: str) -> None:
        if self._bar is not None:
            self._bar.console.print(text, markup=False, highlight=False)
        else:
            self.stream.write(text + "\n")
            self.stream.flush()


def _content_checker():
    """doit's md5 checker trusts an unchanged modification time; ``touch -r`` or ``cp -p``
    restore one. This one compares the content (and the change time and inode first, which no
    tool can restore) every time."""
    from doit.dependency import FileChangedChecker, get_file_md5

    class ContentChecker(FileChangedChecker):
        def check_modified(self, file_path, file_stat, state):
            if not isinstance(state, list | tuple) or len(state) != 4:
                return True
            ctime, ino, size, md5 = state
            if (file_stat.st_ctime_ns, file_stat.st_ino, file_stat.st_size) == (ctime, ino, size):
                return False
            return size != file_stat.st_size or md5 != get_file_md5(file_path)

        def get_state(self, dep, current_state):
            st = os.stat(dep)
            if current_state and list(current_state)[:3] == [st.st_ctime_ns, st.st_ino, st.st_size]:
                return None
            return [st.st_ctime_ns, st.st_ino, st.st_size, get_file_md5(dep)]

    return ContentChecker


def _loader(tasks: list[PlannedTask], project: Path, reporter: Reporter, jobs: int, cache: Any = None):
    from doit.cmd_base import TaskLoader2
    from doit.loader import generate_tasks

    class Loader(TaskLoader2):
        def load_doit_config(self):
            return {
                "dep_file": str(paths.state_file(project)),
                "backend": "json",
                "reporter": reporter,
                "verbosity": 0,
                "num_process": jobs if jobs > 1 else 0,
                "par_type": "process",
                "check_file_uptodate": _content_checker(),
            }

        def load_tasks(self, cmd, pos_args):
            out = []
            for task in tasks:
                out.extend(generate_tasks(task.name, to_doit(task, cache)))
            return out

    return Loader()


def _drop_damaged_state(project: Path, reporter: Reporter) -> None:
    """doit writes its state file in place: a build killed then leaves it truncated, and doit
    would fail every later build. Forget it instead; every task reruns to the same bytes."""
    import json

    state = paths.state_file(project)
    try:
        if state.is_symlink() or (state.exists() and not state.is_file()):
            raise TactileError(
                f"{state.relative_to(project)} is not a plain file; tactilemake keeps its records only "
                "in plain files of out/: delete it"
            )
        if state.exists():
            data = json.loads(state.read_text(encoding="utf-8"))
            if not isinstance(data, dict) or not all(isinstance(v, dict) for v in data.values()):
                raise ValueError("not a mapping of task records")
    except ValueError:
        state.unlink()
        reporter.say(f"{state.relative_to(project)} was damaged (an interrupted build?); rebuilding all")


_HOOKED: list[bool] = []


def _workers_die_with_the_build() -> None:
    """Every process doit forks for a parallel build ends when this process dies."""
    if _HOOKED or not hasattr(os, "register_at_fork"):
        return
    from tactilemake.engine.execute import die_with_parent, remember_parent

    os.register_at_fork(before=remember_parent, after_in_child=die_with_parent)
    _HOOKED.append(True)


def _hint(line: str) -> str:
    if "No space left" in line or "Disk quota" in line:
        return "; the disk is full; free some space and build again"
    if "Permission denied" in line or "Read-only" in line:
        return "; tactilemake must be able to write out/"
    return ""


def run_tasks(
    tasks: list[PlannedTask],
    project: Path,
    *,
    jobs: int = 1,
    stream: IO[str] | None = None,
    cache: Any = None,
) -> BuildReport:
    """Bring every task up to date, through the shared ``cache`` (an engine.config.CacheConfig)
    if given; return what happened to each."""
    from doit.doit_cmd import DoitMain

    stream = stream or sys.stderr
    paths.out_root(project).mkdir(parents=True, exist_ok=True)
    records = Records(project)
    rerun_unrecorded(project, [(t.job.spec, t.name, Path(t.job.receipt)) for t in tasks], records)
    reporter = Reporter(stream, len(tasks), tasks, records)
    _drop_damaged_state(project, reporter)
    if tasks and jobs > 1:
        _workers_die_with_the_build()
    if tasks:
        # No config files: a project's doit.cfg or pyproject.toml must not make doit import code.
        # doit prints its own traceback for an error outside a task (its state file on a full
        # disk): keep what it prints, and say it in one line instead.
        said = io.StringIO()
        with contextlib.redirect_stderr(said):
            code = DoitMain(_loader(tasks, project, reporter, jobs, cache), config_filenames=()).run(["run"])
        if code == 3:
            last = [line for line in said.getvalue().splitlines() if line.strip()][-1:] or ["(no message)"]
            raise TactileError(f"the build could not finish: {last[0]}{_hint(last[0])}")
        if said.getvalue():
            sys.stderr.write(said.getvalue())
    # Tasks doit never reached (upstream failed) count as failed too.
    seen = {t.name for t in reporter.report.tasks}
    for task in tasks:
        if task.name not in seen:
            reporter.report.tasks.append(
                TaskReport(task.name, "failed", 0.0, "not run: an upstream task failed")
            )
    return reporter.report


def remove_unplanned(project: Path, spec_names: list[str], tasks: list[PlannedTask]) -> None:
    """What tasks no longer planned wrote (a renamed output, a stage a recipe dropped) would stay
    as outdated files: delete the files their receipts list, then the receipts, then empty folders."""
    planned = {Path(t.job.receipt) for t in tasks}
    records = Records(project)
    for name in spec_names:
        records.keep_only(name, {t.name for t in tasks if t.job.spec == name})
        folder = paths.spec_dir(project, name) / ".build" / receipts.FOLDER
        if folder.is_symlink() or not folder.is_dir():
            continue
        for path in sorted(folder.glob("*.json")):
            if path in planned or path.is_symlink():
                continue
            data = receipts.read(path)
            if data is not None:
                receipts.forget_files(project, data)
            path.unlink()
        receipts.remove_empty_dirs(paths.spec_dir(project, name))


def written_files(tasks: list[PlannedTask]) -> list[str]:
    """Every file the tasks wrote, by their receipts, and the receipts themselves."""
    out = []
    for task in tasks:
        receipt = Path(task.job.receipt)
        data = receipts.read(receipt)
        if data is not None:
            out += [str(Path(task.job.project) / rel) for rel in data["files"]]
            out.append(str(receipt))
    return out


def forget(tasks: list[PlannedTask], project: Path) -> None:
    """Drop the tasks' records from doit's state, so their next build runs them."""
    from doit.doit_cmd import DoitMain

    if not tasks or not paths.state_file(project).exists():
        return
    reporter = Reporter(sys.stderr, 0)

    with contextlib.redirect_stdout(io.StringIO()):
        DoitMain(_loader(tasks, project, reporter, 1), config_filenames=()).run(
            ["forget", *[t.name for t in tasks]]
        )
