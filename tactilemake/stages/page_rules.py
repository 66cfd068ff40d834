"""Design rules of a swell-paper page (BANA Guidelines and Standards for Tactile Graphics, 2010):
raised lines wide enough to feel, free paper between raised elements, few and spaced textures,
labels clear of lines, no specks too small to find, everything inside the page margins.

Works on any tactile page: named shapes (shapely geometries, page mm, x right, y down) sorted by
their ids (``braille:<name>`` label dots, ``key:<name>`` key dots, ``lead:<name>`` lead lines,
``texture:<area>`` area textures, anything else a line or outline), plus a raster of the raised
lines and textures for the one rule measured on pixels (line width). Each rule has a level:
``error``, ``warning`` or ``off``. See docs/design-rules-paper.md for the numbers and why.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tactilemake.core.drc import Result, Rule, Severity, Violation

#: Shapes are saved to the micrometre: a distance this close to a rule's number meets it.
TOLERANCE_MM = 0.005
#: The levels a rule can have (tactilemake.tasks.drc_common.Level).
LEVELS = ("error", "warning", "off")


@dataclass(frozen=True)
class PageRules:
    """The rules' numbers (mm unless named otherwise) and levels."""

    min_line_mm: float = 0.5
    line_width: str = "error"
    min_gap_mm: float = 3.0  # below: the gap level (an error by default)
    preferred_gap_mm: float = 3.175  # 1/8 in; below it (and above min_gap_mm): a warning
    gap: str = "error"
    max_textures: int = 5
    texture_count: str = "error"
    min_texture_spacing_mm: float = 1.5
    texture_spacing: str = "warning"
    min_label_clearance_mm: float = 3.0
    label_clearance: str = "error"
    min_feature_mm: float = 3.0
    smallest_feature: str = "warning"
    min_margin_mm: float = 10.0
    margin: str = "error"

    def __post_init__(self) -> None:
        for name in (
            "line_width",
            "gap",
            "texture_count",
            "texture_spacing",
            "label_clearance",
            "smallest_feature",
            "margin",
        ):
            if getattr(self, name) not in LEVELS:
                raise ValueError(f"{name} must be one of {', '.join(LEVELS)}, got {getattr(self, name)!r}")
        if self.preferred_gap_mm < self.min_gap_mm:
            raise ValueError(
                f"preferred_gap_mm ({self.preferred_gap_mm:g}) is below min_gap_mm ({self.min_gap_mm:g})"
            )


def shape_class(ident: str) -> str:
    """``braille``, ``key``, ``lead``, ``texture`` or ``line``, from a shape's id."""
    head = ident.split(":", 1)[0]
    return head if ":" in ident and head in ("braille", "key", "lead", "texture") else "line"


