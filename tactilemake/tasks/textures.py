"""Stage ``textures``: a texture for every area, as the spec gives it or so that touching areas
never share one (Furferi et al. 2014, 3.2)."""

from __future__ import annotations

from typing import Annotated, Any

from tactilemake.core.artifacts import AreaMap
from tactilemake.core.texturemap import TextureMap
from tactilemake.speclang.areas import AreaName
from tactilemake.speclang.model import NonNegativeMM, PositiveCount, StageParams, at_most
from tactilemake.tasks.base import TaskContext
from tactilemake.tasks.tactile_common import TextureName, unknown_areas

NAME = "textures"
DOC = "areas -> a texture per area: the spec's, the rest so that touching areas differ"
READS = (AreaMap,)
MAKES = TextureMap
#: ``textures: {area: texture}``: the areas whose texture the spec chooses.
SPEC_FIELDS = {"textures": (dict[AreaName, TextureName] | None, None)}
#: Distinct textures a reader tells apart in one diagram, by the guideline.
GUIDELINE_TEXTURES = 5


class Params(StageParams):
    #: Most distinct textures to use; above 5 the build warns (the guideline's limit).
    max_textures: Annotated[PositiveCount, at_most(9)] = 5
    #: Areas sharing less border than this do not count as touching (0: any contact).
    min_contact_mm: Annotated[NonNegativeMM, at_most(100.0)] = 0.0


def values(spec: Any) -> dict[str, Any]:
    return {"textures": dict(spec.model.textures or {})}


def check(spec: Any) -> list[tuple[str, str, str]]:
    return unknown_areas(spec, "textures")


def run(ctx: TaskContext, params: Params, areas: AreaMap) -> TextureMap:
    import math

    from tactilemake.stages.boundaries import adjacency
    from tactilemake.stages.texture_choice import choose_textures
    from tactilemake.stages.textures import PALETTE

    names = areas.names
    given = {names.index(n) + 1: t for n, t in ctx.values["textures"].items() if n in names}
    touching = adjacency(
        areas.labels, min_contact_px=max(1, math.ceil(params.min_contact_mm / areas.pixel_mm))
    )
    choice = choose_textures(
        len(names),
        [(a, b) for a, b, _ in touching],
        given=given,
        palette=PALETTE,
        max_textures=params.max_textures,
    )
    used = sorted(set(choice.textures))
    guideline = (
        f"the guideline of at most {GUIDELINE_TEXTURES} distinct textures in one tactile diagram "
        "(more are hard to tell apart by touch)"
    )
    if choice.extra:
        ctx.warn(
            f"the touching areas need {len(used)} distinct textures, more than max_textures "
            f"{params.max_textures}: added {', '.join(choice.extra)}; merge small areas or split the picture"
            + (f" ({guideline})" if len(used) > GUIDELINE_TEXTURES else "")
        )
    elif len(used) > GUIDELINE_TEXTURES:
        ctx.warn(f"{len(used)} distinct textures are used ({', '.join(used)}), beyond {guideline}")
    for a, b in choice.clashes:
        ctx.warn(
            f"areas {names[a - 1]!r} and {names[b - 1]!r} touch and both have texture "
            f"{choice.textures[a - 1]!r} as the spec's textures say; "
            "readers will not feel the border between them"
        )
    return TextureMap(choice.textures)
