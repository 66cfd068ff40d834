"""The tactilemake command: the only place that prints errors and sets exit codes."""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
from pathlib import Path

from tactilemake import __version__
from tactilemake.core.errors import TactileError
from tactilemake.engine.report import ProblemJSON, error_problems, problem_json, stopped_json

DEFAULT_TARGET = "specs"


class _UsageError(Exception):
    """A command line argparse rejects, under ``build --json``."""


class _RaisingParser(argparse.ArgumentParser):
    """Raises a usage error instead of exiting, so that ``build --json`` can answer it in JSON."""

    def error(self, message: str):  # type: ignore[override]
        raise _UsageError(f"{self.prog}: error: {message}")


def _parser(raising: bool = False) -> argparse.ArgumentParser:
    cls = _RaisingParser if raising else argparse.ArgumentParser
    p = cls(
        prog="tactilemake",
        description="Build tactile graphics (layered depth diagrams, reliefs, tactile drawings) "
        "from YAML specs. Only what changed is rebuilt.",
        epilog="Task names are <spec>:<stage>, e.g. madonna:heights. Outputs go to out/<spec>/.",
    )
    p.add_argument("--version", action="version", version=f"tactilemake {__version__}")
    p.add_argument(
        "-C",
        "--project",
        metavar="DIR",
        default=".",
        help="project directory holding specs/, recipes/ and out/ (default: .)",
    )
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=cls)

    def targets(cmd: argparse.ArgumentParser, tasks: bool = False) -> None:
        cmd.add_argument(
            "targets",
            nargs="*",
            metavar="SPEC|DIR|TASK" if tasks else "SPEC|DIR",
            help=f"spec files or folders of specs (default: {DEFAULT_TARGET}/)"
            + (", or task names such as madonna:nest (that task and the tasks it needs)" if tasks else ""),
        )

    b = sub.add_parser("build", help="build the outputs of specs, redoing only what changed")
    targets(b, tasks=True)
    b.add_argument("-j", "--jobs", type=int, default=1, metavar="N", help="run N independent tasks at once")
    b.add_argument(
        "--json",
        action="store_true",
        help="print a JSON report on stdout, whatever happens (human lines go to stderr)",
    )
    b.add_argument("--no-cache", action="store_true", help="leave the shared cache alone (docs/cache.md)")
    b.add_argument(
        "--strict",
        action="store_true",
        help="fail when a task warns (a design-rule warning, a trimmed feature...): for CI",
    )
    b.add_argument(
        "--shard",
        metavar="I/N",
        help="build only the specs of shard I of N (balanced by the seconds the shared cache recorded)",
    )
    b.add_argument(
        "--manifest", metavar="FILE", help="write the build manifest (output files by sha256) to FILE"
    )
    b.add_argument(
        "--executor",
        choices=("doit", "local", "dask"),
        default="doit",
        help="doit: this process (default); local: -j N exhibit builds at once; dask: one task per "
        "exhibit on a Dask cluster. local and dask pass results through the shared cache",
    )
    b.add_argument(
        "--address",
        default="",
        metavar="URL",
        help="Dask scheduler (tcp://host:8786); default a LocalCluster",
    )
    targets(sub.add_parser("validate", help="load and check specs and their inputs; build nothing"))
    v = sub.add_parser(
        "verify-determinism",
        help="build a sample of specs twice, in separate processes with other hash seeds, and compare",
    )
    targets(v)
    v.add_argument("--sample", type=int, default=3, metavar="N", help="how many specs to build (default 3)")
    m = sub.add_parser("manifest", help="build manifests: join those of CI shards")
    msub = m.add_subparsers(dest="manifest_command", required=True, metavar="ACTION", parser_class=cls)
    mm = msub.add_parser(
        "merge", help="join the manifests of the shards into the manifest of the whole build"
    )
    mm.add_argument("files", nargs="+", metavar="MANIFEST")
    mm.add_argument("-o", "--output", metavar="FILE", help="write it here (default: stdout)")
    k = sub.add_parser("cache", help="the shared stage cache")
    ksub = k.add_subparsers(dest="cache_command", required=True, metavar="ACTION", parser_class=cls)
    gc = ksub.add_parser("gc", help="delete the least recently used objects of a local cache")
    gc.add_argument(
        "--max-size", required=True, metavar="SIZE", help="what the cache may keep: 10G, 500MB, ..."
    )
    cal = sub.add_parser(
        "calibrate", help="write test sheets to tune a recipe's numbers to a machine (docs/calibration.md)"
    )
    cal.add_argument("--medium", required=True, choices=("swell-paper", "relief", "laser"))
    cal.add_argument("-o", "--output", metavar="DIR", help="default: out/calibration/<medium>/")
    cal.add_argument("--page", choices=("a4", "a3", "braille"), default="a4", help="swell paper's page")
    cal.add_argument(
        "--layer-mm", type=float, default=1.0, metavar="T", help="laser: the material's thickness (default 1)"
    )
    targets(sub.add_parser("list", help="list specs and their outputs"))
    targets(sub.add_parser("graph", help="print the task graph as text"), tasks=True)
    targets(sub.add_parser("report", help="write the build report out/index.html again; build nothing"))
    c = sub.add_parser("clean", help="delete what specs built (out/<spec>/)")
    targets(c)
    c.add_argument("--all", action="store_true", help="clean every spec in specs/ without asking")
    return p


