"""The I/O edge of each stage: read its inputs, call the pure stage, write its outputs.

Each function takes a Job and returns None; errors are raised and turned into task
failures by :func:`tactilemake.build.plan.run_job`.
"""

from __future__ import annotations

from pathlib import Path

from tactilemake.build.job import Job, file_digest
from tactilemake.io.atomic import read_json, read_npy, write_bytes, write_json, write_npy, write_text

# -- areas --------------------------------------------------------------------------------------------


def areas(job: Job) -> None:
    import numpy as np

    from tactilemake.io.edges import read_edges
    from tactilemake.stages.areas import label_areas

    v = job.values
    path = Path(job.files[0])
    drawing = read_edges(path, v["edges"], width_mm=v["width_mm"], pixel_mm=v["pixel_mm"])
    scale, x0, y0 = drawing.to_pixels
    seeds = {
        name: (int(np.floor((y - y0) * scale)), int(np.floor((x - x0) * scale)))
        for name, (x, y) in v["seeds"].items()
    }
    px_mm2 = drawing.pixel_mm**2
    result = label_areas(
        drawing.border, seeds, merge_below_px=int(np.ceil(job.params["merge_below_mm2"] / px_mm2))
    )
    labels = result.labels
    dtype = np.uint16 if labels.max() < 2**16 else np.int32
    key = job.key(file_digests=[file_digest(path)])
    rows, cols = labels.shape
    counts = np.bincount(labels.ravel(), minlength=len(result.names) + len(result.unnamed) + 1)
    write_npy(job.out_dir / "labels.npy", labels.astype(dtype))
    write_json(
        job.out_dir / "areas.json",
        {
            "key": key,
            "pixel_mm": drawing.pixel_mm,
            "shape": [rows, cols],
            "width_mm": cols * drawing.pixel_mm,
            "height_mm": rows * drawing.pixel_mm,
            "names": list(result.names),
            "area_mm2": {n: round(float(counts[i + 1]) * px_mm2, 2) for i, n in enumerate(result.names)},
            "unnamed": [
                {
                    "label": lab,
                    "x_mm": round((c + 0.5) * drawing.pixel_mm, 2),
                    "y_mm": round((r + 0.5) * drawing.pixel_mm, 2),
                    "area_mm2": round(float(counts[lab]) * px_mm2, 2),
                }
                for lab, r, c in result.unnamed
            ],
        },
    )


# -- heights ------------------------------------------------------------------------------------------


def heights(job: Job) -> None:
    from tactilemake.spec.relations import parse_relation
    from tactilemake.stages.heights import solve_heights

    v = job.values
    relations = [r for text in v["relations"] for r in parse_relation(text)]
    solved = solve_heights(list(v["floors"]), relations, floors=v["floors"])
    write_json(job.out_dir / "heights.json", {"key": job.key(), "heights": solved})


def _height_table(areas_meta: dict, solved: dict[str, int]):
    """Height per label: named areas from the solve, unnamed areas on layer 0."""
    import numpy as np

    table = np.zeros(len(areas_meta["names"]) + len(areas_meta["unnamed"]) + 1, dtype=np.int32)
    for i, name in enumerate(areas_meta["names"]):
        table[i + 1] = solved[name]
    return table


# -- layers -------------------------------------------------------------------------------------------


def _ring(ring) -> list[list[float]]:
    return [[round(float(x), 3), round(float(y), 3)] for x, y in ring]


def layers(job: Job) -> None:
    from tactilemake.stages.layers import extract_layers

    meta = read_json(job.input_dir("areas") / "areas.json")
    solved = read_json(job.input_dir("heights") / "heights.json")
    labels = read_npy(job.input_dir("areas") / "labels.npy")
    table = _height_table(meta, solved["heights"])
    result = extract_layers(
        labels,
        table,
        pixel_mm=meta["pixel_mm"],
        simplify_mm=job.params["simplify_mm"],
        label_mm=job.params["label_mm"],
    )
    names = ["(border)", *meta["names"], *[f"unnamed-{u['label']}" for u in meta["unnamed"]]]
    write_json(
        job.out_dir / "layers.json",
        {
            "key": job.key([meta["key"], solved["key"]]),
            "width_mm": meta["width_mm"],
            "height_mm": meta["height_mm"],
            "layers": [
                {
                    "layer": layer.index,
                    "pieces": [
                        {
                            "piece": p.number,
                            "areas": [names[a] for a in p.areas],
                            "area_mm2": round(p.area_mm2, 2),
                            "label": None
                            if p.label_xy is None
                            else {
                                "text": f"{layer.index}.{p.number}",
                                "x_mm": round(float(p.label_xy[0]), 3),
                                "y_mm": round(float(p.label_xy[1]), 3),
                                "height_mm": round(p.label_mm, 2),
                            },
                            "outer": _ring(p.outer),
                            "holes": [_ring(h) for h in p.holes],
                        }
                        for p in layer.pieces
                    ],
                }
                for layer in result
            ],
        },
    )


