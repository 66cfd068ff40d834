# ruff: noqa: E501  (a table of exact messages reads best one case a line)
"""Strange and hostile spec values get one clear line each (file, line, field, what to do), fast,
with bounded memory; never a traceback, never a broken file called built."""

from __future__ import annotations

import os
import re
import struct
import time
import zlib

import pytest

BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n"
    for p, c in zip("abcdef", "bcdefg", strict=True)
)

OUT = "  - kind: layered-depth-diagram\n"


def run(cli, project, *args):
    start = time.perf_counter()
    result = cli("-C", str(project.root), *args)
    assert time.perf_counter() - start < 20, "a hostile input must not make the build hang"
    assert "Traceback" not in result.err + result.out
    return result


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("title: Test", 'title: "a\\x01b"', "specs/t.yaml:1: title: holds the character U+0001 at position 2, which XML (SVG) and PDF metadata cannot hold; remove it"),
        ("title: Test", 'title: "\\0"', "specs/t.yaml:1: title: holds the character U+0000 at position 1"),
        ("title: Test", 'title: "\\uffff"', "specs/t.yaml:1: title: holds the character U+FFFF at position 1"),
        ("title: Test", "title: " + "x" * 20000, "specs/t.yaml:1: title: is 20000 characters long; at most 300 fit the files and pages"),
        ("title: Test", "title: &t [*t]", "specs/t.yaml:1: title[0]: YAML aliases (*name) are not allowed in specs and recipes; write the value out"),
        ("title: Test", "title: Test\n" + BOMB, "YAML aliases (*name) are not allowed"),
        ("pixel_mm: 0.5", "pixel_mm: 1.0e+9", "specs/t.yaml:2: pixel_mm: must be at most 10, got 1000000000.0"),
        ("pixel_mm: 0.5", "pixel_mm: 1e-9", "specs/t.yaml:2: pixel_mm: must be at least 0.01, got 1e-09"),
        ("pixel_mm: 0.5", "pixel_mm: 0.5\nwidth_mm: 1.0e+308", "specs/t.yaml:3: width_mm: must be at most 10000, got 1e+308"),
        (OUT, OUT + "    sheet_width_mm: 1.0e+7\n", "specs/t.yaml:14: outputs[0].sheet_width_mm: must be at most 5000, got 10000000.0"),
        (OUT, OUT + "    resolution_mm: 0.0001\n", "specs/t.yaml:14: outputs[0].resolution_mm: must be at least 0.05, got 0.0001"),
        (OUT, OUT + "    page_width_mm: 50\n", "specs/t.yaml:14: outputs[0].page_width_mm: must be at least 100, got 50.0"),
        (OUT, OUT + "    sheet_width_mm: 1\n    sheet_height_mm: 1\n", "specs/t.yaml:13: outputs[0]: margin_mm 5 leaves no room on a 1 x 1 mm sheet; lower margin_mm or use a larger sheet"),
        (OUT, OUT + "    margin_mm: 1000\n", "specs/t.yaml:13: outputs[0]: margin_mm 1000 leaves no room on a 600 x 400 mm sheet"),
        (OUT, OUT + "    layer_mm: .nan\n", "specs/t.yaml:14: outputs[0].layer_mm: input should be a finite number"),
        ("  bg: [5, 5]", "  bg: {seed: [5, 5], min_layer: 1000000}", "specs/t.yaml:6: areas.bg.min_layer: must be at most 199, got 1000000"),
    ],
    ids=["ctrl-char", "nul", "uffff", "long-title", "recursive-alias", "alias-bomb", "huge-pixel", "tiny-pixel",
         "huge-width", "huge-sheet", "fine-grid", "small-page", "tiny-sheet", "huge-margin", "nan", "huge-floor"],
)  # fmt: skip
def test_a_bad_value_is_one_clear_line(cli, project, old, new, message):
    project.edit(old, new)
    for command in ("validate", "build"):
        result = run(cli, project, command)
        assert result.code == 1
        assert message in result.err, result.err
    assert not (project.root / "out" / "t").exists()


def test_yaml_1_1_words_are_text_so_an_area_may_be_called_no(cli, project):
    project.edit("  box: [15, 15]\n", "  box: [15, 15]\n  no: [40, 35]\n")
    project.edit('  - "box >2 bg"\n', '  - "box >2 bg"\n  - "no > right"\n')
    result = run(cli, project, "validate")
    assert (
        result.err
        == "specs/t.yaml:9: areas.no: seed lies in the same area as 'right'; an unbroken border must separate them\n"
    )


def test_an_empty_depth_is_no_relations(cli, project):
    project.edit('depth:\n  - "right > bg"\n  - "box >2 bg"\n', "depth:\n")
    assert run(cli, project, "build").code == 0
    assert project.manifest()["heights"] == {"bg": 0, "right": 0, "box": 0}


