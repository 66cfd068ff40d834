"""Damaged or hand-edited files are rebuilt, never called up to date: targets are checked by
content against each task's receipt, and the no-op record is not fooled by restored times."""

from __future__ import annotations

import io
import os

import pytest
from conftest import CHANGED, make_project, tree_bytes

LDD = "layered-depth-diagram"


@pytest.fixture(scope="module")
def clean(tmp_path_factory):
    from tactilemake import api

    project = make_project(tmp_path_factory.mktemp("clean") / "proj")
    assert api.build(project.root, stream=io.StringIO()).ok
    return project


def same_edit(path, old: bytes, new: bytes):
    """Edit ``path`` keeping its size and restoring its modification time, as rsync -a or
    cp -p would leave it."""
    st = os.stat(path)
    data = path.read_bytes()
    assert len(old) == len(new) and old in data
    path.write_bytes(data.replace(old, new, 1))
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))


def rebuilt(cli, project) -> list[str]:
    result = cli("-C", str(project.root), "build", "--json")
    assert result.code == 0, result.err
    return [name for name, status in result.statuses().items() if status == "run"]


@pytest.mark.parametrize(
    ("damage", "reruns"),
    [
        ("hand-edited-manifest", ["t:manifest"]),
        ("empty-dxf", ["t:sheets"]),
        ("truncated-pdf", ["t:guide"]),
        ("truncated-intermediate", ["t:layers"]),  # rebuilt to the same bytes: nothing after it reruns
        ("deleted-layer-svg", ["t:layer-svgs"]),
    ],
)
def test_damage_is_rebuilt_to_the_clean_bytes(cli, clean, built, damage, reruns):
    out = built.root / "out" / "t"
    if damage == "hand-edited-manifest":
        same_edit(out / LDD / "manifest.json", b'"spec": "t"', b'"spec": "u"')
    elif damage == "empty-dxf":
        (out / LDD / "sheets" / "sheet-01.dxf").write_bytes(b"")
    elif damage == "truncated-pdf":
        pdf = out / LDD / "guide.pdf"
        pdf.write_bytes(pdf.read_bytes()[:100])
    elif damage == "truncated-intermediate":
        layers = out / ".build" / "layers" / "layers.json"
        layers.write_bytes(layers.read_bytes()[:50])
    elif damage == "deleted-layer-svg":
        (out / LDD / "layers" / "layer-01.svg").unlink()
    assert rebuilt(cli, built) == reruns
    assert tree_bytes(out) == tree_bytes(clean.root / "out" / "t")


def test_a_same_size_spec_edit_with_its_old_time_is_seen(cli, built):
    same_edit(built.spec, b'"box >2 bg"', b'"box >1 bg"')
    assert rebuilt(cli, built) == CHANGED


@pytest.mark.parametrize("name", [".tactilemake-noop.json", ".tactilemake-state.json"])
@pytest.mark.parametrize("content", [b"", b"{not json", b"[1, 2]", b'{"x": 1}'])
def test_a_malformed_record_or_state_is_survived(cli, built, name, content):
    (built.root / "out" / name).write_bytes(content)
    result = cli("-C", str(built.root), "build")
    assert result.code == 0, result.err
    assert "Traceback" not in result.err + result.out


SVG = """<svg xmlns="http://www.w3.org/2000/svg" width="30mm" height="20mm" viewBox="0 0 60 40">
<g fill="none" stroke="black"><rect x="0.5" y="0.5" width="59" height="39"/><path d="M30.5,0 V40"/>
<rect x="10.5" y="10.5" width="10" height="9"/></g></svg>
"""


def test_a_same_size_edit_of_a_drawing_with_its_old_time_is_rebuilt(cli, tmp_path):
    """doit's own md5 check trusts an unchanged modification time; cp -p or rsync -a restore one."""
    from conftest import SPEC

    spec = SPEC.replace("edges: edges.png", "edges: edges.svg")
    project, reference = (make_project(tmp_path / name, spec) for name in ("proj", "reference"))
    (project.root / "specs" / "edges.svg").write_text(SVG)
    assert cli("-C", str(project.root), "build").code == 0
    same_edit(project.root / "specs" / "edges.svg", b'x="10.5"', b'x="12.5"')
    (project.root / "out" / ".tactilemake-noop.json").unlink()  # the full build must see it too
    assert rebuilt(cli, project)[:1] == ["t:areas"]
    (reference.root / "specs" / "edges.svg").write_text(SVG.replace('x="10.5"', 'x="12.5"'))
    assert cli("-C", str(reference.root), "build").code == 0
    assert tree_bytes(project.root / "out" / "t") == tree_bytes(reference.root / "out" / "t")


def test_a_file_written_just_before_a_kill_is_still_the_builds_own(cli, built):
    """A receipt names each file before it is written: killed right after, the file is taken back."""
    from tactilemake.engine import receipts

    stray = built.output / "layers" / "layer-09.svg"
    stray.write_text("<svg/>")  # as if the killed run had written it
    receipt = built.root / "out" / "t" / ".build" / "receipts" / "layer-svgs.json"
    receipts.write_pending(receipt, receipts.read(receipt), [stray], built.root)
    assert rebuilt(cli, built) == ["t:layer-svgs"]
    assert not stray.exists()


@pytest.mark.parametrize("kind", ["fifo", "dev-zero"])
def test_a_strange_no_op_record_is_ignored(cli, built, kind):
    record = built.root / "out" / ".tactilemake-noop.json"
    record.unlink()
    os.mkfifo(record) if kind == "fifo" else record.symlink_to("/dev/zero")
    result = cli("-C", str(built.root), "build")
    assert result.code == 0, result.err
    assert record.is_file() and not record.is_symlink()


def test_a_linked_doit_state_is_refused(cli, built, tmp_path):
    state = built.root / "out" / ".tactilemake-state.json"
    elsewhere = tmp_path / "elsewhere.json"
    elsewhere.write_text("{}")
    state.unlink()
    state.symlink_to(elsewhere)
    (built.root / "out" / ".tactilemake-noop.json").unlink()
    result = cli("-C", str(built.root), "build")
    assert result.code == 1
    assert "out/.tactilemake-state.json is not a plain file" in result.out + result.err
    assert elsewhere.read_text() == "{}"


def test_a_state_of_the_wrong_shape_is_dropped(cli, built):
    (built.root / "out" / ".tactilemake-state.json").write_text('{"t:areas": 5}')
    (built.root / "out" / ".tactilemake-noop.json").write_text('{"x": 5}')
    result = cli("-C", str(built.root), "build")
    assert result.code == 0, result.out + result.err
