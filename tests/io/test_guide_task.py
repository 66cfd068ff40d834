"""The guide stage: what files it writes from a LayerSet and a Nesting, and its parameters."""

import re

import numpy as np
import pydantic
import pytest

from tactilemake.core.artifacts import Label, LayerSet, Nesting, Piece, Placement, Sheet
from tactilemake.tasks import guide
from tactilemake.tasks.base import Job, TaskContext


def rect(x, y, w, h):
    return np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]], dtype=float)


PIECES = (
    Piece("0.1", rect(0, 0, 200, 100), layer=0, number=1),
    Piece("1.1", rect(10, 10, 80, 60), layer=1, number=1, bent=True, local_range=(0, 1), supports=("2s.1",)),
    Piece("1.2", rect(120, 10, 30, 30), layer=1, number=2, label=Label("1.2", 135, 25, 4, underside=True)),
    Piece("2s.1", rect(30, 20, 20, 20), layer=2, role="support", number=1),
    Piece("2.1", rect(120, 60, 20, 20), layer=2, number=1),
)  # fmt: skip
ORDER = ("0.1", "2s.1", "1.2", "1.1", "2.1")
NESTING = Nesting(
    (
        Sheet(0, 600.0, 400.0, (Placement("0.1", 0, 0.0, 5.0, 5.0),), 0.1, False),
        Sheet(
            1,
            600.0,
            400.0,
            (
                Placement("1.1", 1, 0.0, 5.0, 5.0),
                Placement("1.2", 1, 0.0, 100.0, 5.0, mirrored=True),
                Placement("2s.1", 1, 0.0, 200.0, 5.0),
                Placement("2.1", 1, 0.0, 300.0, 5.0),
            ),
            0.05,
            False,
        ),
    ),
    0.07,
    (),
    2.2,
    5.0,
    (600.0, 400.0),
)


def run(tmp_path, layers=None, **params):
    p = guide.Params(**params)
    job = Job(
        "t:guide",
        "guide",
        "t",
        "specs/t.yaml",
        {},
        p,
        {"title": "T", "artist": None, "year": None},
        (),
        (),
        str(tmp_path),
        "k",
    )
    ctx = TaskContext(job, "key")
    guide.run(ctx, p, layers or LayerSet(200.0, 100.0, PIECES, ORDER), NESTING)
    return sorted(str(f.relative_to(tmp_path)) for f in tmp_path.rglob("*") if f.is_file())


def pdf_pages(path):
    return len(re.findall(rb"/Type\s*/Page(?!s)", path.read_bytes()))


def test_the_guide_has_a_map_per_sheet_then_pages_per_layer(tmp_path):
    files = run(tmp_path)
    assert files == [
        "guide.pdf",
        "guide/layer-00.svg",
        "guide/layer-01.svg",
        "guide/layer-02.svg",
        "guide/sheet-01.svg",
        "guide/sheet-02-02.svg",  # the list of sheet 2 beside its drawing would shrink it
        "guide/sheet-02.svg",
    ]
    assert pdf_pages(tmp_path / "guide.pdf") == 6
    # The bent sheet 1.1 and its support 2s.1 (of layer 2) are both on layer 1's page.
    page = (tmp_path / "guide/layer-01.svg").read_text()
    assert 'data-id="2s.1"' in page and 'data-id="1.1"' in page
    assert '1.2<tspan font-weight="normal"> flip before gluing' in page  # engraved underneath, cut mirrored
    assert 'class="piece main flip" data-id="1.2"' in (tmp_path / "guide/sheet-02.svg").read_text()
    assert 'data-id="2s.1"' not in (tmp_path / "guide/layer-02.svg").read_text()


def test_templates_are_a_second_pdf_of_1_to_1_tiles(tmp_path):
    files = run(tmp_path, templates=True)
    assert "guide/templates.pdf" in files
    # 200 x 100 mm fits one landscape A4 tile per layer; layer 0 (the base board) gets none.
    assert pdf_pages(tmp_path / "guide/templates.pdf") == 2
    boxes = re.findall(
        rb"/MediaBox \[ 0 0 ([\d.]+) ([\d.]+) \]", (tmp_path / "guide/templates.pdf").read_bytes()
    )
    assert [(round(float(w) * 25.4 / 72), round(float(h) * 25.4 / 72)) for w, h in boxes] == [(297, 210)] * 2


def test_templates_is_a_strict_flag():
    with pytest.raises(pydantic.ValidationError):
        guide.Params(templates="yes")
    assert guide.Params().templates is False


def test_the_guide_pdf_is_byte_identical_run_to_run(tmp_path):
    run(tmp_path / "a", templates=True)
    run(tmp_path / "b", templates=True)
    for name in ("guide.pdf", "guide/templates.pdf"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
