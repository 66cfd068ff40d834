"""Damaged or hand-edited files are rebuilt, never called up to date: targets are checked by
content against each task's receipt, and the no-op record is not fooled by restored times."""

from __future__ import annotations

import io
import os

import pytest
from conftest import TASKS, make_project, tree_bytes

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
    assert rebuilt(cli, built) == TASKS[1:]


@pytest.mark.parametrize("name", [".tactilemake-noop.json", ".tactilemake-state.json"])
@pytest.mark.parametrize("content", [b"", b"{not json", b"[1, 2]", b'{"x": 1}'])
def test_a_malformed_record_or_state_is_survived(cli, built, name, content):
    (built.root / "out" / name).write_bytes(content)
    result = cli("-C", str(built.root), "build")
    assert result.code == 0, result.err
    assert "Traceback" not in result.err + result.out
