"""Stage ``areas``: an edge drawing and its seeds -> labelled areas (Reichinger et al. 2011, 4.1, 4.4)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from tactilemake.core.artifacts import AreaInfo, AreaMap
from tactilemake.core.errors import AreaProblem, InputProblem
from tactilemake.speclang.areas import AREAS_FIELD
from tactilemake.speclang.model import NonNegativeMM, StageParams
from tactilemake.speclang.sources import edges
from tactilemake.tasks.base import TaskContext

NAME = "areas"
DOC = "edge image -> labelled areas (4-connected interiors), borders filled"
MAKES = AreaMap
SPEC_FIELDS = {"areas": AREAS_FIELD}
REQUIRES = ("areas",)


class Params(StageParams):
    #: Unnamed specks smaller than this join their neighbour.
    merge_below_mm2: NonNegativeMM = 2.0


def values(spec: Any) -> dict[str, Any]:
    m = spec.model
    return {
        **edges.values(m),  # what the reader of the drawing depends on
        "seeds": {name: list(area.seed) for name, area in m.areas.items()},
        "bends": sorted(name for name, area in m.areas.items() if area.bend is not None),
    }


def files(spec: Any) -> list[Path]:
    return [spec.resolve(spec.model.source.edges)]


def _drawing(path: Path, v: dict[str, Any]):
    from tactilemake.io.edges import read_edges

    return read_edges(path, v["edges"], width_mm=v["width_mm"], pixel_mm=v["pixel_mm"])


def run(ctx: TaskContext, params: Params) -> AreaMap:
    import numpy as np

    from tactilemake.stages.areas import label_areas

    v = ctx.values
    drawing = _drawing(Path(ctx.job.files[0]), v)
    seeds = {name: drawing.seed_pixel(x, y) for name, (x, y) in v["seeds"].items()}
    px_mm2 = drawing.pixel_mm**2
    result = label_areas(
        drawing.state,
        seeds,
        merge_below_px=int(np.ceil(params.merge_below_mm2 / px_mm2)),
        bend_names=v["bends"],
    )
    labels = result.labels
    n = len(result.names) + len(result.unnamed)
    counts = np.bincount(labels.ravel(), minlength=n + 1)
    where = {lab: (r, c) for lab, r, c in result.unnamed}
    table = []
    for k in range(1, n + 1):
        at = None
        if k in where:
            r, c = where[k]
            at = (round((c + 0.5) * drawing.pixel_mm, 2), round((r + 0.5) * drawing.pixel_mm, 2))
        table.append(
            AreaInfo(
                name=result.names[k - 1] if k <= len(result.names) else f"unnamed-{k}",
                bend=bool(result.bend[k]),
                group=int(result.group[k]),
                area_mm2=round(float(counts[k]) * px_mm2, 2),
                at_mm=at,
            )
        )
    if result.unnamed:
        ctx.warn(_unnamed_warning(drawing, result.unnamed, set(v["seeds"]), Path(ctx.job.files[0])))
    return AreaMap(
        labels.astype(np.uint16 if n < 2**16 else np.int32),
        np.packbits(result.cut.ravel()),
        tuple(table),
        drawing.pixel_mm,
        labels.shape,
    )


def _unnamed_warning(drawing, unnamed: tuple[tuple[int, int, int], ...], names: set[str], path: Path) -> str:
    """The warning about unnamed areas: one line per area, ready to paste under ``areas:``.

    ``unnamed`` holds (label, row, col) of a pixel inside each area. Its seed is written in the
    drawing's own units with the fewest decimals that still fall into that pixel.
    """
    lines = []
    for label, r, c in unnamed:
        name = f"unnamed_{label}"  # the manifest's unnamed-<label>, as an area name
        while name in names:
            name += "_"
        x, y = _seed_in_pixel(drawing, r, c)
        lines.append(f"  {name}: [{x}, {y}]")
    many = len(unnamed) > 1
    units = "user units" if path.suffix.lower() == ".svg" else "pixels"
    return (
        f"{len(unnamed)} unnamed area{'s' * many} larger than merge_below_mm2 {'sit' if many else 'sits'} "
        f"on layer 0; name {'them' if many else 'it'} under 'areas' (seeds in the drawing's {units}) or "
        f"close {'their' if many else 'its'} borders:\n" + "\n".join(lines)
    )


def _seed_in_pixel(drawing, r: int, c: int) -> tuple[str, str]:
    """(x, y) as text: the shortest decimals nearest the pixel's centre that lie in pixel (r, c)."""
    import math

    scale, x0, y0 = drawing.to_pixels
    cx, cy = (c + 0.5) / scale + x0, (r + 0.5) / scale + y0

    def nearest(lo: float, hi: float, centre: float, digits: int) -> float | None:
        step = 10.0**-digits
        k_lo, k_hi = math.ceil(lo / step - 1e-9), math.ceil(hi / step - 1e-9) - 1
        if k_lo > k_hi:
            return None
        return min(max(round(centre / step), k_lo), k_hi) * step

    def shortest(lo: float, hi: float, centre: float, least: int) -> tuple[float, int]:
        for digits in range(least, 7):
            v = nearest(lo, hi, centre, digits)
            if v is not None:
                return v, digits
        return centre, 6

    for least in range(7):  # more digits if rounding took a value out of its pixel
        x, dx = shortest(c / scale + x0, (c + 1) / scale + x0, cx, least)
        y, dy = shortest(r / scale + y0, (r + 1) / scale + y0, cy, least)
        if drawing.seed_pixel(x, y) == (r, c):
            break
    return f"{x:.{dx}f}", f"{y:.{dy}f}"


def validate(spec: Any) -> list[InputProblem]:
    """Read the drawing: every seed must name an area of its own, every relation fit the bends.

    The checks of the areas and heights stages, with every problem reported at once.
    """
    from tactilemake.stages.areas import interiors, label_areas, seed_problem
    from tactilemake.stages.heights import bend_problems

    m = spec.model
    drawing = _drawing(files(spec)[0], values(spec))
    comp, _, _ = interiors(drawing.state)
    owner: dict[int, str] = {}
    problems: list[InputProblem] = []
    for name, area in m.areas.items():
        r, c = drawing.seed_pixel(*area.seed)
        problem = seed_problem(drawing.state, comp, r, c, owner)
        if problem:
            problems.append(AreaProblem(name, problem))
        else:
            owner[int(comp[r, c])] = name
    if problems:
        return problems
    seeds = {n: drawing.seed_pixel(*a.seed) for n, a in m.areas.items()}
    found = label_areas(drawing.state, seeds, bend_names=[n for n, a in m.areas.items() if a.bend])
    group_of = {n: int(found.group[k]) if found.bend[k] else 0 for k, n in enumerate(found.names, start=1)}
    floors = {n: a.min_layer for n, a in m.areas.items()}
    return bend_problems(m.depth, floors, group_of)
