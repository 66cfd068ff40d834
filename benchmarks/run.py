"""Benchmark tactilemake: full build of a large synthetic project, no-op builds, lazy imports.

    python benchmarks/run.py [--bends 20] [--builds 1] [--runs 5] [--jobs 1] [--source DIR] [--keep DIR]
                             [--json-out FILE]

1. Generates the synthetic project (benchmarks/make_synthetic.py) into a temporary folder: by
   default with 20 bend areas (issue 3); ``--bends 0`` gives the flat-only project of before.
2. Times a full ``tactilemake build --json`` of it in a subprocess: wall seconds, peak RSS of the
   process tree (``os.wait4``), and the seconds of each task from the JSON report.
3. Times a no-op ``tactilemake build specs/`` against ``python -c "import doit, pydantic, yaml"``:
   median of ``--runs`` runs each, interleaved, and their ratio. It runs on the repo's own specs/
   if it holds any (copied with recipes/ into a temporary project and built there first, so the
   repo's out/ is never touched), else on the built synthetic project.
4. Checks that ``tactilemake --help`` and a no-op build import none of the heavy libraries.

``--source DIR`` measures the tactilemake package in ``DIR/tactilemake`` (put first on
PYTHONPATH, ahead of the editable install), e.g. a commit, so that figures do not mix versions
while tactilemake/ is being edited::

    mkdir /tmp/tm-head && git archive HEAD tactilemake | tar -x -C /tmp/tm-head
    python benchmarks/run.py --source /tmp/tm-head --builds 3

Wall seconds on this shared 2-core machine swing by about 30 % with other work; CPU seconds
(user + system of the build's process tree) are reported beside them and are steadier.

Prints a results table; targets: full build (every stage, nested cut sheets included) < 30 s
and peak memory < 3 GB with bends (< 15 s and < 2 GB flat-only), no-op <= 2x the bare imports,
no heavy imports. Exits 1 if a target is missed (2 if a build fails).
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(HERE))

from make_synthetic import DEFAULT_BEND_SPREAD, DEFAULT_BENDS, write_project  # noqa: E402

HEAVY = ("build123d", "OCP", "trimesh", "skimage", "scipy")
#: (full build seconds, peak RSS MB): issue 3's target with bends, the earlier one flat-only.
TARGETS = {"bends": (30.0, 3072.0), "flat": (15.0, 2048.0)}
TARGET_NOOP_RATIO = 2.0


@dataclass
class Measured:
    returncode: int
    seconds: float
    cpu_seconds: float  # user + system, of it and its waited-for children
    system_seconds: float
    max_rss_mb: float
    stdout: str
    stderr: str


def tactilemake_cmd() -> list[str]:
    """The installed console script (what users run), else ``python -m tactilemake``."""
    script = Path(sys.executable).with_name("tactilemake")
    if script.exists():
        return [str(script)]
    found = shutil.which("tactilemake")
    return [found] if found else [sys.executable, "-m", "tactilemake"]


#: Environment of every measured subprocess (``--source`` adds PYTHONPATH).
ENV = dict(os.environ)


def run_measured(cmd: list[str], cwd: Path) -> Measured:
    """Run ``cmd``; wall time and the peak RSS of it and its waited-for children."""
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, cwd=cwd, env=ENV, stdout=out, stderr=err, stdin=subprocess.DEVNULL)
        _, status, usage = os.wait4(proc.pid, 0)
        seconds = time.perf_counter() - t0
        proc.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        # ru_maxrss is in KiB on Linux.
        cpu = usage.ru_utime + usage.ru_stime
        return Measured(
            proc.returncode, seconds, cpu, usage.ru_stime, usage.ru_maxrss / 1024, out.read(), err.read()
        )


def timed_runs(cmd: list[str], cwd: Path, runs: int) -> tuple[list[float], list[float]]:
    """Wall and CPU seconds of ``runs`` runs."""
    wall, cpu = [], []
    for _ in range(runs):
        m = run_measured(cmd, cwd)
        if m.returncode != 0:
            raise SystemExit(f"{' '.join(cmd)} failed ({m.returncode}):\n{m.stderr}")
        wall.append(m.seconds)
        cpu.append(m.cpu_seconds)
    return wall, cpu


IMPORT_PROBE = """
import contextlib, io, json, sys
from tactilemake.cli import main
sink = io.StringIO()
with contextlib.redirect_stdout(sink), contextlib.redirect_stderr(sink):
    try:
        rc = main(sys.argv[1:])
    except SystemExit as exc:
        rc = exc.code
import tactilemake
print(json.dumps({"rc": rc, "modules": sorted({m.split('.')[0] for m in sys.modules}),
                  "tactilemake": tactilemake.__file__}))
