"""Writes the build report ``out/index.html`` (laid out by :mod:`tactilemake.io.site`) from what
is on disk under ``out/``: each output folder's files, previews, ``drc.json`` and
``description.md``, the task receipts (inputs-sha256, and which tasks made which output), and
``out/.tactilemake-report.json``, this module's record of the exhibits' identity and of the
seconds each task's last run took (a build knows only the tasks it ran; the record keeps the
others'). The page changes only when those change: nothing here reads a clock.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from tactilemake import __version__
from tactilemake.core.files import write_text
from tactilemake.engine import paths, receipts

#: The page, and the record it is written from, under out/.
INDEX = "index.html"
RECORD = ".tactilemake-report.json"


def index_path(project: Path) -> Path:
    return paths.out_root(project) / INDEX


def record_path(project: Path) -> Path:
    return paths.out_root(project) / RECORD


def _read_record(project: Path) -> dict[str, Any]:
    try:
        data = json.loads(record_path(project).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        data = None
    if not isinstance(data, dict) or not isinstance(data.get("exhibits"), dict):
        return {"exhibits": {}, "seconds": {}}
    if not isinstance(data.get("seconds"), dict):
        data["seconds"] = {}
    return data


def write_site(project: Path, specs: list[Any], report: Any | None = None) -> Path:
    """Record the exhibits of ``specs`` (``SpecFile``) and the seconds of the tasks ``report`` (a
    ``BuildReport``) ran, then write out/index.html for every exhibit that has an out/ folder."""
    record = _read_record(project)
    for spec in specs:
        m = spec.model
        record["exhibits"][spec.name] = {
            "title": m.title,
            "artist": m.artist,
            "year": m.year,
            "spec": spec.shown,
            "outputs": [[o.folder, o.kind] for o in spec.outputs],
        }
    if report is not None:
        for t in report.tasks:
            if t.status in ("run", "cached"):
                record["seconds"][t.name] = round(float(report.stage_seconds.get(t.name, t.seconds)), 3)
    out = paths.out_root(project)
    record["exhibits"] = {
        n: e for n, e in sorted(record["exhibits"].items()) if paths.spec_dir(project, n).is_dir()
    }
    kept = record["exhibits"]
    record["seconds"] = {n: s for n, s in sorted(record["seconds"].items()) if n.split(":", 1)[0] in kept}
    out.mkdir(parents=True, exist_ok=True)
    write_text(record_path(project), json.dumps(record, indent=1, sort_keys=True, ensure_ascii=False) + "\n")
    text = page(project, record)
    write_text(index_path(project), text)
    return index_path(project)


def page(project: Path, record: dict[str, Any]) -> str:
    """The page's HTML for ``record`` (see :func:`write_site`) and what out/ holds now."""
    from tactilemake.io.site import ExhibitPage, render_site

    exhibits = []
    for name, e in sorted(record["exhibits"].items()):
        made = _receipts(project, name)
        outputs = tuple(
            _output(project, name, str(folder), str(kind), made, record["seconds"], e["title"])
            for folder, kind in e.get("outputs", [])
        )
        exhibits.append(
            ExhibitPage(
                name, str(e["title"]), e.get("artist"), e.get("year"), str(e.get("spec", "")), outputs
            )
        )
    return render_site(exhibits, version=__version__, commit=git_commit(project), project=project.name)


def _receipts(project: Path, spec: str) -> dict[str, dict[str, Any]]:
    """Task name -> its receipt, for the tasks of ``spec`` that finished."""
    folder = paths.spec_dir(project, spec) / ".build" / receipts.FOLDER
    found = {}
    for path in sorted(folder.glob("*.json")) if folder.is_dir() else []:
        data = receipts.read(path)
        if data is not None and data.get("task"):
            found[str(data["task"])] = data
    return found


