"""Writer ``drawing-paper``: a tactile drawing as a swell-paper page at true size (SVG and PDF,
black = raised), a preview PNG, and manifest.json with what the drawing stage measured."""

from __future__ import annotations

import json
from typing import Annotated, Any

from tactilemake import __version__
from tactilemake.core.drawing import TactileDrawing
from tactilemake.speclang.model import PositiveCount, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "drawing-paper"
DOC = "tactile drawing -> swell-paper SVG + PDF at true size, preview PNG, manifest.json with its measures"
READS = (TactileDrawing,)
TARGETS = ("drawing.svg", "drawing.pdf", "preview.png", "manifest.json")
FORMATS = ("svg+pdf",)


class Params(StageParams):
    #: Width of the preview image.
    preview_px: Annotated[PositiveCount, at_least(100), at_most(8000)] = 1200


def values(spec: Any) -> dict[str, Any]:
    return identity_values(spec)


def run(ctx: TaskContext, params: Params, drawing: TactileDrawing) -> None:
    from tactilemake.io.pdf import pages_pdf
    from tactilemake.io.png import png_bytes
    from tactilemake.io.svg_raster import svg_grey
    from tactilemake.io.swell import swell_svg

    v = ctx.values
    meta = ctx.metadata()
    title = drawing.description
    svg = swell_svg(
        page_mm=drawing.page_mm, title=title, metadata=meta, shapes=drawing.geometries(), texts=drawing.texts
    )
    ctx.write_text("drawing.svg", svg)
    pages = [svg]
    if drawing.key_shapes or drawing.key_texts:  # key.svg is written only when there is a key
        key = swell_svg(
            page_mm=drawing.page_mm,
            title=f"{title}: key",
            metadata=meta,
            shapes=drawing.key_geometries(),
            texts=drawing.key_texts,
        )
        ctx.write_text("key.svg", key)
        pages.append(key)
    ctx.write_bytes(
        "drawing.pdf", pages_pdf(pages, title=title, author=v.get("artist") or "", subject=ctx.key)
    )
    preview = svg_grey(svg, width_px=params.preview_px)
    ctx.write_bytes("preview.png", png_bytes(preview, meta, description=f"{title} (black is raised)"))
    manifest = {
        "spec": ctx.job.spec,
        "title": v["title"],
        "kind": ctx.job.kind,
        "generator": f"tactilemake {__version__}",
        "inputs_sha256": ctx.key,
        "description": drawing.description,
        "files": {"svg": "drawing.svg", "pdf": "drawing.pdf", "preview": "preview.png"}
        | ({"key": "key.svg"} if len(pages) > 1 else {}),
        **drawing.measures,
    }
    ctx.write_text("manifest.json", json.dumps(manifest, indent=1, ensure_ascii=False) + "\n")
