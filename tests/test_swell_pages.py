"""The painting pages (tactile-outline, texturised-pattern) as TactileDrawing artifacts: the
page stages, the writers through io.drawing_pages, and the labels placed on them."""

from __future__ import annotations

import re

import numpy as np
import pytest

from tactilemake.core.drawing import TactileDrawing

#: A 40 x 60 area map at 0.5 mm: bg (1) around a box (2), and a right half (3).
LABELS = np.ones((40, 60), dtype=np.int32)
LABELS[:, 30:] = 3
LABELS[10:20, 10:21] = 2
PIXEL_MM = 0.5
META = {"spec": "t"}


def _round_trip(drawing: TactileDrawing, tmp_path) -> TactileDrawing:
    drawing.save(tmp_path)
    return TactileDrawing.load(tmp_path)


def test_the_outline_page_through_a_drawing_is_the_page_drawn_directly(tmp_path):
    from tactilemake.io.drawing_pages import drawing_pages
    from tactilemake.io.swell import swell_svg
    from tactilemake.stages.swell_page import outline_page

    fit, outline = outline_page(
        LABELS, PIXEL_MM, page="a4", margin_mm=15.0, line_mm=1.0, frame=True, simplify_mm=0.05
    )
    direct = swell_svg(page_mm=fit.page_mm, title="T", metadata=META, shapes=[("outline", outline)])
    drawing = _round_trip(
        TactileDrawing.from_geometry(fit.page_mm, [("outline", outline)], [], "T", {}), tmp_path
    )
    pages = drawing_pages(drawing, title="T", key_title="K", metadata=META, author="", subject="s")
    assert pages.page_svg == direct
    assert pages.key_svg is None
    assert len(re.findall(rb"/Type\s*/Page[^s]", pages.pdf)) == 1


# -- labels on the pages ------------------------------------------------------------------------

#: A 200 x 140 mm picture at 0.5 mm: a background (1), a box 60 x 40 mm (2), a 6 mm square (3).
BIG = np.ones((280, 400), dtype=np.int32)
BIG[40:120, 40:160] = 2
BIG[200:212, 300:312] = 3
BIG_NAMES = ["ground", "box", "speck"]
TEXTS = {"ground": "Ground", "box": "Box", "speck": "A little square"}
#: A wide margin keeps the page small (textures are drawn over all of it): the picture at 0.643 x.
MARGIN_MM = 60.0


class _Ctx:
    def __init__(self) -> None:
        self.values = {"title": "T"}
        self.said: list[str] = []

    def note(self, text: str) -> None:
        self.said.append(f"note: {text}")

    def warn(self, text: str) -> None:
        self.said.append(f"warning: {text}")


def _areas(labels: np.ndarray, names: list[str]):
    from tactilemake.core.artifacts import AreaInfo, AreaMap

    table = tuple(
        AreaInfo(n, None, None, float((labels == k).sum()) * PIXEL_MM**2, (0.0, 0.0))
        for k, n in enumerate(names, start=1)
    )
    return AreaMap(labels, np.packbits(np.zeros(labels.shape, bool)), table, PIXEL_MM, labels.shape)


def _labelset(texts: dict[str, str], show: str = "both"):
    from tactilemake.core.braille import translate
    from tactilemake.core.labelset import LabelSet, LabelText

    return LabelSet(
        tuple(LabelText(n, t, translate(t)) for n, t in sorted(texts.items())), show, "ueb-grade1", "en"
    )


def _paths(svg: str) -> dict[str, list[np.ndarray]]:
    """id -> the rings of that path, (n, 2) page mm."""
    out: dict[str, list[np.ndarray]] = {}
    for ident, d in re.findall(r'<path id="([^"]+)" d="([^"]+)"/>', svg):
        rings = []
        for part in d.split("Z"):
            if part.strip():
                pts = part.strip().lstrip("M").split()
                rings.append(np.array([[float(v) for v in p.split(",")] for p in pts]))
        out[ident] = rings
    return out


def _shape(rings: list[np.ndarray]):
    """The even-odd filled shape of ``rings`` (as the SVG fills it): a ring inside an odd
    number of others is a hole of the smallest ring around it."""
    import shapely

    polys = [shapely.Polygon(r) for r in rings]
    tree = shapely.STRtree(polys)
    inside, around = tree.query(shapely.points([r[0] for r in rings]), predicate="within")
    depth = np.bincount(inside, minlength=len(polys))
    holes: dict[int, list[np.ndarray]] = {}
    for k in np.nonzero(depth % 2)[0]:
        outer = [j for i, j in zip(inside, around, strict=True) if i == k and depth[j] == depth[k] - 1]
        holes.setdefault(min(outer, key=lambda j: polys[j].area), []).append(rings[k])
    shells = [shapely.Polygon(rings[k], holes.get(k, [])) for k in np.nonzero(depth % 2 == 0)[0]]
    return shapely.union_all(shells)


