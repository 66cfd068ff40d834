"""Writer ``tag-files``: the braille tags and the key plate for the laser (SVG: cut outline,
face rastered around the dots) and for a printer (STL and 3MF: plates with domed dots), and
the tag list for the assembly guide (tags.pdf: where each tag is glued, and the key), all in
the output's ``tags/`` folder; without labels only tags.pdf, saying so."""

from __future__ import annotations

from tactilemake.core.tags import TagSet
from tactilemake.speclang.model import PositiveMM, StageParams
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "tag-files"
DOC = "braille tags and key plate: SVG for the laser (raised dots), STL/3MF for a printer, tags.pdf"
READS = (TagSet,)
TARGETS = ("tags/",)
FORMATS = ("svg+stl",)


class Params(StageParams):
    cut_stroke_mm: PositiveMM = 0.01
    #: Grid of the printed tags' height field.
    pixel_mm: PositiveMM = 0.1
    #: Between tags laid out on the sheet and on the bed.
    gap_mm: PositiveMM = 4.0


values = identity_values


def run(ctx: TaskContext, params: Params, tags: TagSet) -> None:
    import numpy as np

    from tactilemake.core.errors import StageError
    from tactilemake.io.mesh import stl_bytes, threemf_bytes
    from tactilemake.io.pdf import pages_pdf
    from tactilemake.io.tags import tags_svg
    from tactilemake.stages.laser_tags import cells_of, engrave_region, key_plate, layout, outline, tag_height
    from tactilemake.stages.relief_mesh import check_solid, mesh_surface

    cells = cells_of(tags)
    title = str(ctx.values["title"])

    def sheet(items, what):  # type: ignore[no-untyped-def]
        laid = layout(items, params.gap_mm)
        plates = []
        for t in laid:
            region = engrave_region(t, cells, tags.pad_mm, tags.corner_mm)
            rings = [np.asarray(region.exterior.coords)[:-1]] + [
                np.asarray(h.coords)[:-1] for h in region.interiors
            ]
            plates.append((t.key or t.name, outline(t, tags.corner_mm), rings))
        w = max(t.at_mm[0] + t.size_mm[0] for t in laid) + 1.0
        h = max(t.at_mm[1] + t.size_mm[1] for t in laid) + 1.0
        svg = tags_svg(
            plates,
            width_mm=w,
            height_mm=h,
            title=f"{title}: {what}",
            metadata=ctx.metadata(),
            cut_stroke_mm=params.cut_stroke_mm,
        )
        verts, faces, start = [], [], 0
        for t in laid:
            z, px = tag_height(t, tags, params.pixel_mm)
            v, f, _ = mesh_surface(z, px, 0.02)
            try:
                check_solid(v, f)
            except ValueError as exc:
                raise StageError(
                    ctx.job.task, f"{exc}; nothing written. This is a bug, please report it"
                ) from None
            # the bed's y points away from the viewer: a tag's far edge is its top (y 0)
            v = v + np.array([t.at_mm[0], h - t.at_mm[1] - t.size_mm[1], 0.0])
            verts.append(v)
            faces.append(f + start)
            start += len(v)
        return svg, np.concatenate(verts), np.concatenate(faces)

    placed = list(tags.tags)
    if placed:
        svg, v, f = sheet(placed, "braille tags")
        ctx.write_text("tags/tags.svg", svg)
        ctx.write_bytes("tags/tags.stl", stl_bytes(v, f, ctx.metadata()))
        ctx.write_bytes("tags/tags.3mf", threemf_bytes(v, f, ctx.metadata(), name="braille tags"))
    plate = key_plate(tags)
    if plate is not None:
        svg, v, f = sheet([plate], "key plate")
        ctx.write_text("tags/key-plate.svg", svg)
        ctx.write_bytes("tags/key-plate.stl", stl_bytes(v, f, ctx.metadata()))
    ctx.write_bytes("tags/tags.pdf", pages_pdf([guide_page(tags, title)], title=f"{title}: braille tags"))
    if placed:
        ctx.note(f"{len(placed)} tags written, {len(tags.keyed)} keyed")


def guide_page(tags: TagSet, title: str) -> str:
    """An A4 page in print: where each tag is glued (piece, top-left mm on the picture) and the key."""
    from xml.sax.saxutils import escape

    lines = [f"{title}: braille tags", ""]
    if not tags.tags:
        lines.append("No area has a label (give label: on an area, or a labels: table in the spec).")
    for t in tags.tags:
        where = (
            f"on piece {t.piece} at ({t.at_mm[0]:.1f}, {t.at_mm[1]:.1f}) mm"
            if t.piece
            else "beside the diagram"
        )
        what = f"key {t.key}" if t.key else "label"
        lines.append(
            f"{t.name}: \u201c{t.text}\u201d, {what}, {t.size_mm[0]:.1f} x {t.size_mm[1]:.1f} mm, {where}"
        )
    keyed = tags.keyed
    if keyed:
        lines += ["", "Key plate:"] + [f"{t.key}: {t.text}" for t in keyed]
    body = [
        f'<text x="15" y="{20 + 7 * i}" font-family="sans-serif" font-size="4.5">{escape(s)}</text>'
        for i, s in enumerate(lines)
    ]
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n<svg xmlns="http://www.w3.org/2000/svg" width="210mm" '
        'height="297mm" viewBox="0 0 210 297">\n' + "\n".join(body) + "\n</svg>\n"
    )
