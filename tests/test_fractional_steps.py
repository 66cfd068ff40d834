"""A layered depth diagram is cut from whole sheets: it refuses a fractional depth step."""

from __future__ import annotations

import pytest


@pytest.mark.parametrize("command", ["validate", "build"])
def test_the_layered_kind_refuses_a_fractional_step(cli, project, command):
    project.edit('"box >2 bg"', '"box >1.5 bg"')
    result = cli("-C", str(project.root), command)
    assert result.code == 1
    assert result.err == (
        "specs/t.yaml:11: depth[1]: relation 'box >1.5 bg' steps 1.5 layers; a layered depth "
        "diagram is cut from whole sheets, so write a whole number of layers (fractional steps are for "
        "textured reliefs: give them a spec of their own)\n"
    )
    assert not (project.root / "out").exists()


def test_a_whole_step_written_with_a_point_builds_as_before(cli, project):
    project.edit('"box >2 bg"', '"box >2.0 bg"')
    assert cli("-C", str(project.root), "validate").code == 0
