"""Atomic writes: a target is either its old or its new content, and no temporary outlives a build."""

from __future__ import annotations

import os

import pytest

from tactilemake.core.files import atomic_open, read_json, write_json, write_text


def test_write_leaves_only_the_target(tmp_path):
    target = tmp_path / "sub" / "manifest.json"
    write_json(target, {"a": [1, 2]})
    assert read_json(target) == {"a": [1, 2]}
    assert target.read_text() == '{\n "a": [\n  1,\n  2\n ]\n}\n'
    assert [p.name for p in target.parent.iterdir()] == ["manifest.json"]


def test_failed_write_keeps_the_old_content(tmp_path):
    target = tmp_path / "layer-01.svg"
    write_text(target, "old")
    with pytest.raises(RuntimeError), atomic_open(target, "w") as f:
        f.write("half a fi")
        raise RuntimeError("killed")
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["layer-01.svg"]


def test_next_write_clears_what_a_killed_writer_left(tmp_path):
    target = tmp_path / "labels.npy"
    stale = tmp_path / ".labels.npy.4242.tmp"  # a writer killed with SIGKILL cannot clean up
    stale.write_bytes(b"partial")
    other = tmp_path / ".areas.json.4242.tmp"
    other.write_bytes(b"partial")
    write_text(target, "new")
    assert not stale.exists()
    assert other.exists(), "only the temporaries of the file being written are its to clear"
    assert target.read_text() == "new"


def test_a_running_writers_temporary_is_left_alone(tmp_path):
    """Two builds at once: one must not delete the file the other is writing."""
    target = tmp_path / "nest.json"
    busy = tmp_path / f".nest.json.{os.getppid()}.0a1b2c3d.tmp"  # a live process (our parent)
    busy.write_bytes(b"being written")
    write_text(target, "{}")
    assert busy.exists()


def test_fsync_is_skipped_only_when_asked(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(os, "fsync", lambda fd: calls.append(fd))
    monkeypatch.delenv("TACTILEMAKE_NO_FSYNC")
    write_text(tmp_path / "a.svg", "<svg/>")
    monkeypatch.setenv("TACTILEMAKE_NO_FSYNC", "1")
    write_text(tmp_path / "b.svg", "<svg/>")
    assert len(calls) == 1
