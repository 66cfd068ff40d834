"""Stage ``planes``: areas and the painting's grey levels -> the flat layered bas-relief's height
map, every area a front, horizontal or side plane (Furferi et al. 2014, 3.3)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

from tactilemake.core.artifacts import AreaMap
from tactilemake.core.surface import ReliefSurface
from tactilemake.speclang.areas import AreaName
from tactilemake.speclang.model import NonNegativeMM, PositiveMM, StageParams, at_least, at_most
from tactilemake.speclang.painting import PAINTING_FIELD, PAINTING_SUFFIXES
from tactilemake.tasks.base import TaskContext
from tactilemake.tasks.tactile_common import unknown_areas

NAME = "planes"
DOC = "areas + painting grey levels -> flat layered bas-relief: front, horizontal and side planes"
READS = (AreaMap,)
MAKES = ReliefSurface
SPEC_FIELDS = {
    "painting": PAINTING_FIELD,
    #: ``planes: {area: front | horizontal | side}``: planes the spec declares instead of the grey levels.
    "planes": (dict[AreaName, Literal["front", "horizontal", "side"]] | None, None),
}

Fraction = Annotated[float, at_least(0.0), at_most(1.0)]


class Params(StageParams):
    #: Depth range of the ground, from the horizon to the picture's bottom edge.
    relief_mm: Annotated[PositiveMM, at_most(100.0)] = 8.0
    #: How far a front plane stands out from the plane it stands on.
    step_mm: Annotated[NonNegativeMM, at_most(50.0)] = 1.5
    base_mm: Annotated[PositiveMM, at_most(50.0)] = 3.0
    #: Horizon height as a fraction of the picture's height from the top.
    horizon: Annotated[Fraction, at_most(0.99)] = 0.5
    #: Column the side planes recede towards, as a fraction of the width from the left.
    vanishing: Fraction = 0.5
    #: Grey change (0..1) across an area below which it is a front plane.
    min_change: Fraction = 0.08
    #: Share of an area's grey variance its gradient must explain to count as a ramp.
    min_fit: Fraction = 0.6
    #: One direction's grey change must be this many times the other's.
    dominance: Annotated[float, at_least(1.0), at_most(100.0)] = 2.0
    #: Pixels this close to a border are left out of the fit.
    border_mm: Annotated[NonNegativeMM, at_most(20.0)] = 1.0
    #: Sigma of the Gaussian that smooths the painting's brush marks before the fit.
    blur_mm: Annotated[NonNegativeMM, at_most(20.0)] = 0.5


def _painting(spec: Any) -> str | None:
    m = spec.model
    if m.painting is not None:
        return str(m.painting)
    return getattr(m.source, "image", None)


def values(spec: Any) -> dict[str, Any]:
    return {"painting": _painting(spec), "planes": dict(spec.model.planes or {})}


def files(spec: Any) -> list[Path]:
    rel = _painting(spec)
    return [spec.resolve(rel)] if rel else []


def check(spec: Any) -> list[tuple[str, str, str]]:
    problems = unknown_areas(spec, "planes")
    rel = _painting(spec)
    field = "painting" if spec.model.painting is not None else "source.image"
    if rel is None:
        return [
            *problems,
            (
                "painting",
                "",
                "required field is missing: the flat layered bas-relief reads the painting's grey levels; "
                "give painting: <image file>",
            ),
        ]
    full = spec.resolve(rel)
    shown = str(full.relative_to(spec.project)) if full.is_relative_to(spec.project) else str(full)
    if Path(rel).is_absolute():
        problems.append((field, field, f"{rel!r} is absolute; write it relative to the spec file"))
    elif not full.is_relative_to(spec.project):
        problems.append(
            (field, field, f"{rel!r} escapes the project directory; keep inputs inside the project")
        )
    elif not full.is_file():
        problems.append((field, field, f"file not found: {shown}"))
    elif full.suffix.lower() not in PAINTING_SUFFIXES:
        problems.append(
            (
                field,
                field,
                f"{shown} is a {full.suffix or 'file without extension'}; expected one of: "
                + ", ".join(PAINTING_SUFFIXES),
            )
        )
    return problems


def run(ctx: TaskContext, params: Params, areas: AreaMap) -> ReliefSurface:
    import numpy as np
    from scipy.ndimage import gaussian_filter

    from tactilemake.io.painting import read_grey
    from tactilemake.stages.boundaries import border_distance
    from tactilemake.stages.flat_planes import classify_planes, plane_depths

    path = Path(ctx.job.files[0])
    grey = read_grey(path, areas.shape, shown=ctx.values["painting"])
    if params.blur_mm > 0:
        grey = gaussian_filter(grey, params.blur_mm / areas.pixel_mm, mode="nearest")
    names = areas.names
    given = {names.index(n) + 1: p for n, p in ctx.values["planes"].items() if n in names}
    inside = border_distance(areas.labels, areas.pixel_mm) > params.border_mm
    kinds, _fits = classify_planes(
        grey,
        areas.labels,
        areas.pixel_mm,
        given=given,
        inside=inside,
        min_change=params.min_change,
        min_fit=params.min_fit,
        dominance=params.dominance,
    )
    depth = plane_depths(
        areas.labels,
        kinds,
        relief_mm=params.relief_mm,
        step_mm=params.step_mm,
        horizon=params.horizon,
        vanishing=params.vanishing,
    )
    found = [
        f"{names[k]}: {kinds[k]}"
        for k in range(len(names))
        if k + 1 not in given and kinds[k] != "front" and areas.table[k].named
    ]
    if found:
        ctx.note(
            "planes found from the grey levels (all other areas are front planes; write planes: "
            "{area: front | horizontal | side} to change one): " + ", ".join(found)
        )
    z = (depth + np.float32(params.base_mm)).astype(np.float32)
    return ReliefSurface(z, areas.pixel_mm, params.base_mm)
