"""The I/O edge of each stage: read its inputs, call the pure stage, write its outputs.

Each function takes a Job and returns None or a list of ``(kind, text)`` remarks ("warning"
or "note") for the build to print; errors are raised and turned into task failures by
:func:`tactilemake.build.plan.run_job`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from tactilemake.build.job import Job, file_digest
from tactilemake.errors import InputError, StageError
from tactilemake.io.atomic import read_json, read_npy, write_bytes, write_json, write_npy, write_text


class AreaTable:
    """What the areas stage found, as read back by later stages."""

    def __init__(self, folder: Path):
        self.meta: dict[str, Any] = read_json(folder / "areas.json")
        self.folder = folder
        self.names: list[str] = [a["name"] for a in self.meta["labels"]]  # label k -> names[k - 1]

    @property
    def key(self) -> str:
        return self.meta["key"]

    @property
    def pixel_mm(self) -> float:
        return self.meta["pixel_mm"]

    def labels(self):
        return read_npy(self.folder / "labels.npy")

    def cut(self):
        """(H, W) bool: black border pixels."""
        import numpy as np

        rows, cols = self.meta["shape"]
        return (
            np.unpackbits(read_npy(self.folder / "cut.npy"), count=rows * cols)
            .reshape(rows, cols)
            .astype(bool)
        )

    def arrays(self):
        """(is_bend, group) per label, index 0 unused."""
        import numpy as np

        is_bend = np.array([False] + [a["bend"] for a in self.meta["labels"]], dtype=bool)
        group = np.array([0] + [a["group"] for a in self.meta["labels"]], dtype=np.int32)
        return is_bend, group

    def height_table(self, solved: dict[str, int]):
        """Height per label: named areas from the solve, unnamed ones on 0 (or offset 0)."""
        import numpy as np

        return np.array([0] + [solved.get(n, 0) for n in self.names], dtype=np.int32)


# -- areas --------------------------------------------------------------------------------------------


def areas(job: Job) -> list[tuple[str, str]]:
    import numpy as np

    from tactilemake.io.edges import read_edges
    from tactilemake.stages.areas import label_areas

    v = job.values
    path = Path(job.files[0])
    drawing = read_edges(path, v["edges"], width_mm=v["width_mm"], pixel_mm=v["pixel_mm"])
    scale, x0, y0 = drawing.to_pixels
    seeds = {name: drawing.seed_pixel(x, y) for name, (x, y) in v["seeds"].items()}
    px_mm2 = drawing.pixel_mm**2
    result = label_areas(
        drawing.state,
        seeds,
        merge_below_px=int(np.ceil(job.params["merge_below_mm2"] / px_mm2)),
        bend_names=v["bends"],
    )
    labels = result.labels
    n = len(result.names) + len(result.unnamed)
    rows, cols = labels.shape
    counts = np.bincount(labels.ravel(), minlength=n + 1)
    where = {lab: (r, c) for lab, r, c in result.unnamed}
    table = []
    for k in range(1, n + 1):
        entry: dict[str, Any] = {
            "name": result.names[k - 1] if k <= len(result.names) else f"unnamed-{k}",
            "bend": bool(result.bend[k]),
            "group": int(result.group[k]),
            "area_mm2": round(float(counts[k]) * px_mm2, 2),
        }
        if k in where:
            r, c = where[k]
            entry["at_mm"] = [round((c + 0.5) * drawing.pixel_mm, 2), round((r + 0.5) * drawing.pixel_mm, 2)]
        table.append(entry)
    write_npy(job.out_dir / "labels.npy", labels.astype(np.uint16 if n < 2**16 else np.int32))
    write_npy(job.out_dir / "cut.npy", np.packbits(result.cut.ravel()))
    write_json(
        job.out_dir / "areas.json",
        {
            "key": job.key(file_digests=[file_digest(path)]),
            "pixel_mm": drawing.pixel_mm,
            "shape": [rows, cols],
            "width_mm": cols * drawing.pixel_mm,
            "height_mm": rows * drawing.pixel_mm,
            "labels": table,
        },
    )
    if not result.unnamed:
        return []
    # Seeds in the drawing's own units, ready to paste into the spec.
    seeds = [f"[{(c + 0.5) / scale + x0:.0f}, {(r + 0.5) / scale + y0:.0f}]" for _, r, c in result.unnamed]
    more = f" and {len(seeds) - 5} more" if len(seeds) > 5 else ""
    return [
        (
            "warning",
            f"{len(seeds)} unnamed area{'s' * (len(seeds) > 1)} larger than merge_below_mm2 "
            f"{'sit' if len(seeds) > 1 else 'sits'} on layer 0, with seeds at {', '.join(seeds[:5])}{more}; "
            "name them in 'areas' or close their borders (manifest.json lists them all)",
        )
    ]


# -- heights ------------------------------------------------------------------------------------------


def heights(job: Job) -> None:
    from tactilemake.spec.relations import parse_relation
    from tactilemake.stages.heights import bend_problems, solve_heights

    table = AreaTable(job.input_dir("areas"))
    group_of = {a["name"]: a["group"] if a["bend"] else 0 for a in table.meta["labels"]}
    v = job.values
    problems = bend_problems(v["relations"], v["floors"], group_of)
    if problems:
        raise InputError(*problems[0])
    relations = [rel for _, text in v["relations"] for rel in parse_relation(text)]
    floors = {n: f for n, f in v["floors"].items() if not group_of[n]}
    solved = solve_heights(list(v["floors"]), relations, floors=floors)
    write_json(job.out_dir / "heights.json", {"key": job.key([table.key]), "heights": solved})


# -- relief -------------------------------------------------------------------------------------------


def relief(job: Job) -> None:
    import numpy as np

    from tactilemake.stages.bends import MIN_CONTACT_MM, BendSetting, interpolate_bends

    table = AreaTable(job.input_dir("areas"))
    solved = read_json(job.input_dir("heights") / "heights.json")
    is_bend, group = table.arrays()
    # Settings may be given on any area of a bend; where given twice they must agree.
    chosen: dict[int, dict[str, tuple[Any, str]]] = {}
    for name, bend in job.values["bends"].items():
        k = table.names.index(name) + 1
        if not is_bend[k]:
            continue
        mine = chosen.setdefault(int(group[k]), {})
        for key in ("t", "planar"):
            if bend[key] is None:
                continue
            if key in mine and mine[key][0] != bend[key]:
                raise InputError(
                    f"areas.{name}",
                    f"bend {key} {bend[key]!r} of {name!r} differs from "
                    f"{mine[key][0]!r} given on {mine[key][1]!r}, which lies in the same bend",
                )
            mine[key] = (bend[key], name)
    settings = {
        g: BendSetting(
            t=float(v["t"][0]) if "t" in v else 1.0, planar=bool(v["planar"][0]) if "planar" in v else False
        )
        for g, v in chosen.items()
    }
    heights = table.height_table(solved["heights"])
    surface = interpolate_bends(
        table.labels(),
        heights,
        is_bend,
        group,
        settings=settings,
        cut=table.cut(),
        # Named areas only: an error about an unnamed bend points at the edge drawing.
        names=[a["name"] for a in table.meta["labels"] if "at_mm" not in a],
        min_contact_px=int(np.ceil(MIN_CONTACT_MM / table.pixel_mm)),
    )
    write_npy(job.out_dir / "relief.npy", surface)
    write_json(
        job.out_dir / "relief.json",
        {"key": job.key([table.key, solved["key"]]), "max_height": float(surface.max())},
    )


# -- layers -------------------------------------------------------------------------------------------


def _ring(ring) -> list[list[float]]:
    return [[round(float(x), 3), round(float(y), 3)] for x, y in ring]


#: Pieces smaller than this (mm2) are hard to pick up, glue and tell apart.
SMALL_PIECE_MM2 = 10.0


def _ids(ids: list[str], most: int = 8) -> str:
    return ", ".join(ids[:most]) + (f" and {len(ids) - most} more" if len(ids) > most else "")


def layers(job: Job) -> list[tuple[str, str]]:
    import numpy as np

    from tactilemake.stages.assembly import EPS, plan_assembly
    from tactilemake.stages.layers import extract_layers

    table = AreaTable(job.input_dir("areas"))
    solved = read_json(job.input_dir("heights") / "heights.json")
    rel_meta = read_json(job.input_dir("relief") / "relief.json")
    surface = read_npy(job.input_dir("relief") / "relief.npy")
    labels = table.labels()
    is_bend, group = table.arrays()
    heights = table.height_table(solved["heights"])
    result = extract_layers(
        labels,
        surface,
        heights,
        is_bend=is_bend,
        group=group,
        cut=table.cut(),
        pixel_mm=table.pixel_mm,
        simplify_mm=job.params["simplify_mm"],
        label_mm=job.params["label_mm"],
        names=table.names,
    )
    assembly = plan_assembly(result.pieces, result.stacks)
    # Built-in verification: the stacked layers must give back the solved relief.
    err = np.abs(result.top - (surface + 1))
    bend_px = is_bend[labels]
    flat_err = float(err[~bend_px].max()) if (~bend_px).any() else 0.0
    bend_err = float(err[bend_px].max()) if bend_px.any() else 0.0
    if flat_err > 0 or bend_err > 1 or assembly.max_overlap > EPS or assembly.max_gap >= 1:
        raise StageError(
            job.task,
            f"re-stacking the layers does not reproduce the relief (flat error "
            f"{flat_err}, bend error {bend_err:.3f}, overlap {assembly.max_overlap:.3f}, "
            f"gap {assembly.max_gap:.3f} layers); this is a bug, please report it",
        )
    names = ["(border)", *table.names]
    groups = [
        {"areas": [names[k] for k in g.labels], "base_layer": g.base, "candidates": list(g.candidates)}
        for g in result.groups
    ]
    write_json(
        job.out_dir / "layers.json",
        {
            "key": job.key([table.key, solved["key"], rel_meta["key"]]),
            "width_mm": table.meta["width_mm"],
            "height_mm": table.meta["height_mm"],
            "bend_groups": groups,
            "order": list(assembly.order),
            "verify": {
                "flat_max_error_layers": flat_err,
                "bend_max_error_layers": round(bend_err, 6),
                "max_gap_layers": round(assembly.max_gap, 4),
                "max_overlap_layers": round(assembly.max_overlap, 6),
            },
            "unnamed": [
                {"name": a["name"], "at_mm": a["at_mm"], "area_mm2": a["area_mm2"]}
                for a in table.meta["labels"]
                if "at_mm" in a
            ],
            "pieces": [
                {
                    "id": p.id,
                    "layer": p.layer,
                    "role": p.role,
                    "bent": p.bent,
                    "local_layers": [round(p.local_range[0], 3), round(p.local_range[1], 3)],
                    "supports": list(assembly.supports.get(p.id, ())),
                    "areas": [names[a] for a in p.areas],
                    "area_mm2": round(p.area_mm2, 2),
                    "label": None
                    if p.label_xy is None
                    else {
                        "text": p.id,
                        "x_mm": round(float(p.label_xy[0]), 3),
                        "y_mm": round(float(p.label_xy[1]), 3),
                        "height_mm": round(p.label_mm, 2),
                    },
                    "outer": _ring(p.outer),
                    "holes": [_ring(h) for h in p.holes],
                    "slits": [_ring(s) for s in p.slits],
                }
                for p in result.pieces
            ],
        },
    )
    notes = []
    small = [p.id for p in result.pieces if p.area_mm2 < SMALL_PIECE_MM2]
    if small:
        notes.append(
            (
                "warning",
                f"{len(small)} piece{'s' * (len(small) > 1)} smaller than "
                f"{SMALL_PIECE_MM2:g} mm2, hard to handle: {_ids(small)}; merge or enlarge their areas",
            )
        )
    bare = [p.id for p in result.pieces if p.label_xy is None]
    if bare:
        notes.append(
            (
                "note",
                f"{len(bare)} of {len(result.pieces)} pieces get no engraved number, because no "
                f"layer above would hide it from the visitor's fingers: {_ids(bare)}; the assembly "
                "guide shows where each goes",
            )
        )
    return notes


def prune(folder: Path, wanted: set[str]) -> None:
    """Delete what an earlier build left in a writer's own folder: fewer layers or sheets now
    must not leave old files that someone could cut."""
    for path in folder.iterdir():
        if path.name not in wanted and path.is_file():
            path.unlink()


def read_pieces(folder: Path) -> dict[str, Any]:
    return read_json(folder / "layers.json")


def sheet_names(pieces: list[dict]) -> list[tuple[int, str]]:
    """(layer, role) of every layer sheet, in order."""
    return sorted({(p["layer"], p["role"]) for p in pieces}, key=lambda lr: (lr[0], lr[1] != "main"))


def layer_file(layer: int, role: str) -> str:
    return f"layer-{layer:02d}{'s' if role == 'support' else ''}.svg"


def engraving(piece: dict) -> list[list[tuple[float, float]]]:
    from tactilemake.io.strokefont import text_strokes

    label = piece["label"]
    if not label:
        return []
    return text_strokes(label["text"], (label["x_mm"], label["y_mm"]), label["height_mm"])


# -- writers ------------------------------------------------------------------------------------------


def layer_svgs(job: Job) -> None:
    import numpy as np

    from tactilemake.io.svg import document, polyline_d, ring_d

    data = read_pieces(job.input_dir("layers"))
    key = job.key([data["key"]])
    folder = job.out_dir / "layers"
    wanted = set()
    for layer, role in sheet_names(data["pieces"]):
        pieces = [p for p in data["pieces"] if p["layer"] == layer and p["role"] == role]
        cuts, engravings = [], []
        for piece in pieces:
            # Inner cuts first: a piece cut free before its holes would shift on the bed.
            cuts += [polyline_d(s) for s in piece["slits"]]
            cuts += [ring_d(np.asarray(h)) for h in piece["holes"]]
            cuts.append(ring_d(np.asarray(piece["outer"])))
            engravings += [polyline_d(s) for s in engraving(piece)]
        name = layer_file(layer, role)
        wanted.add(name)
        what = "layer" if role == "main" else "support layer"
        svg = document(
            width_mm=data["width_mm"],
            height_mm=data["height_mm"],
            title=f"{job.values['title']}: {what} {layer}",
            metadata={**job.metadata(key), "layer": str(layer), "role": role, "pieces": str(len(pieces))},
            cuts=cuts,
            engravings=engravings,
            cut_stroke_mm=job.params["cut_stroke_mm"],
            engrave_stroke_mm=job.params["engrave_stroke_mm"],
        )
        write_text(folder / name, svg)
    prune(folder, wanted)


def preview(job: Job) -> None:
    import numpy as np
    from PIL import Image

    from tactilemake.io.png import png_bytes

    meta = read_json(job.input_dir("relief") / "relief.json")
    surface = read_npy(job.input_dir("relief") / "relief.npy")
    top = max(float(surface.max()), 1.0)
    # Layer 0 dark grey, the top layer white: lighter is nearer, as in Reichinger's Fig. 1c.
    image = (40 + np.round(215 * surface / top)).astype(np.uint8)
    longest = max(image.shape)
    if longest > job.params["preview_px"]:
        f = job.params["preview_px"] / longest
        size = (max(1, round(image.shape[1] * f)), max(1, round(image.shape[0] * f)))
        image = np.asarray(Image.fromarray(image).resize(size, Image.Resampling.NEAREST))
    key = job.key([meta["key"]])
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
    data = read_pieces(job.input_dir("layers"))
    solved = read_json(job.input_dir("heights") / "heights.json")["heights"]
    nested, _ = read_nesting(job.input_dir("nest"))
    where = {pid: (sh["index"] + 1, rot) for sh in nested["sheets"] for pid, rot, _, _ in sh["placements"]}
    p = job.params
    layers_out = []
    for layer, role in sheet_names(data["pieces"]):
        pieces = [q for q in data["pieces"] if q["layer"] == layer and q["role"] == role]
        layers_out.append(
            {
                "layer": layer,
                "role": role,
                "file": f"layers/{layer_file(layer, role)}",
                "top_mm": round((layer + 1) * p["layer_mm"], 3),
                "pieces": len(pieces),
                "bent_pieces": [q["id"] for q in pieces if q["bent"]],
                "unlabelled_pieces": [q["id"] for q in pieces if not q["label"]],
                "on_sheets": sorted({where[q["id"]][0] for q in pieces}),
                "areas": sorted({a for q in pieces for a in q["areas"]}),
            }
        )
    v = job.values
    levels = {q["layer"] for q in data["pieces"]}
    write_json(
        job.out_dir / "manifest.json",
        {
            "spec": job.spec,
            "title": v["title"],
            "artist": v["artist"],
            "year": v["year"],
            "kind": job.kind,
            "generator": job.metadata("")["generator"],
            "inputs_sha256": job.key([data["key"], nested["key"]]),
            "size_mm": [data["width_mm"], data["height_mm"]],
            "layer_mm": p["layer_mm"],
            "total_height_mm": round(len(levels) * p["layer_mm"], 3),
            "pieces": len(data["pieces"]),
            "sheet_mm": nested["sheet_mm"],
            "sheets": len(nested["sheets"]),
            # File stems: the recipe decides which of .svg and .dxf the sheets stage writes.
            "sheet_files": [f"sheets/sheet-{sh['index'] + 1:02d}" for sh in nested["sheets"]],
            "material_utilisation": nested["utilisation"],
            "sheet_utilisation": [sh["utilisation"] for sh in nested["sheets"]],
            "oversized_pieces": nested["oversized"],
            "piece_sheets": {
                pid: {"sheet": sheet, "rotation_deg": rot} for pid, (sheet, rot) in where.items()
            },
            "heights": solved,
            "bend_groups": data["bend_groups"],
            "unnamed_areas": data["unnamed"],
            "verify": data["verify"],
            "gluing_order": data["order"],
            "layers": layers_out,
        },
    )


def guide(job: Job) -> None:
    """Assembly guide: one page per layer, SVG and one PDF of all pages."""
    import numpy as np

    from tactilemake.io.guide import GuidePiece, guide_page_svg, guide_pdf

    data = read_pieces(job.input_dir("layers"))
    key = job.key([data["key"]])
    by_id = {p["id"]: p for p in data["pieces"]}
    position = {pid: i for i, pid in enumerate(data["order"])}

    def page_of(p: dict) -> int:
        # A bent sheet goes on the page where its last support is glued.
        return max([p["layer"], *(by_id[s]["layer"] for s in p["supports"])])

    def piece(p: dict) -> GuidePiece:
        label = p["label"]
        return GuidePiece(
            id=p["id"],
            outer=np.asarray(p["outer"]),
            holes=tuple(np.asarray(h) for h in p["holes"]),
            role=p["role"],
            bent=p["bent"],
            supports=tuple(p["supports"]),
            label_xy=(label["x_mm"], label["y_mm"]) if label else None,
        )

    pages = {}
    for p in data["pieces"]:
        pages.setdefault(page_of(p), []).append(p)
    folder = job.out_dir / "guide"
    svgs, wanted = [], set()
    for level in sorted(pages):
        here = sorted(pages[level], key=lambda p: position[p["id"]])
        below = [piece(p) for p in data["pieces"] if p["role"] == "main" and page_of(p) == level - 1]
        svg = guide_page_svg(
            title=job.values["title"],
            layer=level,
            width_mm=data["width_mm"],
            height_mm=data["height_mm"],
            below=below,
            pieces=[piece(p) for p in here],
            order=[p["id"] for p in here],
            page_mm=(job.params["page_width_mm"], job.params["page_height_mm"]),
            metadata={**job.metadata(key), "layer": str(level)},
        )
        name = f"layer-{level:02d}.svg"
        write_text(folder / name, svg)
        wanted.add(name)
        svgs.append(svg)
    prune(folder, wanted)
    subject = f"spec {job.spec}, inputs-sha256 {key}"
    write_bytes(
        job.out_dir / "guide.pdf",
        guide_pdf(svgs, title=f"{job.values['title']}: assembly guide", subject=subject),
    )


# -- nesting and sheets -------------------------------------------------------------------------------


def _nest_pieces(data: dict) -> list:
    import numpy as np

    from tactilemake.stages.nesting import NestPiece

    return [
        NestPiece(p["id"], np.asarray(p["outer"]), tuple(np.asarray(h) for h in p["holes"]))
        for p in data["pieces"]
    ]


def nest(job: Job) -> list[tuple[str, str]]:
    from tactilemake.stages.nesting import nest_pieces

    data = read_pieces(job.input_dir("layers"))
    p = job.params
    rotations = (0, 90, 180, 270) if p["rotate"] else (0,)
    result = nest_pieces(
        _nest_pieces(data),
        sheet_width_mm=p["sheet_width_mm"],
        sheet_height_mm=p["sheet_height_mm"],
        gap_mm=p["kerf_mm"] + p["spacing_mm"],
        margin_mm=p["margin_mm"],
        rotations=rotations,
        resolution_mm=p["resolution_mm"],
    )
    write_json(
        job.out_dir / "nest.json",
        {
            "key": job.key([data["key"]]),
            "sheet_mm": [p["sheet_width_mm"], p["sheet_height_mm"]],
            "gap_mm": result.gap_mm,
            "margin_mm": result.margin_mm,
            "utilisation": round(result.utilisation, 4),
            "oversized": list(result.oversized),
            "sheets": [
                {
                    "index": sh.index,
                    "width_mm": sh.width_mm,
                    "height_mm": sh.height_mm,
                    "utilisation": round(sh.utilisation, 4),
                    "oversized": sh.oversized,
                    "placements": [
                        [pl.id, pl.rotation_deg, round(pl.dx_mm, 4), round(pl.dy_mm, 4)]
                        for pl in sh.placements
                    ],
                }
                for sh in result.sheets
            ],
        },
    )
    if not result.oversized:
        return []
    return [
        (
            "warning",
            f"{_ids(list(result.oversized))} fit{'s' * (len(result.oversized) == 1)} no "
            f"{p['sheet_width_mm']:g} x {p['sheet_height_mm']:g} mm sheet and got a sheet of "
            "its own; cut them from larger stock or split their areas",
        )
    ]


def read_nesting(folder: Path):
    from tactilemake.stages.nesting import Nesting, Placement, Sheet

    data = read_json(folder / "nest.json")
    sheets = tuple(
        Sheet(
            sh["index"],
            sh["width_mm"],
            sh["height_mm"],
            tuple(Placement(pid, sh["index"], rot, dx, dy) for pid, rot, dx, dy in sh["placements"]),
            sh["utilisation"],
            sh["oversized"],
        )
        for sh in data["sheets"]
    )
    return data, Nesting(
        sheets, data["utilisation"], tuple(data["oversized"]), data["gap_mm"], data["margin_mm"]
    )


def sheets(job: Job) -> None:
    """Nested cut sheets: one SVG and/or one DXF per sheet."""
    import numpy as np

    from tactilemake.io.sheets import sheet_dxf, sheet_svg

    data = read_pieces(job.input_dir("layers"))
    meta, nesting = read_nesting(job.input_dir("nest"))
    key = job.key([data["key"], meta["key"]])
    pieces = _nest_pieces(data)
    engravings = {p["id"]: [np.asarray(s) for s in engraving(p)] for p in data["pieces"] if p["label"]}
    slits = {p["id"]: [np.asarray(s) for s in p["slits"]] for p in data["pieces"] if p["slits"]}
    formats = job.format.split("+")
    folder = job.out_dir / "sheets"
    wanted = set()
    for sheet in nesting.sheets:
        stem = f"sheet-{sheet.index + 1:02d}"
        if "svg" in formats:
            svg = sheet_svg(
                pieces,
                nesting,
                sheet.index,
                engravings=engravings,
                slits=slits,
                title=f"{job.values['title']}: sheet {sheet.index + 1} of {len(nesting.sheets)}",
                metadata=job.metadata(key),
                cut_stroke_mm=job.params["cut_stroke_mm"],
                engrave_stroke_mm=job.params["engrave_stroke_mm"],
            )
            write_text(folder / f"{stem}.svg", svg)
            wanted.add(f"{stem}.svg")
        if "dxf" in formats:
            write_bytes(
                folder / f"{stem}.dxf",
                sheet_dxf(
                    pieces,
                    nesting,
                    sheet.index,
                    engravings=engravings,
                    slits=slits,
                    metadata=job.metadata(key),
                ),
            )
            wanted.add(f"{stem}.dxf")
    prune(folder, wanted)
