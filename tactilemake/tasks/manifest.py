"""Writer ``manifest``: manifest.json, what the diagram holds and where each piece went."""

from __future__ import annotations

import json
from typing import Annotated

from tactilemake import __version__
from tactilemake.core.artifacts import Heights, LayerSet, Nesting
from tactilemake.speclang.model import PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext, identity_values
from tactilemake.tasks.layer_svgs import layer_file

NAME = "manifest"
DOC = "manifest.json: layers, areas per layer, pieces, sheet size"
READS = (LayerSet, Heights, Nesting)
TARGETS = ("manifest.json",)
FORMATS = ("json",)


class Params(StageParams):
    #: Sheet thickness = height of one layer.
    layer_mm: Annotated[PositiveMM, at_most(50.0)] = 1.0


values = identity_values

#: What each figure of the layers' self-check measures, written beside them.
VERIFY_NOTES = {
    "flat_max_error_layers": (
        "largest difference between the re-stacked layers and the solved height on flat areas (must be 0)"
    ),
    "bend_max_error_layers": (
        "largest difference between the top of the re-stacked bent sheets and the interpolated "
        "bend surface (at most 1)"
    ),
    "max_gap_layers": (
        "thickest air gap under a bent sheet, between it and the pieces it rests on "
        "(under 1 layer: the wedge under a ramp)"
    ),
    "max_overlap_layers": "deepest a bent sheet would have to pass into a piece under it (0 up to rounding)",
    "max_stretch_layers": (
        "largest height difference across a black border that a piece keeps joined, which the "
        "sheet would have to stretch to take (must be 0)"
    ),
}


def run(ctx: TaskContext, params: Params, layers: LayerSet, heights: Heights, nesting: Nesting) -> None:
    where = nesting.where()
    layers_out = []
    for layer, role in layers.sheets():
        pieces = layers.on(layer, role)
        layers_out.append(
            {
                "layer": layer,
                "role": role,
                "file": f"layers/{layer_file(layer, role)}",
                "top_mm": round((layer + 1) * params.layer_mm, 3),
                "pieces": len(pieces),
                "bent_pieces": [q.id for q in pieces if q.bent],
                "unlabelled_pieces": [q.id for q in pieces if not q.label],
                "on_sheets": sorted({where[q.id][0] for q in pieces}),
                "areas": sorted({a for q in pieces for a in q.areas}),
            }
        )
    v = ctx.values
    saved = layers.to_json()
    manifest = {
        "spec": ctx.job.spec,
        "title": v["title"],
        "artist": v["artist"],
        "year": v["year"],
        "kind": ctx.job.kind,
        "generator": f"tactilemake {__version__}",
        "inputs_sha256": ctx.key,
        "size_mm": [layers.width_mm, layers.height_mm],
        "layer_mm": params.layer_mm,
        # The re-stacked top surface: supports and raised bent sheets included.
        "total_height_mm": round(layers.top_layers * params.layer_mm, 3),
        "pieces": len(layers.pieces),
        "sheet_mm": list(nesting.sheet_mm),
        "sheets": len(nesting.sheets),
        # File stems: the recipe decides which of .svg and .dxf the sheets stage writes.
        "sheet_files": [f"sheets/sheet-{sh.index + 1:02d}" for sh in nesting.sheets],
        "material_utilisation": round(nesting.utilisation, 4),
        "sheet_utilisation": [round(sh.utilisation, 4) for sh in nesting.sheets],
        "oversized_pieces": list(nesting.oversized),
        "piece_sheets": {pid: {"sheet": sheet, "rotation_deg": rot} for pid, (sheet, rot) in where.items()},
        # Flat areas: their layer. Bend areas: the lowest and highest height their surface reaches.
        "heights": {k: list(layers.bend_ranges.get(k, ())) or h for k, h in heights.heights.items()},
        "bend_groups": saved["bend_groups"],
        "unnamed_areas": saved["unnamed"],
        # Parts of pieces narrower than min_feature_mm, cut off where the sheet would break.
        "fragile_features": saved["fragile_features"],
        "verify": layers.verify,
        "verify_notes": VERIFY_NOTES,
        "gluing_order": list(layers.order),
        "layers": layers_out,
    }
    ctx.write_text("manifest.json", json.dumps(manifest, indent=1, ensure_ascii=False) + "\n")
