"""What the painting page stages (``outline-page``, ``pattern-page``) share: the labels placed
on the page, what they raise and print, and their key page entries."""

from __future__ import annotations

import dataclasses
from typing import Annotated, Any

from tactilemake.speclang.model import PositiveMM, at_least, at_most

#: Free paper around a braille label (BANA tactile graphics: at least 3 mm from any line).
LabelClearanceMM = Annotated[PositiveMM, at_least(3.0), at_most(20.0)]


#: Spacing of the grid the labels are placed on, page mm (a tenth of a braille cell's width).
GRID_MM = 0.25
#: Print size (cap height, mm) of a label on the page: small, to sit in the free paper around
#: the braille; and of the key page's captions.
TEXT_MM = 2.0
KEY_TEXT_MM = 3.0


@dataclasses.dataclass(frozen=True)
class PageLabels:
    """The labels of a page: as placed, what they raise and print, and what they keep clear."""

    placed: tuple[Any, ...]  # stages.label_place.Placed, in page-grid mm
    marks: list[tuple[str, Any]]  # braille:/key:/lead: shapes, page mm
    texts: list[tuple[float, float, float, str]]
    keep_out: Any  # where textures must not run
    key_shapes: list[tuple[str, Any]]  # the key page's label entries
    key_texts: list[tuple[float, float, float, str]]
    unplaced: list[str]  # labels drawn on neither the page nor the key page

    def measures(self) -> dict[str, Any]:
        return {
            "inline": sorted(p.name for p in self.placed if p.inline),
            "keyed": {p.name: p.key for p in self.placed if not p.inline and p.drawn},
            "key_page_only": sorted(p.name for p in self.placed if not p.drawn),
            "unplaced": sorted(self.unplaced),
        }

    def say(self, ctx: Any) -> None:
        """Note the counts, warn about the labels left out."""
        if not self.placed and not self.unplaced:
            return
        keyed = sorted((p for p in self.placed if p.key and p.drawn), key=lambda p: (len(p.key), p.key))
        inline = sum(p.inline for p in self.placed)
        ctx.note(
            f"labels: {inline} inside their areas, {len(keyed)} by a key"
            + (": " + ", ".join(f"{p.key} {p.name}" for p in keyed) if keyed else "")
        )
        lost = [p.name for p in self.placed if not p.drawn]
        if lost:
            ctx.warn(
                f"{len(lost)} label key(s) found no free place on the page and are on the key page only: "
                f"{', '.join(lost)}; a larger page (page: a3) gives them room"
            )
        if self.unplaced:
            ctx.warn(
                f"{len(self.unplaced)} label(s) found no room on the key page: {', '.join(self.unplaced)}; "
                "a larger page (page: a3) or a shorter label gives them one"
            )


def page_labels(
    areas: Any,
    fit: Any,
    outline: Any,
    labels: Any,
    *,
    margin_mm: float,
    clearance_mm: float,
    lead_mm: float,
    gap_mm: float,
    key_top_mm: float,
) -> PageLabels:
    """Place the labels of ``labels`` (a LabelSet) that name areas of ``areas`` (an AreaMap) on
    the page ``fit``, clear of ``outline``; the key page's entries start at ``key_top_mm``."""
    import shapely

    from tactilemake.stages.braille_cells import Cells
    from tactilemake.stages.label_place import place_labels
    from tactilemake.stages.page_labels import (
        keep_out,
        key_entries,
        label_marks,
        label_texts,
        page_regions,
        raster_shapes,
    )

    known = set(areas.names)
    wanted = [lb for lb in labels.labels if lb.name in known]
    if not wanted:
        return PageLabels((), [], [], shapely.Polygon(), [], [], [])
    cells = Cells()
    regions, origin = page_regions(areas.labels, areas.pixel_mm, fit, GRID_MM)
    blocked = raster_shapes(outline, regions.shape, origin, GRID_MM)
    names = {k: n for k, n in enumerate(areas.names, start=1)}
    # The grid's clearance is measured between cell centres: one cell more keeps the true
    # distance from the braille to the drawn lines at clearance_mm or more.
    placed = place_labels(
        regions, names, wanted, GRID_MM, blocked, cells=cells, clearance_mm=clearance_mm + GRID_MM
    )
    braille, printed = labels.show in ("braille", "both"), labels.show in ("print", "both")
    marks = label_marks(placed, origin, cells=cells, lead_mm=lead_mm, braille=braille)
    texts = label_texts(placed, origin, text_mm=TEXT_MM, braille=braille) if printed else []
    away = keep_out(placed, origin, clearance_mm=clearance_mm, lead_mm=lead_mm, gap_mm=gap_mm)
    keyed = sorted((p for p in placed if not p.inline), key=lambda p: (len(p.key), p.key))
    key_shapes: list[tuple[str, Any]] = []
    key_texts: list[tuple[float, float, float, str]] = []
    left: list[str] = []
    if keyed:
        key_texts.append((margin_mm, key_top_mm + KEY_TEXT_MM, KEY_TEXT_MM, "Key: labels"))
        key_shapes, entry_texts, left = key_entries(
            keyed,
            fit.page_mm,
            top_mm=key_top_mm + KEY_TEXT_MM + 5.0,
            margin_mm=margin_mm,
            cells=cells,
            text_mm=KEY_TEXT_MM,
            braille=braille,
            printed=printed,
        )
        key_texts += entry_texts
    unplaced = sorted({lb.name for lb in wanted} - {p.name for p in placed}) + left
    return PageLabels(placed, marks, texts, away, key_shapes, key_texts, unplaced)