def check_page(
    shapes: list[tuple[str, Any]],
    page_mm: tuple[float, float],
    raised: np.ndarray | None,
    mm_per_px: float,
    rules: PageRules = PageRules(),
    *,
    patterns: dict[str, str] | None = None,
    frame: str = "page",
) -> Result:
    """Every rule of ``rules`` on one page.

    Parameters
    ----------
    shapes : (id, shapely (Multi)Polygon) in page mm, x right, y down
    page_mm : (width, height) of the page
    raised : (H, W) bool, True where a line, lead or texture is raised (no braille dots), sampled
        every ``mm_per_px`` from the page's top-left corner; None skips the line-width rule
    patterns : texture shape id -> the texture's pattern name ("dots", "grid"...); a texture id
        missing here counts as a pattern of its own
    frame : what the places are measured on, for the messages ("page", "key page")

    Returns
    -------
    Result with the violations in rule order, each at its place in page mm.
    """
    if mm_per_px <= 0:
        raise ValueError(f"mm_per_px must be positive, got {mm_per_px}")
    if raised is not None and raised.ndim != 2:
        raise ValueError(f"raised must be a 2-D grid, got shape {raised.shape}")
    found: list[Violation] = []
    measured: dict[str, float] = {}
    checked: list[tuple[str, float, str, str]] = []  # (rule, limit, unit, level)
    if rules.line_width != "off" and raised is not None:
        checked.append(("line-width", rules.min_line_mm, "mm", rules.line_width))
        found += _line_width(raised, mm_per_px, rules, frame, measured)
    if rules.gap != "off":
        checked.append(("gap", rules.min_gap_mm, "mm", rules.gap))
        found += _gaps(shapes, rules, frame, measured)
    if rules.texture_count != "off":
        checked.append(("texture-count", float(rules.max_textures), "textures", rules.texture_count))
        found += _texture_count(shapes, patterns or {}, rules, frame, measured)
    if rules.texture_spacing != "off":
        checked.append(("texture-spacing", rules.min_texture_spacing_mm, "mm", rules.texture_spacing))
        found += _texture_spacing(shapes, rules, frame, measured)
    if rules.label_clearance != "off":
        checked.append(("label-clearance", rules.min_label_clearance_mm, "mm", rules.label_clearance))
        found += _label_clearance(shapes, rules, frame, measured)
    if rules.smallest_feature != "off":
        checked.append(("smallest-feature", rules.min_feature_mm, "mm", rules.smallest_feature))
        found += _smallest_feature(shapes, rules, frame, measured)
    if rules.margin != "off":
        checked.append(("margin", rules.min_margin_mm, "mm", rules.margin))
        found += _margins(shapes, page_mm, rules, frame, measured)
    counts: dict[str, int] = {}
    for v in found:
        counts[v.rule] = counts.get(v.rule, 0) + 1
    return Result(
        "swell-paper",
        tuple(Rule(r, limit, unit, level, counts.get(r, 0)) for r, limit, unit, level in checked),  # type: ignore[arg-type]
        tuple(found),
        measured,
    )


def _severity(level: str) -> Severity:
    return "error" if level == "error" else "warning"


def _line_width(
    raised: np.ndarray, px: float, rules: PageRules, frame: str, measured: dict[str, float]
) -> list[Violation]:
    """Twice the distance to the paper, on the skeleton of the raised lines, less half a pixel
    on each side (the distance transform counts to the centre of the first paper pixel). The
    skeleton within ``min_line_mm`` of its own ends is left out: it runs into the corners of a
    line's end, where any line is thin. Thin places are clustered: skeleton pixels within 1 mm
    of each other are one place, reported at their mean, with the least width found there; a
    place shorter than ``min_line_mm`` is a corner or a bump where lines meet, and is left out."""
    from scipy import ndimage
    from skimage.morphology import skeletonize

    mask = np.asarray(raised, dtype=bool)
    if not mask.any():
        return []
    rows, cols = np.nonzero(mask)
    r0, c0 = max(int(rows.min()) - 2, 0), max(int(cols.min()) - 2, 0)
    sub = np.pad(mask[r0 : int(rows.max()) + 1, c0 : int(cols.max()) + 1], 2)
    r0, c0 = r0 - 2, c0 - 2
    edt = ndimage.distance_transform_edt(sub)
    skel = skeletonize(sub)
    # Thinning leaves the skeleton a pixel off the centre of a slanted line: take the largest
    # distance in its 3 x 3 neighbourhood, which holds the centre.
    width = (2.0 * ndimage.maximum_filter(edt, size=3) - 1.0) * px
    neighbours = ndimage.convolve(skel.astype(np.uint8), np.ones((3, 3), np.uint8), mode="constant") - 1
    ends = skel & (neighbours <= 1)
    near_end = ndimage.distance_transform_edt(~ends) * px <= rules.min_line_mm
    body = skel & ~near_end
    # A line drawn at the limit measures within a pixel of it.
    thin = body & (width < rules.min_line_mm - px)
    count = 0
    if thin.any():
        groups, count = ndimage.label(ndimage.distance_transform_edt(~thin) * px <= 0.5)
        rr, cc = np.nonzero(thin)
        lab = groups[rr, cc] - 1
        n = np.bincount(lab, minlength=count)
        short = n[lab] * px < rules.min_line_mm  # a corner or a bump where lines meet, not a line
        body[rr[short], cc[short]] = False
    if body.any():
        measured["thinnest_line_mm"] = round(float(width[body].min()), 3)
    if not count:
        return []
    ys = np.bincount(lab, weights=rr, minlength=count)
    xs = np.bincount(lab, weights=cc, minlength=count)
    least = np.full(count, np.inf)
    np.minimum.at(least, lab, width[rr, cc])
    places = []
    for k in np.nonzero(n * px >= rules.min_line_mm)[0].tolist():
        x = (xs[k] / n[k] + c0 + 0.5) * px
        y = (ys[k] / n[k] + r0 + 0.5) * px
        places.append((round(float(y), 3), round(float(x), 3), float(least[k]), int(n[k]) * px))
    out = []
    for y, x, w, length in sorted(places):
        out.append(
            Violation(
                "line-width",
                _severity(rules.line_width),
                f"raised line {w:.2f} mm wide over {length:.1f} mm "
                f"(at least {rules.min_line_mm:g} mm); widen it",
                (round(x, 3), round(y, 3)),
                frame,
                round(w, 3),
                rules.min_line_mm,
            )
        )
    return out


