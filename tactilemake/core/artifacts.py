"""The artifact types of layered depth diagrams: areas, heights, relief, layers and nesting.

Lengths are millimetres, (x, y) with y pointing down as in SVG; images are (row, col).
Geometry is rounded when saved (1 micrometre for outlines, 0.1 for placements), so every
writer reads exactly the same numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from tactilemake.core.artifact import Artifact

# -- areas --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class AreaInfo:
    """One labelled area: label k is ``AreaMap.table[k - 1]``."""

    name: str  # the spec's name, or "unnamed-<k>"
    bend: bool
    group: int  # bend group (1..), 0 for flat areas
    area_mm2: float
    at_mm: tuple[float, float] | None = None  # an inner point of an unnamed area, (x, y) mm

    @property
    def named(self) -> bool:
        return self.at_mm is None


@dataclass(frozen=True, eq=False)
class AreaMap(Artifact):
    """Labelled areas of a drawing (borders filled) and its black border pixels."""

    name = "areas"
    arrays = ("labels", "cut_bits")

    labels: np.ndarray  # (H, W) uint16 or int32: area label per pixel, 1..
    cut_bits: np.ndarray  # packed bits of the (H, W) bool black-border mask
    table: tuple[AreaInfo, ...]
    pixel_mm: float
    shape: tuple[int, int]

    @property
    def names(self) -> list[str]:
        """names[k - 1] is the name of label k."""
        return [a.name for a in self.table]

    @property
    def width_mm(self) -> float:
        return self.shape[1] * self.pixel_mm

    @property
    def height_mm(self) -> float:
        return self.shape[0] * self.pixel_mm

    @cached_property
    def cut(self) -> np.ndarray:
        """(H, W) bool: black border pixels."""
        rows, cols = self.shape
        return np.unpackbits(self.cut_bits, count=rows * cols).reshape(rows, cols).astype(bool)

    def bend_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """(is_bend, group) per label, index 0 unused."""
        is_bend = np.array([False] + [a.bend for a in self.table], dtype=bool)
        group = np.array([0] + [a.group for a in self.table], dtype=np.int32)
        return is_bend, group

    def height_table(self, heights: dict[str, int | float], dtype: Any = np.int32) -> np.ndarray:
        """Height per label: named areas from ``heights``, the rest on 0 (or offset 0). Layers
        are whole (int32); a relief keeps fractional steps with ``dtype=np.float64``."""
        return np.array([0] + [heights.get(n, 0) for n in self.names], dtype=dtype)

    def to_json(self) -> dict[str, Any]:
        return {
            "pixel_mm": self.pixel_mm,
            "shape": list(self.shape),
            "width_mm": self.width_mm,
            "height_mm": self.height_mm,
            "labels": [
                {
                    "name": a.name,
                    "bend": a.bend,
                    "group": a.group,
                    "area_mm2": a.area_mm2,
                    **({"at_mm": list(a.at_mm)} if a.at_mm is not None else {}),
                }
                for a in self.table
            ],
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> AreaMap:
        table = tuple(
            AreaInfo(
                a["name"], a["bend"], a["group"], a["area_mm2"], tuple(a["at_mm"]) if "at_mm" in a else None
            )
            for a in data["labels"]
        )
        return cls(arrays["labels"], arrays["cut_bits"], table, data["pixel_mm"], tuple(data["shape"]))


# -- heights and relief -------------------------------------------------------------------------------


@dataclass(frozen=True)
class Heights(Artifact):
    """Layer of every named flat area; offset (relative layer) of every bend area. Whole
    layers are ints; a fractional step (textured reliefs only) gives floats."""

    name = "heights"

    heights: dict[str, int | float]

    def to_json(self) -> dict[str, Any]:
        return {"heights": self.heights}

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> Heights:
        return cls(data["heights"])


@dataclass(frozen=True, eq=False)
class Relief(Artifact):
    """Height map in layers, bends interpolated."""

    name = "relief"
    arrays = ("surface",)

    surface: np.ndarray  # (H, W) float32, layers

    def to_json(self) -> dict[str, Any]:
        return {"max_height": float(self.surface.max())}

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> Relief:
        return cls(arrays["surface"])


# -- pieces and layers --------------------------------------------------------------------------------


@dataclass(frozen=True)
class Label:
    """An engraved piece number: text centred on (x_mm, y_mm), cap height ``height_mm``.

    ``underside``: engraved on the face that is glued down, because nothing above would hide
    it on top. The piece then lies mirrored on the sheet (see :class:`Placement`), the number
    reads true as cut, and the workshop turns the piece over before gluing it.
    """

    text: str
    x_mm: float
    y_mm: float
    height_mm: float
    underside: bool = False


@dataclass(frozen=True, eq=False)
class Piece:
    """One piece to cut: an outline with holes and inner cuts, and where its number goes.

    The one piece type of the package: layers make them, nesting places them, the sheet,
    layer and guide writers draw them.
    """

    id: str  # "3.2": main layer 3, piece 2; "3s.1": support layer 3, piece 1
    outer: np.ndarray  # (n, 2) float, (x, y) mm, not repeating its first point
    holes: tuple[np.ndarray, ...] = ()  # each (m, 2) float
    slits: tuple[np.ndarray, ...] = ()  # open inner cuts where the sheet steps, (k, 2) each
    layer: int = 0
    role: str = "main"  # "main" | "support"
    number: int = 0  # within its layer and role, from 1
    areas: tuple[str, ...] = ()  # names of the areas it covers
    area_mm2: float = 0.0
    bent: bool = False
    local_range: tuple[float, float] = (0.0, 0.0)  # lowest and highest local height, layers
    supports: tuple[str, ...] = ()  # a bent piece: ids of the pieces glued under it first
    label: Label | None = None

    @property
    def kind(self) -> str:
        """How the assembly guide draws it: "main", "support" or "bent"."""
        return "bent" if self.bent else self.role

    @property
    def label_xy(self) -> tuple[float, float] | None:
        return None if self.label is None else (self.label.x_mm, self.label.y_mm)


def _ring(ring: np.ndarray) -> list[list[float]]:
    return [[round(float(x), 3), round(float(y), 3)] for x, y in ring]


def _piece_json(p: Piece) -> dict[str, Any]:
    return {
        "id": p.id,
        "layer": p.layer,
        "role": p.role,
        "number": p.number,
        "bent": p.bent,
        "local_layers": [round(p.local_range[0], 3), round(p.local_range[1], 3)],
        "supports": list(p.supports),
        "areas": list(p.areas),
        "area_mm2": round(p.area_mm2, 2),
        "label": None
        if p.label is None
        else {
            "text": p.label.text,
            "x_mm": round(float(p.label.x_mm), 3),
            "y_mm": round(float(p.label.y_mm), 3),
            "height_mm": round(p.label.height_mm, 2),
            "underside": p.label.underside,
        },
        "outer": _ring(p.outer),
        "holes": [_ring(h) for h in p.holes],
        "slits": [_ring(s) for s in p.slits],
    }


def _piece(d: dict[str, Any]) -> Piece:
    label = d["label"]
    return Piece(
        id=d["id"],
        outer=np.asarray(d["outer"], dtype=float),
        holes=tuple(np.asarray(h, dtype=float) for h in d["holes"]),
        slits=tuple(np.asarray(s, dtype=float) for s in d["slits"]),
        layer=d["layer"],
        role=d["role"],
        number=d["number"],
        areas=tuple(d["areas"]),
        area_mm2=d["area_mm2"],
        bent=d["bent"],
        local_range=tuple(d["local_layers"]),
        supports=tuple(d["supports"]),
        label=None
        if label is None
        else Label(label["text"], label["x_mm"], label["y_mm"], label["height_mm"], label["underside"]),
    )


@dataclass(frozen=True)
class BendGroup:
    """A sheet group of section 4.5 as recorded: its areas and the base layer chosen."""

    areas: tuple[str, ...]
    base_layer: int
    candidates: tuple[int, ...]


@dataclass(frozen=True)
class UnnamedArea:
    name: str
    at_mm: tuple[float, float]
    area_mm2: float


@dataclass(frozen=True)
class FragileFeature:
    """A part of a piece narrower than the smallest feature, cut off it (see stages/features.py)."""

    piece: str  # the piece it was cut from; "" when the whole piece was too narrow
    layer: int
    role: str
    areas: tuple[str, ...]
    area_mm2: float


@dataclass(frozen=True, eq=False)
class LayerSet(Artifact):
    """Every piece of every layer, the gluing order and the re-stacking check."""

    name = "layers"
    schema = 3

    width_mm: float
    height_mm: float
    pieces: tuple[Piece, ...]  # by layer, main before support, then number
    order: tuple[str, ...]  # piece ids in gluing order
    bend_groups: tuple[BendGroup, ...] = ()
    verify: dict[str, float] = field(default_factory=dict)
    unnamed: tuple[UnnamedArea, ...] = ()
    #: Lowest and highest height (layers) of the top surface on each bend area.
    bend_ranges: dict[str, tuple[float, float]] = field(default_factory=dict)
    #: Height of the re-stacked top surface above the bottom of layer 0, in layers.
    top_layers: float = 0.0
    trims: tuple[FragileFeature, ...] = ()

    def sheets(self) -> list[tuple[int, str]]:
        """(layer, role) of every layer sheet, in order."""
        return sorted({(p.layer, p.role) for p in self.pieces}, key=lambda lr: (lr[0], lr[1] != "main"))

    def on(self, layer: int, role: str) -> list[Piece]:
        return [p for p in self.pieces if p.layer == layer and p.role == role]

    def to_json(self) -> dict[str, Any]:
        return {
            "width_mm": self.width_mm,
            "height_mm": self.height_mm,
            "bend_groups": [
                {"areas": list(g.areas), "base_layer": g.base_layer, "candidates": list(g.candidates)}
                for g in self.bend_groups
            ],
            "order": list(self.order),
            "verify": self.verify,
            "unnamed": [
                {"name": u.name, "at_mm": list(u.at_mm), "area_mm2": u.area_mm2} for u in self.unnamed
            ],
            "bend_ranges": {k: list(v) for k, v in self.bend_ranges.items()},
            "top_layers": self.top_layers,
            "fragile_features": [
                {
                    "piece": t.piece,
                    "layer": t.layer,
                    "role": t.role,
                    "areas": list(t.areas),
                    "area_mm2": t.area_mm2,
                }
                for t in self.trims
            ],
            "pieces": [_piece_json(p) for p in self.pieces],
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> LayerSet:
        return cls(
            width_mm=data["width_mm"],
            height_mm=data["height_mm"],
            pieces=tuple(_piece(p) for p in data["pieces"]),
            order=tuple(data["order"]),
            bend_groups=tuple(
                BendGroup(tuple(g["areas"]), g["base_layer"], tuple(g["candidates"]))
                for g in data["bend_groups"]
            ),
            verify=data["verify"],
            unnamed=tuple(UnnamedArea(u["name"], tuple(u["at_mm"]), u["area_mm2"]) for u in data["unnamed"]),
            bend_ranges={k: (v[0], v[1]) for k, v in data["bend_ranges"].items()},
            top_layers=data["top_layers"],
            trims=tuple(
                FragileFeature(t["piece"], t["layer"], t["role"], tuple(t["areas"]), t["area_mm2"])
                for t in data["fragile_features"]
            ),
        )


# -- nesting ------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Placement:
    """Where a piece goes: mirror if asked, rotate about the origin by ``rotation_deg``, then translate.

    A point ``p`` of the piece lands at ``R @ M @ p + (dx_mm, dy_mm)`` on sheet ``sheet``, with
    ``R = [[cos a, -sin a], [sin a, cos a]]`` and ``M = diag(-1, 1)`` when ``mirrored`` (the
    identity otherwise). In the y-down sheet frame a positive angle turns the piece clockwise
    as seen on screen. A mirrored piece is cut face down: the workshop turns it over before
    gluing. See :func:`place`.
    """

    id: str
    sheet: int  # 0-based index into Nesting.sheets
    rotation_deg: float
    dx_mm: float
    dy_mm: float
    mirrored: bool = False


@dataclass(frozen=True)
class Sheet:
    """One sheet of material and the pieces on it, in placing order."""

    index: int
    width_mm: float
    height_mm: float
    placements: tuple[Placement, ...]
    utilisation: float  # piece area (holes subtracted) / sheet area
    oversized: bool  # made to measure for one piece too big for the standard sheet


@dataclass(frozen=True)
class Nesting(Artifact):
    """Pieces placed on sheets of material."""

    name = "nest"
    schema = 4

    sheets: tuple[Sheet, ...]
    utilisation: float  # all piece area / all sheet area, made-to-measure sheets included
    oversized: tuple[str, ...]  # ids of pieces that fit no standard sheet in any rotation
    gap_mm: float  # least distance between two cut paths
    margin_mm: float  # least distance between a cut path and the sheet edge
    sheet_mm: tuple[float, float] = (0.0, 0.0)  # the standard sheet asked for
    kerf_mm: float = 0.0
    cut_offset_mm: float = 0.0  # cut paths run this far outside outlines, inside holes

    def placement(self, piece_id: str) -> Placement:
        """The placement of one piece; KeyError if it has none."""
        for sheet in self.sheets:
            for p in sheet.placements:
                if p.id == piece_id:
                    return p
        raise KeyError(piece_id)

    def where(self) -> dict[str, tuple[int, float]]:
        """Piece id -> (sheet number from 1, rotation in degrees)."""
        return {pl.id: (sh.index + 1, pl.rotation_deg) for sh in self.sheets for pl in sh.placements}

    def to_json(self) -> dict[str, Any]:
        return {
            "sheet_mm": list(self.sheet_mm),
            "kerf_mm": self.kerf_mm,
            "cut_offset_mm": self.cut_offset_mm,
            "gap_mm": self.gap_mm,
            "margin_mm": self.margin_mm,
            "utilisation": round(self.utilisation, 4),
            "oversized": list(self.oversized),
            "sheets": [
                {
                    "index": sh.index,
                    "width_mm": sh.width_mm,
                    "height_mm": sh.height_mm,
                    "utilisation": round(sh.utilisation, 4),
                    "oversized": sh.oversized,
                    "placements": [
                        {
                            "id": pl.id,
                            "rotation_deg": pl.rotation_deg,
                            "dx_mm": round(pl.dx_mm, 4),
                            "dy_mm": round(pl.dy_mm, 4),
                            "mirrored": pl.mirrored,
                        }
                        for pl in sh.placements
                    ],
                }
                for sh in self.sheets
            ],
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> Nesting:
        sheets = tuple(
            Sheet(
                sh["index"],
                sh["width_mm"],
                sh["height_mm"],
                tuple(
                    Placement(
                        pl["id"], sh["index"], pl["rotation_deg"], pl["dx_mm"], pl["dy_mm"], pl["mirrored"]
                    )
                    for pl in sh["placements"]
                ),
                sh["utilisation"],
                sh["oversized"],
            )
            for sh in data["sheets"]
        )
        return cls(
            sheets,
            data["utilisation"],
            tuple(data["oversized"]),
            data["gap_mm"],
            data["margin_mm"],
            tuple(data["sheet_mm"]),
            data["kerf_mm"],
            data["cut_offset_mm"],
        )


@dataclass(frozen=True, eq=False)
class SheetDrawing:
    """One nested sheet as the laser follows it: placed paths in mm, sheet frame, in order."""

    sheet: Sheet
    cuts: tuple[tuple[np.ndarray, bool], ...]  # (n, 2) points and whether the path is closed
    engravings: tuple[np.ndarray, ...]  # (k, 2) open polylines
    cut_ids: tuple[str, ...] = ()  # the piece id of each cut
    engraving_ids: tuple[str, ...] = ()  # the piece id of each engraving


def cos_sin(deg: float) -> tuple[float, float]:
    """cos and sin of an angle: the part beyond whole quarter turns, then those turns exactly.

    Quarter turns must be exact so that a turned raster stays on the grid; rasterising and
    :func:`place` both use this split, so they agree to the last bit.
    """
    q = math.floor(deg / 90.0)
    f = math.radians(deg - 90.0 * q)
    c, s = (1.0, 0.0) if f == 0 else (math.cos(f), math.sin(f))
    for _ in range(q % 4):
        c, s = -s, c
    return c, s


def place(points: np.ndarray, placement: Placement) -> np.ndarray:
    """Points (n, 2) mm in piece coordinates -> (n, 2) mm on the placement's sheet."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    c, s = cos_sin(placement.rotation_deg)
    x, y = pts[:, 0], pts[:, 1]
    if placement.mirrored:
        x = -x
    return np.column_stack([c * x - s * y + placement.dx_mm, s * x + c * y + placement.dy_mm])
