"""The shipped landscape and madonna with their braille tags, built in a copy of specs/ in
tmp_path: labels inline vs keyed, the tag files, and the laser design-rule check passing."""

from __future__ import annotations

import json
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from tactilemake.cli import main

SPECS = Path(__file__).resolve().parents[1] / "specs"
LDD = "layered-depth-diagram"

pytestmark = pytest.mark.slow  # the layered stages of two exhibits


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("tags")
    shutil.copytree(SPECS, root / "specs", ignore=shutil.ignore_patterns("out"))
    tasks = [f"{s}:{t}" for s in ("landscape", "madonna") for t in ("tag-files", "drc-laser")]
    assert main(["-C", str(root), "build", *tasks]) == 0
    return root


@pytest.mark.parametrize(("spec", "inline", "keyed"), [("landscape", 8, 5), ("madonna", 10, 7)])
def test_inline_and_keyed_counts_and_the_check(built, spec, inline, keyed):
    tags = json.loads((built / "out" / spec / ".build" / "label-tags" / "tags.json").read_text())
    assert sum(1 for t in tags["tags"] if not t["key"]) == inline
    assert sum(1 for t in tags["tags"] if t["key"]) == keyed
    assert all(t["piece"] for t in tags["tags"])  # every tag has room on its piece
    drc = json.loads((built / "out" / spec / LDD / "drc-laser.json").read_text())
    assert (drc["passed"], drc["errors"], drc["warnings"]) == (True, 0, 0)
    assert drc["measured"]["tags_inline"] == inline and drc["measured"]["tags_keyed"] == keyed
    assert drc["measured"]["tag_cell_pitch_min_mm"] == pytest.approx(6.2)
    assert drc["measured"]["least_engraving_clearance_mm"] >= 0.3
    folder = built / "out" / spec / LDD / "tags"
    assert sorted(p.name for p in folder.iterdir()) == [
        "key-plate.stl",
        "key-plate.svg",
        "tags.3mf",
        "tags.pdf",
        "tags.stl",
        "tags.svg",
    ]
    root = ET.parse(folder / "tags.svg").getroot()
    ns = {"s": "http://www.w3.org/2000/svg"}
    assert len(root.findall(".//s:g[@id='cut']/s:path", ns)) == inline + keyed


def test_printed_tags_are_closed_solids(built):
    from tactilemake.stages.meshes import is_closed, weld

    data = (built / "out" / "landscape" / LDD / "tags" / "tags.stl").read_bytes()
    count = int.from_bytes(data[80:84], "little")
    tri = np.frombuffer(
        data, dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")], offset=84, count=count
    )
    _vertices, faces = weld(tri["v"].reshape(-1, 3).astype(np.float64), np.arange(3 * count).reshape(-1, 3))
    assert is_closed(faces)
    z = tri["v"][:, :, 2]
    assert z.min() == 0.0 and z.max() == pytest.approx(1.5 + 0.48, abs=0.01)
