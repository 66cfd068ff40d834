"""The tactile line drawing of a part-segmented object (Panotopoulou et al. 2020, section 4), the
whole pipeline: master camera, part cameras and skeletons, connections, up-vector alignment,
compositing, page fit, cross-section textures, outlines and gaps, and the measures of the result.

Lengths: object mm for the 3D steps, page mm (y down) from the page fit on. Line widths, gaps
and section spacing are page lengths: the object is scaled to fit the page, the lines are not.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: Surface samples over the whole object (each part gets its share, and at least PART_SAMPLES).
OBJECT_SAMPLES = 24_000
PART_SAMPLES = 400
#: The composed connection points of a connection followed by the compositing lie closer than this.
CONNECTION_GOAL_MM = 1.0
#: A part keeps at least this share of its outline.
VISIBLE_GOAL = 0.9


@dataclass(frozen=True)
class DrawnPart:
    name: str
    outline: Any  # shapely geometry, page mm: the raised outline
    texture: Any  # shapely geometry, page mm: the raised cross-section lines
    visible_fraction: float
    sections: int  # sections drawn (with a visible line)
    texture_spacing_mm: float | None  # smallest free space between two of its texture lines
    camera: dict[str, Any]  # view direction, up, rotation, skeleton: for the manifest
    region: Any = None  # shapely geometry, page mm: what of the part's silhouette is seen


@dataclass(frozen=True)
class LineDrawing:
    page_mm: tuple[float, float]
    scale: float  # page mm per object mm
    parts: list[DrawnPart]  # in the object's part order
    order: list[str]  # farthest first, as layered
    master: dict[str, Any]
    connections: list[dict[str, Any]]
    smallest_gap_mm: float | None  # between raised geometry of two parts (None: none that near)
    notes: list[str] = field(default_factory=list)


def draw_parts(
    names: list[str],
    meshes: list[tuple[np.ndarray, np.ndarray]],
    *,
    page: str,
    margin_mm: float,
    outline_mm: float,
    gap_mm: float,
    line_mm: float,
    section_spacing_mm: float,
    texture_gap_mm: float,
    contact_mm: float | None = None,
    order: list[str] | None = None,
) -> LineDrawing:
    """The tactile line drawing of named part meshes.

    Parameters
    ----------
    names : part names
    meshes : per part ((n, 3) float64 vertices mm, z up; (m, 3) int faces)
    page : a key of ``page_layout.PAGES``
    margin_mm : free border on the page
    outline_mm : width of each part's raised outline on the page
    gap_mm : flat paper between the raised lines of two parts
    line_mm : width of a texture line
    section_spacing_mm : distance between neighbouring sections along a skeleton, on the page
    texture_gap_mm : least free space between two texture lines of a part
    contact_mm : surfaces closer than this touch (object mm); default 1 % of the object's size
    order : part names farthest first, instead of the master camera's depth order

    Raises
    ------
    ValueError
        On unusable arguments (no parts, an unknown or missing name in ``order``).
    """
    import shapely

    from tactilemake.stages.compositing import PartView, compose, depth_order
    from tactilemake.stages.cross_sections import flattened_section, section_lines
    from tactilemake.stages.master_camera import master_camera
    from tactilemake.stages.mesh_samples import sample_surface, triangle_areas
    from tactilemake.stages.page_layout import fit_page
    from tactilemake.stages.part_cameras import part_camera
    from tactilemake.stages.part_contacts import find_contacts
    from tactilemake.stages.part_outlines import outlines_and_gaps, smallest_gap, smallest_spacing
    from tactilemake.stages.silhouette import silhouette
    from tactilemake.stages.up_alignment import align_up

    if not meshes or len(names) != len(meshes):
        raise ValueError(f"need one mesh per name, got {len(names)} names and {len(meshes)} meshes")
    n = len(meshes)
    verts = [np.asarray(v, dtype=np.float64) for v, _ in meshes]
    faces = [np.asarray(f, dtype=np.int64) for _, f in meshes]
    allv = np.concatenate(verts)
    offsets = np.cumsum([0] + [len(v) for v in verts[:-1]])
    allf = np.concatenate([f + o for f, o in zip(faces, offsets, strict=True)])
    size = float(np.max(allv.max(axis=0) - allv.min(axis=0)))
    notes: list[str] = []

    # 4.2: the master camera.
    master = master_camera(allv, allf)

    # Surface samples at one density over the whole object.
    areas = [float(triangle_areas(v, f).sum()) for v, f in zip(verts, faces, strict=True)]
    total = sum(areas) or 1.0
    counts = [max(PART_SAMPLES, round(OBJECT_SAMPLES * a / total)) for a in areas]
    samples = [sample_surface(v, f, c) for v, f, c in zip(verts, faces, counts, strict=True)]
    per_sample = [a / c for a, c in zip(areas, counts, strict=True)]

    # 4.3: part cameras and skeletons.
    cams = [
        part_camera(
            names[k],
            samples[k],
            verts[k],
            faces[k],
            master_direction=master.direction,
            master_right=master.right,
        )
        for k in range(n)
    ]

    # 4.5: connections, then the up vectors.
    spacing = float(np.sqrt(total / OBJECT_SAMPLES))
    reach = contact_mm if contact_mm is not None else max(0.01 * size, 2.5 * spacing)
    contacts = find_contacts(samples, per_sample, contact_mm=reach)
    points: list[list[np.ndarray]] = [[] for _ in range(n)]
    for c in contacts:
        points[c.a].append(c.point)
        points[c.b].append(c.point)
    frames = [
        align_up(cams[k].direction, cams[k].up, cams[k].centroid, points[k], master.right) for k in range(n)
    ]

    # 4.6: depth order and compositing.
    if order is None:
        layering = depth_order(verts, master.direction)
    else:
        unknown = [o for o in order if o not in names]
        missing = [m for m in names if m not in order]
        if unknown or missing or len(set(order)) != len(order):
            raise ValueError(_order_problem(order, names, unknown, missing))
        layering = [names.index(o) for o in order]
    views = [PartView(f.right, f.up, cams[k].centroid, np.zeros(2)) for k, f in enumerate(frames)]
    tree = [(c.a, c.b, c.point) for c in contacts if c.in_tree]
    views = compose(views, tree, layering[0])

    # The page: the picture's bounds from every projected vertex.
    placed = [views[k].project(verts[k]) for k in range(n)]
    stack = np.concatenate(placed)
    bounds = (*stack.min(axis=0), *stack.max(axis=0))
    fit = fit_page(bounds, page=page, margin_mm=margin_mm, border_mm=outline_mm / 2)

    sils = [silhouette(fit.place(placed[k]), faces[k]) for k in range(n)]

    # 4.4: cross sections along each skeleton, spaced on the page.
    step = section_spacing_mm / fit.scale
    textures: list[list[Any]] = []
    drawn_counts = []
    for k in range(n):
        sk = cams[k].skeleton
        count = int(sk.length_mm // step)
        if count < 1:
            textures.append([])
            drawn_counts.append(0)
            continue
        s = (sk.length_mm - (count - 1) * step) / 2 + step * np.arange(count)
        pts, tans = sk.at(s)

        def to_page(p: np.ndarray, view: PartView = views[k]) -> np.ndarray:
            return fit.place(view.project(p))

        fills = [
            flattened_section(verts[k], faces[k], pts[i], tans[i], cams[k].direction, to_page)
            for i in range(count)
        ]
        lines = section_lines(fills, gap_mm=texture_gap_mm, line_mm=line_mm)
        inside = sils[k].buffer(-outline_mm / 2, quad_segs=8)
        clipped = [ln.intersection(inside) for ln in lines]
        textures.append(clipped)
        drawn_counts.append(sum(1 for ln in clipped if not ln.is_empty))

    ink = outlines_and_gaps(sils, textures, layering, outline_mm=outline_mm, gap_mm=gap_mm, line_mm=line_mm)

    # Measures.
    conns: list[dict[str, Any]] = []
    for c in contacts:
        pa = fit.place(views[c.a].project(c.point))[0]
        pb = fit.place(views[c.b].project(c.point))[0]
        conns.append(
            {
                "parts": [names[c.a], names[c.b]],
                "point_mm": _vec(np.round(c.point, 3)),
                "kind": "nearest" if c.near else "contact",
                "contact_mm2": round(c.area_mm2, 3),
                "bridged_mm": round(c.gap_mm, 3),
                "in_tree": c.in_tree,
                "distance_mm": round(float(np.linalg.norm(pa - pb)), 4),
            }
        )
    dropped = [c for c in conns if not c["in_tree"]]
    if dropped:
        notes.append(
            f"the part graph has {len(dropped)} cycle(s); dropped the weakest contact of each: "
            + ", ".join(f"{'-'.join(c['parts'])} ({c['contact_mm2']:g} mm2)" for c in dropped)
        )
    near = [c for c in conns if c["kind"] == "nearest"]
    if near:
        notes.append(
            "parts touching nothing joined to the nearest part: "
            + ", ".join(f"{'-'.join(c['parts'])} ({c['bridged_mm']:g} mm apart)" for c in near)
        )
    # What is seen of each part: its silhouette less those of the parts in front (labels go there).
    seen: list[Any] = [None] * n
    front = shapely.Polygon()
    for k in reversed(layering):
        seen[k] = sils[k].difference(front) if not front.is_empty else sils[k]
        front = shapely.union(front, sils[k])
    parts = []
    for k in range(n):
        sp = smallest_spacing(ink[k].texture_lines, line_mm=line_mm, reach_mm=3 * section_spacing_mm)
        cam = cams[k]
        parts.append(
            DrawnPart(
                names[k],
                ink[k].outline,
                ink[k].texture,
                ink[k].visible_fraction,
                drawn_counts[k],
                sp,
                {
                    "direction": _vec(cam.direction),
                    "up": _vec(frames[k].up),
                    "up_rotation_deg": round(frames[k].angle_deg, 3),
                    "skeleton": cam.skeleton.kind,
                    "skeleton_length_mm": round(cam.skeleton.length_mm, 3),
                    "rejected_axis": _vec(cam.axes[cam.rejected]),
                },
                seen[k],
            )
        )
    gap = smallest_gap([shapely.union(i.outline, i.texture) for i in ink], reach_mm=2 * gap_mm + outline_mm)
    return LineDrawing(
        fit.page_mm,
        fit.scale,
        parts,
        [names[k] for k in layering],
        {
            "azimuth_deg": master.azimuth_deg,
            "direction": _vec(master.direction),
            "silhouette_mm": round(master.silhouette_mm, 3),
            "views_measured": len(master.tried),
        },
        conns,
        gap,
        notes,
    )


def measures(d: LineDrawing, *, gap_mm: float, texture_gap_mm: float) -> dict[str, Any]:
    """The figures of a drawing, for its manifest: connections, outlines, gaps and spacings,
    with the goals they are held to and the parts and connections that miss them."""
    spacings = [p.texture_spacing_mm for p in d.parts if p.texture_spacing_mm is not None]
    return {
        "page_mm": list(d.page_mm),
        "scale": round(d.scale, 6),
        "master_camera": d.master,
        "order_farthest_first": d.order,
        "connections": d.connections,
        "parts": {
            p.name: {
                "visible_outline_fraction": round(p.visible_fraction, 4),
                "sections": p.sections,
                "texture_spacing_mm": None
                if p.texture_spacing_mm is None
                else round(p.texture_spacing_mm, 4),
                **p.camera,
            }
            for p in d.parts
        },
        "smallest_gap_mm": None if d.smallest_gap_mm is None else round(d.smallest_gap_mm, 4),
        "smallest_texture_spacing_mm": round(min(spacings), 4) if spacings else None,
        "goals": {
            "connection_distance_mm": CONNECTION_GOAL_MM,
            "visible_outline_fraction": VISIBLE_GOAL,
            "gap_mm": gap_mm,
            "texture_spacing_mm": texture_gap_mm,
        },
        "below_goal": {
            "connections": [
                c["parts"] for c in d.connections if c["in_tree"] and c["distance_mm"] >= CONNECTION_GOAL_MM
            ],
            "cycle_connections": [c["parts"] for c in d.connections if not c["in_tree"]],
            "visible_outline": [p.name for p in d.parts if p.visible_fraction < VISIBLE_GOAL],
        },
        "notes": d.notes,
    }


def _order_problem(order: list[str], names: list[str], unknown: list[str], missing: list[str]) -> str:
    if unknown:
        return f"names unknown parts {', '.join(map(repr, unknown))} (parts: {', '.join(names)})"
    if missing:
        return f"leaves out parts {', '.join(map(repr, missing))}; list every part once, farthest first"
    return "names a part twice; list every part once, farthest first"


def _vec(a: Any) -> list[float]:
    return [round(float(x), 6) + 0.0 for x in a]
