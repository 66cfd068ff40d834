"""Writer ``guide``: the assembly guide, a page per layer (SVG) and all pages as one PDF."""

from __future__ import annotations

from typing import Annotated

from tactilemake.core.artifacts import LayerSet, Piece
from tactilemake.core.errors import StageError
from tactilemake.speclang.model import PositiveMM, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "guide"
DOC = "assembly guide: a page per layer (SVG, and all pages as one PDF) with the gluing order"
READS = (LayerSet,)
TARGETS = ("guide/", "guide.pdf")
FORMATS = ("pdf",)


class Params(StageParams):
    #: A4 landscape; a page needs room for a title, a list and a drawing.
    page_width_mm: Annotated[PositiveMM, at_least(100.0), at_most(2000.0)] = 297.0
    page_height_mm: Annotated[PositiveMM, at_least(100.0), at_most(2000.0)] = 210.0


values = identity_values


def run(ctx: TaskContext, params: Params, layers: LayerSet) -> None:
    from tactilemake.io.pdf import pages_pdf

    by_id = {p.id: p for p in layers.pieces}
    position = {pid: i for i, pid in enumerate(layers.order)}

    def page_of(p: Piece) -> int:
        # A bent sheet goes on the page where its last support is glued.
        return max([p.layer, *(by_id[s].layer for s in p.supports)])

    pages: dict[int, list[Piece]] = {}
    for p in layers.pieces:
        pages.setdefault(page_of(p), []).append(p)
    svgs = []
    for level in sorted(pages):
        here = sorted(pages[level], key=lambda p: position[p.id])
        try:
            svg = _page(ctx, params, layers, level, here, page_of)
        except ValueError as exc:
            raise StageError(
                ctx.job.task,
                f"layer {level} ({len(here)} pieces) does not fit a {params.page_width_mm:g} x "
                f"{params.page_height_mm:g} mm guide page ({exc}); "
                "use a larger page_width_mm and page_height_mm",
            ) from None
        ctx.write_text(f"guide/layer-{level:02d}.svg", svg)
        svgs.append(svg)
    v = ctx.values
    work = ", ".join(str(x) for x in (v["title"], v["artist"], v["year"]) if x is not None)
    subject = f"assembly guide of {work}; spec {ctx.job.spec}, inputs-sha256 {ctx.key}"
    title = f"{v['title']}: assembly guide"
    ctx.write_bytes("guide.pdf", pages_pdf(svgs, title=title, author=v["artist"] or "", subject=subject))


def _page(ctx: TaskContext, params: Params, layers: LayerSet, level: int, here: list[Piece], page_of) -> str:
    from tactilemake.io.guide import guide_page_svg

    return guide_page_svg(
        title=ctx.values["title"],
        layer=level,
        width_mm=layers.width_mm,
        height_mm=layers.height_mm,
        below=[p for p in layers.pieces if p.role == "main" and page_of(p) == level - 1],
        pieces=here,
        order=[p.id for p in here],
        page_mm=(params.page_width_mm, params.page_height_mm),
        metadata={**ctx.metadata(), "layer": str(level)},
    )
