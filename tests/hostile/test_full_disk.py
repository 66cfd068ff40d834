"""A full disk: the build stops with one clear line, leaves no half-written file, and the next
build, with room again, gives the clean result. Runs on a small tmpfs (skipped where this
machine cannot mount one, e.g. without root)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest
from conftest import make_project, tree_bytes

pytestmark = pytest.mark.slow


@pytest.fixture
def small_disk(tmp_path):
    mount = tmp_path / "disk"
    mount.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4m", "tmpfs", str(mount)], capture_output=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.decode().strip()}")
    yield mount
    subprocess.run(["umount", str(mount)], check=False)


def build(root):
    return subprocess.run(
        [sys.executable, "-m", "tactilemake", "-C", str(root), "build"], capture_output=True, text=True
    )


def test_a_full_disk_is_a_clear_error_and_the_next_build_is_clean(small_disk, tmp_path):
    reference = make_project(tmp_path / "reference")
    assert build(reference.root).returncode == 0
    project = make_project(small_disk / "proj")
    free = shutil.disk_usage(small_disk).free
    filler = small_disk / "filler"
    filler.write_bytes(b"\0" * (free - 60_000))  # room for a few outputs only
    full = build(project.root)
    assert full.returncode == 1
    text = full.stdout + full.stderr
    assert "Traceback" not in text
    assert "No space left on device" in text and "the disk is full; free some space and build again" in text
    assert not list((project.root / "out").rglob("*.tmp"))
    filler.unlink()
    again = build(project.root)
    assert again.returncode == 0, again.stdout + again.stderr
    assert tree_bytes(project.root / "out" / "t") == tree_bytes(reference.root / "out" / "t")
    os.sync()
