"""The braille-relief stage on madonna's textured relief (1500 x 2000 samples at 0.2 mm): CPU
seconds of each part (rough ground, placement, rendering), of the key plate, and of the mesh
stage on the same surface, for the ratio.

    python benchmarks/braille_relief.py [--project DIR]

The project (default: a temporary copy of the repository's specs/) is built up to
``madonna:texture`` and ``madonna:labels`` first (not timed); each part then runs in this
process as the task calls it, timed by ``resource.getrusage`` (user + system CPU).
"""

from __future__ import annotations

import argparse
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--project", type=Path, default=None)
    args = parser.parse_args()
    root = args.project
    if root is None:
        root = Path(tempfile.mkdtemp(prefix="braille-relief-")) / "proj"
        shutil.copytree(Path(__file__).resolve().parents[1] / "specs", root / "specs")
    subprocess.run(
        [sys.executable, "-m", "tactilemake", "-C", str(root), "build", "madonna:texture", "madonna:labels"],
        check=True,
    )
    import numpy as np

    from tactilemake.core.artifacts import AreaMap
    from tactilemake.core.labelset import LabelSet
    from tactilemake.core.surface import ReliefSurface
    from tactilemake.stages.braille_cells import Cells
    from tactilemake.stages.key_plate import key_lines, plate_heights
    from tactilemake.stages.label_place import place_labels
    from tactilemake.stages.relief_labels import Block, label_surface, rough_ground
    from tactilemake.stages.relief_mesh import check_solid, mesh_surface
    from tactilemake.tasks.braille_relief import Params

    cache = root / "out" / "madonna" / ".build"
    surface = ReliefSurface.load(cache / "texture")
    areas = AreaMap.load(cache / "areas")
    labels = LabelSet.load(cache / "labels")
    p = Params()
    names = {k: a.name for k, a in enumerate(areas.table, start=1) if a.named}
    times: dict[str, float] = {}
    t0, w0 = cpu(), time.perf_counter()
    blocked = rough_ground(surface.z_mm, surface.pixel_mm, bump_mm=p.bump_mm, window_mm=p.window_mm)
    t1 = cpu()
    placed = place_labels(
        areas.labels, names, labels.labels, surface.pixel_mm, blocked, clearance_mm=p.label_clearance_mm
    )
    t2 = cpu()
    blocks = [Block(q.braille, q.at_mm, q.size_mm, q.lead_mm) for q in placed if q.drawn]
    z = label_surface(surface.z_mm, surface.pixel_mm, surface.base_mm, blocks, cells=Cells())
    t3, w3 = cpu(), time.perf_counter()
    times["rough ground"], times["place_labels"], times["render"] = t1 - t0, t2 - t1, t3 - t2
    times["stage total"] = t3 - t0
    keyed = [q for q in placed if not q.inline]
    plate = plate_heights(
        key_lines([("".join(q.braille), q.full) for q in keyed]), pixel_mm=0.1, plate_mm=2.0, margin_mm=6.0
    )
    v, f, _ = mesh_surface(plate, 0.1, 0.02)
    check_solid(v, f)
    t4 = cpu()
    times["key plate (heights, mesh, check)"] = t4 - t3
    v, f, _ = mesh_surface(z, surface.pixel_mm, 0.05)
    check_solid(v, f)
    t5 = cpu()
    times["mesh of the labelled relief (same run)"] = t5 - t4
    inline = sum(1 for q in placed if q.inline)
    print(
        f"grid {surface.shape[1]} x {surface.shape[0]} at {surface.pixel_mm} mm, {len(placed)} labels: "
        f"{inline} inline, {len(placed) - inline} keyed, {int(np.sum([len(b.lines) for b in blocks]))} lines"
    )
    for name, seconds in times.items():
        print(f"{name:40s} {seconds:7.2f} s CPU")
    ratio = times["stage total"] / times["mesh of the labelled relief (same run)"]
    print(f"stage / mesh CPU ratio {ratio:.2f}; stage wall {w3 - w0:.2f} s")


if __name__ == "__main__":
    main()
