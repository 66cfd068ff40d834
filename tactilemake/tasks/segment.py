"""Stage ``segment``: a painting's clusters, corrected and named by the spec -> labelled areas.

The same artifact the ``areas`` stage makes from an edge drawing, with the same meaning: the
corrected contour image is read as an edge drawing is (areas are the 4-connected regions
between contour pixels, named by the seeds under ``areas``, specks under ``merge_below_mm2``
join their neighbour, contour pixels take the nearest area's label and are the cut mask), so
every stage that reads areas works unchanged on a painting.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from tactilemake.core.artifacts import AreaMap
from tactilemake.core.clusters import Clusters
from tactilemake.core.errors import InputProblem
from tactilemake.speclang.areas import AREAS_FIELD
from tactilemake.speclang.model import NonNegativeMM, StageParams
from tactilemake.speclang.sources import image
from tactilemake.tasks.base import TaskContext

NAME = "segment"
DOC = "painting clusters + the spec's merges, contours and seeds -> labelled areas"
READS = (Clusters,)
MAKES = AreaMap
SPEC_FIELDS = {"areas": AREAS_FIELD}


class Params(StageParams):
    #: Unnamed specks smaller than this join their neighbour (as in the ``areas`` stage).
    merge_below_mm2: NonNegativeMM = 2.0


class FieldProblem(InputProblem):
    """A problem with the spec field ``field`` (``source.merge[0][1]``)."""

    def __init__(self, field: str, message: str):
        self.field = field
        super().__init__(message)


def values(spec: Any) -> dict[str, Any]:
    m = spec.model
    return {
        **image.values(m),
        **image.corrections(m),
        "seeds": {name: list(area.seed) for name, area in (m.areas or {}).items()},
        "bends": sorted(name for name, area in (m.areas or {}).items() if area.bend is not None),
    }


def files(spec: Any) -> list[Path]:
    svg = spec.model.source.contours_svg
    return [spec.resolve(svg)] if svg else []


def pixel(x: float, y: float) -> tuple[int, int]:
    """(row, col) of a point (x, y) in the painting's pixels."""
    import math

    return math.floor(y), math.floor(x)


def scale_mm(cols: int, width_mm: float | None, pixel_mm: float | None) -> float:
    """Size of one painting pixel on the object, from the spec's width_mm or pixel_mm."""
    from tactilemake.core.errors import ScaleProblem

    if pixel_mm is None:
        assert width_mm is not None
        return width_mm / cols
    if width_mm is not None and abs(width_mm - pixel_mm * cols) > 0.01 * width_mm:
        raise ScaleProblem(
            f"width_mm {width_mm:g} disagrees with pixel_mm {pixel_mm:g} x {cols} pixels = "
            f"{pixel_mm * cols:g} mm; give only one of them",
        )
    return float(pixel_mm)


def extra_contours(ctx: TaskContext, shape: tuple[int, int]):
    """(H, W) bool: the pixels of the spec's extra contours (polylines and SVG shapes)."""
    import numpy as np

    from tactilemake.core.errors import DrawingProblem
    from tactilemake.io.painting import read_contour_svg
    from tactilemake.io.raster import line_pixels

    rows, cols = shape
    v = ctx.values
    mask = np.zeros(shape, dtype=bool)
    lines: list[tuple[str, np.ndarray]] = [
        (f"source.contours[{i}]", np.asarray(line, dtype=float)) for i, line in enumerate(v["contours"])
    ]
    if v["contours_svg"]:
        where = "source.contours_svg"
        try:
            drawn = read_contour_svg(Path(ctx.job.files[0]), v["contours_svg"], limit=4.0 * max(rows, cols))
        except DrawingProblem as exc:
            raise FieldProblem(where, exc.message) from None
        if not drawn:
            raise FieldProblem(where, f"{v['contours_svg']} shows no shape; draw the contours as strokes")
        lines += [(where, line) for line in drawn]
    for where, line in lines:
        xy = line_pixels(line)
        inside = (xy[:, 0] >= 0) & (xy[:, 0] < cols) & (xy[:, 1] >= 0) & (xy[:, 1] < rows)
        if not inside.any():
            shown = "a shape" if where.endswith("svg") else "the polyline"
            raise FieldProblem(
                where, f"{shown} lies outside the painting ({cols} x {rows} pixels); give points inside it"
            )
        mask[xy[inside, 1], xy[inside, 0]] = True
    return mask


