"""Bas-relief of a 40k-triangle mesh at 300 x 300 mm and 0.2 mm per sample: CPU seconds per stage
and for the whole build.

    python benchmarks/basrelief.py [--mesh F] [--size-mm 280] [--pixel-mm 0.2] [--build]

Without ``--mesh`` the mesh is synthetic: a closed bumpy terrain block, 280 x 280 mm, whose
top is a 140 x 140 grid (39,200 top triangles, 40,880 with walls and bottom), seen from above,
so that with the 10 mm margin the relief is exactly 300 x 300 mm, 1501 x 1501 samples.
``--mesh`` takes a real file instead (``../shared/data/meshes/SheenChair/SheenChair.gltf`` has
39,936 triangles), scaled so that its longest side is ``--size-mm``, seen from the automatic
view. Each stage's pure function is timed as its task calls it (``resource.getrusage``: user +
system CPU of this process); ``--build`` also runs ``tactilemake build`` on a project holding
the mesh and reports the CPU of that child process.
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def terrain(size_mm: float = 280.0, n: int = 140) -> tuple[np.ndarray, np.ndarray]:
    """A closed block whose top is a bumpy n x n grid: (vertices, faces), outward."""
    x = np.linspace(0, size_mm, n + 1)
    xx, yy = np.meshgrid(x, x)
    zz = 30 + 12 * np.sin(xx / 23) * np.cos(yy / 31) + 4 * np.sin(xx / 5 + yy / 7)
    top = np.stack([xx.ravel(), yy.ravel(), zz.ravel()], axis=1)
    off = (n + 1) ** 2
    idx = np.arange(off).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    faces = [np.stack([a, b, c], 1), np.stack([a, c, d], 1)]
    # Walls down from the border, and a bottom fan around its centre (vertex 2 * off).
    ring = np.concatenate([idx[0, :-1], idx[:-1, -1], idx[-1, :0:-1], idx[:0:-1, 0]])
    nxt = np.roll(ring, -1)
    faces += [np.stack([ring, ring + off, nxt], 1), np.stack([nxt, ring + off, nxt + off], 1)]
    faces += [np.stack([ring + off, np.full_like(ring, 2 * off), nxt + off], 1)]
    v = np.concatenate([top, top * [1, 1, 0], [[size_mm / 2, size_mm / 2, 0]]])
    return v, np.concatenate(faces)


def write_stl(path: Path, v: np.ndarray, f: np.ndarray) -> None:
    rec = np.zeros(len(f), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    rec["v"] = v[f]
    path.write_bytes(b"terrain".ljust(80) + np.uint32(len(f)).tobytes() + rec.tobytes())


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--mesh")
    ap.add_argument("--size-mm", type=float, default=280.0)
    ap.add_argument("--pixel-mm", type=float, default=0.2)
    ap.add_argument("--build", action="store_true")
    args = ap.parse_args()

    from tactilemake.core.parts import PartedObject
    from tactilemake.stages.basrelief import gradient_relief, linear_relief
    from tactilemake.stages.hillshade import hillshade
    from tactilemake.stages.relief_mesh import check_solid, mesh_surface
    from tactilemake.stages.zbuffer import best_view, render, ring_direction
    from tactilemake.tasks.parts import read_mesh_source

    times: dict[str, float] = {}
    tmp = Path(tempfile.mkdtemp(prefix="basrelief-bench-"))
    (tmp / "specs").mkdir()
    t = cpu()
    if args.mesh:
        source = Path(args.mesh).resolve()
        obj = read_mesh_source(source, {"units": None, "up": None, "size_mm": args.size_mm, "parts": {}})
        direction = None
    else:
        v, f = terrain(args.size_mm)
        source = tmp / "specs" / "terrain.stl"
        write_stl(source, v, f)
        obj = PartedObject.from_parts([("terrain", v, f)], [True])
        direction = np.array([0.0, 0.0, -1.0])
    times["parts (read)"] = cpu() - t
    vertices, faces, part_of_face = obj.merged()
    cull = np.asarray(obj.closed, dtype=bool)[part_of_face]  # as the view stage does
    print(f"mesh: {source.name}, {obj.triangles} triangles, {len(obj.names)} parts")
    if direction is None:
        t = cpu()
        azimuth, _ = best_view(vertices, faces, elevation_deg=0.0, step_deg=15.0, cull=cull)
        times["view: auto (24 ring views)"] = cpu() - t
        direction = ring_direction(azimuth, 0.0)
    t = cpu()
    view = render(vertices, faces, direction, pixel_mm=args.pixel_mm, margin_mm=10.0, cull=cull)
    times["view: z-buffer"] = cpu() - t
    covered = view.face >= 0
    height = np.where(covered, view.height_mm, 0.0)
    rows, cols = height.shape
    width, depth = (cols - 1) * args.pixel_mm, (rows - 1) * args.pixel_mm
    print(f"relief: {width:.1f} x {depth:.1f} mm, {cols} x {rows} samples")
    t = cpu()
    z = gradient_relief(height, covered, pixel_mm=args.pixel_mm, relief_mm=6.0, wall_mm=0.8)
    times["bas-relief: gradient domain"] = cpu() - t
    t = cpu()
    linear_relief(height, covered, pixel_mm=args.pixel_mm, relief_mm=6.0, wall_mm=0.8)
    linear = cpu() - t
    t = cpu()
    mv, mf, err = mesh_surface((z + 3.0).astype(np.float32), args.pixel_mm, 0.05)
    check_solid(mv, mf)
    times["mesh: triangulate + manifold3d"] = cpu() - t
    t = cpu()
    hillshade((z + 3.0).astype(np.float32), args.pixel_mm, 315.0, 45.0)
    times["shade"] = cpu() - t
    total = sum(times.values())
    for k, s in times.items():
        print(f"  {k:34s} {s:6.2f} s CPU")
    print(f"  {'total':34s} {total:6.2f} s CPU   (linear scale instead of gradient: {linear:.2f} s)")
    print(f"  solid: {len(mf)} triangles, vertical error {err:.3f} mm")

    if args.build:
        spec = tmp / "specs" / "bench.yaml"
        if args.mesh:
            import shutil

            target = tmp / "specs" / "model"
            shutil.copytree(source.parent, target)
            rel, extra = f"model/{source.name}", f"  size_mm: {args.size_mm}\n"
            view_line = ""
        else:
            rel, extra, view_line = "terrain.stl", "  units: mm\n", "    view: top\n"
        spec.write_text(
            f"title: Benchmark\nsource:\n  mesh: {rel}\n{extra}outputs:\n  - kind: bas-relief\n{view_line}"
            f"    pixel_mm: {args.pixel_mm}\n"
        )
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        wall = time.perf_counter()
        subprocess.run([sys.executable, "-m", "tactilemake", "-C", str(tmp), "build"], check=True)
        wall = time.perf_counter() - wall
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        used = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        print(f"tactilemake build: {used:.2f} s CPU, {wall:.2f} s wall (in {tmp})")


if __name__ == "__main__":
    main()
