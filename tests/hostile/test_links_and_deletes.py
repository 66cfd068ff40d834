"""The build deletes only files it wrote, never through a symbolic link, and writes into no
linked folder: a laser PC's shared folder linked into out/ keeps every file."""

from __future__ import annotations

import os

import pytest

LDD = "layered-depth-diagram"


@pytest.fixture
def share(tmp_path):
    """A folder outside the project with a file the build never wrote."""
    folder = tmp_path / "laser-share"
    folder.mkdir()
    (folder / "job-from-yesterday.svg").write_text("<svg/>")
    return folder


def build(cli, project):
    return cli("-C", str(project.root), "build")


@pytest.mark.parametrize("link", ["out", "out/t", "out/t/.build", f"out/t/{LDD}", f"out/t/{LDD}/sheets"])
def test_a_linked_folder_is_refused_and_nothing_behind_it_is_touched(cli, project, share, link):
    if link != "out":
        assert build(cli, project).code == 0
    target = project.root / link
    if target.exists():
        for f in sorted(target.rglob("*"), reverse=True):
            f.rmdir() if f.is_dir() else f.unlink()
        target.rmdir()
    target.parent.mkdir(parents=True, exist_ok=True)
    target.symlink_to(share, target_is_directory=True)
    project.edit('"box >2 bg"', '"box >1 bg"')  # something to rebuild
    result = build(cli, project)
    assert result.code == 1
    assert f"{link} is a symbolic link (to {share})" in result.err
    assert "Traceback" not in result.err
    assert sorted(p.name for p in share.iterdir()) == ["job-from-yesterday.svg"]


def test_clean_deletes_only_what_the_build_wrote(cli, project):
    assert build(cli, project).code == 0
    mine = project.output / "sheets" / "my-notes.txt"
    mine.write_text("keep me")
    result = cli("-C", str(project.root), "clean", "specs/t.yaml")
    assert result.code == 0
    assert mine.read_text() == "keep me"
    assert "left 1 file that no build wrote: out/t/layered-depth-diagram/sheets/my-notes.txt" in result.out
    assert [p.name for p in project.output.rglob("*") if p.is_file()] == ["my-notes.txt"]


def test_a_stray_file_in_a_writer_folder_is_kept_and_named(cli, project):
    assert build(cli, project).code == 0
    stray = project.output / "layers" / "layer-09.svg"
    stray.write_text("<svg/>")
    project.edit('"box >2 bg"', '"box >1 bg"')
    result = build(cli, project)
    assert result.code == 0
    assert stray.exists()
    assert "holds files this build did not write, left alone: layer-09.svg" in result.out


def test_fewer_layers_delete_the_old_layer_files_the_build_wrote(cli, project):
    assert build(cli, project).code == 0
    assert (project.output / "layers" / "layer-02.svg").exists()
    project.edit('"box >2 bg"', '"box >1 bg"')
    assert build(cli, project).code == 0
    assert sorted(p.name for p in (project.output / "layers").iterdir()) == ["layer-00.svg", "layer-01.svg"]


def test_a_file_replaced_by_a_link_is_not_followed(cli, project, share):
    assert build(cli, project).code == 0
    manifest = project.output / "manifest.json"
    manifest.unlink()
    os.symlink(share / "job-from-yesterday.svg", manifest)
    result = build(cli, project)
    assert result.code == 0
    assert (share / "job-from-yesterday.svg").read_text() == "<svg/>"
    assert not manifest.is_symlink() and manifest.read_text().startswith("{")