def _outline_page(texts: dict[str, str], show: str = "both", labels=BIG, names=BIG_NAMES):
    from tactilemake.io.drawing_pages import drawing_pages
    from tactilemake.tasks import outline_page

    ctx = _Ctx()
    params = outline_page.Params(margin_mm=MARGIN_MM)
    drawing = outline_page.run(ctx, params, _areas(labels, names), _labelset(texts, show))
    pages = drawing_pages(drawing, title="T", key_title="K", metadata=META, author="", subject="s")
    return drawing, pages, ctx.said


def test_braille_dots_on_the_written_page_measure_to_the_bana_numbers():
    import shapely

    drawing, pages, said = _outline_page({"ground": "Ground", "box": "Box"})
    assert said[-1] == "note: labels: 2 inside their areas, 0 by a key"
    paths = _paths(pages.page_svg)
    outline = _shape(paths["outline"])
    blocks = []
    for name in ("ground", "box"):
        rings = paths[f"braille:{name}"]
        centres = np.array([r.mean(axis=0) for r in rings])
        diameters = np.array([r[:, 0].max() - r[:, 0].min() for r in rings])
        assert diameters == pytest.approx(1.44, abs=0.002)  # the dot base
        # Dots sit on the cell grid: 2.5 mm within a cell, 6.2 mm from cell to cell.
        x0, y0 = centres[:, 0].min(), centres[:, 1].min()
        within = np.round((centres[:, 0] - x0) % 6.2, 3) % 6.2  # a column of some cell
        assert set(within) <= {0.0, 2.5, 3.7}
        assert set(np.round((centres[:, 1] - y0) % 10.0, 3)) <= {0.0, 2.5, 5.0}
        assert set(np.round(np.diff(np.unique(np.round(centres[:, 0], 3))), 3)) <= {2.5, 3.7, 6.2}
        discs = _shape(rings)
        assert discs.distance(outline) >= 3.0 - 1e-9  # BANA: a label at least 3 mm from any line
        blocks.append(shapely.box(*discs.bounds))
    assert not blocks[0].intersects(blocks[1])
    # The braille of "Box": capital sign, b, o, x.
    from tactilemake.core.braille import translate

    assert len(paths["braille:box"]) == sum(bin(ord(c) - 0x2800).count("1") for c in translate("Box"))
    # Print under the braille for the sighted helper (show: both).
    assert [t[3] for t in drawing.texts] == ["Ground", "Box"] or sorted(t[3] for t in drawing.texts) == [
        "Box",
        "Ground",
    ]
    assert pages.key_svg is None


def test_a_label_too_long_for_its_area_gets_a_key_a_lead_line_and_its_text_on_the_key_page():
    import shapely

    drawing, pages, said = _outline_page(TEXTS)
    keyed = drawing.measures["labels"]["keyed"]
    assert list(keyed) == ["speck"]
    key = keyed["speck"]
    assert said[-1] == f"note: labels: 2 inside their areas, 1 by a key: {key} speck"
    paths = _paths(pages.page_svg)
    assert "key:speck" in paths and "braille:speck" not in paths
    lead = _shape(paths["lead:speck"])
    assert not lead.buffer(-0.25).is_empty  # a raised line at least 0.5 mm wide
    from tactilemake.stages.swell_page import fit_page

    fit = fit_page(200.0, 140.0, page="a4", margin_mm=MARGIN_MM)
    speck = shapely.box(*fit.place([[150.0, 100.0]])[0], *fit.place([[156.0, 106.0]])[0])  # on the page
    assert lead.intersects(speck.buffer(-0.5))  # it leads into the area
    # The key page: the key, then the label in full, in braille and print.
    assert pages.key_svg is not None
    key_paths = _paths(pages.key_svg)
    from tactilemake.core.braille import translate

    dots = sum(bin(ord(c) - 0x2800).count("1") for c in translate("A little square"))
    assert len(key_paths["braille:speck"]) == dots
    assert f">{key}: A little square</text>" in pages.key_svg
    assert len(re.findall(rb"/Type\s*/Page[^s]", pages.pdf)) == 2