# -- writers ------------------------------------------------------------------------------------------


def layer_file(index: int) -> str:
    return f"layer-{index:02d}.svg"


def layer_svgs(job: Job) -> None:
    import numpy as np

    from tactilemake.io.strokefont import text_strokes
    from tactilemake.io.svg import document, polyline_d, ring_d

    data = read_json(job.input_dir("layers") / "layers.json")
    key = job.key([data["key"]])
    folder = job.out_dir / "layers"
    wanted = set()
    title = job.values["title"]
    for layer in data["layers"]:
        cuts, engravings = [], []
        for piece in layer["pieces"]:
            # Inner cuts first: a piece cut free before its holes would shift on the bed.
            cuts += [ring_d(np.asarray(h)) for h in piece["holes"]]
            cuts.append(ring_d(np.asarray(piece["outer"])))
            label = piece["label"]
            if label:
                for stroke in text_strokes(label["text"], (label["x_mm"], label["y_mm"]), label["height_mm"]):
                    engravings.append(polyline_d(stroke))
        name = layer_file(layer["layer"])
        wanted.add(name)
        svg = document(
            width_mm=data["width_mm"],
            height_mm=data["height_mm"],
            title=f"{title}: layer {layer['layer']}",
            metadata={**job.metadata(key), "layer": str(layer["layer"]), "pieces": str(len(layer["pieces"]))},
            cuts=cuts,
            engravings=engravings,
            cut_stroke_mm=job.params["cut_stroke_mm"],
            engrave_stroke_mm=job.params["engrave_stroke_mm"],
        )
        write_text(folder / name, svg)
    for stale in folder.glob("layer-*.svg"):
        if stale.name not in wanted:
            stale.unlink()


def preview(job: Job) -> None:
    import numpy as np
    from PIL import Image

    from tactilemake.io.png import png_bytes

    meta = read_json(job.input_dir("areas") / "areas.json")
    solved = read_json(job.input_dir("heights") / "heights.json")
    labels = read_npy(job.input_dir("areas") / "labels.npy")
    table = _height_table(meta, solved["heights"])
    top = max(int(table.max()), 1)
    # Layer 0 dark grey, the top layer white: lighter is nearer, as in Reichinger's Fig. 1c.
    greys = (40 + np.round(215 * table / top)).astype(np.uint8)
    image = greys[labels]
    longest = max(image.shape)
    if longest > job.params["preview_px"]:
        f = job.params["preview_px"] / longest
        size = (max(1, round(image.shape[1] * f)), max(1, round(image.shape[0] * f)))
        image = np.asarray(Image.fromarray(image).resize(size, Image.Resampling.NEAREST))
    key = job.key([meta["key"], solved["key"]])
    write_bytes(
        job.out_dir / "preview.png",
        png_bytes(
            image,
            {
                "Title": f"{job.spec} height map",
                "Software": "tactilemake",
                **{f"tactilemake:{k}": v for k, v in job.metadata(key).items()},
            },
        ),
    )


def manifest(job: Job) -> None:
    data = read_json(job.input_dir("layers") / "layers.json")
    solved = read_json(job.input_dir("heights") / "heights.json")["heights"]
    p = job.params
    sheet = [p["sheet_width_mm"], p["sheet_height_mm"]]
    size = [data["width_mm"], data["height_mm"]]
    fits = (size[0] <= sheet[0] and size[1] <= sheet[1]) or (size[1] <= sheet[0] and size[0] <= sheet[1])
    layers_out = []
    for layer in data["layers"]:
        names = sorted({a for piece in layer["pieces"] for a in piece["areas"]})
        layers_out.append(
            {
                "layer": layer["layer"],
                "file": f"layers/{layer_file(layer['layer'])}",
                "top_mm": round((layer["layer"] + 1) * p["layer_mm"], 3),
                "pieces": len(layer["pieces"]),
                "unlabelled_pieces": sum(1 for piece in layer["pieces"] if not piece["label"]),
                "areas": names,
            }
        )
    v = job.values
    write_json(
        job.out_dir / "manifest.json",
        {
            "spec": job.spec,
            "title": v["title"],
            "artist": v["artist"],
            "year": v["year"],
            "kind": "layered-depth-diagram",
            "generator": job.metadata("")["generator"],
            "inputs_sha256": job.key([data["key"]]),
            "size_mm": size,
            "layer_mm": p["layer_mm"],
            "total_height_mm": round(len(data["layers"]) * p["layer_mm"], 3),
            "sheet_mm": sheet,
            "fits_one_sheet_per_layer": fits,
            "sheets": len(data["layers"]) if fits else None,
            "pieces": sum(item["pieces"] for item in layers_out),
            "heights": solved,
            "layers": layers_out,
        },
    )
