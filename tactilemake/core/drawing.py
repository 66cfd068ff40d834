"""The tactile drawing: raised shapes on one page at true size, ready for swell paper.

Made by the stages that draw 3D objects on paper (``line-drawing``, ``bana-views``); read by the
writer that puts it into SVG, PDF and a preview (``drawing-paper``). Page mm, (x, y) with y down,
as in SVG. Every shape is filled black (raised); ``texts`` are print labels for the sighted helper.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from tactilemake.core.artifact import Artifact

#: Decimals of the saved coordinates: 1 micrometre, so every writer reads the same numbers.
DECIMALS = 3


@dataclass(frozen=True, eq=False)
class TactileDrawing(Artifact):
    """Named raised shapes on a page, the labels beside them, and what was measured."""

    name = "drawing"

    page_mm: tuple[float, float]  # (width, height) as laid out
    shapes: tuple[tuple[str, str], ...]  # (id, WKT of a shapely (Multi)Polygon, page mm)
    texts: tuple[tuple[float, float, float, str], ...]  # (x, y, size mm, text): baseline start
    description: str  # what the page shows, one line
    measures: dict[str, Any]  # JSON: the figures the manifest reports
    #: The key page (same page size): labels that did not fit, key then full text; empty: none.
    key_shapes: tuple[tuple[str, str], ...] = ()
    key_texts: tuple[tuple[float, float, float, str], ...] = ()

    @classmethod
    def from_geometry(
        cls,
        page_mm: tuple[float, float],
        shapes: list[tuple[str, Any]],
        texts: list[tuple[float, float, float, str]],
        description: str,
        measures: dict[str, Any],
        key_shapes: list[tuple[str, Any]] = (),  # type: ignore[assignment]
        key_texts: list[tuple[float, float, float, str]] = (),  # type: ignore[assignment]
    ) -> TactileDrawing:
        """From shapely geometries (empty ones left out)."""
        return cls(
            (float(page_mm[0]), float(page_mm[1])),
            _wkts(shapes),
            _texts(texts),
            description,
            measures,
            _wkts(key_shapes),
            _texts(key_texts),
        )

    def geometries(self) -> list[tuple[str, Any]]:
        """(id, shapely geometry) of every shape."""
        import shapely

        return [(ident, shapely.from_wkt(wkt)) for ident, wkt in self.shapes]

    def key_geometries(self) -> list[tuple[str, Any]]:
        """(id, shapely geometry) of every shape of the key page."""
        import shapely

        return [(ident, shapely.from_wkt(wkt)) for ident, wkt in self.key_shapes]

    def to_json(self) -> dict[str, Any]:
        return {
            "page_mm": list(self.page_mm),
            "shapes": [{"id": i, "wkt": w} for i, w in self.shapes],
            "texts": [list(t) for t in self.texts],
            "description": self.description,
            "measures": self.measures,
            "key_shapes": [{"id": i, "wkt": w} for i, w in self.key_shapes],
            "key_texts": [list(t) for t in self.key_texts],
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> TactileDrawing:
        w, h = data["page_mm"]
        return cls(
            (float(w), float(h)),
            tuple((s["id"], s["wkt"]) for s in data["shapes"]),
            tuple((float(x), float(y), float(z), str(t)) for x, y, z, t in data["texts"]),
            str(data["description"]),
            dict(data["measures"]),
            tuple((s["id"], s["wkt"]) for s in data.get("key_shapes", [])),
            tuple((float(x), float(y), float(z), str(t)) for x, y, z, t in data.get("key_texts", [])),
        )


def _wkts(shapes: Any) -> tuple[tuple[str, str], ...]:
    import shapely

    return tuple(
        (ident, shapely.to_wkt(g, rounding_precision=DECIMALS, trim=True))
        for ident, g in shapes
        if g is not None and not g.is_empty
    )


def _texts(texts: Any) -> tuple[tuple[float, float, float, str], ...]:
    return tuple((round(x, DECIMALS), round(y, DECIMALS), size, t) for x, y, size, t in texts)