def png_header(width: int, height: int) -> bytes:
    """A PNG whose header claims width x height and holds almost nothing (a decompression bomb)."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", ihdr)
        + chunk(b"IDAT", zlib.compress(b"\0" * 64))
        + chunk(b"IEND", b"")
    )


@pytest.mark.parametrize(
    ("drawing", "message"),
    [
        (png_header(60000, 60000), "edges.png is 60000 x 60000 pixels, over the limit of 30,000,000 pixels"),
        (
            b'<svg xmlns="http://www.w3.org/2000/svg" width="30mm" height="20mm" viewBox="0 0 0 0"/>',
            "its viewBox has no area",
        ),
        (b"<html><body>not a drawing</body></html>", "has no <svg> root element; export the drawing as SVG"),
        (
            b'<svg xmlns="http://www.w3.org/2000/svg" width="30mm" height="20mm" viewBox="0 0 30 20">'
            b'<path id="stray" d="M1,1 L1e12,10" stroke="black"/></svg>',
            "stray reaches far outside the page, from (1, 1) to (1e+12, 10) mm",
        ),
    ],
    ids=["png-bomb", "empty-viewbox", "not-svg", "far-path"],
)
def test_a_strange_drawing_is_one_clear_line(cli, project, drawing, message):
    name = "edges.png" if drawing.startswith(b"\x89PNG") else "edges.svg"
    (project.root / "specs" / name).write_bytes(drawing)
    project.edit("edges: edges.png", f"edges: {name}")
    line = f"specs/t.yaml:4: source.edges: {name}"
    checked = run(cli, project, "validate")
    assert checked.code == 1
    assert checked.err.startswith(line) and message in checked.err, checked.err
    built = run(cli, project, "build")
    assert built.code == 1
    assert "FAILED t:areas" in built.out and message in built.out, built.out


def test_a_fifo_or_a_device_as_a_recipe_is_refused_at_once(cli, project):
    recipes = project.root / "recipes"
    recipes.mkdir()
    os.mkfifo(recipes / "x.yaml")
    result = run(cli, project, "build")
    assert result.err == "recipes/x.yaml: is not a regular file; a spec or recipe must be a plain file\n"
    (recipes / "x.yaml").unlink()
    (recipes / "x.yaml").symlink_to("/dev/zero")
    assert run(cli, project, "build").err == result.err


def test_a_nul_in_a_path_is_refused(cli, project):
    result = run(cli, project, "build", "specs/t\0.yaml")
    assert (result.code, result.err) == (
        1,
        "a path on the command line holds a NUL character; no file name can\n",
    )


def test_a_300_character_name_is_a_clear_error(cli, project):
    result = run(cli, project, "build", "specs/" + "x" * 300 + ".yaml")
    assert result.code == 1
    assert result.err.startswith("tactilemake: File name too long: ")
    assert result.err.endswith(
        "; a file name is too long for this file system; use a shorter spec or output name\n"
    )


def test_jobs_are_capped_and_checked(cli, project):
    assert run(cli, project, "build", "-j", "99999999999").code == 0
    assert run(cli, project, "build", "-j", "0").err == "-j/--jobs must be at least 1, got 0\n"


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads and writes whatever the permissions say")
def test_a_read_only_out_is_a_clear_error(cli, project):
    (project.root / "out").mkdir()
    (project.root / "out").chmod(0o555)
    try:
        result = run(cli, project, "build")
    finally:
        (project.root / "out").chmod(0o755)
    assert result.code == 1
    assert "permission denied" in result.err.lower()


def test_a_stage_that_hits_a_bug_reports_one_line_and_logs_the_traceback(cli, project, monkeypatch):
    import tactilemake.tasks.heights as heights

    def broken(*args):
        raise KeyError("oops")

    monkeypatch.setattr(heights, "run", broken)
    result = run(cli, project, "build")
    assert result.code == 1
    assert (
        "t:heights: internal error (KeyError: 'oops'); this is a bug, please report it with the traceback in"
        in result.out
    )
    assert "KeyError: 'oops'" in (project.root / "out" / ".tactilemake-errors.log").read_text()


def test_a_layer_too_crowded_for_one_guide_page_continues_on_more_pages(tmp_path):
    import numpy as np

    from tactilemake.core.artifacts import LayerSet, Nesting, Piece, Placement, Sheet
    from tactilemake.tasks import guide
    from tactilemake.tasks.base import Job, TaskContext

    def rect(x, y):
        return np.array([[x, y], [x + 1.5, y], [x + 1.5, y + 4], [x, y + 4]], dtype=float)

    pieces = tuple(Piece(f"0.{k}", rect(2 * k % 190, 5 * (k // 95)), number=k) for k in range(1, 241))
    layers = LayerSet(200.0, 100.0, pieces, tuple(p.id for p in pieces))
    placements = tuple(
        Placement(p.id, 0, 0.0, 10.0 + 19 * (k % 30) - p.outer[0, 0], 10.0 + 40 * (k // 30) - p.outer[0, 1])
        for k, p in enumerate(pieces)
    )
    nesting = Nesting((Sheet(0, 600.0, 400.0, placements, 0.01, False),), 0.01, (), 2.2, 5.0, (600.0, 400.0))
    job = Job(
        "t:guide",
        "guide",
        "t",
        "specs/t.yaml",
        {},
        guide.Params(),
        {"title": "T", "artist": None, "year": None},
        (),
        (),
        str(tmp_path),
        "k",
    )
    guide.run(TaskContext(job, "key"), guide.Params(), layers, nesting)
    # The layer: its drawing, a page more of the list, five detail pages; the sheet map: its
    # drawing and two pages more of its list. All of them in the PDF.
    assert sorted(p.name for p in (tmp_path / "guide").iterdir()) == [
        "layer-00-02.svg",
        "layer-00-03.svg",
        "layer-00-04.svg",
        "layer-00-05.svg",
        "layer-00-06.svg",
        "layer-00-07.svg",
        "layer-00.svg",
        "sheet-01-02.svg",
        "sheet-01-03.svg",
        "sheet-01.svg",
    ]
    assert len(re.findall(rb"/Type\s*/Page(?!s)", (tmp_path / "guide.pdf").read_bytes())) == 10
