"""Title, artist and year in every file that carries metadata (docs/spec.md): each format is
parsed back with a reader of its own and the values compared, XML-special characters included."""

from __future__ import annotations

import io
import re
import xml.etree.ElementTree as ET

import ezdxf
import numpy as np
from PIL import Image

from tactilemake.core.artifacts import Piece
from tactilemake.io.pdf import pages_pdf
from tactilemake.io.png import png_bytes
from tactilemake.io.sheets import sheet_dxf
from tactilemake.io.svg import NAMESPACES, read_metadata, svg_document
from tactilemake.stages.cutorder import sheet_paths
from tactilemake.stages.nesting import nest_pieces

TITLE = 'Virgin & Child <1512> "Alba"'
ARTIST = "Raffaello Sanzio & workshop"
META = {"title": TITLE, "artist": ARTIST, "year": "c. 1511", "spec": "alba", "inputs-sha256": "ab12"}
SVG = "{http://www.w3.org/2000/svg}"
RDF, CC, DC, TM = (f"{{{NAMESPACES[k]}}}" for k in ("rdf", "cc", "dc", "tm"))


def document(metadata=META) -> str:
    return svg_document(width="10", height="5", title=f"{TITLE}: layer 1", metadata=metadata, body=[])


def test_svg_metadata_is_rdf_as_inkscape_writes_it():
    svg = document()
    root = ET.fromstring(svg)
    assert root.find(f"{SVG}title").text == f"{TITLE}: layer 1"
    (metadata,) = root.findall(f"{SVG}metadata")
    # Nothing but rdf:RDF directly in <metadata>: Inkscape warns about any other element there.
    assert [child.tag for child in metadata] == [f"{RDF}RDF"]
    (work,) = metadata[0]
    assert work.tag == f"{CC}Work" and work.get(f"{RDF}about") == ""
    assert [(e.tag, e.text) for e in work][:5] == [
        (f"{DC}format", "image/svg+xml"),
        (f"{DC}type", None),
        (f"{DC}title", TITLE),
        (f"{DC}date", "c. 1511"),
        (f"{DC}creator", None),
    ]
    assert work.find(f"{DC}type").get(f"{RDF}resource") == "http://purl.org/dc/dcmitype/StillImage"
    assert work.find(f"{DC}creator/{CC}Agent/{DC}title").text == ARTIST
    assert [(e.tag, e.text) for e in work][5:] == [(f"{TM}spec", "alba"), (f"{TM}inputs-sha256", "ab12")]
    # The namespaces Inkscape declares for its metadata, with the URIs it uses.
    for prefix, uri in [
        ("dc", "http://purl.org/dc/elements/1.1/"),
        ("cc", "http://creativecommons.org/ns#"),
        ("rdf", "http://www.w3.org/1999/02/22-rdf-syntax-ns#"),
    ]:
        assert f'xmlns:{prefix}="{uri}"' in svg.split(">", 2)[1]
    assert "&amp; Child &lt;1512&gt;" in svg
    assert read_metadata(svg) == META


def test_svg_without_artist_or_year_leaves_them_out():
    svg = document({"title": "Untitled", "spec": "u"})
    work = ET.fromstring(svg).find(f"{SVG}metadata/{RDF}RDF/{CC}Work")
    assert work.find(f"{DC}creator") is None and work.find(f"{DC}date") is None
    assert read_metadata(svg) == {"title": "Untitled", "spec": "u"}


def test_svg_metadata_key_must_be_an_xml_name():
    import pytest

    with pytest.raises(ValueError, match="metadata key 'a b' is not an XML name"):
        document({"a b": "x"})


def test_dxf_header_carries_them_as_custom_properties(tmp_path):
    pieces = [Piece("1.1", np.array([[0, 0], [10, 0], [10, 10], [0, 10]], dtype=float))]
    drawing = sheet_paths(pieces, nest_pieces(pieces), 0)
    meta = {**META, "title": "two\nlines & <more>"}
    data = sheet_dxf(drawing, metadata=meta)
    assert sheet_dxf(drawing, metadata=meta) == data
    (tmp_path / "s.dxf").write_bytes(data)
    doc = ezdxf.readfile(tmp_path / "s.dxf")
    assert list(doc.header.custom_vars) == [("title", "two lines & <more>"), *list(META.items())[1:]]
    assert doc.header["$INSUNITS"] == 4


def test_png_text_chunks():
    image = np.zeros((3, 4), dtype=np.uint8)
    data = png_bytes(image, META, description="a height map")
    assert png_bytes(image, META, description="a height map") == data
    with Image.open(io.BytesIO(data)) as im:
        assert im.text == {
            "Title": TITLE,
            "Author": ARTIST,
            "Creation Time": "c. 1511",
            "Description": "a height map",
            "Software": "tactilemake",
            "tactilemake:spec": "alba",
            "tactilemake:inputs-sha256": "ab12",
        }
    assert b"tEXtTitle\0" + TITLE.encode("latin-1") in data