def _components(shapes: list[tuple[str, Any]], classes: tuple[str, ...]) -> list[tuple[Any, str]]:
    """The separate raised pieces of the shapes of ``classes``: (polygon, the ids it holds)."""
    import shapely

    chosen = [(i, g) for i, g in shapes if shape_class(i) in classes and not g.is_empty]
    if not chosen:
        return []
    union = shapely.union_all([g for _, g in chosen])
    parts = [p for p in shapely.get_parts(union).tolist() if p.geom_type == "Polygon" and not p.is_empty]
    tree = shapely.STRtree([g for _, g in chosen])
    out = []
    for p in sorted(parts, key=lambda p: (p.bounds[1], p.bounds[0], p.area)):
        hit = tree.query(p, predicate="intersects")
        out.append((p, " and ".join(sorted({chosen[int(j)][0] for j in hit}))))
    return out


def _closest(a: Any, b: Any) -> tuple[float, tuple[float, float]]:
    """Distance of two geometries and the middle of the shortest line between them."""
    import shapely

    line = shapely.shortest_line(a, b)
    (x0, y0), (x1, y1) = shapely.get_coordinates(line)
    return float(shapely.distance(a, b)), (round((x0 + x1) / 2, 3), round((y0 + y1) / 2, 3))


def _gaps(
    shapes: list[tuple[str, Any]], rules: PageRules, frame: str, measured: dict[str, float]
) -> list[Violation]:
    """Free paper between separate raised lines (outlines, lines, lead lines), edge to edge.
    Texture elements have their own rule (texture-spacing), braille its own (label-clearance)."""
    import shapely

    comps = _components(shapes, ("line", "lead"))
    if len(comps) < 2:
        return []
    polys = [p for p, _ in comps]
    tree = shapely.STRtree(polys)
    left, right = tree.query(polys, predicate="dwithin", distance=rules.preferred_gap_mm)
    out = []
    least = None
    for i, j in sorted({(int(a), int(b)) for a, b in zip(left, right, strict=True) if a < b}):
        d, at = _closest(polys[i], polys[j])
        least = d if least is None else min(least, d)
        if d >= rules.preferred_gap_mm - TOLERANCE_MM:
            continue
        below = d < rules.min_gap_mm - TOLERANCE_MM
        # Two pieces of one shape are a line the drawing broke on purpose (where a part in
        # front crosses it): a break narrower than the gap may be felt as none, a warning.
        own = bool(set(comps[i][1].split(" and ")) & set(comps[j][1].split(" and ")))
        severity: Severity = _severity(rules.gap) if below and not own else "warning"
        goal = (
            f"at least {rules.min_gap_mm:g} mm"
            if below
            else f"{rules.preferred_gap_mm:g} mm (1/8 in) preferred, {rules.min_gap_mm:g} mm at least"
        )
        out.append(
            Violation(
                "gap",
                severity,
                (
                    f"break in a raised line {d:.2f} mm wide ({goal}); widen the break or close it"
                    if own
                    else f"raised lines {d:.2f} mm apart ({goal}); move them apart or join them"
                ),
                at,
                frame,
                round(d, 3),
                rules.min_gap_mm if below else rules.preferred_gap_mm,
                f"{comps[i][1]} / {comps[j][1]}",
            )
        )
    if least is not None:
        measured["smallest_gap_mm"] = round(least, 3)
    return out


