"""Issue 12 at museum scale: a generated project of many exhibits of mixed size, built cold, from a
warm shared cache in a fresh clone, after one edit, in 2 CI shards, and on a Dask LocalCluster of
1 and 2 workers.

    python benchmarks/cache_farm.py [--exhibits 40] [--dask-exhibits 16] [--keep DIR]

Every build is ``python -m tactilemake ... build --json`` in a child process; its wall time is a
monotonic clock around it and its CPU time the children's rusage (user + system, the Dask workers'
processes included once they have exited). Prints the figures as a Markdown table for
docs/benchmarks.md and exits 1 if a claim the issue makes does not hold (a stage recomputed from a
warm cache, different bytes, a merged manifest unlike the unsharded one).

The exhibits come from make_synthetic.py (Voronoi drawings, no blobs: those need 1000 px), from
320 x 420 to 560 x 740 pixels, two thirds of them with 2 bend areas.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
SIZES = [(320, 420, 18), (400, 520, 24), (480, 640, 30), (560, 740, 36)]


def generate(project: Path, count: int) -> list[str]:
    """``count`` exhibits e00, e01, ... in ``project``/specs; their names."""
    sys.path.insert(0, str(HERE))
    from make_synthetic import write_project

    names = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(count):
            width, height, sites = SIZES[i % len(SIZES)]
            name = f"e{i:02d}"
            where = Path(tmp) / name
            try:
                made = write_project(
                    where,
                    seed=100 + i,
                    width=width,
                    height=height,
                    n_sites=sites,
                    n_blobs=0,
                    bends=2 * (i % 3 > 0),
                )
            except ValueError:  # too few cells fit a bend: a flat exhibit
                shutil.rmtree(where, ignore_errors=True)
                made = write_project(
                    where, seed=100 + i, width=width, height=height, n_sites=sites, n_blobs=0, bends=0
                )
            (project / "specs" / name).mkdir(parents=True)
            shutil.copyfile(made.edges, project / "specs" / name / "edges.png")
            text = made.spec.read_text().replace("name: synthetic", f"name: {name}")
            text = text.replace("synthetic/edges.png", f"{name}/edges.png")
            text = text.replace("title: Synthetic benchmark drawing", f"title: Exhibit {i}")
            (project / "specs" / f"{name}.yaml").write_text(text)
            names.append(name)
    return names


def configure(project: Path, cache: Path, write: bool) -> None:
    (project / "tactilemake.toml").write_text(f'[cache]\nurl = "{cache}"\nwrite = {str(write).lower()}\n')


def clone(src: Path, dest: Path, cache: Path, write: bool) -> Path:
    """A fresh clone: the specs and drawings only (no out/, no doit state)."""
    shutil.copytree(src / "specs", dest / "specs")
    configure(dest, cache, write)
    return dest


def run(project: Path, *args: str) -> tuple[dict, float, float]:
    """(the build's JSON report, wall seconds, CPU seconds of the children)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    env = {**os.environ, "PYTHONPATH": str(REPO), "TACTILEMAKE_NO_FSYNC": "1"}
    done = subprocess.run(
        [sys.executable, "-m", "tactilemake", "-C", str(project), "build", "--json", *args],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    report = json.loads(done.stdout)
    if not report["ok"]:
        raise SystemExit(f"build failed in {project}: {done.stderr[-3000:]}")
    return report, wall, cpu


def statuses(report: dict) -> dict[str, int]:
    out: dict[str, int] = {}
    for t in report["tasks"]:
        out[t["status"]] = out.get(t["status"], 0) + 1
    return out


def tree(folder: Path, names: list[str]) -> dict[str, bytes]:
    out = {}
    for name in names:
        top = folder / "out" / name
        out.update(
            {str(p.relative_to(folder)): p.read_bytes() for p in sorted(top.rglob("*")) if p.is_file()}
        )
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--exhibits", type=int, default=40)
    p.add_argument("--dask-exhibits", type=int, default=16, help="exhibits of the 1- and 2-worker builds")
    p.add_argument("--keep", type=Path, help="build here and keep it (default: a temporary folder)")
    args = p.parse_args(argv)
    top = args.keep or Path(tempfile.mkdtemp(prefix="tactilemake-farm-"))
    top.mkdir(parents=True, exist_ok=True)
    rows: list[tuple[str, str]] = []
    failures: list[str] = []

    main_ci = top / "main"
    names = generate(main_ci, args.exhibits)
    cache = top / "cache"
    configure(main_ci, cache, write=True)
    cold, cold_wall, cold_cpu = run(main_ci)
    rows.append(
        ("cold build, empty cache", f"{cold_wall:.1f} s wall, {cold_cpu:.1f} s CPU, {statuses(cold)}")
    )

    fresh = clone(main_ci, top / "fresh", cache, write=False)
    warm, warm_wall, warm_cpu = run(fresh)
    ran = [t["name"] for t in warm["tasks"] if t["status"] != "cached"]
    same = tree(fresh, names) == tree(main_ci, names)
    rows.append(
        (
            "fresh clone, warm cache",
            f"{warm_wall:.1f} s wall ({100 * warm_wall / cold_wall:.1f} % of cold), {warm_cpu:.1f} s CPU "
            f"({100 * warm_cpu / cold_cpu:.1f} %), {statuses(warm)}, outputs byte-identical: {same}",
        )
    )
    if ran or not same:
        failures.append(f"warm clone recomputed {ran} or differs ({same})")

    edited = names[len(names) // 2]
    spec = fresh / "specs" / f"{edited}.yaml"
    spec.write_text(spec.read_text().replace(f"title: Exhibit {len(names) // 2}", "title: Edited"))
    configure(fresh, cache, write=True)
    edit, edit_wall, _ = run(fresh)
    recomputed = sorted(t["name"] for t in edit["tasks"] if t["status"] == "run")
    rows.append(
        ("one title edited, same clone", f"{edit_wall:.1f} s wall, recomputed: {', '.join(recomputed)}")
    )
    other = clone(fresh, top / "other", cache, write=False)
    elsewhere, _, _ = run(other)
    again = sorted(t["name"] for t in elsewhere["tasks"] if t["status"] == "run")
    rows.append(
        ("the edit, in another fresh clone", f"recomputed: {again or 'nothing'}; {statuses(elsewhere)}")
    )
    if any(not n.startswith(f"{edited}:") for n in recomputed) or again:
        failures.append(f"the edit recomputed {recomputed} / {again}")

    run(main_ci, "--manifest", str(top / "whole.json"))
    shard_walls = []
    for i in (1, 2):
        shard = clone(main_ci, top / f"shard{i}", cache, write=False)
        _, wall, _ = run(shard, "--shard", f"{i}/2", "--manifest", str(top / f"shard{i}.json"))
        shard_walls.append(wall)
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    shards = [str(top / "shard1.json"), str(top / "shard2.json")]
    subprocess.run(
        [sys.executable, "-m", "tactilemake", "manifest", "merge", *shards, "-o", str(top / "merged.json")],
        check=True,
        env=env,
    )
    merged_same = (top / "merged.json").read_bytes() == (top / "whole.json").read_bytes()
    sizes = [len(json.loads((top / f"shard{i}.json").read_text())["exhibits"]) for i in (1, 2)]
    rows.append(
        (
            "2 shards vs 1, warm cache",
            f"exhibits {sizes[0]} + {sizes[1]}, {shard_walls[0]:.1f} s + {shard_walls[1]:.1f} s wall; merged "
            f"manifest equals the unsharded one: {merged_same}",
        )
    )
    if not merged_same:
        failures.append("merged manifest differs")

    subset = names[: args.dask_exhibits]
    dask_walls = {}
    for workers in (1, 2):
        project = top / f"dask{workers}"
        (project / "specs").mkdir(parents=True)
        for name in subset:
            shutil.copytree(main_ci / "specs" / name, project / "specs" / name)
            shutil.copyfile(main_ci / "specs" / f"{name}.yaml", project / "specs" / f"{name}.yaml")
        configure(project, top / f"cache-dask{workers}", write=True)
        report, wall, cpu = run(project, "--executor", "dask", "-j", str(workers))
        dask_walls[workers] = wall
        rows.append(
            (
                f"Dask LocalCluster, {workers} worker(s), {len(subset)} exhibits, empty cache",
                f"{wall:.1f} s wall, {cpu:.1f} s CPU, here: {statuses(report)}",
            )
        )
    same_dask = tree(top / "dask1", subset) == tree(top / "dask2", subset) == tree(main_ci, subset)
    rows.append(
        (
            "Dask 2 workers vs 1",
            f"{dask_walls[1] / dask_walls[2]:.2f}x throughput; outputs byte-identical (and equal to the "
            f"local build's): {same_dask}",
        )
    )
    if not same_dask:
        failures.append("Dask outputs differ")

    print(f"\n{len(names)} exhibits, machine: {os.cpu_count()} processors, load {os.getloadavg()[0]:.1f}\n")
    print("| case | figure |\n|---|---|")
    for case, figure in rows:
        print(f"| {case} | {figure} |")
    if not args.keep:
        shutil.rmtree(top, ignore_errors=True)
    for f in failures:
        print(f"FAILED: {f}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
