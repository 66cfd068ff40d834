"""Cutter locations by tactilemake's CAM and by OpenCAMLib's BatchDropCutter, same surface.

    python benchmarks/cam_vs_opencamlib.py [--rows 200] [--cols 300] [--pixel-mm 0.2]
                                           [--diameter-mm 3] [--every 10 4]

The height map is benchmarks/relief_mesh.py's synthetic relief (Voronoi areas on 10 levels,
steps over 3 samples, texture). It is written as a binary STL here, two triangles per cell
split along the diagonal from (row, col) to (row + 1, col + 1), i.e. in machine coordinates
(x = col * pixel, y = (rows - 1 - row) * pixel) from (x, y) to (x + pixel, y - pixel): the
``diagonal="main"`` triangulation of tactilemake.stages.tooloffset. OpenCAMLib reads that STL and
drops a ball on every ``--every`` rows x cols-th sample (it is slow); tactilemake computes every
sample. Reported: CPU seconds (resource.getrusage, both threads counted) and wall seconds,
points per CPU second for both, their ratio, and the largest height difference at the shared
points; also how far a plain dilation over the samples reads below OpenCAMLib.
Needs the optional extra ``bench`` (opencamlib).
"""

from __future__ import annotations

import argparse
import math
import resource
import struct
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))


def cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def stl_bytes(z: np.ndarray, pixel_mm: float) -> bytes:
    """Binary STL of the top surface: two triangles per cell along the main diagonal."""
    rows, cols = z.shape
    r, c = np.mgrid[0:rows, 0:cols]
    xyz = np.stack([c * pixel_mm, (rows - 1 - r) * pixel_mm, z], axis=-1).astype(np.float32)
    a, b, cc, d = xyz[:-1, :-1], xyz[:-1, 1:], xyz[1:, :-1], xyz[1:, 1:]
    tris = np.concatenate(
        [np.stack([a, b, d], -2).reshape(-1, 3, 3), np.stack([a, cc, d], -2).reshape(-1, 3, 3)]
    )
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    rec = np.zeros(len(tris), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    rec["n"], rec["v"] = n, tris
    return b"tactilemake cam benchmark".ljust(80, b" ") + struct.pack("<I", len(tris)) + rec.tobytes()


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=200)
    ap.add_argument("--cols", type=int, default=300)
    ap.add_argument("--pixel-mm", type=float, default=0.2)
    ap.add_argument("--diameter-mm", type=float, default=3.0)
    ap.add_argument("--every", type=int, nargs=2, default=(10, 4))
    args = ap.parse_args()

    import opencamlib as ocl
    from relief_mesh import synthetic

    from tactilemake.stages.cutter import Tool
    from tactilemake.stages.tooloffset import cutter_location

    p = args.pixel_mm
    # float32 like a ReliefSurface, so both read the same numbers
    z = synthetic(args.rows, args.cols).astype(np.float32).astype(np.float64)
    tool = Tool("ball", "ball", args.diameter_mm, 30.0, 0.3, 1.0, 1000.0, 300.0, 18000.0)

    best_cpu = best_wall = math.inf
    for _ in range(5):
        c0, w0 = cpu(), time.perf_counter()
        mine = cutter_location(z, p, tool, diagonal="main")
        best_cpu, best_wall = min(best_cpu, cpu() - c0), min(best_wall, time.perf_counter() - w0)
    n_mine = z.size

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "relief.stl"
        path.write_bytes(stl_bytes(z, p))
        surf = ocl.STLSurf()
        ocl.STLReader(str(path), surf)
    rows_i = np.arange(0, args.rows, args.every[0])
    cols_i = np.arange(0, args.cols, args.every[1])
    rr, cc = (a.ravel() for a in np.meshgrid(rows_i, cols_i, indexing="ij"))
    bdc = ocl.BatchDropCutter()
    bdc.setSTL(surf)
    bdc.setCutter(ocl.BallCutter(args.diameter_mm, 30.0))
    bdc.setThreads(2)
    for r, c in zip(rr.tolist(), cc.tolist(), strict=True):
        bdc.appendPoint(ocl.CLPoint(c * p, (args.rows - 1 - r) * p, -100.0))
    c0, w0 = cpu(), time.perf_counter()
    bdc.run()
    ocl_cpu, ocl_wall = cpu() - c0, time.perf_counter() - w0
    got = {(round(q.x / p), round(q.y / p)): q.z for q in bdc.getCLPoints()}
    theirs = np.array([got[(c, args.rows - 1 - r)] for r, c in zip(rr.tolist(), cc.tolist(), strict=True)])

    # a plain dilation over the samples: the vertex term alone
    k = math.ceil(tool.radius_mm / p)
    pad = np.pad(z, k, constant_values=-np.inf)
    plain = np.full(z.shape, -np.inf)
    for a in range(-k, k + 1):
        for b in range(-k, k + 1):
            d = math.hypot(a, b) * p
            if d <= tool.radius_mm:
                h = float(tool.profile(d))
                np.maximum(plain, pad[k + a : k + a + z.shape[0], k + b : k + b + z.shape[1]] - h, out=plain)

    diff = mine[rr, cc] - theirs
    print(f"surface {args.rows} x {args.cols} at {p} mm, ball {args.diameter_mm} mm, {len(rr)} shared points")
    print(
        f"tactilemake: {n_mine} points, {best_cpu:.3f} s CPU, {best_wall:.3f} s wall (best of 5): "
        f"{n_mine / best_cpu:,.0f} points per CPU second, {n_mine / best_wall:,.0f} per wall second"
    )
    print(
        f"OpenCAMLib : {len(rr)} points, {ocl_cpu:.1f} s CPU, {ocl_wall:.1f} s wall, 2 threads: "
        f"{len(rr) / ocl_cpu:,.1f} points per CPU second, {len(rr) / ocl_wall:,.1f} per wall second"
    )
    print(
        f"ratio (points per CPU second): {(n_mine / best_cpu) / (len(rr) / ocl_cpu):,.0f}x; "
        f"(per wall second): {(n_mine / best_wall) / (len(rr) / ocl_wall):,.0f}x"
    )
    print(f"largest |tactilemake - OpenCAMLib|: {np.abs(diff).max():.2e} mm")
    print(f"plain dilation over the samples: up to {(theirs - plain[rr, cc]).max():.3f} mm below OpenCAMLib")


if __name__ == "__main__":
    main()
