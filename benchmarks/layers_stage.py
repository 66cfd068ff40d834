"""Time the layers stage alone on a built project's artifacts: CPU seconds and peak memory.

    python benchmarks/layers_stage.py PROJECT [--spec synthetic] [--source DIR] [--runs 2]
                                      [--min-feature-mm 1.5]

PROJECT must have been built up to ``relief`` at least (``tactilemake build``, or
``profile_stages.py --project PROJECT --until relief``). Each run is a fresh interpreter that
loads the ``areas``, ``heights`` and ``relief`` artifacts from ``out/<spec>/.build/`` and runs
``extract_layers`` and ``plan_assembly`` as the layers task does; the imports and the loading
are not timed. ``--source DIR`` runs the package in ``DIR/tactilemake``; give it twice or more
(and ``--runs``) to alternate versions under the same load. Prints, per run, the CPU seconds
(user + system), the wall seconds, the peak RSS of the process and the re-stacking figures.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

CHILD = r"""
import json, resource, sys, time
from pathlib import Path
import numpy as np
from tactilemake.core.artifacts import AreaMap, Heights, Relief
from tactilemake.stages.assembly import plan_assembly
from tactilemake.stages import layers
import scipy.ndimage, skimage.measure, shapely  # imported before the clock starts
build = Path(sys.argv[1]) / "out" / sys.argv[2] / ".build"
areas, heights = AreaMap.load(build / "areas"), Heights.load(build / "heights")
relief = Relief.load(build / "relief")
is_bend, group = areas.bend_arrays()
extra = {}
if "min_feature_mm" in layers.extract_layers.__code__.co_varnames:
    extra["min_feature_mm"] = float(sys.argv[3])
ru0, t0 = resource.getrusage(resource.RUSAGE_SELF), time.perf_counter()
result = layers.extract_layers(
    areas.labels, relief.surface, areas.height_table(heights.heights), is_bend=is_bend, group=group,
    cut=areas.cut, pixel_mm=areas.pixel_mm, names=areas.names, **extra,
)
asm = plan_assembly(result.pieces, result.stacks)
ru1, wall = resource.getrusage(resource.RUSAGE_SELF), time.perf_counter() - t0
cpu = ru1.ru_utime - ru0.ru_utime + ru1.ru_stime - ru0.ru_stime
print(json.dumps({"cpu_s": round(cpu, 2), "wall_s": round(wall, 2), "peak_mib": ru1.ru_maxrss // 1024,
                  "pieces": len(result.pieces), "max_gap": float(asm.max_gap),
                  "max_overlap": float(asm.max_overlap), "stretch": float(getattr(result, "stretch", 0.0))}))
"""


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("project", type=Path)
    p.add_argument("--spec", default="synthetic", help="spec name (default synthetic)")
    p.add_argument("--source", type=Path, action="append", help="DIR holding tactilemake/ (repeatable)")
    p.add_argument("--runs", type=int, default=1, help="rounds over the sources (default 1)")
    p.add_argument("--min-feature-mm", type=float, default=1.5, help="as the recipe's default (1.5)")
    args = p.parse_args(argv)
    sources = args.source or [Path(__file__).resolve().parent.parent]
    for _ in range(args.runs):
        for source in sources:
            env = {**os.environ, "PYTHONPATH": str(source.resolve())}
            cmd = [sys.executable, "-c", CHILD, str(args.project), args.spec, str(args.min_feature_mm)]
            done = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=args.project)
            if done.returncode:
                print(f"{source}: failed\n{done.stderr}", file=sys.stderr)
                return 1
            figures = json.loads(done.stdout.strip().splitlines()[-1])
            print(f"{source}: " + ", ".join(f"{k} {v}" for k, v in figures.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
