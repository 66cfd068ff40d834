"""The BANA-style baseline (Panotopoulou et al. 2020, 3.2 and 5): the object in two canonical
views, front and side, each part filled with one of the standard textures (``stages.textures``),
a raised outline around each part and a gap between parts, both views on one page at one scale,
each labelled in print and braille.

Each view is an orthographic z-buffer (``stages.zbuffer``) whose samples say which part is seen;
each part's visible region is traced from its samples into a polygon. Within a view the nearer of
two neighbouring parts keeps its outline and the other is cut back (``part_outlines``). Touching
parts get different textures (a greedy colouring of the contact graph).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: The canonical views: name, where the camera looks (the object's front faces -y).
VIEWS = (("front", (0.0, 1.0, 0.0)), ("side", (-1.0, 0.0, 0.0)))
#: Raster samples of a view per page mm.
SAMPLES_PER_MM = 4
#: Free space between the two views, and between a view and its labels (page mm).
VIEW_GAP_MM = 15.0
LABEL_GAP_MM = 4.0
PRINT_MM = 4.0
#: The narrowest raised line (BANA): thinner slivers are dropped.
MIN_LINE_MM = 0.5


@dataclass(frozen=True)
class BanaPage:
    page_mm: tuple[float, float]
    scale: float
    shapes: list[tuple[str, Any]]
    texts: list[tuple[float, float, float, str]]
    measures: dict[str, Any]
    notes: list[str] = field(default_factory=list)


def bana_views(
    names: list[str],
    meshes: list[tuple[np.ndarray, np.ndarray]],
    *,
    page: str,
    margin_mm: float,
    outline_mm: float,
    gap_mm: float,
    textures: list[str],
    texture_clearance_mm: float,
) -> BanaPage:
    """Front and side views of the parts, textured, outlined and labelled, on one page.

    Parameters
    ----------
    names, meshes : per part its name and ((n, 3) vertices mm, z up; (m, 3) faces)
    page, margin_mm : paper (``page_layout.PAGES``) and its free border
    outline_mm, gap_mm : outline width and the gap between parts, page mm
    textures : texture names (``stages.textures.TEXTURES``) handed out in this order
    texture_clearance_mm : free space between a part's outline and its texture
    """
    import shapely

    from tactilemake.stages.braille_label import LINE_MM, braille_dots, braille_width_mm
    from tactilemake.stages.mesh_samples import sample_surface, triangle_areas
    from tactilemake.stages.page_layout import PAGES
    from tactilemake.stages.page_rules import close_slits, drop_slivers
    from tactilemake.stages.part_contacts import find_contacts
    from tactilemake.stages.part_outlines import outlines_and_gaps, smallest_gap
    from tactilemake.stages.textures import texture, texture_in
    from tactilemake.stages.zbuffer import camera, render

    if not meshes or len(names) != len(meshes):
        raise ValueError(f"need one mesh per name, got {len(names)} names and {len(meshes)} meshes")
    if not textures:
        raise ValueError("textures must name at least one texture")
    n = len(meshes)
    verts = [np.asarray(v, dtype=np.float64) for v, _ in meshes]
    faces = [np.asarray(f, dtype=np.int64) for _, f in meshes]
    allv = np.concatenate(verts)
    offsets = np.cumsum([0] + [len(v) for v in verts[:-1]])
    allf = np.concatenate([f + o for f, o in zip(faces, offsets, strict=True)])
    part_of_face = np.repeat(np.arange(n), [len(f) for f in faces])
    size = float(np.max(allv.max(axis=0) - allv.min(axis=0)))

    # Textures: touching parts differ (contacts at 1 % of the object's size).
    areas = [float(triangle_areas(v, f).sum()) for v, f in zip(verts, faces, strict=True)]
    counts = [max(200, round(8000 * a / (sum(areas) or 1.0))) for a in areas]
    samples = [sample_surface(v, f, c) for v, f, c in zip(verts, faces, counts, strict=True)]
    contacts = find_contacts(
        samples, [a / c for a, c in zip(areas, counts, strict=True)], contact_mm=0.01 * size
    )
    touching: dict[int, set[int]] = {k: set() for k in range(n)}
    for c in contacts:
        if not c.near:
            touching[c.a].add(c.b)
            touching[c.b].add(c.a)
    chosen: list[str] = []
    for k in range(n):
        used = {chosen[j] for j in touching[k] if j < k}
        free = [t for t in textures if t not in used]
        chosen.append(free[0] if free else textures[k % len(textures)])

    # Layout: both views side by side at one scale, labels above them.
    frames = [(label, camera(np.asarray(d))) for label, d in VIEWS]
    extents = []
    for _, (right, up, _fwd) in frames:
        u, v = allv @ right, allv @ up
        extents.append((float(u.min()), float(u.max()), float(v.min()), float(v.max())))
    widths = [e[1] - e[0] for e in extents]
    height = max(e[3] - e[2] for e in extents)
    label_mm = PRINT_MM + LABEL_GAP_MM + LINE_MM + LABEL_GAP_MM
    pw, ph = PAGES[page]
    best = None
    for lw, lh in ((pw, ph), (ph, pw)):
        aw = lw - 2 * margin_mm - VIEW_GAP_MM - 2 * outline_mm
        ah = lh - 2 * margin_mm - label_mm - outline_mm
        if aw <= 0 or ah <= 0:
            raise ValueError(
                f"margin_mm {margin_mm:g} leaves no room for two views on a {pw:g} x {ph:g} mm page"
            )
        s = min(aw / sum(widths), ah / height)
        if best is None or s > best[0] * (1 + 1e-9):
            best = (s, lw, lh)
    assert best is not None
    scale, lw, lh = best
    total_w = scale * sum(widths) + VIEW_GAP_MM + 2 * outline_mm
    x = (lw - total_w) / 2 + outline_mm / 2
    top = (lh - (scale * height + label_mm + outline_mm)) / 2

    shapes: list[tuple[str, Any]] = []
    texts: list[tuple[float, float, float, str]] = []
    view_measures: dict[str, dict[str, Any]] = {}
    raised_all = []
    patterns: dict[str, str] = {}  # texture shape id -> its texture (drc-paper counts them)
    notes: list[str] = []
    px = 1.0 / (SAMPLES_PER_MM * scale)
    for (label, (_, _, fwd)), (u0, _, _, v1), w in zip(frames, extents, widths, strict=True):
        view = render(allv, allf, fwd, pixel_mm=px, margin_mm=2 * px)
        (ox, oy) = view.origin_mm
        rows = view.face.shape[0]
        # picture (u, v) -> page: x + scale * (u - u0), top + label + scale * (v1 - v)
        y_top = top + label_mm + outline_mm / 2

        def to_page(
            xy: np.ndarray, u0: float = u0, v1: float = v1, x: float = x, y_top: float = y_top
        ) -> np.ndarray:
            return np.column_stack([x + scale * (xy[:, 0] - u0), y_top + scale * (v1 - xy[:, 1])])

        seen = np.where(view.face >= 0, part_of_face[np.maximum(view.face, 0)], -1)
        regions, depth = [], []
        for k in range(n):
            mask = seen == k
            if not mask.any():
                regions.append(shapely.Polygon())
                depth.append(-np.inf)
                continue
            poly = _trace(mask, ox, oy, rows, px)
            regions.append(shapely.transform(poly, to_page).simplify(0.5 / SAMPLES_PER_MM))
            depth.append(float(view.height_mm[mask].mean()))
        order = sorted(range(n), key=lambda k: (depth[k], k))  # farthest (lowest) first
        shown = [k for k in order if not regions[k].is_empty]
        fills = []
        for k in range(n):
            inner = (
                regions[k].buffer(-(outline_mm / 2 + texture_clearance_mm))
                if not regions[k].is_empty
                else None
            )
            fills.append(
                texture_in(texture(chosen[k]), inner) if inner is not None and not inner.is_empty else None
            )
        ink = outlines_and_gaps(
            [regions[k] for k in shown],
            [[] for _ in shown],
            list(range(len(shown))),
            outline_mm=outline_mm,
            gap_mm=gap_mm,
            line_mm=outline_mm,
            fills=[fills[k] for k in shown],
        )
        part_measures = {}
        for k, i in zip(shown, ink, strict=True):
            # Slivers and slits left by cutting parts back are too thin to feel (drc-paper).
            outline = drop_slivers(i.outline, MIN_LINE_MM)
            fill = drop_slivers(close_slits(outline, i.texture, MIN_LINE_MM), MIN_LINE_MM)
            shapes.append((f"{label}-{names[k]}-outline", outline))
            shapes.append((f"texture:{label}-{names[k]}", fill))
            patterns[f"texture:{label}-{names[k]}"] = chosen[k]
            raised_all.append(shapely.union(i.outline, i.texture))
            part_measures[names[k]] = {
                "texture": chosen[k],
                "visible_outline_fraction": round(i.visible_fraction, 4),
                "textured": not i.texture.is_empty,
            }
        hidden = [names[k] for k in range(n) if regions[k].is_empty]
        if hidden:
            notes.append(f"{label} view: hidden behind other parts: {', '.join(hidden)}")
        gap = smallest_gap(
            [shapely.union(i.outline, i.texture) for i in ink], reach_mm=2 * gap_mm + outline_mm
        )
        view_measures[label] = {
            "direction": [float(c) + 0.0 for c in fwd],
            "parts": part_measures,
            "hidden_parts": hidden,
            "smallest_gap_mm": None if gap is None else round(gap, 4),
        }
        # Labels: print for the sighted helper, braille for the reader, centred over the view.
        centre = x + scale * w / 2
        texts.append((centre - 0.3 * PRINT_MM * len(label), top + PRINT_MM, PRINT_MM, label.upper()))
        bw = braille_width_mm(label)
        dots = braille_dots(label, centre - bw / 2, top + PRINT_MM + LABEL_GAP_MM)
        shapes.append((f"braille:{label}", dots))
        x += scale * w + VIEW_GAP_MM + outline_mm
    gaps = [float(v["smallest_gap_mm"]) for v in view_measures.values() if v["smallest_gap_mm"] is not None]
    measures: dict[str, Any] = {
        "page_mm": [lw, lh],
        "scale": round(scale, 6),
        "views": view_measures,
        "textures": dict(zip(names, chosen, strict=True)),
        "texture_patterns": patterns,
        "smallest_gap_mm": min(gaps) if gaps else None,
        "goals": {"gap_mm": gap_mm},
        "notes": notes,
    }
    return BanaPage((lw, lh), scale, shapes, texts, measures, notes)


def _trace(mask: np.ndarray, ox: float, oy: float, rows: int, px: float) -> Any:
    """The samples of ``mask`` as a polygon in view mm: each run of a row a box one sample tall.

    The boxes are built in sample units, where neighbouring rows share their edges exactly
    (in mm, rounding would leave hairline slits between them), and scaled afterwards.
    """
    import shapely

    pad = np.pad(mask, ((0, 0), (1, 1)))
    d = np.diff(pad.astype(np.int8), axis=1)
    r0, c0 = np.nonzero(d == 1)
    _, c1 = np.nonzero(d == -1)  # same rows, in the same order
    up = (rows - 1 - r0).astype(np.float64)
    boxes = shapely.box(c0 - 0.5, up - 0.5, c1 - 0.5, up + 0.5)
    whole = shapely.union_all(boxes)
    return shapely.transform(whole, lambda c: c * px + np.array([ox, oy]))
