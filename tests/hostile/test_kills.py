"""A killed build (SIGKILL, or SIGTERM as a CI job cancelled) may leave work to redo, never a
result that differs from a clean build, and never an output called up to date that is stale.

The reproduction of issue 7: build, change a depth arrow, start a build and kill it part-way,
change the arrow back, build: every file must equal a clean build of the spec as it is.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import UP_TO_DATE, make_project, tree_bytes

pytestmark = pytest.mark.slow


def popen(root: Path, *args: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "tactilemake", "-C", str(root), "build", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """A clean build of the tiny project."""
    root = tmp_path_factory.mktemp("reference") / "proj"
    project = make_project(root)
    assert subprocess.run([sys.executable, "-m", "tactilemake", "-C", str(root), "build"]).returncode == 0
    return project


def outputs(root: Path) -> dict[str, bytes]:
    return tree_bytes(root / "out" / "t")


@pytest.mark.parametrize(
    ("sig", "after"),
    [
        (signal.SIGKILL, 1),
        (signal.SIGKILL, 3),
        (signal.SIGKILL, 5),
        (signal.SIGKILL, 8),
        (signal.SIGTERM, 2),
        (signal.SIGTERM, 6),
    ],
    ids=["kill-1", "kill-3", "kill-5", "kill-8", "term-2", "term-6"],
)
def test_a_build_killed_part_way_then_reverted_equals_a_clean_build(cli, reference, tmp_path, sig, after):
    root = tmp_path / "proj"
    shutil.copytree(reference.root, root)
    project = make_project(root)  # the same spec and drawing, already built
    project.edit('"box >2 bg"', '"box >3 bg"')
    proc = popen(root)
    try:
        for _ in range(after):
            line = proc.stdout.readline()
            if not line.startswith("built  "):
                break
        os.kill(proc.pid, sig)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.stdout.close()
    project.edit('"box >3 bg"', '"box >2 bg"')
    result = cli("-C", str(root), "build")
    assert result.code == 0, result.err
    assert outputs(root) == outputs(reference.root)
    again = cli("-C", str(root), "build")
    assert again.out == UP_TO_DATE
    assert not list((root / "out").rglob("*.tmp"))


def test_sigterm_stops_the_build_and_says_so(tmp_path):
    project = make_project(tmp_path / "proj")
    proc = popen(project.root)
    try:
        assert proc.stdout.readline().startswith("built  t:")
        os.kill(proc.pid, signal.SIGTERM)
        rest = proc.communicate(timeout=60)[0]
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode in (130, 0)  # 0 only if the build had finished already
    assert "Traceback" not in rest


def children(pid: int) -> list[int]:
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                status = (entry / "status").read_text()
            except OSError:
                continue
            if f"\nPPid:\t{pid}\n" in status:
                out.append(int(entry.name))
    return out


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs /proc (Linux)")
def test_killing_a_parallel_build_leaves_no_worker_running(tmp_path):
    import time

    from test_build_e2e import grid_project

    project = grid_project(tmp_path / "proj")
    proc = popen(project.root, "-j", "2")
    try:
        workers: list[int] = []
        deadline = time.monotonic() + 60
        while len(workers) < 2 and time.monotonic() < deadline and proc.poll() is None:
            workers = children(proc.pid)
            time.sleep(0.05)
        assert len(workers) >= 2, "the build did not start its workers"
        time.sleep(0.5)  # let them take up tasks
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.stdout.close()
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(Path(f"/proc/{w}").exists() for w in workers):
        time.sleep(0.1)
    alive = [
        w
        for w in workers
        if Path(f"/proc/{w}").exists() and "State:\tZ" not in Path(f"/proc/{w}/status").read_text()
    ]
    assert alive == [], "workers outlived the build they belonged to"
