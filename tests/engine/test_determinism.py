"""The determinism gate: a sample built twice, in two processes with other hash seeds."""

from __future__ import annotations

import pytest
from conftest import make_project

from tactilemake.cli import main


@pytest.mark.slow
def test_the_tiny_project_is_deterministic(tmp_path, capsys):
    project = make_project(tmp_path / "p")
    assert main(["-C", str(project.root), "verify-determinism", "--sample", "5"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("specs/t.yaml: ") and out[0].endswith(" files, identical")
    files = int(out[0].split(": ")[1].split(" ")[0])
    assert files > 20  # outputs, intermediates and receipts
    assert out[1] == f"1 specs built twice, {files} files compared: deterministic"
    assert not (project.root / "out").exists()  # built in scratch folders only


def test_differences_are_found(tmp_path):
    """Two trees that differ in one file, and in a file only one of them has."""
    from tactilemake.engine.determinism import _tree, differences

    a, b = tmp_path / "a", tmp_path / "b"
    for root, text in ((a, "1"), (b, "2")):
        (root / "x").mkdir(parents=True)
        (root / "x" / "same.json").write_text("{}")
        (root / "x" / "other.json").write_text(text)
    (b / "x" / "extra.json").write_text("{}")
    assert differences(_tree(a), _tree(b)) == ["x/extra.json", "x/other.json"]
    assert differences(_tree(a), _tree(a)) == []


def test_the_sample_size_is_checked(tmp_path, capsys):
    project = make_project(tmp_path / "p")
    assert main(["-C", str(project.root), "verify-determinism", "--sample", "0"]) == 1
    assert capsys.readouterr().err == "--sample must be at least 1, got 0\n"