"""


def imported_heavy(args: list[str], cwd: Path) -> tuple[int, list[str], str]:
    """Run the CLI with ``args`` in a fresh interpreter; the heavy top-level modules it imported."""
    m = run_measured([sys.executable, "-c", IMPORT_PROBE, *args], cwd)
    if m.returncode != 0:
        raise SystemExit(f"import probe {args} failed:\n{m.stderr}")
    data = json.loads(m.stdout.strip().splitlines()[-1])
    return data["rc"], [h for h in HEAVY if h in data["modules"]], data["tactilemake"]


def code_state(source: Path) -> dict:
    """Which tactilemake was measured: HEAD, files changed since, and a hash of the package source."""
    import hashlib

    def git(*a: str) -> str:
        r = subprocess.run(["git", *a], cwd=REPO, capture_output=True, text=True)
        return r.stdout.strip() if r.returncode == 0 else ""

    h = hashlib.sha256()
    for f in sorted((source / "tactilemake").rglob("*")):
        if f.is_file() and f.suffix in (".py", ".yaml"):
            h.update(str(f.relative_to(source)).encode() + b"\0" + f.read_bytes())
    if source != REPO:
        return {"source": str(source), "head": None, "changed": [], "source_sha256": h.hexdigest()[:12]}
    changed = [line[3:] for line in git("status", "--porcelain", "--", "tactilemake").splitlines()]
    return {
        "source": str(source),
        "head": git("rev-parse", "--short", "HEAD"),
        "changed": changed,
        "source_sha256": h.hexdigest()[:12],
    }


def repo_has_specs() -> bool:
    specs = REPO / "specs"
    return specs.is_dir() and any(specs.rglob("*.yaml"))


def fmt_table(rows: list[tuple[str, str, str, str]]) -> str:
    head = ("measure", "value", "target", "met")
    widths = [max(len(r[i]) for r in [head, *rows]) for i in range(4)]
    line = lambda r: "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()  # noqa: E731
    return "\n".join([line(head), line(tuple("-" * w for w in widths)), *map(line, rows)])


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--keep", type=Path, help="generate into this folder (must be empty/new) and keep it")
    p.add_argument("--runs", type=int, default=5, help="runs per no-op timing (median; default 5)")
    p.add_argument("--builds", type=int, default=1, help="full builds from scratch (median; default 1)")
    p.add_argument("--jobs", type=int, default=1, help="tactilemake build -j for the full build")
    p.add_argument("--seed", type=int, default=7)
    p.add_argument(
        "--bends",
        type=int,
        default=DEFAULT_BENDS,
        help=f"bend areas in the synthetic drawing (default {DEFAULT_BENDS}; 0: the flat-only project)",
    )
    p.add_argument(
        "--bend-spread",
        type=int,
        default=DEFAULT_BEND_SPREAD,
        help=f"most layers between a bend's seam neighbours (default {DEFAULT_BEND_SPREAD})",
    )
    p.add_argument("--json-out", type=Path, help="also write all figures here as JSON")
    p.add_argument("--source", type=Path, help="measure DIR/tactilemake instead of the installed one")
    args = p.parse_args(argv)
    source = args.source.resolve() if args.source else REPO
    if args.source:
        if not (source / "tactilemake" / "__init__.py").is_file():
            p.error(f"{source}/tactilemake/__init__.py not found")
        ENV["PYTHONPATH"] = os.pathsep.join([str(source), *filter(None, [ENV.get("PYTHONPATH")])])

    if args.keep:
        args.keep.mkdir(parents=True, exist_ok=True)
        if any(args.keep.iterdir()):
            p.error(f"{args.keep} is not empty")
        project, cleanup = args.keep.resolve(), None
    else:
        cleanup = tempfile.TemporaryDirectory(prefix="tactilemake-bench-")
        project = Path(cleanup.name)
    tm = tactilemake_cmd()
    results: dict = {
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "machine": {
            "nproc": os.cpu_count(),
            "python": platform.python_version(),
            "platform": platform.platform(),
            "loadavg_before": [round(x, 2) for x in os.getloadavg()],
        },
        "code": code_state(source),
        "command": tm,
        "project": str(project),
    }
    try:
        # (a) generate -----------------------------------------------------------------------------
        print(f"generating synthetic project in {project} ...", file=sys.stderr)
        made = write_project(project, seed=args.seed, bends=args.bends, bend_spread=args.bend_spread)
        results["synthetic"] = {
            "variant": "bends" if args.bends else "flat",
            "bends": len(made.bends),
            "bend_spread": args.bend_spread if args.bends else None,
            "planar_bends": [b["name"] for b in made.bends if "planar" in b["setting"]],
            "bend_areas": made.bends,
            "size_px": [made.width, made.height],
            "areas": made.areas,
            "relations": made.relations,
            "layers": made.layers,
            "cells": made.cells,
            "blobs": made.blobs,
            "nested_blobs": made.nested_blobs,
            "generate_seconds": round(made.seconds, 2),
        }

        # (b) full build ---------------------------------------------------------------------------
        cmd = [*tm, "build", "--json", "-j", str(args.jobs), "specs/"]
        builds: list[tuple[Measured, dict[str, float]]] = []
        load_at_builds: list[float] = []
        for i in range(args.builds):
            print(f"full build {i + 1}/{args.builds} ...", file=sys.stderr)
            shutil.rmtree(project / "out", ignore_errors=True)
            load_at_builds.append(round(os.getloadavg()[0], 2))
            full = run_measured(cmd, project)
            if full.returncode != 0:
                print(full.stdout, full.stderr, file=sys.stderr)
                return 2
            tasks = json.loads(full.stdout)["tasks"]
            builds.append((full, {t["name"].split(":", 1)[1]: t["seconds"] for t in tasks}))
        full, task_s = sorted(builds, key=lambda b: b[0].seconds)[len(builds) // 2]  # the median build
        manifest = json.loads((project / "out/synthetic/layered-depth-diagram/manifest.json").read_text())
        results["full_build"] = {
            "argv": cmd[len(tm) :],
            "seconds": round(full.seconds, 2),
            "cpu_seconds": round(full.cpu_seconds, 2),
            "system_seconds": round(full.system_seconds, 2),
            "all_seconds": [round(b[0].seconds, 2) for b in builds],
            "all_cpu_seconds": [round(b[0].cpu_seconds, 2) for b in builds],
            "loadavg_1min_at_start": load_at_builds,
            "max_rss_mb": round(max(b[0].max_rss_mb for b in builds), 1),
            "task_seconds": task_s,
            "outside_tasks_seconds": round(full.seconds - sum(task_s.values()), 2),
            "layers_built": len(manifest["layers"]),
            "pieces": manifest["pieces"],
            "bend_groups": len(manifest.get("bend_groups", [])),
            "sheets": manifest.get("sheets"),
            "sheet_files": sorted(
                f.name for f in (project / "out/synthetic/layered-depth-diagram/sheets").glob("sheet-*")
            ),
        }

        # (c) no-op build vs bare imports ---------------------------------------------------------
        print("no-op builds ...", file=sys.stderr)
        noop_cmd = [*tm, "build", "specs/"]
        if repo_has_specs():
            noop_dir = project / "repo-copy"
            shutil.copytree(REPO / "specs", noop_dir / "specs")
            if (REPO / "recipes").is_dir():
                shutil.copytree(REPO / "recipes", noop_dir / "recipes")
            first = run_measured(noop_cmd, noop_dir)
            summary = (first.stdout.strip().splitlines() or [""])[-1]
            results["repo_specs_build"] = {"seconds": round(first.seconds, 2), "summary": summary}
            if first.returncode != 0:
                # E.g. --source is an older tactilemake that cannot build today's specs.
                print(
                    f"repo specs do not build with this tactilemake ({summary}); "
                    "timing the no-op on the synthetic project",
                    file=sys.stderr,
                )
                noop_dir = project
        else:
            noop_dir = project
        probe = run_measured(noop_cmd, noop_dir)
        if probe.returncode != 0 or "built 0," not in probe.stdout:
            print(probe.stdout, probe.stderr, file=sys.stderr)
            return 2
        bare_cmd = [sys.executable, "-c", "import doit, pydantic, yaml"]
        # Interleave the two, so a burst of load elsewhere hits both alike.
        noop_wall, noop_cpu, bare_wall, bare_cpu = [], [], [], []
        for _ in range(args.runs):
            w, c = timed_runs(noop_cmd, noop_dir, 1)
            noop_wall += w
            noop_cpu += c
            w, c = timed_runs(bare_cmd, noop_dir, 1)
            bare_wall += w
            bare_cpu += c
        med = statistics.median
        results["noop"] = {
            "on": "repo specs/ (copy)" if noop_dir != project else "synthetic project (built)",
            "build_median_s": round(med(noop_wall), 3),
            "build_runs_s": [round(t, 3) for t in noop_wall],
            "build_cpu_median_s": round(med(noop_cpu), 3),
            "bare_imports_median_s": round(med(bare_wall), 3),
            "bare_imports_runs_s": [round(t, 3) for t in bare_wall],
            "bare_imports_cpu_median_s": round(med(bare_cpu), 3),
            "ratio": round(med(noop_wall) / med(bare_wall), 2),
            "cpu_ratio": round(med(noop_cpu) / med(bare_cpu), 2),
        }

        # (d) heavy imports -------------------------------------------------------------------------
        print("import checks ...", file=sys.stderr)
        _, help_heavy, imported_from = imported_heavy(["--help"], project)
        rc, noop_heavy, _ = imported_heavy(["build", "specs/"], noop_dir)
        if rc != 0:
            return 2
        results["heavy_imports"] = {"help": help_heavy, "noop_build": noop_heavy}
        results["code"]["imported_from"] = imported_from
        if code_state(source)["source_sha256"] != results["code"]["source_sha256"]:
            results["code"]["changed_during_run"] = True
        results["machine"]["loadavg_after"] = [round(x, 2) for x in os.getloadavg()]
    finally:
        if cleanup is not None:
            cleanup.cleanup()

    fb, no, hv = results["full_build"], results["noop"], results["heavy_imports"]
    target_s, target_mb = TARGETS[results["synthetic"]["variant"]]
    results["targets"] = {"build_s": target_s, "rss_mb": target_mb, "noop_ratio": TARGET_NOOP_RATIO}
    ok_build = fb["seconds"] < target_s
    ok_rss = fb["max_rss_mb"] < target_mb
    ok_noop = no["ratio"] <= TARGET_NOOP_RATIO
    ok_help, ok_noop_imp = not hv["help"], not hv["noop_build"]
    yes = lambda ok: "yes" if ok else "NO"  # noqa: E731
    s = results["synthetic"]
    rows = [
        ("synthetic project", f"{s['size_px'][0]}x{s['size_px'][1]} px, {s['areas']} areas", "", ""),
        ("", f"{s['relations']} relations, {s['layers']} layers", "", ""),
        (
            "",
            f"{s['bends']} bend areas ({len(s['planar_bends'])} planar), seams <= {s['bend_spread']} layers"
            if s["bends"]
            else "flat only (no bends)",
            "",
            "",
        ),
        (
            f"full build (-j {args.jobs}, median of {args.builds})",
            f"{fb['seconds']:.2f} s wall, {fb['cpu_seconds']:.2f} s CPU ({fb['system_seconds']:.2f} sys)",
            f"< {target_s:g} s",
            yes(ok_build),
        ),
        (
            "",
            f"{fb['pieces']} pieces, {fb['bend_groups']} bend groups, {fb['sheets']} sheets "
            f"({len(fb['sheet_files'])} SVG/DXF files)",
            "",
            "",
        ),
        ("peak memory (max RSS)", f"{fb['max_rss_mb']:.0f} MB", f"< {target_mb:g} MB", yes(ok_rss)),
        *[(f"  task {name}", f"{sec:.3f} s", "", "") for name, sec in fb["task_seconds"].items()],
        ("  outside tasks", f"{fb['outside_tasks_seconds']:.2f} s", "", ""),
        (
            f"no-op build ({no['on']})",
            f"{no['build_median_s']:.3f} s wall, {no['build_cpu_median_s']:.3f} s CPU",
            "",
            "",
        ),
        (
            "python -c 'import doit, pydantic, yaml'",
            f"{no['bare_imports_median_s']:.3f} s wall, {no['bare_imports_cpu_median_s']:.3f} s CPU",
            "",
            "",
        ),
        (
            "no-op / bare imports",
            f"{no['ratio']:.2f}x wall, {no['cpu_ratio']:.2f}x CPU",
            f"<= {TARGET_NOOP_RATIO:g}x",
            yes(ok_noop),
        ),
        ("heavy imports: --help", ", ".join(hv["help"]) or "none", "none", yes(ok_help)),
        ("heavy imports: no-op build", ", ".join(hv["noop_build"]) or "none", "none", yes(ok_noop_imp)),
    ]
    m = results["machine"]
    print(f"\ntactilemake benchmark, {results['date']}")
    print(f"machine: {m['nproc']} CPUs, Python {m['python']}, {m['platform']}")
    print(f"load average before/after: {m['loadavg_before']} / {m['loadavg_after']}")
    c = results["code"]
    where = f"HEAD {c['head']} + {len(c['changed'])} changed file(s)" if c["head"] else c["source"]
    print(f"code: {c['imported_from']} ({where}), source sha256 {c['source_sha256']}")
    if c.get("changed_during_run"):
        print("WARNING: tactilemake's source changed during the run; figures mix two versions")
    print(
        f"full builds (s): {fb['all_seconds']} wall, {fb['all_cpu_seconds']} CPU; "
        f"1-min load average as each began: {fb['loadavg_1min_at_start']}"
    )
    print(f"no-op runs (s): build {no['build_runs_s']}, bare imports {no['bare_imports_runs_s']}\n")
    print(fmt_table(rows))
    if args.json_out:
        args.json_out.write_text(json.dumps(results, indent=1) + "\n")
    return 0 if all([ok_build, ok_rss, ok_noop, ok_help, ok_noop_imp]) else 1


if __name__ == "__main__":
    raise SystemExit(main())
