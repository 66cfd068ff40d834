"""A large relief to finishing G-code: CPU seconds per step and peak memory.

    python benchmarks/cam_large.py [--rows 2000] [--cols 2800] [--pixel-mm 0.2] [--roughing]

400 x 560 mm at 0.2 mm per sample by default, benchmarks/relief_mesh.py's synthetic relief
(10 mm over a 5 mm base). The steps are those of the ``cam`` and ``gcode`` stages for one
finishing pass with a 3 mm ball (stepover 0.4 mm, along x): tool offset and raster, G-code text,
reading it back, the gouge check against the tool offset, the simulated carve and the
comparison with the target; ``--stl`` adds the ``mesh`` stage's steps (adaptive mesh at
0.05 mm, manifold check, binary STL). ``--roughing`` adds a 6 mm flat-end roughing pass (its tool offset,
raster, text, check and carve). CPU seconds from resource.getrusage (both threads counted);
peak memory is the process's maximum resident set.
"""

from __future__ import annotations

import argparse
import resource
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))


def cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=2000)
    ap.add_argument("--cols", type=int, default=2800)
    ap.add_argument("--pixel-mm", type=float, default=0.2)
    ap.add_argument("--roughing", action="store_true")
    ap.add_argument("--stl", action="store_true", help="also the mesh stage: adaptive mesh, check, STL bytes")
    args = ap.parse_args()

    from relief_mesh import synthetic

    from tactilemake.io.gcode import ProgramPass, gcode_program, parse_gcode
    from tactilemake.stages.carve import carve, compare, deepest_entry
    from tactilemake.stages.cutter import Tool
    from tactilemake.stages.toolpaths import finishing_pass, roughing_pass

    p = args.pixel_mm
    z = synthetic(args.rows, args.cols).astype(np.float32).astype(np.float64)
    top = float(np.ceil(z.max() * 1000) / 1000)
    ball = Tool("ball3", "ball", 3.0, 20.0, 0.4, 1.0, 1500.0, 400.0, 18000.0)
    flat = Tool("flat6", "flat", 6.0, 22.0, 2.4, 2.0, 1800.0, 500.0, 18000.0)
    times: list[tuple[str, float, float]] = []

    def step(name: str, f, *args, **kwargs):
        c0, w0 = cpu(), time.perf_counter()
        out = f(*args, **kwargs)
        times.append((name, cpu() - c0, time.perf_counter() - w0))
        return out

    passes = []
    if args.roughing:
        passes.append(
            step(
                "roughing: tool offset + raster",
                lambda: roughing_pass(z, p, flat, allowance_mm=0.5, top_mm=top, safe_z_mm=top + 5),
            )
        )
    passes.append(
        step("finishing: tool offset + raster", lambda: finishing_pass(z, p, ball, safe_z_mm=top + 5))
    )
    carved = np.full(z.shape, top)
    for k, one in enumerate(passes):
        work = one.points.copy()
        work[:, 2] -= top
        tool = {
            "name": one.tool.name,
            "shape": one.tool.shape,
            "diameter_mm": one.tool.diameter_mm,
            "feed_mm_min": one.tool.feed_mm_min,
            "plunge_mm_min": one.tool.plunge_mm_min,
            "spindle_rpm": one.tool.spindle_rpm,
        }
        program = [ProgramPass(k + 1, one.name, tool, work, one.moves)]
        text = step(
            f"{one.name}: G-code text",
            gcode_program,
            program,
            dialect="linuxcnc",
            header=["b"],
            safe_z_mm=5.0,
        )
        segs = step(f"{one.name}: read back", parse_gcode, text)
        pts = segs[0].points.copy()
        pts[:, 2] += top
        clear = np.full((3, *z.shape), -np.inf, dtype=np.float32)
        for along, (cl, seg) in one.clear.items():
            clear[0] = np.maximum(clear[0], cl)
            if along == "x":
                clear[1, :, :-1] = seg
            else:
                clear[2, :-1, :] = seg
        depth, _ = step(
            f"{one.name}: check against the tool offset", deepest_entry, pts, clear, p, step_mm=p / 2
        )
        carved = step(f"{one.name}: simulated carve", carve, carved, p, [(one.tool, pts)], step_mm=p / 2)
        found = step(f"{one.name}: compare with the target", compare, z, carved, p)
        print(
            f"{one.name}: {len(one.points):,} points, {len(text) / 1e6:.1f} MB of G-code, "
            f"deepest below the tool offset {depth:.4f} mm, carve deepest {found.gouge_mm:.4f} mm, "
            f"most left {found.excess_mm:.3f} mm, 99 % within {found.excess_p99_mm:.3f} mm"
        )
    if args.stl:
        from tactilemake.io.mesh import stl_bytes
        from tactilemake.stages.relief_mesh import check_solid, mesh_surface

        v, f, err = step("mesh: adaptive triangulation", mesh_surface, z.astype(np.float32), p, 0.05)
        step("mesh: manifold check", check_solid, v, f)
        stl = step("mesh: STL bytes", stl_bytes, v, f, {})
        print(f"mesh: {len(f):,} triangles, error {err:.4f} mm, {len(stl) / 1e6:.1f} MB of STL")
    total_cpu = sum(t[1] for t in times)
    print(
        f"surface {args.rows} x {args.cols} at {p} mm "
        f"({(args.cols - 1) * p:.0f} x {(args.rows - 1) * p:.0f} mm)"
    )
    for name, c, w in times:
        print(f"  {name:45s} {c:7.2f} s CPU {w:7.2f} s wall")
    print(f"  {'total':45s} {total_cpu:7.2f} s CPU")
    print(f"peak memory {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024 / 1024:.2f} GB")


if __name__ == "__main__":
    main()