def _texture_count(
    shapes: list[tuple[str, Any]],
    patterns: dict[str, str],
    rules: PageRules,
    frame: str,
    measured: dict[str, float],
) -> list[Violation]:
    """Distinct area textures on the page: more than a reader can tell apart and remember."""
    first: dict[str, tuple[str, Any]] = {}
    for ident, g in shapes:
        if shape_class(ident) == "texture" and not g.is_empty:
            first.setdefault(patterns.get(ident, ident), (ident, g))
    measured["textures"] = float(len(first))
    if len(first) <= rules.max_textures:
        return []
    extra = sorted(first.items(), key=lambda kv: kv[1][0])[rules.max_textures :]
    out = []
    for pattern, (ident, g) in extra:
        c = g.representative_point()
        out.append(
            Violation(
                "texture-count",
                _severity(rules.texture_count),
                f"{len(first)} distinct textures on the {frame} (at most {rules.max_textures}); "
                f"texture {pattern!r} is one too many: reuse a texture or split the page",
                (round(c.x, 3), round(c.y, 3)),
                frame,
                float(len(first)),
                float(rules.max_textures),
                ident,
            )
        )
    return out


def _texture_spacing(
    shapes: list[tuple[str, Any]], rules: PageRules, frame: str, measured: dict[str, float]
) -> list[Violation]:
    """Free paper between the separate elements of a texture, and between a texture's elements
    and any line they do not touch; one place per texture, its closest."""
    import shapely

    lines = [p for p, _ in _components(shapes, ("line", "lead"))]
    out = []
    least = None
    for ident, g in shapes:
        if shape_class(ident) != "texture" or g.is_empty:
            continue
        elements = [p for p in shapely.get_parts(shapely.union_all([g])).tolist() if not p.is_empty]
        others = elements + lines
        tree = shapely.STRtree(others)
        left, right = tree.query(elements, predicate="dwithin", distance=rules.min_texture_spacing_mm)
        worst: tuple[float, tuple[float, float]] | None = None
        places = 0
        for i, j in zip(left.tolist(), right.tolist(), strict=True):
            if j < len(elements) and j <= i:
                continue  # each pair of elements once, and not an element with itself
            d, at = _closest(elements[i], others[j])
            if d <= 0.0:
                continue  # touching: felt as one
            if d >= rules.min_texture_spacing_mm - TOLERANCE_MM:
                continue
            least = d if least is None else min(least, d)
            places += 1
            if worst is None or d < worst[0]:
                worst = (d, at)
        if worst is not None:
            out.append(
                Violation(
                    "texture-spacing",
                    _severity(rules.texture_spacing),
                    f"texture elements {worst[0]:.2f} mm apart "
                    f"(at least {rules.min_texture_spacing_mm:g} mm) at {places} place"
                    f"{'s' if places != 1 else ''}; space the texture out",
                    worst[1],
                    frame,
                    round(worst[0], 3),
                    rules.min_texture_spacing_mm,
                    ident,
                )
            )
    if least is not None:
        measured["smallest_texture_spacing_mm"] = round(least, 3)
    return out


def _label_clearance(
    shapes: list[tuple[str, Any]], rules: PageRules, frame: str, measured: dict[str, float]
) -> list[Violation]:
    """Free paper between each braille label (or key) and every line, texture or other mark
    that is not braille, edge to edge; a key's own lead line is left out."""
    import shapely

    out = []
    least = None
    for ident, g in shapes:
        cls = shape_class(ident)
        if cls not in ("braille", "key") or g.is_empty:
            continue
        name = ident.split(":", 1)[1]
        rest = [
            h
            for other, h in shapes
            if shape_class(other) not in ("braille", "key") and other != f"lead:{name}" and not h.is_empty
        ]
        if not rest:
            continue
        d, at = _closest(g, shapely.union_all(rest))
        least = d if least is None else min(least, d)
        if d < rules.min_label_clearance_mm - TOLERANCE_MM:
            what = "braille label" if cls == "braille" else "braille key"
            out.append(
                Violation(
                    "label-clearance",
                    _severity(rules.label_clearance),
                    f"{what} {d:.2f} mm from a raised line (at least {rules.min_label_clearance_mm:g} mm); "
                    "move the label or use a key",
                    at,
                    frame,
                    round(d, 3),
                    rules.min_label_clearance_mm,
                    ident,
                )
            )
    if least is not None:
        measured["smallest_label_clearance_mm"] = round(least, 3)
    return out


