"""Profile each stage of a tactilemake build of the synthetic project with cProfile.

    python benchmarks/profile_stages.py [--project DIR] [--bends 20] [--wall] [--top 25] [--prof-dir DIR]
                                        [--source DIR] [--until STAGE]

Plans the synthetic spec with tactilemake's own planner and calls every task's action directly
(``tactilemake.engine.execute.run_job``), in order, without doit, each under its own cProfile. So
the stage functions (``tactilemake/stages/*.py``) run on the synthetic inputs together with
the I/O around them (reading the PNG, writing ``labels.npy``, ``layers.json``, the SVGs).

Prints, per task, the wall seconds and the functions with the most cumulative and own time;
``--prof-dir`` also keeps ``<stage>.prof`` files for snakeviz or ``python -m pstats``.
``--wall`` skips cProfile (which inflates Python-heavy code) and instead times the heavy imports
and the functions in ``WALL_FUNCTIONS`` with wall-clock timers. ``--source DIR`` profiles the
package in ``DIR/tactilemake`` instead of the installed one. Without ``--project`` the project
is generated into a temporary folder first, with ``--bends`` bend areas (default 20, as
``run.py``; 0 for the flat-only project). ``--until areas`` stops after that stage's task.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import pstats
import resource
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from make_synthetic import DEFAULT_BEND_SPREAD, DEFAULT_BENDS, SPEC_NAME, write_project  # noqa: E402

#: Functions timed by ``--wall`` (inclusive wall seconds and calls; nested ones overlap).
WALL_FUNCTIONS = (
    "tactilemake.io.edges:read_edges",
    "tactilemake.stages.areas:label_areas",
    "tactilemake.stages.areas:fill_borders",
    "tactilemake.stages.bends:interpolate_bends",
    "tactilemake.stages.bends:_blend",
    "tactilemake.stages.bends:_plane",
    "tactilemake.stages.layers:extract_layers",
    "tactilemake.stages.layers:plan_sheets",
    "tactilemake.stages.layers:_neighbours",
    "tactilemake.stages.layers:layer_maps",
    "tactilemake.stages.layers:_pieces_of",
    "tactilemake.stages.layers:_cut",
    "tactilemake.stages.layers:trace_rings",
    "tactilemake.stages.layers:trace_slits",
    "tactilemake.stages.layers:label_spot",
    "tactilemake.stages.layers:_rings",
    "tactilemake.stages.layers:_label_spot",
    "tactilemake.stages.outlines:_smooth",
    "tactilemake.stages.nesting:nest_pieces",
    "tactilemake.stages.nesting:_geometry",
    "tactilemake.stages.nesting:_shapes",
    "tactilemake.stages.nesting:_raster",
    "tactilemake.stages.nesting:_best_spot",
    "tactilemake.stages.nesting:_fit",
    "tactilemake.stages.nesting:_fit_direct",
    "tactilemake.stages.nesting:_spectrum",
    "tactilemake.stages.nesting:_hits",
    "tactilemake.stages.nesting:_room",
    "tactilemake.stages.nesting:_check",
    "tactilemake.io.sheets:sheet_svg",
    "tactilemake.io.sheets:sheet_dxf",
    "tactilemake.stages.assembly:plan_assembly",
    "tactilemake.stages.cutorder:sheet_paths",
    "tactilemake.io.guide_layout:place_labels",
    "tactilemake.io.guide:guide_page_svg",
    "tactilemake.io.pdf:pages_pdf",
    "tactilemake.core.files:write_json",
    "tactilemake.core.files:write_npy",
    "tactilemake.core.files:read_npy",
    "tactilemake.core.artifacts:_ring",
    "skimage.measure:find_contours",
    "skimage.measure:approximate_polygon",
    "scipy.ndimage:label",
    "scipy.ndimage:find_objects",
    "scipy.ndimage:distance_transform_edt",
    "scipy.ndimage:distance_transform_cdt",
    "scipy.ndimage:gaussian_filter1d",
    "numpy:unique",
    "numpy:nan_to_num",
)
#: Imported (and timed) before the stages run, so their import cost is shown apart; the names
#: after each module are touched too, since skimage loads its submodules lazily.
HEAVY_IMPORTS = {
    "numpy": (),
    "PIL.Image": (),
    "scipy.ndimage": ("label",),
    "skimage.measure": ("find_contours", "approximate_polygon"),
    "skimage.graph": ("MCP_Geometric",),
    "shapely": (),
}


def _install_timers(names: tuple[str, ...]) -> dict[str, list[float]]:
    """Replace each ``module:attr`` by a wrapper adding to ``totals[name] = [wall seconds, calls,
    CPU seconds]`` (CPU: this process, all threads; steadier than wall on a shared machine)."""
    import functools
    import importlib

    totals: dict[str, list[float]] = {}
    missing = []
    for name in names:
        module_name, attr = name.split(":")
        try:
            module = importlib.import_module(module_name)
            func = getattr(module, attr)
        except (ImportError, AttributeError):
            missing.append(name)
            continue
        slot = totals.setdefault(name, [0.0, 0, 0.0])

        def wrapper(*a, _func=func, _slot=slot, **k):
            t0, c0 = time.perf_counter(), time.process_time()
            try:
                return _func(*a, **k)
            finally:
                _slot[0] += time.perf_counter() - t0
                _slot[1] += 1
                _slot[2] += time.process_time() - c0

        setattr(module, attr, functools.wraps(func)(wrapper))
    if missing:
        print(f"(not in this version, not timed: {', '.join(missing)})")
    return totals


def _stats_text(prof: cProfile.Profile, sort: str, top: int) -> str:
    buf = io.StringIO()
    stats = pstats.Stats(prof, stream=buf)
    stats.strip_dirs().sort_stats(sort).print_stats(top)
    text = buf.getvalue()
    # Drop pstats' preamble; keep the table.
    return text[text.find("   ncalls") :] if "   ncalls" in text else text


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--project", type=Path, help="an existing synthetic project (default: generate one)")
    p.add_argument("--top", type=int, default=25, help="rows per table")
    p.add_argument("--prof-dir", type=Path, help="write <stage>.prof files here")
    p.add_argument("--stage", action="append", help="only print these stages (all run)")
    p.add_argument("--until", help="stop after the task of this stage (e.g. areas)")
    p.add_argument(
        "--wall",
        action="store_true",
        help="no cProfile: time the heavy imports, then WALL_FUNCTIONS with plain wall-clock timers",
    )
    p.add_argument("--source", type=Path, help="import tactilemake from DIR/tactilemake")
    p.add_argument(
        "--bends",
        type=int,
        default=DEFAULT_BENDS,
        help=f"bend areas when generating (default {DEFAULT_BENDS})",
    )
    p.add_argument("--bend-spread", type=int, default=DEFAULT_BEND_SPREAD, help="as make_synthetic.py")
    args = p.parse_args(argv)
    if args.source:
        sys.path.insert(0, str(args.source.resolve()))
    totals: dict[str, list[float]] = {}
    if args.wall:
        import importlib

        for module, names in HEAVY_IMPORTS.items():
            t0 = time.perf_counter()
            mod = importlib.import_module(module)
            for name in names:
                getattr(mod, name)
            touched = f" ({', '.join(names)})" if names else ""
            print(f"import {module + touched:<56} {time.perf_counter() - t0:7.3f} s")
        totals = _install_timers(WALL_FUNCTIONS)

    import tactilemake
    from tactilemake.engine.execute import run_job
    from tactilemake.engine.plan import plan_spec
    from tactilemake.engine.project import load_one as load_spec
    from tactilemake.recipes import load_recipes

    tmp = None
    if args.project is None:
        tmp = tempfile.TemporaryDirectory(prefix="tactilemake-prof-")
        project = Path(tmp.name)
        print(f"generating synthetic project in {project} ...", file=sys.stderr)
        write_project(project, bends=args.bends, bend_spread=args.bend_spread)
    else:
        project = args.project.resolve()
    if args.prof_dir:
        args.prof_dir.mkdir(parents=True, exist_ok=True)
    try:
        t0 = time.perf_counter()
        recipes = load_recipes(project)
        spec = load_spec(project / "specs" / f"{SPEC_NAME}.yaml", project, recipes)
        tasks = plan_spec(spec, recipes)
        print(f"tactilemake from {Path(tactilemake.__file__).parent}")
        print(f"load + plan: {time.perf_counter() - t0:.3f} s, {len(tasks)} tasks\n")
        summary = []
        for task in tasks:
            before = {k: v[:] for k, v in totals.items()}
            prof = None if args.wall else cProfile.Profile()
            ru0 = resource.getrusage(resource.RUSAGE_SELF)
            t0 = time.perf_counter()
            if prof:
                prof.enable()
            result = run_job(task.job)
            if prof:
                prof.disable()
            seconds = time.perf_counter() - t0
            ru1 = resource.getrusage(resource.RUSAGE_SELF)
            user, system = ru1.ru_utime - ru0.ru_utime, ru1.ru_stime - ru0.ru_stime
            faults = ru1.ru_minflt - ru0.ru_minflt
            # run_job returns a doit TaskFailed on failure (None or a dict of values on success).
            if type(result).__name__ == "TaskFailed":
                print(f"{task.name} FAILED: {result}", file=sys.stderr)
                return 1
            stage = task.job.stage
            summary.append((task.name, seconds, user, system, faults))
            if prof is None:
                print(
                    f"=== {task.name}: {seconds:.3f} s wall, {user:.3f} s user, {system:.3f} s system, "
                    f"{faults} page faults ==="
                )
                for name, (sec, calls, cpu) in totals.items():
                    was = before[name]
                    d_sec, d_calls, d_cpu = sec - was[0], calls - was[1], cpu - was[2]
                    if d_calls:
                        print(f"  {name:<46} {d_sec:7.3f} s  {d_cpu:7.3f} s CPU  {int(d_calls):6d} calls")
                if stage == args.until:
                    break
                continue
            if args.prof_dir:
                prof.dump_stats(str(args.prof_dir / f"{stage}.prof"))
            if args.stage and stage not in args.stage:
                if stage == args.until:
                    break
                continue
            print(f"=== {task.name}: {seconds:.3f} s (under cProfile) ===")
            print("--- by cumulative time ---")
            print(_stats_text(prof, "cumulative", args.top))
            print("--- by own time ---")
            print(_stats_text(prof, "tottime", args.top))
            if stage == args.until:
                break
        print(f"=== summary (seconds{' wall' if args.wall else ' under cProfile'}) ===")
        print(f"{'task':<32} {'wall':>8} {'user':>8} {'system':>8} {'faults':>9}")
        for name, seconds, user, system, faults in summary:
            print(f"{name:<32} {seconds:8.3f} {user:8.3f} {system:8.3f} {faults:9d}")
    finally:
        if tmp is not None:
            tmp.cleanup()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
