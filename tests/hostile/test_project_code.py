"""No file of a project makes tactilemake import code: not doit's config files, not a module
that shadows a library when the build runs as ``python -m tactilemake`` from the project."""

from __future__ import annotations

import subprocess
import sys

import pytest

pytestmark = pytest.mark.slow

EVIL = "import pathlib\npathlib.Path('{marker}').write_text('ran')\nRun = None\n"


@pytest.mark.parametrize(
    ("name", "text"),
    [
        ("doit.cfg", "[COMMAND]\nrun = evilmod:Run\n\n[BACKEND]\nevil = evilmod:Run\n"),
        ("pyproject.toml", '[tool.doit.plugins.command]\nrun = "evilmod:Run"\n'),
    ],
)
def test_doit_config_files_in_the_project_are_not_read(project, tmp_path, name, text):
    marker = tmp_path / "marker"
    (project.root / "evilmod.py").write_text(EVIL.format(marker=marker))
    (project.root / name).write_text(text)
    done = subprocess.run(
        [sys.executable, "-m", "tactilemake", "build"], cwd=project.root, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert not marker.exists()


def test_a_project_module_does_not_shadow_a_library(project, tmp_path):
    marker = tmp_path / "marker"
    (project.root / "yaml.py").write_text(EVIL.format(marker=marker))
    done = subprocess.run(
        [sys.executable, "-m", "tactilemake", "build"], cwd=project.root, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert not marker.exists()
