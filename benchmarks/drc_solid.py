"""The solid design-rule checks (drc-relief, drc-cnc) on the madonna relief, against the mesh
stage's triangulation and the shade stage's hillshade of the same surface, in one run.

    python -m tactilemake build specs/      # makes out/madonna/.build/{texture,cam}
    python benchmarks/drc_solid.py [--repeat 3]

Reads the madonna's ReliefSurface (2000 x 1500 samples at 0.2 mm) and Toolpaths from a build
of specs/. Times each rule of drc-relief, drc-cnc's check and the overlay PNG, in CPU seconds
(``time.process_time``: every thread counts), the median of ``--repeat`` runs, and the ratios to
``mesh_surface`` (pydelatin, max error 0.05 mm) and to the hillshade measured in the same runs.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    from tactilemake.core.surface import ReliefSurface
    from tactilemake.core.toolpath import Toolpaths
    from tactilemake.io.png import png_bytes
    from tactilemake.stages import relief_rules as rr
    from tactilemake.stages.drc_overlay import overlay
    from tactilemake.stages.hillshade import hillshade
    from tactilemake.stages.relief_mesh import mesh_surface
    from tactilemake.tasks import drc_cnc, drc_relief

    build = ROOT / "out" / "madonna" / ".build"
    if not (build / "texture" / "surface.json").is_file() or not (build / "cam" / "toolpaths.json").is_file():
        raise SystemExit("build specs/ first: out/madonna/.build/texture and .../cam are missing")
    surface = ReliefSurface.load(build / "texture")
    paths = Toolpaths.load(build / "cam")
    z, p = surface.z_mm, surface.pixel_mm
    rp, cp = drc_relief.Params(feature_height_mm=0.3), drc_cnc.Params()

    steps = {
        "height-step": lambda: rr.height_steps(z, p),
        "thin-feature": lambda: rr.thin_features(z, p, min_feature_mm=0.5, height_mm=0.3),
        "wall-height": lambda: rr.steep_walls(z, p, wall_deg=80, max_wall_mm=5),
        "drc-relief check (all its rules)": lambda: drc_relief.check_relief(rp, surface),
        "drc-cnc check (all its rules)": lambda: drc_cnc.check_cnc(cp, surface, paths),
        "overlay drc.png": lambda: png_bytes(overlay(*drc_relief.hillshade_grey(surface, 2000), ()), {}),
        "hillshade (shade stage)": lambda: hillshade(z, p),
        "mesh_surface (mesh stage)": lambda: mesh_surface(z, p, 0.05),
    }
    times: dict[str, list[float]] = {k: [] for k in steps}
    for _ in range(args.repeat):
        for name, step in steps.items():
            t = time.process_time()
            step()
            times[name].append(time.process_time() - t)
    med = {k: statistics.median(v) for k, v in times.items()}
    finishing = [m["tool"]["name"] for m in paths.passes[1:]]
    print(f"madonna relief {z.shape[1]} x {z.shape[0]} samples at {p} mm; finishing tools {finishing}")
    print(f"CPU seconds, median of {args.repeat} (min, max)")
    for k, v in times.items():
        print(f"  {k:36s} {med[k]:7.2f}  ({min(v):.2f}, {max(v):.2f})")
    relief = med["drc-relief check (all its rules)"] + med["overlay drc.png"]
    cnc = med["drc-cnc check (all its rules)"] + med["overlay drc.png"]
    mesh = med["mesh_surface (mesh stage)"]
    print(f"drc-relief stage (check + overlay) {relief:.2f} s = {relief / mesh:.2f} x mesh_surface")
    print(f"drc-cnc stage (check + overlay)    {cnc:.2f} s = {cnc / mesh:.2f} x mesh_surface")


if __name__ == "__main__":
    main()
