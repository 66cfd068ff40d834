"""Writer ``key-plate``: the labels a relief keys (or cannot carry) on a plate of their own,
``key-plate.stl`` and ``key-plate.3mf``: each key and its full label in domed braille.

It reads the ``LabelledSurface`` that ``braille-relief`` made. With nothing keyed it lists every
label (a legend), so the plate is always there to print beside the relief.
"""

from __future__ import annotations

from typing import Annotated

from tactilemake.core.labelledsurface import LabelledSurface
from tactilemake.speclang.model import PositiveMM, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "key-plate"
DOC = "keyed labels of a relief -> a braille key plate, STL and 3MF (mm)"
READS = (LabelledSurface,)
TARGETS = ("key-plate.stl", "key-plate.3mf")
FORMATS = ("stl+3mf", "stl", "3mf")


class Params(StageParams):
    #: Thickness of the plate under the dots.
    plate_mm: Annotated[PositiveMM, at_least(1.0), at_most(20.0)] = 2.0
    #: Flat border around the braille.
    plate_margin_mm: Annotated[PositiveMM, at_least(3.0), at_most(50.0)] = 6.0
    #: Grid of the plate's height field (a 1.44 mm dot is 14 samples across at 0.1).
    plate_pixel_mm: Annotated[PositiveMM, at_least(0.02), at_most(0.25)] = 0.1
    #: No sample of the height field farther than this from the solid's top.
    plate_error_mm: Annotated[PositiveMM, at_most(0.1)] = 0.02


values = identity_values


def run(ctx: TaskContext, params: Params, surface: LabelledSurface) -> None:
    from tactilemake.core.errors import StageError
    from tactilemake.io.mesh import stl_bytes, threemf_bytes
    from tactilemake.stages.key_plate import key_lines, plate_heights
    from tactilemake.stages.relief_mesh import check_solid, mesh_surface

    keyed = [label for label in surface.labels if label.where != "inline"]
    keyed.sort(key=lambda label: (label.where != "key", len(label.key), label.key, label.name))
    if not keyed:
        keyed = sorted(surface.labels, key=lambda label: label.name)
        if keyed:
            ctx.note(f"every label sits on the relief; the key plate lists all {len(keyed)} as a legend")
        else:
            ctx.note("no labels: the key plate is blank")
    lines = key_lines([(label.key_braille, label.full) for label in keyed])
    z = plate_heights(
        lines, pixel_mm=params.plate_pixel_mm, plate_mm=params.plate_mm, margin_mm=params.plate_margin_mm
    )
    vertices, faces, _error = mesh_surface(z, params.plate_pixel_mm, params.plate_error_mm)
    try:
        check_solid(vertices, faces)
    except ValueError as exc:
        raise StageError(ctx.job.task, f"{exc}; nothing written. This is a bug, please report it") from None
    formats = (ctx.job.format or FORMATS[0]).split("+")
    metadata = ctx.metadata()
    if "stl" in formats:
        ctx.write_bytes("key-plate.stl", stl_bytes(vertices, faces, metadata))
    if "3mf" in formats:
        name = f"{ctx.values['name']} key plate"
        ctx.write_bytes("key-plate.3mf", threemf_bytes(vertices, faces, metadata, name=name))
    rows, cols = z.shape
    size = f"{(cols - 1) * params.plate_pixel_mm:.0f} x {(rows - 1) * params.plate_pixel_mm:.0f} mm"
    ctx.note(f"key plate {size}: {len(keyed)} labels in {len(lines)} braille lines")
