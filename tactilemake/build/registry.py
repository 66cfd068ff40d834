"""The registered stages: what each reads, which parameters it takes, what it writes.

A recipe names stages from here; nothing else can run. Importing this module is
cheap: an action is named by ``module:function`` and imported only when it runs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from tactilemake.spec.model import SpecFile

ParamType = type[float] | type[int] | type[bool] | type[str]


@dataclass(frozen=True)
class StageInfo:
    """One stage as the planner sees it."""

    name: str
    action: str  # "module:function", called with a Job
    doc: str
    params: dict[str, ParamType] = field(default_factory=dict)
    reads: tuple[str, ...] = ()  # upstream stages whose folders it reads
    #: The spec values the stage depends on; only these enter its up-to-date hash.
    spec_values: Callable[[SpecFile], Any] = lambda spec: None
    #: Input files from the spec (absolute paths); doit tracks their content.
    spec_files: Callable[[SpecFile], list[str]] = lambda spec: []
    #: Files the stage writes in its folder; a name ending in "/" is a folder.
    targets: tuple[str, ...] = ()
    formats: tuple[str, ...] = ()
    #: Writers put fabrication files in the output's folder; others in the build cache.
    writer: bool = False


def _edge_values(spec: SpecFile) -> dict[str, Any]:
    m = spec.model
    return {
        "edges": m.source.edges,
        "width_mm": m.width_mm,
        "pixel_mm": m.pixel_mm,
        "seeds": {name: list(area.seed) for name, area in m.areas.items()},
        "bends": sorted(name for name, area in m.areas.items() if area.bend is not None),
    }


def _height_values(spec: SpecFile) -> dict[str, Any]:
    m = spec.model
    return {
        "floors": {name: area.min_layer for name, area in m.areas.items()},
        "relations": [[i, text] for i, text in enumerate(m.depth)],
    }


def _bend_values(spec: SpecFile) -> dict[str, Any]:
    return {
        "bends": {
            name: {"t": area.bend.t, "planar": area.bend.planar}
            for name, area in spec.model.areas.items()
            if area.bend is not None
        }
    }


def _title_values(spec: SpecFile) -> dict[str, Any]:
    m = spec.model
    return {"name": m.name, "title": m.title, "artist": m.artist, "year": m.year}


STAGES: dict[str, StageInfo] = {
    s.name: s
    for s in [
        StageInfo(
            "areas",
            "tactilemake.build.actions:areas",
            "edge image -> labelled areas (4-connected interiors), borders filled",
            params={"merge_below_mm2": float},
            spec_values=_edge_values,
            spec_files=lambda spec: [str(spec.resolve(spec.model.source.edges))],
            targets=("labels.npy", "cut.npy", "areas.json"),
        ),
        StageInfo(
            "heights",
            "tactilemake.build.actions:heights",
            "depth relations -> integer layer per flat area, relative layer per bend area",
            reads=("areas",),
            spec_values=_height_values,
            targets=("heights.json",),
        ),
        StageInfo(
            "relief",
            "tactilemake.build.actions:relief",
            "heights + bends -> height map, bends interpolated inside each bend",
            reads=("areas", "heights"),
            spec_values=_bend_values,
            targets=("relief.npy", "relief.json"),
        ),
        StageInfo(
            "layers",
            "tactilemake.build.actions:layers",
            "height map -> main and support layers, cut outlines in mm, gluing order",
            params={"simplify_mm": float, "label_mm": float},
            reads=("areas", "heights", "relief"),
            targets=("layers.json",),
        ),
        StageInfo(
            "layer-svgs",
            "tactilemake.build.actions:layer_svgs",
            "one SVG per layer at true mm scale: red hairline cuts, blue engraving",
            params={"cut_stroke_mm": float, "engrave_stroke_mm": float},
            reads=("layers",),
            spec_values=_title_values,
            targets=("layers/",),
            formats=("svg",),
            writer=True,
        ),
        StageInfo(
            "nest",
            "tactilemake.build.actions:nest",
            "pieces -> placements on sheets of material (rotating where that saves sheets)",
            params={
                "sheet_width_mm": float,
                "sheet_height_mm": float,
                "kerf_mm": float,
                "spacing_mm": float,
                "margin_mm": float,
                "rotate": bool,
                "resolution_mm": float,
            },
            reads=("layers",),
            targets=("nest.json",),
        ),
        StageInfo(
            "sheets",
            "tactilemake.build.actions:sheets",
            "nested cut sheets for the laser: SVG and DXF, red hairline cuts, blue engraving",
            params={"cut_stroke_mm": float, "engrave_stroke_mm": float},
            reads=("layers", "nest"),
            spec_values=_title_values,
            targets=("sheets/",),
            formats=("svg+dxf", "svg", "dxf"),
            writer=True,
        ),
        StageInfo(
            "guide",
            "tactilemake.build.actions:guide",
            "assembly guide: a page per layer (SVG, and all pages as one PDF) with the gluing order",
            params={"page_width_mm": float, "page_height_mm": float},
            reads=("layers",),
            spec_values=_title_values,
            targets=("guide/", "guide.pdf"),
            formats=("pdf",),
            writer=True,
        ),
        StageInfo(
            "preview",
            "tactilemake.build.actions:preview",
            "height map preview PNG, one grey level per layer",
            params={"preview_px": int},
            reads=("relief",),
            spec_values=lambda spec: {"name": spec.model.name},
            targets=("preview.png",),
            formats=("png",),
            writer=True,
        ),
        StageInfo(
            "manifest",
            "tactilemake.build.actions:manifest",
            "manifest.json: layers, areas per layer, pieces, sheet size",
            params={"layer_mm": float},
            reads=("layers", "heights", "nest"),
            spec_values=_title_values,
            targets=("manifest.json",),
            formats=("json",),
            writer=True,
        ),
    ]
}


#: Numeric parameters are positive unless listed here with their own lower bound (inclusive).
LOWER_BOUNDS: dict[str, float] = {"merge_below_mm2": 0.0, "kerf_mm": 0.0, "spacing_mm": 0.0, "margin_mm": 0.0}
#: Upper bounds (inclusive) where a larger value is certainly a mistake.
UPPER_BOUNDS: dict[str, float] = {"layer_mm": 50.0, "preview_px": 20000, "resolution_mm": 10.0}


def param_problem(name: str, value: Any) -> str | None:
    """Why ``value`` is out of range for parameter ``name``, or None."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    low = LOWER_BOUNDS.get(name)
    if low is None and not value > 0:
        return f"must be greater than 0, got {value!r}"
    if low is not None and value < low:
        return f"must be at least {low:g}, got {value!r}"
    high = UPPER_BOUNDS.get(name)
    if high is not None and value > high:
        return f"must be at most {high:g}, got {value!r}"
    return None
