"""Stage ``view``: the part-segmented object -> an orthographic depth view on the relief's grid,
seen from a named side, a given direction, or the side with the longest silhouette."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field, field_validator

from tactilemake.core.depthview import DepthView
from tactilemake.core.parts import PartedObject
from tactilemake.speclang.model import Number, PositiveMM, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext

NAME = "view"
DOC = "part meshes -> orthographic depth view and visible part per sample (auto: longest silhouette)"
READS = (PartedObject,)
MAKES = DepthView


class Params(StageParams):
    #: Where the camera looks: auto (the ring view with the longest silhouette), a side (front
    #: looks along +y at the object's front), or a direction [x, y, z].
    view: (
        Literal["auto", "front", "back", "left", "right", "top", "bottom"] | tuple[Number, Number, Number]
    ) = "auto"
    #: Height of the automatic view's ring of cameras: 0 level, 30 looking down at 30 degrees.
    elevation_deg: Annotated[Number, Field(ge=-89, le=89)] = 0.0
    #: Spacing of the automatic view's cameras on the ring.
    azimuth_step_deg: Annotated[Number, Field(ge=1, le=90)] = 15.0
    #: Grid spacing of the view and of the relief made from it.
    pixel_mm: Annotated[PositiveMM, at_least(0.01), at_most(10.0)] = 0.2
    #: Flat border around the object's outline.
    margin_mm: Annotated[Number, Field(ge=0, le=1000)] = 10.0

    @field_validator("view")
    @classmethod
    def _not_zero(cls, v: object) -> object:
        if isinstance(v, tuple) and not any(v):
            raise ValueError("a view direction [x, y, z] must not be [0, 0, 0]")
        return v


def run(ctx: TaskContext, params: Params, obj: PartedObject) -> DepthView:
    import numpy as np

    from tactilemake.stages.zbuffer import NAMED_VIEWS, best_view, render, ring_direction

    vertices, faces, part_of_face = obj.merged()
    # A closed part's faces turned away from the camera are always hidden by its front ones.
    cull = np.asarray(obj.closed, dtype=bool)[part_of_face] if len(obj.names) else None
    if params.view == "auto":
        azimuth, tried = best_view(
            vertices, faces, elevation_deg=params.elevation_deg, step_deg=params.azimuth_step_deg, cull=cull
        )
        direction = ring_direction(azimuth, params.elevation_deg)
        length = dict(tried)[azimuth]
        ctx.note(
            f"view auto: azimuth {azimuth:g} deg, elevation {params.elevation_deg:g} deg, the longest "
            f"silhouette of {len(tried)} ring views ({length:.0f} mm; "
            f"the shortest {min(t[1] for t in tried):.0f} mm)"
        )
    elif isinstance(params.view, str):
        direction = np.asarray(NAMED_VIEWS[params.view])
    else:
        direction = np.asarray(params.view, dtype=np.float64)
    direction = np.round(direction / np.linalg.norm(direction), 12) + 0.0  # no -0.0 in the JSON
    view = render(vertices, faces, direction, pixel_mm=params.pixel_mm, margin_mm=params.margin_mm, cull=cull)
    covered = view.face >= 0
    part = np.where(covered, part_of_face[np.maximum(view.face, 0)], -1).astype(np.int16)
    height = np.where(covered, view.height_mm, 0.0).astype(np.float32)
    right, up, fwd = (_vec(a) for a in view.frame)
    p = vertices @ np.asarray(fwd)
    x0, y0 = view.origin_mm
    return DepthView(
        height,
        part,
        params.pixel_mm,
        obj.names,
        fwd,
        right,
        up,
        float(p.max() - p.min()),
        (round(x0, 9) + 0.0, round(y0, 9) + 0.0),
        round(float(p.max()), 9) + 0.0,
    )


def _vec(a: Any) -> tuple[float, float, float]:
    """A unit vector as JSON-stable floats (rounded, no -0.0)."""
    x, y, z = (round(float(c), 12) + 0.0 for c in a)
    return (x, y, z)