def test_png_text_beyond_latin_1_goes_into_an_itxt_chunk():
    data = png_bytes(np.zeros((2, 2), dtype=np.uint8), {"title": "Мадонна", "artist": "Rafaël"})
    with Image.open(io.BytesIO(data)) as im:
        assert (im.text["Title"], im.text["Author"]) == ("Мадонна", "Rafaël")
    assert b"iTXtTitle" in data and b"tEXtAuthor\0Rafa\xebl" in data


def pdf_info(pdf: bytes) -> dict[str, str]:
    """The document information dictionary of a plain (PDF 1.4, no object streams) file."""
    (ref,) = re.findall(rb"/Info (\d+) 0 R", pdf)
    body = re.search(rb"\n" + ref + rb" 0 obj\s*<<(.*?)>>\s*endobj", pdf, re.S).group(1)
    info = {}
    for key, literal, hexa in re.findall(rb"/(\w+)\s*(?:\(((?:\\.|[^\\)])*)\)|<([0-9A-Fa-f]*)>)", body):
        if hexa:
            raw = bytes.fromhex(hexa.decode())
            info[key.decode()] = (
                raw[2:].decode("utf-16-be") if raw[:2] == b"\xfe\xff" else raw.decode("latin-1")
            )
        else:
            info[key.decode()] = re.sub(rb"\\(.)", rb"\1", literal).decode("latin-1")
    return info


def test_pdf_information_dictionary():
    page = document()
    pdf = pages_pdf([page], title=f"{TITLE}: assembly guide", author="Raphaël", subject="of alba")
    assert pages_pdf([page], title=f"{TITLE}: assembly guide", author="Raphaël", subject="of alba") == pdf
    info = pdf_info(pdf)
    assert {k: info[k] for k in ("Title", "Author", "Subject", "Creator")} == {
        "Title": f"{TITLE}: assembly guide",
        "Author": "Raphaël",
        "Subject": "of alba",
        "Creator": "tactilemake",
    }
    assert info["CreationDate"].removeprefix("D:").startswith("20000101000000")  # PDF_DATE, not now


def test_pdf_with_parentheses_in_the_title():
    info = pdf_info(pages_pdf([document()], title="Study (after Raphael) \\ 2"))
    assert info["Title"] == "Study (after Raphael) \\ 2"
    assert "Author" not in info


def test_every_output_of_a_build_carries_title_artist_and_year(cli, tmp_path):
    from conftest import SPEC, make_project

    identity = 'title: "Virgin & Child <1512> \\"Alba\\""\nartist: Raphaël & workshop\nyear: 1511'
    project = make_project(tmp_path / "p", SPEC.replace("title: Test", identity))
    assert cli("-C", str(project.root), "build").code == 0
    out = project.output
    work = {"title": TITLE, "artist": "Raphaël & workshop", "year": "1511"}
    svgs = (
        sorted(out.glob("layers/*.svg")) + sorted(out.glob("sheets/*.svg")) + sorted(out.glob("guide/*.svg"))
    )
    # Three layers, one cut sheet; the guide's three layer pages and its sheet map (two pages).
    assert [p.name for p in svgs] == [
        *(f"layer-{i:02d}.svg" for i in range(3)),
        "sheet-01.svg",
        *(f"layer-{i:02d}.svg" for i in range(3)),
        "sheet-01-02.svg",
        "sheet-01.svg",
    ]
    for svg in svgs:
        meta = read_metadata(svg.read_bytes())
        assert {k: meta[k] for k in work} == work, svg
        assert meta["spec"] == "t" and meta["generator"].startswith("tactilemake ")
    doc = ezdxf.readfile(out / "sheets" / "sheet-01.dxf")
    assert dict(doc.header.custom_vars) == {
        **work,
        "spec": "t",
        "task": "t:sheets",
        "generator": dict(doc.header.custom_vars)["generator"],
        "inputs-sha256": dict(doc.header.custom_vars)["inputs-sha256"],
    }
    with Image.open(out / "preview.png") as im:
        assert (im.text["Title"], im.text["Author"], im.text["Creation Time"]) == (
            TITLE,
            work["artist"],
            "1511",
        )
    info = pdf_info((out / "guide.pdf").read_bytes())
    assert (info["Title"], info["Author"]) == (f"{TITLE}: assembly guide", work["artist"])
    assert info["Subject"].startswith(
        f"assembly guide of {TITLE}, Raphaël & workshop, 1511; spec t, inputs-sha256 "
    )
    manifest = project.manifest()
    assert (manifest["title"], manifest["artist"], manifest["year"]) == (TITLE, work["artist"], 1511)
