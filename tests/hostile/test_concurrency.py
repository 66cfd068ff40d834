"""Two builds of one project at once: the second waits for the first, both succeed, and the
outputs are those of a single clean build."""

from __future__ import annotations

import subprocess
import sys

import pytest
from conftest import make_project, tree_bytes

pytestmark = pytest.mark.slow


def test_two_builds_at_once_both_succeed_with_the_clean_result(tmp_path):
    project = make_project(tmp_path / "proj")
    reference = make_project(tmp_path / "reference")

    def cmd(root, *args):
        return [sys.executable, "-m", "tactilemake", "-C", str(root), "build", *args]

    assert subprocess.run(cmd(reference.root), capture_output=True).returncode == 0
    for round in range(3):
        procs = [
            subprocess.Popen(cmd(project.root, *jobs), stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
            for jobs in ([], ["-j", "2"])
        ]
        outs = [p.communicate(timeout=120)[0].decode() for p in procs]
        assert [p.returncode for p in procs] == [0, 0], outs
        assert all("Traceback" not in o for o in outs)
        assert tree_bytes(project.root / "out" / "t") == tree_bytes(reference.root / "out" / "t")
        old, new = ('"box >2 bg"', '"box >1 bg"') if round % 2 == 0 else ('"box >1 bg"', '"box >2 bg"')
        project.edit(old, new)
        reference.edit(old, new)
        assert subprocess.run(cmd(reference.root), capture_output=True).returncode == 0
