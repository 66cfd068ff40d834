"""The tactilemake command: the only place that prints errors and sets exit codes."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from tactilemake import __version__
from tactilemake.errors import SpecError, TactileError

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


def _spec_paths(project: Path, targets: list[str]) -> list[Path]:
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


def _load(project: Path, targets: list[str]):
    from tactilemake.recipes import load_recipes
    from tactilemake.spec.load import load_spec

    recipes = load_recipes(project)
    specs, errors = [], []
    for path in _spec_paths(project, targets):
        try:
            specs.append(load_spec(path, project, recipes))
        except SpecError as exc:
            errors.append(str(exc))
    by_name: dict[str, str] = {}
    for spec in specs:
        if spec.name in by_name:
            errors.append(
                f"{spec.shown}: name: spec name {spec.name!r} is used by {by_name[spec.name]} too; "
                "names must be unique (they name the out/ folder)"
            )
        by_name.setdefault(spec.name, spec.shown)
    if errors:
        raise TactileError("\n".join(errors))
    return specs, recipes


def _plan(specs, recipes):
    from tactilemake.build.plan import plan_spec

    return [t for spec in specs for t in plan_spec(spec, recipes)]


def _report(report, as_json: bool) -> int:
    if as_json:
        print(json.dumps(report.as_json()))
    print(report.summary(), file=sys.stderr if as_json else sys.stdout)
    return 0 if report.ok else 1


def cmd_build(args, project: Path) -> int:
    from tactilemake.build import stamp
    from tactilemake.build.report import BuildReport

    spec_paths = _spec_paths(project, args.targets)
    done = stamp.still_built(project, spec_paths)
    if done is not None:  # nothing changed since the last complete build
        return _report(BuildReport.all_up_to_date(done), args.json)

    from tactilemake.build import paths
    from tactilemake.build.runner import remove_unplanned, run_tasks, written_files

    # Signatures of the inputs first: an edit saved during the build must not count as built.
    before = stamp.snapshot(project, spec_paths, [])
    specs, recipes = _load(project, args.targets)
    tasks = _plan(specs, recipes)
    files = [f for t in tasks for f in t.file_dep if not f.startswith(str(paths.out_root(project)))]
    before.update({f: sig for f, sig in stamp.snapshot(project, [], files).items() if f not in before})
    remove_unplanned(project, [s.name for s in specs], tasks)
    report = run_tasks(tasks, project, jobs=max(1, args.jobs), stream=sys.stderr if args.json else sys.stdout)
    if report.ok:
        # doit's own state too: if it is damaged or reset, the next build goes through doit.
        after = [str(paths.state_file(project))]
        stamp.record(project, spec_paths, before, after, written_files(tasks), [t.name for t in tasks])
    return _report(report, args.json)


def cmd_validate(args, project: Path) -> int:
    from tactilemake.spec.inputs import check_inputs

    specs, _ = _load(project, args.targets)
    errors = []
    for spec in specs:
        try:
            check_inputs(spec)
        except SpecError as exc:
            errors.append(str(exc))
    if errors:
        raise TactileError("\n".join(errors))
    print(f"{len(specs)} spec{'s' * (len(specs) != 1)} valid")
    return 0


def cmd_list(args, project: Path) -> int:
    from tactilemake.build import paths

    specs, _ = _load(project, args.targets)
    for spec in specs:
        m = spec.model
        print(f"{spec.name}  ({spec.shown})  {m.title}")
        for out in m.outputs:
            folder = paths.output_dir(project, spec.name, out.folder).relative_to(project)
            print(f"  {out.kind:<24} -> {folder}/")
    return 0


def cmd_graph(args, project: Path) -> int:
    specs, recipes = _load(project, args.targets)
    for task in _plan(specs, recipes):
        after = ", ".join(task.upstream) or "-"
        print(f"{task.name}  <- {after}")
        for target in task.targets:
            print(f"    {Path(target).relative_to(project)}{'/' if target.endswith('/') else ''}")
    return 0


def cmd_clean(args, project: Path) -> int:
    import shutil

    from tactilemake.build import paths, stamp
    from tactilemake.build.runner import forget

    specs, recipes = _load(project, args.targets)
    forget(_plan(specs, recipes), project)
    stamp.forget(project)
    for spec in specs:
        folder = paths.spec_dir(project, spec.name)
        if folder.exists():
            shutil.rmtree(folder)
            print(f"removed {folder.relative_to(project)}/")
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
    project = Path(args.project).resolve()
    try:
        if not project.is_dir():
            raise TactileError(f"{args.project}: project directory not found")
        return COMMANDS[args.command](args, project)
    except TactileError as exc:
        print(exc, file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