def cmd_build(args, project: Path) -> int:
    from tactilemake import api

    stream = sys.stderr if args.json else sys.stdout
    # stdout is the JSON report's alone: whatever else would go there goes to stderr.
    with contextlib.redirect_stdout(sys.stderr) if args.json else contextlib.nullcontext():
        report, built = _build(args, project, stream)
        if args.manifest:
            from tactilemake.core.files import write_text
            from tactilemake.engine.shard import dumps

            write_text(Path(args.manifest), dumps(api.build_manifest(project, *built)))
    if args.json:
        _print_json(report.as_json())
    print(report.summary(), file=stream)
    warned = sum(1 for r in report.remarks if r.level == "warning")
    if args.strict and warned and report.ok:
        print(f"--strict: {warned} warnings, so the build fails", file=stream)
        return 1
    return 0 if report.ok else 1


def _build(args, project: Path, stream):
    """Run the build the arguments ask for; the report, and the specs and shard for the manifest."""
    from tactilemake import api
    from tactilemake.engine.report import BuildReport

    options = {
        "jobs": args.jobs,
        "cache": not args.no_cache,
        "executor": args.executor,
        "address": args.address,
    }
    if args.shard is None:
        report = api.build(project, args.targets, stream=stream, **options)
        if not args.manifest:
            return report, ([], None)
        paths, names = api.split_targets(project, args.targets)
        return report, (api.spec_paths(project, paths) if not names else [], None)
    from tactilemake.engine.shard import parse_shard

    mine, info = api.shard_specs(project, args.targets, parse_shard(args.shard))
    print(f"shard {args.shard}: {len(mine)} of {len(info['specs'])} specs", file=stream)
    if not mine:
        return BuildReport(), ([], info)
    return api.build(project, [str(p) for p in mine], stream=stream, **options), (mine, info)


def _print_json(data: dict) -> None:
    sys.stdout.write(json.dumps(data, ensure_ascii=False) + "\n")
    sys.stdout.flush()


def cmd_validate(args, project: Path) -> int:
    from tactilemake import api

    specs, remarks = api.validate(project, args.targets)
    for remark in remarks:
        print(remark.line())
    print(f"{len(specs)} spec{'s' * (len(specs) != 1)} valid")
    return 0


def cmd_list(args, project: Path) -> int:
    from tactilemake import api
    from tactilemake.engine import paths

    specs, _ = api.load(project, args.targets)
    for spec in specs:
        print(f"{spec.name}  ({spec.shown})  {spec.model.title}")
        for out in spec.outputs:
            folder = paths.output_dir(project, spec.name, out.folder).relative_to(project)
            print(f"  {out.kind:<24} -> {folder}/")
    return 0


def cmd_graph(args, project: Path) -> int:
    from tactilemake import api

    for task in api.plan_targets(project, args.targets):
        after = ", ".join(task.upstream) or "-"
        print(f"{task.name}  <- {after}")
        for target in task.targets:
            print(f"    {Path(target).relative_to(project)}{'/' if target.endswith('/') else ''}")
    return 0


def cmd_clean(args, project: Path) -> int:
    from tactilemake import api
    from tactilemake.engine import paths

    if args.all and args.targets:
        raise TactileError("clean: give either --all or spec files and folders, not both")
    if not args.all and not args.targets:
        where = f"every spec in {DEFAULT_TARGET}/"
        if not sys.stdin.isatty():
            raise TactileError(
                f"clean without a spec deletes what {where} built; pass --all to do so, or name the "
                f"specs to clean (tactilemake clean {DEFAULT_TARGET}/madonna.yaml)"
            )
        specs, _ = api.load(project, [])
        shown = ", ".join(f"{paths.spec_dir(project, s.name).relative_to(project)}/" for s in specs)
        answer = input(f"delete everything built for {where} ({shown})? [y/N] ")
        if answer.strip().lower() not in ("y", "yes"):
            print("nothing deleted")
            return 1
    removed, left = api.clean(project, args.targets)
    for folder in removed:
        print(f"removed {folder.relative_to(project)}/")
    if left:
        shown = ", ".join(str(p.relative_to(project)) for p in left[:5]) + (" ..." if len(left) > 5 else "")
        print(f"left {len(left)} file{'s' * (len(left) != 1)} that no build wrote: {shown}")
    return 0


