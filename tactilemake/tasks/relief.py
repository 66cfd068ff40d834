"""Stage ``relief``: heights and bend settings -> the height map, bends interpolated (4.3, 4.4)."""

from __future__ import annotations

from typing import Any

from tactilemake.core.artifacts import AreaMap, Heights, Relief
from tactilemake.core.errors import AreaProblem
from tactilemake.speclang.model import StageParams
from tactilemake.tasks.base import TaskContext

NAME = "relief"
DOC = "heights + bends -> height map, bends interpolated inside each bend"
READS = (AreaMap, Heights)
MAKES = Relief
REQUIRES = ("areas",)


class Params(StageParams):
    pass


def values(spec: Any) -> dict[str, Any]:
    return {
        "bends": {
            name: {"t": area.bend.t, "planar": area.bend.planar}
            for name, area in spec.model.areas.items()
            if area.bend is not None
        }
    }


def run(ctx: TaskContext, params: Params, areas: AreaMap, heights: Heights) -> Relief:
    import numpy as np

    from tactilemake.core.constants import MIN_CONTACT_MM
    from tactilemake.stages.bends import BendSetting, interpolate_bends

    is_bend, group = areas.bend_arrays()
    names = areas.names
    # Settings may be given on any area of a bend; where given twice they must agree.
    chosen: dict[int, dict[str, tuple[Any, str]]] = {}
    for name, bend in ctx.values["bends"].items():
        k = names.index(name) + 1
        if not is_bend[k]:
            continue
        mine = chosen.setdefault(int(group[k]), {})
        for key in ("t", "planar"):
            if bend[key] is None:
                continue
            if key in mine and mine[key][0] != bend[key]:
                raise AreaProblem(
                    name,
                    f"bend {key} {bend[key]!r} of {name!r} differs from "
                    f"{mine[key][0]!r} given on {mine[key][1]!r}, which lies in the same bend",
                )
            mine[key] = (bend[key], name)
    settings = {
        g: BendSetting(
            t=float(v["t"][0]) if "t" in v else 1.0, planar=bool(v["planar"][0]) if "planar" in v else False
        )
        for g, v in chosen.items()
    }
    surface = interpolate_bends(
        areas.labels,
        areas.height_table(heights.heights, dtype=np.float64),  # a fractional step stays exact
        is_bend,
        group,
        settings=settings,
        cut=areas.cut,
        # Named areas only: an error about an unnamed bend points at the edge drawing.
        names=[a.name for a in areas.table if a.named],
        min_contact_px=int(np.ceil(MIN_CONTACT_MM / areas.pixel_mm)),
    )
    return Relief(surface)
