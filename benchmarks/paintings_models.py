"""Issue 9, target 8: the three models of a 2000 x 3000 painting (tactile outline, texturised
pattern, flat layered bas-relief), CPU seconds and peak memory, stage by stage.

Run: ``python benchmarks/paintings_models.py`` (from the repository root). The painting is the
still life of specs/stilllife/paint.py at 2000 x 3000 pixels, its areas the edge drawing the same
script paints, 0.2 mm per pixel (600 x 400 mm). Every stage runs as the build runs it; the
mesh stage (the lead's) is included, as the recipes end in it.
"""

from __future__ import annotations

import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "specs" / "stilllife"))


def cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def main() -> None:
    import numpy as np
    import paint

    from tactilemake.core.artifacts import AreaInfo, AreaMap
    from tactilemake.stages.boundaries import adjacency, area_shapes, border_distance, border_lines
    from tactilemake.stages.flat_planes import classify_planes, plane_depths
    from tactilemake.stages.relief_mesh import mesh_surface
    from tactilemake.stages.swell_page import fit_page, outline_shapes, pattern_shapes
    from tactilemake.stages.tactile_relief import outline_surface, pattern_surface
    from tactilemake.stages.texture_choice import choose_textures
    from tactilemake.stages.textures import PALETTE

    rows, cols, px = 2000, 3000, 0.2
    t = cpu()
    labels = paint.label_map(rows, cols)
    grey = paint.paint(rows, cols).astype(np.float32).mean(axis=2) / 255
    print(f"painting and areas made ({cpu() - t:.1f} s CPU, not counted)")
    n = int(labels.max())
    areas = AreaMap(
        labels.astype(np.uint16),
        np.zeros(1, np.uint8),
        tuple(AreaInfo(f"a{k}", False, 0, 0.0) for k in range(1, n + 1)),
        px,
        labels.shape,
    )
    times: dict[str, float] = {}

    def step(name, f):
        t0, w0 = cpu(), time.perf_counter()
        out = f()
        times[name] = cpu() - t0
        print(f"{name:28s} {times[name]:6.2f} s CPU  ({time.perf_counter() - w0:.2f} s wall)")
        return out

    z1 = step("outline-relief", lambda: outline_surface(labels, px))
    fit = fit_page(areas.width_mm, areas.height_mm, page="a4", margin_mm=15)

    def paper():
        lines = border_lines(labels, px)
        return lines, outline_shapes(
            lines, fit, width_mm=areas.width_mm, height_mm=areas.height_mm, line_mm=1.0, frame=True
        )

    _lines, outline = step("outline-paper (geometry)", paper)
    choice = step(
        "textures",
        lambda: choose_textures(
            n, [(a, b) for a, b, _ in adjacency(labels)], palette=PALETTE, max_textures=5
        ),
    )
    z2 = step("pattern-relief", lambda: pattern_surface(labels, choice.textures, px))
    step(
        "pattern-paper (geometry)",
        lambda: pattern_shapes(
            area_shapes(labels, px), choice.textures, outline, fit, gap_mm=2.0, min_width_mm=0.5
        ),
    )

    def planes():
        from scipy.ndimage import gaussian_filter

        g = gaussian_filter(grey, 0.5 / px, mode="nearest")
        kinds, _ = classify_planes(g, labels, px, inside=border_distance(labels, px) > 1.0)
        return plane_depths(labels, kinds, relief_mm=8.0, step_mm=1.5) + 3.0, kinds

    z3, kinds = step("planes", planes)
    for name, z in (("mesh (outline)", z1), ("mesh (pattern)", z2), ("mesh (bas-relief)", z3)):
        step(name, lambda z=z: mesh_surface(z, px, 0.05))
    total = sum(times.values())
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"planes found: {dict(zip([a for a, _ in paint.AREAS], kinds, strict=True))}")
    print(f"all three models: {total:.1f} s CPU, peak RSS {peak:.0f} MiB")


if __name__ == "__main__":
    main()