def test_label_pages_are_byte_identical_across_runs():
    first = _outline_page(TEXTS)[1]
    second = _outline_page(TEXTS)[1]
    assert first.page_svg == second.page_svg and first.key_svg == second.key_svg and first.pdf == second.pdf


def test_print_only_labels_raise_no_dots():
    drawing, pages, _ = _outline_page(TEXTS, show="print")
    assert not any(i.startswith(("braille:", "key:")) for i, _ in drawing.shapes)
    assert {t[3] for t in drawing.texts} >= {"Ground", "Box"}
    assert ">Ground</text>" in pages.page_svg


def test_labels_naming_no_area_change_nothing(tmp_path):
    bare = _outline_page({})[1]
    other = _outline_page({"a_part_elsewhere": "Leg"})[1]
    assert bare.page_svg == other.page_svg and other.key_svg is None


def _pattern_page(texts: dict[str, str], margin_mm: float = MARGIN_MM):
    from tactilemake.core.texturemap import TextureMap
    from tactilemake.io.drawing_pages import drawing_pages
    from tactilemake.tasks import pattern_page

    ctx = _Ctx()
    drawing = pattern_page.run(
        ctx,
        pattern_page.Params(margin_mm=margin_mm),
        _areas(BIG, BIG_NAMES),
        TextureMap(("lines_0", "lines_45", "grid")),
        _labelset(texts),
    )
    return drawing, drawing_pages(drawing, title="T", key_title="K", metadata=META, author="", subject="s")


def test_without_labels_the_pattern_page_is_the_page_drawn_directly():
    from tactilemake.io.swell import swell_svg
    from tactilemake.stages.boundaries import area_shapes
    from tactilemake.stages.swell_page import key_layout, outline_page, pattern_shapes

    fit, outline = outline_page(
        BIG, PIXEL_MM, page="a4", margin_mm=MARGIN_MM, line_mm=1.0, frame=True, simplify_mm=0.05
    )
    textures = ("lines_0", "lines_45", "grid")
    filled = pattern_shapes(
        area_shapes(BIG, PIXEL_MM, tolerance_mm=0.05), textures, outline, fit, gap_mm=2.0, min_width_mm=0.5
    )
    shapes = [("outline", outline), *((f"texture:{BIG_NAMES[k - 1]}", filled[k]) for k in sorted(filled))]
    entries = sorted((t, [n]) for t, n in zip(textures, BIG_NAMES, strict=True))
    key_shapes, key_texts = key_layout(
        entries, fit.page_mm, margin_mm=MARGIN_MM, line_mm=1.0, gap_mm=2.0, min_width_mm=0.5
    )
    drawing, pages = _pattern_page({})
    assert pages.page_svg == swell_svg(page_mm=fit.page_mm, title="T", metadata=META, shapes=shapes)
    assert pages.key_svg == swell_svg(
        page_mm=fit.page_mm, title="K", metadata=META, shapes=key_shapes, texts=key_texts
    )
    assert "labels" not in drawing.measures


def test_textures_keep_clear_of_the_labels_on_a_pattern_page():
    _, pages = _pattern_page(TEXTS, margin_mm=35.0)  # room on the key page below the swatches
    paths = _paths(pages.page_svg)
    marks = {i: _shape(r) for i, r in paths.items() if i.startswith(("braille:", "key:"))}
    leads = {i: _shape(r) for i, r in paths.items() if i.startswith("lead:")}
    textures = {i: _shape(r) for i, r in paths.items() if i.startswith("texture:")}
    assert set(marks) == {"braille:ground", "braille:box", "key:speck"} and set(leads) == {"lead:speck"}
    assert set(textures) == {"texture:ground", "texture:box"}  # the speck is too small for one
    for texture in textures.values():
        for mark in marks.values():
            assert texture.distance(mark) >= 3.0 - 1e-6
        for lead in leads.values():
            assert texture.distance(lead) >= 2.0 - 1e-6  # the texture's gap to any line
    # The key page holds the textures' swatches and, below them, the label's key.
    key_paths = _paths(pages.key_svg)
    swatches = [f"swatch-{t}" for t in ("lines_0", "grid", "lines_45")]  # frames, then textures
    assert {*swatches, *(f"texture:{s}" for s in swatches), "key:speck", "braille:speck"} == set(key_paths)
    swatch_bottom = max(max(r[:, 1].max() for r in key_paths[s]) for s in swatches)
    assert min(r[:, 1].min() for r in key_paths["key:speck"]) > swatch_bottom