def cmd_verify_determinism(args, project: Path) -> int:
    from tactilemake import api

    if args.sample < 1:
        raise TactileError(f"--sample must be at least 1, got {args.sample}")
    verdict = api.verify_determinism(project, args.targets, sample=args.sample, stream=sys.stdout)
    for line in verdict.failed + [f"differs: {d}" for d in verdict.differ[:20]]:
        print(line)
    word = "deterministic" if verdict.ok else "NOT deterministic"
    print(f"{len(verdict.specs)} specs built twice, {verdict.files} files compared: {word}")
    return 0 if verdict.ok else 1


def cmd_manifest(args, project: Path) -> int:
    from tactilemake.core.files import write_text
    from tactilemake.engine.shard import dumps, merge

    found = []
    for name in args.files:
        try:
            found.append((name, json.loads(Path(name).read_text(encoding="utf-8"))))
        except ValueError as exc:
            raise TactileError(f"{name}: not JSON ({exc})") from None
    text = dumps(merge(found))
    if args.output:
        write_text(Path(args.output), text)
    else:
        sys.stdout.write(text)
    return 0


def cmd_cache(args, project: Path) -> int:
    from tactilemake.engine.cache import gc
    from tactilemake.engine.config import load_config, parse_size

    try:
        limit = parse_size(args.max_size)
    except ValueError as exc:
        raise TactileError(f"--max-size: {exc}") from None
    config = load_config(project)
    if config.cache is None:
        raise TactileError(
            "cache gc: this project has no shared cache (set url in [tool.tactilemake.cache] of "
            "pyproject.toml or [cache] of tactilemake.toml; docs/cache.md)"
        )
    deleted, freed, left = gc(config.cache, limit)
    print(f"deleted {deleted} objects ({freed} bytes); the cache holds {left} bytes")
    return 0


def cmd_report(args, project: Path) -> int:
    from tactilemake import api

    path = api.report(project, args.targets)
    print(f"wrote {path.relative_to(project) if path.is_relative_to(project) else path}")
    return 0


def cmd_calibrate(args, project: Path) -> int:
    from tactilemake.engine.calibrate import calibrate

    out = Path(args.output) if args.output else project / "out" / "calibration" / args.medium
    for path in calibrate(args.medium, out, page=args.page, layer_mm=args.layer_mm):
        print(f"wrote {path}")
    return 0


COMMANDS = {
    "calibrate": cmd_calibrate,
    "verify-determinism": cmd_verify_determinism,
    "manifest": cmd_manifest,
    "cache": cmd_cache,
    "build": cmd_build,
    "validate": cmd_validate,
    "list": cmd_list,
    "graph": cmd_graph,
    "clean": cmd_clean,
    "report": cmd_report,
}


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    # ``build --json`` answers in JSON whatever happens, a usage error included.
    as_json = "build" in argv and "--json" in argv
    try:
        args = _parser(raising=as_json).parse_args(argv)
    except _UsageError as exc:
        return _fail(True, str(exc), [problem_json(None, None, "", str(exc))], 2)
    as_json = getattr(args, "json", False)
    try:
        if "\0" in args.project or any("\0" in t for t in getattr(args, "targets", ())):
            raise TactileError("a path on the command line holds a NUL character; no file name can")
        project = Path(args.project).resolve()
        if not project.is_dir():
            raise TactileError(f"{args.project}: project directory not found")
        return COMMANDS[args.command](args, project)
    except TactileError as exc:
        return _fail(as_json, str(exc), error_problems(exc), 1)
    except KeyboardInterrupt:
        return _fail(as_json, "interrupted", [problem_json(None, None, "", "interrupted")], 130)
    except OSError as exc:
        from tactilemake.engine.execute import describe_os_error

        text = f"tactilemake: {describe_os_error(exc)}"
        return _fail(as_json, text, [problem_json(None, None, "", text)], 1)
    except Exception as exc:  # a bug: one line here, the traceback in a log file
        text = _report_bug(exc)
        return _fail(as_json, text, [problem_json(None, None, "", text)], 2)


def _fail(as_json: bool, text: str, problems: list[ProblemJSON], code: int) -> int:
    """Say why a command stopped (stderr), and under ``--json`` the same as a report on stdout."""
    print(text, file=sys.stderr)
    if as_json:
        _print_json(stopped_json(problems))
    return code


def _report_bug(exc: Exception) -> str:
    import tempfile
    import traceback

    with tempfile.NamedTemporaryFile("w", prefix="tactilemake-crash-", suffix=".log", delete=False) as log:
        log.write(traceback.format_exc())
    return (
        f"tactilemake: internal error ({type(exc).__name__}: {exc}); this is a bug, please report it "
        f"with {log.name}"
    )


if __name__ == "__main__":
    sys.exit(main())
