"""Writer ``guide``: the assembly guide, a map per nested sheet and pages per layer (SVG), all of
them as one PDF, and optionally 1:1 templates of every layer (a second PDF)."""

from __future__ import annotations

from typing import Annotated

from tactilemake.core.artifacts import LayerSet, Nesting
from tactilemake.speclang.model import Flag, PositiveMM, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "guide"
DOC = "assembly guide: sheet maps and pages per layer with the gluing order (SVG, one PDF); 1:1 templates"
READS = (LayerSet, Nesting)
TARGETS = ("guide/", "guide.pdf")
FORMATS = ("pdf",)
#: Written into guide/ when ``templates`` is on.
TEMPLATES = "guide/templates.pdf"


class Params(StageParams):
    #: A4 landscape; a page needs room for a title, a list and a drawing.
    page_width_mm: Annotated[PositiveMM, at_least(100.0), at_most(2000.0)] = 297.0
    page_height_mm: Annotated[PositiveMM, at_least(100.0), at_most(2000.0)] = 210.0
    #: Also write every layer at true scale, tiled over pages of this size, to guide/templates.pdf.
    templates: Flag = False


values = identity_values


def run(ctx: TaskContext, params: Params, layers: LayerSet, nesting: Nesting) -> None:
    from tactilemake.io.guide import guide_layer_svgs
    from tactilemake.io.guide_layout import guide_pages, stack_notes
    from tactilemake.io.guide_sheets import sheet_map_svgs, template_svgs
    from tactilemake.io.pdf import pages_pdf

    title = ctx.values["title"]
    page_mm = (params.page_width_mm, params.page_height_mm)
    by_id = {p.id: p for p in layers.pieces}
    page = guide_pages(layers.pieces)
    flip = {pl.id for sh in nesting.sheets for pl in sh.placements if pl.mirrored}
    flip |= {p.id for p in layers.pieces if p.label is not None and p.label.underside}
    notes, raised = stack_notes(layers.pieces, layers.order, page, flip)

    pages: list[str] = []
    for sheet in nesting.sheets:
        svgs = sheet_map_svgs(
            title=title,
            sheet=sheet,
            n_sheets=len(nesting.sheets),
            pieces=by_id,
            order=layers.order,
            page_of=page,
            flip=flip,
            page_mm=page_mm,
            metadata={**ctx.metadata(), "sheet": str(sheet.index + 1)},
        )
        for k, svg in enumerate(svgs, start=1):
            ctx.write_text(f"guide/sheet-{sheet.index + 1:02d}{f'-{k:02d}' if k > 1 else ''}.svg", svg)
        pages += svgs

    levels = sorted(set(page.values()))
    templates: list[str] = []
    for level in levels:
        order = [pid for pid in layers.order if page[pid] == level]
        here = [by_id[pid] for pid in order]
        below = [p for p in layers.pieces if p.role == "main" and page[p.id] == level - 1]
        mine = {p.id for p in here}
        earlier = sorted(
            {s for p in here for s in p.supports if s in by_id and s not in mine},
            key=layers.order.index,
        )
        svgs = guide_layer_svgs(
            title=title,
            layer=level,
            width_mm=layers.width_mm,
            height_mm=layers.height_mm,
            below=below,
            pieces=here,
            order=order,
            page_mm=page_mm,
            metadata={**ctx.metadata(), "layer": str(level)},
            flip=flip,
            earlier=[by_id[s] for s in earlier],
            notes=notes,
            raised=raised,
        )
        for k, svg in enumerate(svgs, start=1):
            ctx.write_text(f"guide/layer-{level:02d}{f'-{k:02d}' if k > 1 else ''}.svg", svg)
        pages += svgs
        if params.templates and level > 0:  # layer 0 is the base board itself
            tiles = template_svgs(
                title=title,
                layer=level,
                width_mm=layers.width_mm,
                height_mm=layers.height_mm,
                below=below,
                pieces=here,
                flip=flip,
                page_mm=page_mm,
                metadata={**ctx.metadata(), "layer": str(level)},
            )
            templates += [svg for _, svg in tiles]
    v = ctx.values
    work = ", ".join(str(x) for x in (v["title"], v["artist"], v["year"]) if x is not None)
    subject = f"assembly guide of {work}; spec {ctx.job.spec}, inputs-sha256 {ctx.key}"
    author = v["artist"] or ""
    pdf = pages_pdf(pages, title=f"{title}: assembly guide", author=author, subject=subject)
    ctx.write_bytes("guide.pdf", pdf)
    if templates:
        pdf = pages_pdf(templates, title=f"{title}: 1:1 templates", author=author, subject=subject)
        ctx.write_bytes(TEMPLATES, pdf)
