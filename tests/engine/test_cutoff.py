"""Early cutoff: a task whose output comes out byte-identical leaves the tasks after it up to
date, because their keys depend on the content of what they read, not on upstream configuration.

Each case edits the built tiny project, builds again, and checks which tasks ran (from
``build --json``) and that ``out/t`` is byte for byte what a clean build of the edited project
makes, receipts included.
"""

from __future__ import annotations

import io
import shutil
from pathlib import Path

import pytest
from conftest import CHANGED, SPEC, TASKS, Project, make_project, restore_build, tree_bytes

from tactilemake.cli import main

REDUNDANT = ('  - "box >2 bg"\n', '  - "box >2 bg"\n  - "box > bg"\n')  # box >2 bg already says it
SEED_MOVED = ("  bg: [5, 5]", "  bg: [6, 5]")  # the same area: its labels are those of before
REAL = ('"box >2 bg"', '"box >3 bg"')  # box one layer higher: every later stage sees it


def resave(png: Path) -> None:
    """Save the edge PNG again with the same pixels: other compression, a text chunk."""
    from PIL import Image, PngImagePlugin

    with Image.open(png) as im:
        im.load()
        pixels = im.copy()
    info = PngImagePlugin.PngInfo()
    info.add_text("Software", "an image editor")
    before = png.read_bytes()
    pixels.save(png, compress_level=1, pnginfo=info)
    assert png.read_bytes() != before


def edit(project: Project, case: str) -> None:
    if case == "redundant-relation":
        project.edit(*REDUNDANT)
    elif case == "seed-moved":
        project.edit(*SEED_MOVED)
    elif case == "png-resaved":
        resave(project.edges)
    elif case == "real-change":
        project.edit(*REAL)
    else:
        raise AssertionError(case)


def clean_build(where: Path, project: Project) -> Path:
    """``out/t`` of a clean build of ``project``'s spec and drawing, made in ``where``."""
    from tactilemake import api

    clean = make_project(where, project.spec.read_text(encoding="utf-8"))
    shutil.copyfile(project.edges, clean.edges)
    assert api.build(clean.root, stream=io.StringIO()).ok
    return clean.root / "out" / "t"


def statuses(cli, project: Project, *extra: str) -> dict[str, str]:
    result = cli("-C", str(project.root), "build", "--json", *extra)
    assert result.code == 0, result.err
    return result.statuses()


@pytest.mark.parametrize(
    ("case", "jobs", "ran"),
    [
        ("redundant-relation", 1, ["t:heights"]),
        ("seed-moved", 1, ["t:areas"]),
        ("seed-moved", 2, ["t:areas"]),
        ("png-resaved", 1, ["t:areas"]),
        ("real-change", 1, CHANGED),
    ],
)
def test_only_the_tasks_whose_output_can_change_run(cli, built, tmp_path, case, jobs, ran):
    edit(built, case)
    got = statuses(cli, built, "-j", str(jobs))
    assert got == {name: "run" if name in ran else "up-to-date" for name in TASKS}
    assert tree_bytes(built.root / "out" / "t") == tree_bytes(clean_build(tmp_path / "clean", built))
    # And the build after that is a no-op.
    assert statuses(cli, built) == dict.fromkeys(TASKS, "up-to-date")


def test_a_cut_off_task_still_runs_once_what_it_reads_changes(cli, built):
    """After a redundant relation cut relief off, a real change still reaches it."""
    edit(built, "redundant-relation")
    assert statuses(cli, built)["t:relief"] == "up-to-date"
    built.edit(*REAL)
    got = statuses(cli, built)
    assert [name for name in TASKS if got[name] == "run"] == CHANGED


def test_a_build_whose_doit_state_was_lost_reruns_what_read_other_bytes(cli, tiny_build, tmp_path):
    """doit saves its state only when its run ends. Build a real change, put doit's state of the
    build before back (as a SIGKILL before the save leaves it), revert the change, build: heights
    goes back to the bytes of before, and with them the same bytes as doit's state recorded; the
    tasks after it must still see that what they last read was other bytes, and run again."""
    project = restore_build(tiny_build)
    state = project.root / "out" / ".tactilemake-state.json"
    saved = state.read_bytes()
    project.edit(*REAL)
    assert main(["-C", str(project.root), "build"]) == 0
    state.write_bytes(saved)
    project.write(SPEC)
    (project.root / "out" / ".tactilemake-noop.json").unlink()
    got = statuses(cli, project)
    assert [name for name in TASKS if got[name] == "run"] == CHANGED
    _, pristine = tiny_build
    assert tree_bytes(project.root / "out" / "t") == tree_bytes(pristine / "out" / "t")


def test_an_artifact_records_its_content_not_the_configuration_that_made_it(built):
    """The key in an artifact's JSON is the digest of its data, so a seed moved within its area
    saves the very same areas.json; the inputs hash, which does change, is in the receipt."""
    import json

    areas = built.root / "out" / "t" / ".build" / "areas" / "areas.json"
    receipt = built.root / "out" / "t" / ".build" / "receipts" / "areas.json"
    before, key_before = areas.read_bytes(), json.loads(receipt.read_text())["key"]
    edit(built, "seed-moved")
    assert main(["-C", str(built.root), "build"]) == 0
    assert areas.read_bytes() == before
    assert json.loads(receipt.read_text())["key"] != key_before
