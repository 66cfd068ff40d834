"""The braille-relief stage on hand-made surfaces and labels: inline labels, keys with lead lines,
clearance from lines, the coarse-grid and no-dots cases."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.core.braille import translate
from tactilemake.core.labelledsurface import LabelledSurface
from tactilemake.core.labelset import LabelSet, LabelText
from tactilemake.core.surface import ReliefSurface
from tactilemake.stages.braille_cells import Cells, dot_centres
from tactilemake.tasks.braille_relief import Params, label_relief


class Ctx:
    def __init__(self) -> None:
        self.remarks: list[tuple[str, str]] = []

    def warn(self, text: str) -> None:
        self.remarks.append(("warning", text))

    def note(self, text: str) -> None:
        self.remarks.append(("note", text))


def labels(**texts: str) -> LabelSet:
    return LabelSet(
        tuple(LabelText(n, t, translate(t)) for n, t in sorted(texts.items())), "both", "ueb-grade1", "en"
    )


def outline_plate(pixel_mm: float = 0.2) -> tuple[ReliefSurface, np.ndarray, dict[int, str]]:
    """A 120 x 80 mm outline relief: a wide field (1) and an 8 mm strip (2) at the right, a
    1 mm line 0.8 mm high between them and round the edge."""
    rows, cols = round(80 / pixel_mm), round(120 / pixel_mm)
    z = np.full((rows, cols), 2.0, dtype=np.float32)
    regions = np.ones((rows, cols), dtype=np.int32)
    strip = round(8 / pixel_mm)
    line = round(1 / pixel_mm)
    regions[:, cols - strip :] = 2
    z[:, cols - strip - line : cols - strip] = 2.8
    z[:line], z[-line:], z[:, :line], z[:, -line:] = 2.8, 2.8, 2.8, 2.8
    regions[z > 2.0] = 0
    return ReliefSurface(z, pixel_mm, 2.0), regions, {1: "field", 2: "strip"}


def test_a_label_that_fits_sits_inline_and_one_that_does_not_is_keyed_with_a_lead_line():
    surface, regions, names = outline_plate()
    ctx = Ctx()
    out = label_relief(ctx, Params(), surface, labels(field="Meadow", strip="Stream"), regions, names)
    assert isinstance(out, LabelledSurface)
    assert [(label.name, label.where) for label in out.labels] == [("field", "inline"), ("strip", "key")]
    field, strip = out.labels
    assert strip.key == "a" and strip.key_braille == translate("a")
    assert strip.full == (translate("Stream"),)
    assert strip.lead_mm  # the strip is too narrow for the key: it sits outside, with a lead line
    assert ctx.remarks == [("note", "labels: 1 inline, 1 keyed")]
    px = surface.pixel_mm
    # the lead line ends in the strip, raised 0.5 mm above the plate
    x, y = strip.lead_mm[-1]
    assert regions[round(y / px), round(x / px)] == 2
    assert out.z_mm[round(y / px), round(x / px)] == pytest.approx(2.5)
    # every dot 0.48 mm high, and at least 3 mm from the lines
    lines = surface.z_mm > 2.0  # the raised lines themselves
    far = np.argwhere(lines)
    for label, drawn in ((field, field.full), (strip, (strip.key_braille,))):
        centres = dot_centres(list(drawn), *label.at_mm, Cells())
        assert len(centres)
        for cx, cy in centres:
            assert out.z_mm[round(cy / px), round(cx / px)] == pytest.approx(2.48, abs=0.02)
        # the block's corners (dots' edges) keep the clearance from every line sample
        x0, y0 = label.at_mm
        x1, y1 = x0 + label.size_mm[0], y0 + label.size_mm[1]
        dx = np.maximum(np.maximum(x0 - far[:, 1] * px, far[:, 1] * px - x1), 0)
        dy = np.maximum(np.maximum(y0 - far[:, 0] * px, far[:, 0] * px - y1), 0)
        assert float(np.hypot(dx, dy).min()) >= 3.0 - px
    # the two blocks do not overlap
    (a0, b0), (a1, b1) = field.at_mm, strip.at_mm
    assert (
        a0 + field.size_mm[0] <= a1
        or a1 + strip.size_mm[0] <= a0
        or b0 + field.size_mm[1] <= b1
        or b1 + strip.size_mm[1] <= b0
    )


def test_a_grid_too_coarse_for_domes_puts_every_label_on_the_key_plate():
    surface, regions, names = outline_plate(pixel_mm=0.5)
    ctx = Ctx()
    out = label_relief(ctx, Params(), surface, labels(field="Meadow", strip="Stream"), regions, names)
    assert [label.where for label in out.labels] == ["plate", "plate"]
    assert np.array_equal(out.z_mm, surface.z_mm)
    assert ctx.remarks == [
        (
            "warning",
            "the relief's grid of 0.5 mm per sample is coarser than 0.25 mm: a 1.44 mm braille dot "
            "would be 2.9 samples across and cannot be felt as a dome; all 2 labels go on the key "
            "plate (give pixel_mm 0.2 or finer to put them on the relief)",
        ),
        ("note", "2 labels on the key plate only: the relief's grid is too coarse for domed dots"),
    ]


def test_no_dots_leaves_the_surface_alone_and_lists_every_label_for_the_plate():
    surface, regions, names = outline_plate()
    ctx = Ctx()
    out = label_relief(
        ctx, Params(dots=False), surface, labels(strip="Stream", field="Meadow"), regions, names
    )
    assert [(label.name, label.where, label.key) for label in out.labels] == [
        ("field", "plate", ""),
        ("strip", "plate", ""),
    ]
    assert np.array_equal(out.z_mm, surface.z_mm)
    assert ctx.remarks == [
        ("note", "2 labels on the key plate only: this relief carries no dots (dots: false)")
    ]


def test_labels_of_other_names_are_left_out_and_the_record_round_trips(tmp_path):
    surface, regions, names = outline_plate()
    out = label_relief(Ctx(), Params(), surface, labels(field="Meadow", vase="Vase"), regions, names)
    assert [label.name for label in out.labels] == ["field"]
    out.save(tmp_path)
    back = LabelledSurface.load(tmp_path)
    assert back.labels == out.labels and back.show == "both"
    assert np.array_equal(ReliefSurface.load(tmp_path).z_mm, out.z_mm)  # mesh reads it as a surface


def test_a_part_the_view_does_not_see_goes_on_the_key_plate():
    surface, regions, names = outline_plate()
    ctx = Ctx()
    names = {**names, 3: "bulb"}  # no sample of the grid shows part 3
    out = label_relief(ctx, Params(), surface, labels(field="Meadow", bulb="Bulb"), regions, names)
    assert [(label.name, label.where) for label in out.labels] == [("bulb", "plate"), ("field", "inline")]
    assert ctx.remarks == [
        ("note", "not seen on the relief (hidden in this view), so on the key plate only: bulb"),
        ("note", "labels: 1 inline, 0 keyed on the relief, 1 on the key plate only"),
    ]