def run(ctx: TaskContext, params: Params, clusters: Clusters) -> AreaMap:
    import numpy as np

    from tactilemake.stages.areas import label_areas
    from tactilemake.stages.segment import CorrectionProblem, check_seeds, corrected_border

    v = ctx.values
    rows, cols = clusters.shape
    pixel_mm = scale_mm(cols, v["width_mm"], v["pixel_mm"])
    merge = [[pixel(x, y) for x, y in group] for group in v["merge"]]
    try:
        border = corrected_border(clusters.labels, merge=merge, extra=extra_contours(ctx, (rows, cols)))
    except CorrectionProblem as exc:
        raise FieldProblem(f"source.{exc.where}", exc.message) from None
    seeds = {name: pixel(x, y) for name, (x, y) in v["seeds"].items()}
    check_seeds(border, seeds)
    px_mm2 = pixel_mm**2
    result = label_areas(
        border,
        seeds,
        merge_below_px=int(np.ceil(params.merge_below_mm2 / px_mm2)),
        bend_names=v["bends"],
    )
    table = area_table(result, pixel_mm)
    for i, group in enumerate(merge):
        parts = len({int(result.labels[r, c]) for r, c in group})
        if parts > 1:
            ctx.warn(
                f"source.merge[{i}]: the clusters of its seeds do not all touch, so they stay {parts} areas; "
                "name each and relate them with '=' under depth, or merge only clusters that touch"
            )
    if result.unnamed:
        ctx.note(unnamed_note(result.unnamed, set(v["seeds"])))
    n = len(table)
    labels = result.labels
    return AreaMap(
        labels.astype(np.uint16 if n < 2**16 else np.int32),
        np.packbits(result.cut.ravel()),
        tuple(table),
        pixel_mm,
        (rows, cols),
    )


def area_table(result: Any, pixel_mm: float) -> list[Any]:
    """The AreaInfo of every label, as the ``areas`` stage makes it."""
    import numpy as np

    from tactilemake.core.artifacts import AreaInfo

    n = len(result.names) + len(result.unnamed)
    counts = np.bincount(result.labels.ravel(), minlength=n + 1)
    where = {lab: (r, c) for lab, r, c in result.unnamed}
    table = []
    for k in range(1, n + 1):
        at = None
        if k in where:
            r, c = where[k]
            at = (round((c + 0.5) * pixel_mm, 2), round((r + 0.5) * pixel_mm, 2))
        table.append(
            AreaInfo(
                name=result.names[k - 1] if k <= len(result.names) else f"unnamed-{k}",
                bend=bool(result.bend[k]),
                group=int(result.group[k]),
                area_mm2=round(float(counts[k]) * pixel_mm**2, 2),
                at_mm=at,
            )
        )
    return table


def unnamed_note(unnamed: tuple[tuple[int, int, int], ...], names: set[str]) -> str:
    """The note about unnamed areas: one line per area, ready to paste under ``areas:``; the
    number in each name is the label segments.png prints on the area."""
    lines = []
    for label, r, c in unnamed:
        name = f"unnamed_{label}"
        while name in names:
            name += "_"
        lines.append(f"  {name}: [{c}, {r}]")
    many = len(unnamed) > 1
    return (
        f"{len(unnamed)} area{'s' * many} of the segmentation {'have' if many else 'has'} no name (a layered "
        f"depth diagram puts {'them' if many else 'it'} on layer 0); to refer to one, name it under 'areas' "
        "with its seed (x, y in the painting's pixels; segments.png prints the numbers), or join areas "
        "with source.merge:\n" + "\n".join(lines)
    )
