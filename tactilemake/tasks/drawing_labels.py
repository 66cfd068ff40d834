"""Part labels on a tactile page, shared by the drawing stages (``line-drawing``, ``bana-views``):
the spec's labels placed by ``stages.part_labels.label_page`` with the recipe's numbers, and
what was placed said in the build's notes and the manifest."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from tactilemake.core.labelset import LabelSet
from tactilemake.tasks.base import TaskContext


@dataclass
class Labelled:
    """What labels add to a drawing: shapes and print texts on the page and the key page."""

    shapes: list[tuple[str, Any]] = field(default_factory=list)
    texts: list[tuple[float, float, float, str]] = field(default_factory=list)
    key_shapes: list[tuple[str, Any]] = field(default_factory=list)
    key_texts: list[tuple[float, float, float, str]] = field(default_factory=list)
    inline: list[str] = field(default_factory=list)
    keyed: list[str] = field(default_factory=list)
    unplaced: list[str] = field(default_factory=list)
    blocks: list[Any] = field(default_factory=list)

    def figures(self) -> dict[str, Any]:
        """For the manifest: which parts are labelled in place, which by a key."""
        return {"inline": self.inline, "keyed": self.keyed, "key_page_only": self.unplaced}


def label_parts(
    ctx: TaskContext,
    labels: LabelSet,
    page_mm: tuple[float, float],
    regions: list[tuple[str, Any]],
    shapes: list[tuple[str, Any]],
    texts: list[tuple[float, float, float, str]],
    *,
    margin_mm: float,
    clearance_mm: float,
    dot_base_mm: float,
) -> Labelled:
    """Place the labels of the parts in ``regions`` (name, what is seen of it, page mm) clear of
    the lines of ``shapes`` and of ``texts`` already on the page; nothing when the spec labels no
    part. Textures (``texture:*`` shapes) give way, as a transcriber interrupts a texture for a
    label: ``shapes`` of the result holds every shape of the page, less the texture elements
    nearer than ``clearance_mm`` to a label or a lead line."""
    names = {n for n, _ in regions}
    wanted = [lb for lb in labels.labels if lb.name in names]
    if not wanted:
        return Labelled(shapes=list(shapes))

    import shapely

    from tactilemake.stages.braille_cells import Cells
    from tactilemake.stages.page_rules import shape_class
    from tactilemake.stages.part_labels import label_page, text_box

    lines = [g for i, g in shapes if shape_class(i) != "texture"]
    drawn = lines + [text_box(t) for t in texts]
    page = label_page(
        page_mm,
        regions,
        drawn,
        wanted,
        braille=labels.braille,
        show_print=labels.print,
        margin_mm=margin_mm,
        clearance_mm=clearance_mm,
        cells=Cells(dot_base_mm=dot_base_mm),
    )
    ctx.note(
        f"labels: {len(page.inline)} in their part, {len(page.keyed)} by a key"
        + (f" ({', '.join(page.unplaced)} on the key page only)" if page.unplaced else "")
    )
    kept = list(shapes)
    if page.blocks:
        # Whole texture elements give way (a cut element would end in a sliver).
        near = shapely.union_all(page.blocks)
        kept = []
        for i, g in shapes:
            if shape_class(i) == "texture" and not g.is_empty:
                elements = shapely.get_parts(g)
                far = shapely.distance(elements, near) >= clearance_mm
                g = shapely.union_all(elements[far]) if far.any() else shapely.MultiPolygon()
            kept.append((i, g))
    return Labelled(
        kept + page.shapes,
        page.texts,
        page.key_shapes,
        page.key_texts,
        page.inline,
        page.keyed,
        page.unplaced,
        page.blocks,
    )
