"""The tactilemake command: the only place that prints errors and sets exit codes."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from tactilemake import __version__
from tactilemake.core.errors import TactileError

DEFAULT_TARGET = "specs"


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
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
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def targets(cmd: argparse.ArgumentParser) -> None:
        cmd.add_argument(
            "targets",
            nargs="*",
            metavar="SPEC|DIR",
            help=f"spec files or folders of specs (default: {DEFAULT_TARGET}/)",
        )

    b = sub.add_parser("build", help="build the outputs of specs, redoing only what changed")
    targets(b)
    b.add_argument("-j", "--jobs", type=int, default=1, metavar="N", help="run N independent tasks at once")
    b.add_argument("--json", action="store_true", help="print a machine-readable report on stdout")
    targets(sub.add_parser("validate", help="load and check specs and their inputs; build nothing"))
    targets(sub.add_parser("list", help="list specs and their outputs"))
    targets(sub.add_parser("graph", help="print the task graph as text"))
    targets(sub.add_parser("clean", help="delete what specs built (out/<spec>/)"))
    return p


def _report(report, as_json: bool) -> int:
    if as_json:
        print(json.dumps(report.as_json()))
    print(report.summary(), file=sys.stderr if as_json else sys.stdout)
    return 0 if report.ok else 1


def cmd_build(args, project: Path) -> int:
    from tactilemake import api

    report = api.build(project, args.targets, jobs=args.jobs, stream=sys.stderr if args.json else sys.stdout)
    return _report(report, args.json)


def cmd_validate(args, project: Path) -> int:
    from tactilemake import api

    specs = api.validate(project, args.targets)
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

    for task in api.plan(*api.load(project, args.targets)):
        after = ", ".join(task.upstream) or "-"
        print(f"{task.name}  <- {after}")
        for target in task.targets:
            print(f"    {Path(target).relative_to(project)}{'/' if target.endswith('/') else ''}")
    return 0


def cmd_clean(args, project: Path) -> int:
    from tactilemake import api

    removed, left = api.clean(project, args.targets)
    for folder in removed:
        print(f"removed {folder.relative_to(project)}/")
    if left:
        shown = ", ".join(str(p.relative_to(project)) for p in left[:5]) + (" ..." if len(left) > 5 else "")
        print(f"left {len(left)} file{'s' * (len(left) != 1)} that no build wrote: {shown}")
    return 0


COMMANDS = {
    "build": cmd_build,
    "validate": cmd_validate,
    "list": cmd_list,
    "graph": cmd_graph,
    "clean": cmd_clean,
}


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        if "\0" in args.project or any("\0" in t for t in getattr(args, "targets", ())):
            raise TactileError("a path on the command line holds a NUL character; no file name can")
        project = Path(args.project).resolve()
        if not project.is_dir():
            raise TactileError(f"{args.project}: project directory not found")
        return COMMANDS[args.command](args, project)
    except TactileError as exc:
        print(exc, file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except OSError as exc:
        from tactilemake.engine.execute import describe_os_error

        print(f"tactilemake: {describe_os_error(exc)}", file=sys.stderr)
        return 1
    except Exception as exc:  # a bug: one line here, the traceback in a log file
        return _report_bug(exc)


def _report_bug(exc: Exception) -> int:
    import tempfile
    import traceback

    with tempfile.NamedTemporaryFile("w", prefix="tactilemake-crash-", suffix=".log", delete=False) as log:
        log.write(traceback.format_exc())
    print(
        f"tactilemake: internal error ({type(exc).__name__}: {exc}); this is a bug, please report it "
        f"with {log.name}",
        file=sys.stderr,
    )
    return 2


if __name__ == "__main__":
    sys.exit(main())
