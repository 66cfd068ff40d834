"""Writer ``layer-svgs``: one SVG per layer in painting position, for checking."""

from __future__ import annotations

from tactilemake.core.artifacts import LayerSet
from tactilemake.speclang.model import PositiveMM, StageParams
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "layer-svgs"
DOC = "one SVG per layer at true mm scale: red hairline cuts, blue engraving"
READS = (LayerSet,)
TARGETS = ("layers/",)
FORMATS = ("svg",)


class Params(StageParams):
    #: Hairline: lasers read it as a vector cut.
    cut_stroke_mm: PositiveMM = 0.01
    engrave_stroke_mm: PositiveMM = 0.2


values = identity_values


def layer_file(layer: int, role: str) -> str:
    return f"layer-{layer:02d}{'s' if role == 'support' else ''}.svg"


def run(ctx: TaskContext, params: Params, layers: LayerSet) -> None:
    from tactilemake.core.strokefont import label_strokes
    from tactilemake.io.svg import laser_document, polyline_d, ring_d

    for layer, role in layers.sheets():
        pieces = layers.on(layer, role)
        cuts, engravings = [], []
        for piece in pieces:
            # Inner cuts first: a piece cut free before its holes would shift on the bed.
            cuts += [polyline_d(s) for s in piece.slits]
            cuts += [ring_d(h) for h in piece.holes]
            cuts.append(ring_d(piece.outer))
            engravings += [polyline_d(s) for s in label_strokes(piece.label)]
        what = "layer" if role == "main" else "support layer"
        svg = laser_document(
            width_mm=layers.width_mm,
            height_mm=layers.height_mm,
            title=f"{ctx.values['title']}: {what} {layer}",
            metadata={**ctx.metadata(), "layer": str(layer), "role": role, "pieces": str(len(pieces))},
            cuts=cuts,
            engravings=engravings,
            cut_stroke_mm=params.cut_stroke_mm,
            engrave_stroke_mm=params.engrave_stroke_mm,
        )
        ctx.write_text(f"layers/{layer_file(layer, role)}", svg)
