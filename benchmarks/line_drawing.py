"""Issue 11's speed target: a 40k-triangle, 8-part object to a tactile line drawing, SVG + PDF.

    python benchmarks/line_drawing.py [--mesh path/to/model.gltf --size-mm 200]

Without ``--mesh`` the object is synthetic and fixed: a stool with a back (a seat disc, four
legs, two rails and an ellipsoid back), 40,960 triangles in 8 parts, finely
tessellated primitives from trimesh. Measured: CPU seconds of this process (user + system, from
``resource.getrusage``) for what the ``line-drawing`` stage and the SVG + PDF part of the
``drawing-paper`` writer do, and per step. The preview PNG is not part of the target.
"""

from __future__ import annotations

import argparse
import resource
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def stool() -> list[tuple[str, np.ndarray, np.ndarray]]:
    import trimesh

    def cyl(r: float, h: float, sections: int, at, axis=None):
        m = trimesh.creation.cylinder(radius=r, height=h, sections=sections)
        if axis is not None:
            m.apply_transform(trimesh.geometry.align_vectors([0, 0, 1], axis))
        m.apply_translation(at)
        return m

    parts = {
        "seat": cyl(60, 12, 2048, (0, 0, 156)),
        **{
            f"leg_{a}{b}": cyl(4, 150, 512, (40 * sx, 40 * sy, 75))
            for a, sx in (("l", -1), ("r", 1))
            for b, sy in (("f", -1), ("b", 1))
        },
        "rail_l": cyl(3, 80, 512, (-40, 0, 50), axis=[0, 1, 0]),
        "rail_r": cyl(3, 80, 512, (40, 0, 50), axis=[0, 1, 0]),
    }
    back = trimesh.creation.icosphere(subdivisions=5)
    back.apply_scale([60, 8, 50])
    back.apply_translation([0, 50, 212])
    parts["back"] = back
    return [(n, np.asarray(m.vertices, dtype=np.float64), np.asarray(m.faces)) for n, m in parts.items()]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--mesh")
    ap.add_argument("--size-mm", type=float, default=200.0)
    args = ap.parse_args()
    import shapely  # noqa: F401  (imports are not the stage's work)

    from tactilemake.core.drawing import TactileDrawing
    from tactilemake.io.pdf import pages_pdf
    from tactilemake.io.swell import swell_svg
    from tactilemake.stages import line_drawing as ld

    if args.mesh:
        from tactilemake.tasks.parts import read_mesh_source

        obj = read_mesh_source(
            Path(args.mesh), {"units": None, "up": None, "size_mm": args.size_mm, "parts": {}}
        )
        parts = [(n, *obj.part(n)) for n in obj.names]
    else:
        parts = stool()
    triangles = sum(len(f) for _, _, f in parts)
    print(f"{len(parts)} parts, {triangles} triangles")
    t0 = cpu()
    d = ld.draw_parts(
        [n for n, _, _ in parts],
        [(v, f) for _, v, f in parts],
        page="a4",
        margin_mm=15,
        outline_mm=1.0,
        gap_mm=3.0,
        line_mm=0.5,
        section_spacing_mm=5.0,
        texture_gap_mm=2.5,
    )
    figures = ld.measures(d, gap_mm=3.0, texture_gap_mm=2.5)
    t1 = cpu()
    shapes = [
        (f"{p.name}-{k}", g) for p in d.parts for k, g in (("outline", p.outline), ("texture", p.texture))
    ]
    art = TactileDrawing.from_geometry(d.page_mm, shapes, [], "benchmark", figures)
    svg = swell_svg(page_mm=art.page_mm, title="benchmark", metadata={}, shapes=art.geometries())
    t2 = cpu()
    pdf = pages_pdf([svg], title="benchmark")
    t3 = cpu()
    print(
        f"line-drawing stage {t1 - t0:.2f} s CPU; SVG {t2 - t1:.2f} s ({len(svg) / 1e6:.1f} MB); "
        f"PDF {t3 - t2:.2f} s ({len(pdf) / 1e6:.1f} MB)"
    )
    print(f"total {t3 - t0:.2f} s CPU (target: under 20 s)")
    print(
        f"smallest gap {figures['smallest_gap_mm']} mm, "
        f"smallest texture spacing {figures['smallest_texture_spacing_mm']} mm"
    )


if __name__ == "__main__":
    main()