def _smallest_feature(
    shapes: list[tuple[str, Any]], rules: PageRules, frame: str, measured: dict[str, float]
) -> list[Violation]:
    """Separate raised lines (not braille dots, not texture elements) that fit in a square of
    ``min_feature_mm``: a finger finds a speck, but cannot tell its shape."""
    out = []
    least = None
    for p, ids in _components(shapes, ("line", "lead")):
        rect = p.minimum_rotated_rectangle
        xy = np.asarray(rect.exterior.coords) if rect.geom_type == "Polygon" else np.zeros((2, 2))
        sides = np.hypot(*np.diff(xy[:3], axis=0).T) if len(xy) >= 3 else np.zeros(2)
        across = float(sides.max()) if len(sides) else 0.0
        least = across if least is None else min(least, across)
        if across < rules.min_feature_mm:
            c = p.representative_point()
            out.append(
                Violation(
                    "smallest-feature",
                    _severity(rules.smallest_feature),
                    f"raised shape only {across:.2f} mm across (at least {rules.min_feature_mm:g} mm); "
                    "enlarge it or leave it out",
                    (round(c.x, 3), round(c.y, 3)),
                    frame,
                    round(across, 3),
                    rules.min_feature_mm,
                    ids,
                )
            )
    if least is not None:
        measured["smallest_feature_mm"] = round(least, 3)
    return out


def _margins(
    shapes: list[tuple[str, Any]],
    page_mm: tuple[float, float],
    rules: PageRules,
    frame: str,
    measured: dict[str, float],
) -> list[Violation]:
    """Every raised shape (dots included) at least ``min_margin_mm`` inside the page's edges."""
    import shapely

    w, h = page_mm
    edge = shapely.box(0.0, 0.0, w, h).exterior
    out = []
    least = None
    for ident, g in shapes:
        if g.is_empty:
            continue
        x0, y0, x1, y1 = g.bounds
        d = float(min(x0, y0, w - x1, h - y1))
        least = d if least is None else min(least, d)
        if d < rules.min_margin_mm - TOLERANCE_MM:
            line = shapely.shortest_line(g, edge)
            x, y = shapely.get_coordinates(line)[0]
            what = "braille dots" if shape_class(ident) in ("braille", "key") else "raised shape"
            out.append(
                Violation(
                    "margin",
                    _severity(rules.margin),
                    f"{what} {d:.2f} mm from the edge of the {frame} (at least {rules.min_margin_mm:g} mm)",
                    (round(float(x), 3), round(float(y), 3)),
                    frame,
                    round(d, 3),
                    rules.min_margin_mm,
                    ident,
                )
            )
    if least is not None:
        measured["smallest_margin_mm"] = round(least, 3)
    return out


def drop_slivers(geometry: Any, min_width_mm: float) -> Any:
    """``geometry`` less the slivers narrower than ``min_width_mm`` (a morphological opening by
    a disc just under that width): what cutting one shape back against another leaves between
    them, too thin to feel and too thin to swell reliably. Lines at least that wide keep their
    width; their corners and ends are rounded by half of it."""
    if geometry is None or geometry.is_empty:
        return geometry
    r = 0.48 * min_width_mm
    return geometry.buffer(-r, quad_segs=4).buffer(r, quad_segs=4).intersection(geometry)


def close_slits(outline: Any, texture: Any, min_width_mm: float) -> Any:
    """``texture`` grown into the slits narrower than ``min_width_mm`` between it and
    ``outline`` (a morphological closing of the two together): a texture line that runs along
    its outline a hair apart is felt as one thicker line, so it is drawn as one."""
    import shapely

    if texture is None or texture.is_empty or outline is None or outline.is_empty:
        return texture
    r = 0.5 * min_width_mm
    closed = shapely.union(outline, texture).buffer(r, quad_segs=4).buffer(-r, quad_segs=4)
    return shapely.union(texture, closed.difference(outline))
