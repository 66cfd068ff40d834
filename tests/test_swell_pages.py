"""The painting pages (tactile-outline, texturised-pattern) as TactileDrawing artifacts: the
page stages, the writers through io.drawing_pages, and the labels placed on them."""

from __future__ import annotations

import re

import numpy as np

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
