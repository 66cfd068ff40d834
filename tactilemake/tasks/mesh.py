"""Writer ``mesh``: the relief surface as a closed solid, binary STL and 3MF in millimetres.

Any kind whose last artifact is a :class:`~tactilemake.core.surface.ReliefSurface` lists this
stage. The solid is checked by manifold3d before it is written, and its figures (triangles, the
triangulation's largest vertical error, volume) go to ``mesh.json`` beside it.
"""

from __future__ import annotations

from typing import Annotated

from tactilemake.core.surface import ReliefSurface
from tactilemake.speclang.model import PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "mesh"
DOC = "relief surface -> watertight solid: STL and 3MF (mm), adaptive triangulation"
READS = (ReliefSurface,)
TARGETS = ("relief.stl", "relief.3mf", "mesh.json")
FORMATS = ("stl+3mf", "stl", "3mf")


class Params(StageParams):
    #: No sample of the height field lies farther than this above or below the mesh.
    max_error_mm: Annotated[PositiveMM, at_most(1.0)] = 0.05


values = identity_values


def run(ctx: TaskContext, params: Params, surface: ReliefSurface) -> None:
    import json

    from tactilemake.core.errors import StageError
    from tactilemake.io.mesh import stl_bytes, threemf_bytes
    from tactilemake.stages.relief_mesh import check_solid, mesh_surface

    vertices, faces, error_mm = mesh_surface(surface.z_mm, surface.pixel_mm, params.max_error_mm)
    try:
        volume = check_solid(vertices, faces)
    except ValueError as exc:
        raise StageError(ctx.job.task, f"{exc}; nothing written. This is a bug, please report it") from None
    formats = (ctx.job.format or FORMATS[0]).split("+")
    metadata = ctx.metadata()
    if "stl" in formats:
        ctx.write_bytes("relief.stl", stl_bytes(vertices, faces, metadata))
    if "3mf" in formats:
        ctx.write_bytes("relief.3mf", threemf_bytes(vertices, faces, metadata, name=str(ctx.values["name"])))
    rows, cols = surface.shape
    grid = 2 * (rows - 1) * (cols - 1)
    width, depth = surface.size_mm
    report = {
        "triangles": len(faces),
        "vertices": len(vertices),
        "grid_triangles": grid,
        "max_error_mm": round(error_mm, 6),
        "size_mm": [round(width, 4), round(depth, 4), round(float(surface.z_mm.max()), 4)],
        "volume_mm3": round(volume, 1),
        "manifold": True,
    }
    ctx.write_text("mesh.json", json.dumps(report, indent=2) + "\n")
    share = len(faces) / grid
    ctx.note(f"{len(faces)} triangles ({share:.1%} of the full grid), vertical error <= {error_mm:.3f} mm")