def _output(
    project: Path,
    spec: str,
    folder: str,
    kind: str,
    made: dict[str, dict[str, Any]],
    seconds: dict[str, float],
    title: str,
) -> Any:
    from tactilemake.core.digest import file_digest
    from tactilemake.io.site import FileEntry, OutputPage, Preview, TaskEntry

    root = paths.output_dir(project, spec, folder)
    if not root.is_dir():
        return OutputPage(folder, kind, built=False)
    out = paths.out_root(project)
    listed = {path: digest for data in made.values() for path, digest in data["files"].items()}
    files, previews = [], []
    for path in sorted(p for p in root.rglob("*") if p.is_file() and not p.name.startswith(".")):
        rel_project = str(path.relative_to(project))
        digest = listed.get(rel_project) or file_digest(path)
        name = str(path.relative_to(root))
        href = str(path.relative_to(out))
        files.append(FileEntry(href, name, path.stat().st_size, digest))
        if path.suffix.lower() == ".png" and path.parent == root:
            previews.append(Preview(href, name, _alt(path, title, folder)))
    tasks = _tasks_of(project, spec, folder, made)
    return OutputPage(
        folder,
        kind,
        built=True,
        about=_about(root / "description.md"),
        previews=tuple(previews),
        files=tuple(files),
        drc=_drc(root / "drc.json"),
        tasks=tuple(TaskEntry(t, str(made[t].get("key", "")), seconds.get(t)) for t in tasks),
    )


def _alt(path: Path, title: str, folder: str) -> str:
    """What a preview shows: the description its writer put into the PNG, else the standard
    one for its name, else its name; with the exhibit and the output it belongs to."""
    from tactilemake.io.png import png_text
    from tactilemake.io.site import SHOWS

    try:
        text = png_text(path.read_bytes()).get("Description", "")
    except OSError:
        text = ""
    shows = text or SHOWS.get(path.name, f"picture {path.name}")
    return f"{title}, {folder}: {shows}"


def _about(path: Path) -> str:
    """The first paragraph under "What this is" in a description.md, or "" without one."""
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return ""
    _, found, rest = text.partition("## What this is\n\n")
    return rest.split("\n\n", 1)[0].strip() if found else ""


def _drc(path: Path) -> dict[str, Any] | None:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def _tasks_of(project: Path, spec: str, folder: str, made: dict[str, dict[str, Any]]) -> list[str]:
    """The tasks that made an output: those that wrote into its folder and, through the files
    their receipts say they read, every task upstream; upstream first, then by name."""
    prefix = str(paths.output_dir(project, spec, folder).relative_to(project)) + "/"
    writer_of = {path: task for task, data in made.items() for path in data["files"]}
    writers = sorted(t for t, data in made.items() if any(p.startswith(prefix) for p in data["files"]))
    order: list[str] = []
    seen: set[str] = set()

    def visit(task: str) -> None:
        if task in seen:
            return
        seen.add(task)
        for path in sorted(made[task].get("inputs", {})):
            up = writer_of.get(path)
            if up is not None and up != task:
                visit(up)
        order.append(task)

    for w in writers:
        visit(w)
    return order


def git_commit(project: Path) -> str | None:
    """The commit checked out in the git repository holding ``project``, read from ``.git``
    without running git (worktrees and packed refs included); None outside a repository."""
    for folder in (project, *project.parents):
        dot = folder / ".git"
        if dot.is_file():  # a worktree or submodule: "gitdir: <path>"
            text = dot.read_text(encoding="utf-8", errors="replace").strip()
            if not text.startswith("gitdir:"):
                return None
            gitdir = (folder / text.removeprefix("gitdir:").strip()).resolve()
        elif dot.is_dir():
            gitdir = dot
        else:
            continue
        return _head(gitdir)
    return None


def _head(gitdir: Path) -> str | None:
    try:
        head = (gitdir / "HEAD").read_text(encoding="utf-8").strip()
    except OSError:
        return None
    if not head.startswith("ref:"):
        return head or None
    ref = head.removeprefix("ref:").strip()
    common = gitdir
    if (gitdir / "commondir").is_file():
        common = (gitdir / (gitdir / "commondir").read_text(encoding="utf-8").strip()).resolve()
    for base in (gitdir, common):
        if (base / ref).is_file():
            return (base / ref).read_text(encoding="utf-8").strip() or None
    try:
        packed = (common / "packed-refs").read_text(encoding="utf-8")
    except OSError:
        return None
    for line in packed.splitlines():
        sha, _, name = line.partition(" ")
        if name == ref:
            return sha
    return None
