"""Adaptive relief mesh against the full grid: triangles, vertical error, CPU seconds end to end.

    python benchmarks/relief_mesh.py [--rows 1500] [--cols 2000] [--pixel-mm 0.2] [--surface F.npy]

The surface is a ReliefSurface-like height field in mm: ``--surface`` loads one (e.g. a built
exhibit's ``out/<spec>/.build/<task>/z_mm.npy``); otherwise a synthetic relief is made: 60
Voronoi areas on 10 height levels (10 mm of relief over a 5 mm base), each level step softened
over 3 px, plus a painting-like texture (band-passed noise, 0.3 mm amplitude) on half of them.
End to end is what the mesh stage does: triangulate, close, check with manifold3d, write STL.
The full grid is two triangles per cell, closed the same way. The vertical error is measured at
every grid sample (exact point location in the top triangles), so "random pixels" are all pixels.
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def synthetic(rows: int, cols: int, seed: int = 1) -> np.ndarray:
    from scipy import ndimage

    rng = np.random.default_rng(seed)
    seeds = rng.random((60, 2)) * (rows, cols)
    r, c = np.mgrid[0:rows, 0:cols]
    nearest = np.zeros((rows, cols), np.int32)
    best = np.full((rows, cols), np.inf)
    for k, (sr, sc) in enumerate(seeds):
        d = (r - sr) ** 2 + (c - sc) ** 2
        closer = d < best
        nearest[closer], best[closer] = k, d[closer]
    level = rng.integers(0, 11, 60)[nearest].astype(np.float64)
    z = 5.0 + ndimage.uniform_filter(level, 3)  # 1 mm per level
    noise = ndimage.gaussian_filter(rng.standard_normal((rows, cols)), 2.0)
    noise -= ndimage.gaussian_filter(noise, 8.0)
    textured = (nearest % 2 == 0) * noise / noise.std() * 0.3
    return (z + textured).astype(np.float32)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=1500)
    ap.add_argument("--cols", type=int, default=2000)
    ap.add_argument("--pixel-mm", type=float, default=0.2)
    ap.add_argument("--max-error-mm", type=float, default=0.05)
    ap.add_argument("--surface")
    args = ap.parse_args()

    import manifold3d  # noqa: F401  imported before the clock starts
    import pydelatin  # noqa: F401

    from tactilemake.io.mesh import stl_bytes
    from tactilemake.stages.relief_mesh import check_solid, grid_mesh, mesh_surface, surface_error

    z = np.load(args.surface) if args.surface else synthetic(args.rows, args.cols)
    rows, cols = z.shape
    meta = {"spec": "bench"}

    t = time.process_time()
    v, f, reported = mesh_surface(z, args.pixel_mm, args.max_error_mm)
    check_solid(v, f)
    adaptive_stl = stl_bytes(v, f, meta)
    adaptive_s = time.process_time() - t

    t = time.process_time()
    gv, gf = grid_mesh(z, args.pixel_mm)
    check_solid(gv, gf)
    grid_stl = stl_bytes(gv, gf, meta)
    grid_s = time.process_time() - t

    measured = surface_error(z, v, f, args.pixel_mm)
    top = 2 * (rows - 1) * (cols - 1)
    print(f"surface {rows} x {cols} at {args.pixel_mm} mm/px, max_error_mm {args.max_error_mm}")
    print(f"full grid: {len(gf)} triangles, {len(grid_stl) / 1e6:.0f} MB STL, {grid_s:.2f} s CPU")
    print(
        f"adaptive:  {len(f)} triangles ({len(f) / top:.2%} of the grid's top), "
        f"{len(adaptive_stl) / 1e6:.1f} MB STL, {adaptive_s:.2f} s CPU"
    )
    print(f"vertical error: reported {reported:.4f} mm, at all {rows * cols} samples {measured:.4f} mm")
    print(f"end to end: {grid_s / adaptive_s:.1f}x faster than the full grid")


if __name__ == "__main__":
    main()
