"""What CI reads: ``build --json`` is one JSON document on stdout whatever happens, warnings are
repeated by every build (up-to-date tasks included), and ``validate`` lists the unnamed areas a
build warns about, with seeds ready to paste into the spec."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import (
    DRC_NOTES,
    NOTES,
    SPEC,
    TASKS,
    UNLABELLED,
    UP_TO_DATE,
    WARNINGS,
    Project,
    make_project,
    tiny_edges,
)

from tactilemake import cli as cli_module
from tactilemake.core.errors import StageError

KEYS = ["ok", "summary", "tasks", "warnings", "notes", "errors"]
NOT_RUN = "not run: an upstream task failed"
#: What the tiny project's layers task says: a note (said once, by the run that makes it) and a
#: warning (said by every build), without their "note: specs/t.yaml: " prefixes.
NOTE = NOTES[0].removeprefix("note: specs/t.yaml: ")
SMALL = WARNINGS[0].removeprefix("warning: specs/t.yaml: ")
LAYERS_WARNING = {"task": "t:layers", "file": "specs/t.yaml", "message": SMALL}
#: The warning about the unnamed box of :func:`unnamed_project`, as the areas task gives it.
UNNAMED = (
    "1 unnamed area larger than merge_below_mm2 sits on layer 0; name it under 'areas' (seeds in the "
    "drawing's pixels) or close its borders:\n  unnamed_4: [44, 29]"
)


def unnamed_project(root) -> Project:
    """The tiny project with a closed box in the right half that no seed names (rows 26-33, cols 41-49)."""
    border = tiny_edges()
    border[25:35, [40, 50]] = True
    border[[25, 34], 40:51] = True
    return make_project(root, border=border)


def build_json(cli, project: Project, *args: str):
    result = cli("-C", str(project.root), "build", "--json", *args)
    return result, json.loads(result.out)


def stopped(*errors: dict) -> dict:
    return {"ok": False, "summary": None, "tasks": [], "warnings": [], "notes": [], "errors": list(errors)}


def problem(file, line, field, message) -> dict:
    return {"file": file, "line": line, "field": field, "message": message}


# ---------------------------------------------------------------------------------------------
# build --json: errors


def test_broken_yaml(cli, project):
    project.edit("title: Test", "title: [Test")
    result, report = build_json(cli, project)
    assert result.code == 1
    message = "invalid YAML: did not find expected ',' or ']'"
    assert report == stopped(problem("specs/t.yaml", 2, None, message))
    assert result.err == f"specs/t.yaml:2: {message}\n"
    assert result.out.count("\n") == 1  # one JSON document, one line


def test_spec_field_errors_of_several_files(cli, project):
    project.edit("pixel_mm: 0.5", "pixel_mm: fine")
    project.edit('"box >2 bg"', '"box >2 bgg"')
    (project.root / "specs" / "u.yaml").write_text(SPEC.replace("title: Test", "titl: Test"))
    result, report = build_json(cli, project)
    assert result.code == 1
    assert report == stopped(
        problem("specs/t.yaml", 2, "pixel_mm", "expected a number, got 'fine'"),
        problem("specs/u.yaml", 1, "titl", result.err.splitlines()[1].split("titl: ", 1)[1]),
        problem("specs/u.yaml", 1, "title", "required field is missing"),
    )
    assert result.err.splitlines() == [
        "specs/t.yaml:2: pixel_mm: expected a number, got 'fine'",
        "specs/u.yaml:1: titl: unknown key 'titl'; did you mean 'title'? (allowed: areas, artist, "
        "corrections, depth, labels, language, name, outputs, painting, part_order, pixel_mm, planes, "
        "source, textures, title, width_mm, year)",
        "specs/u.yaml:1: title: required field is missing",
    ]
    assert not (project.root / "out").exists()


def test_two_specs_with_one_name(cli, project):
    (project.root / "specs" / "u.yaml").write_text("name: t\n" + SPEC)
    result, report = build_json(cli, project)
    message = "spec name 't' is used by specs/t.yaml too; names must be unique (they name the out/ folder)"
    assert (result.code, report) == (1, stopped(problem("specs/u.yaml", None, "name", message)))
    assert result.err == f"specs/u.yaml: name: {message}\n"


def test_an_input_problem_fails_its_task_with_the_spec_line(cli, project):
    project.edit("  box: [15, 15]", "  box: [10.5, 15]")
    result, report = build_json(cli, project)
    assert result.code == 1
    message = "seed lies on a border pixel; move it into the interior of the area"
    areas, *rest = report.pop("tasks")
    assert report == {
        "ok": False,
        "summary": f"built 0, up to date 0, failed {len(TASKS)}",
        "warnings": [],
        "notes": [],
        "errors": [],
    }
    assert areas.pop("seconds") >= 0
    assert areas == {
        "name": "t:areas",
        "status": "failed",
        "message": f"specs/t.yaml:8: areas.box: {message}",
        "problems": [problem("specs/t.yaml", 8, "areas.box", message)],
    }
    assert rest == [
        {"name": name, "status": "failed", "seconds": 0.0, "message": NOT_RUN, "problems": []}
        for name in TASKS[1:]
    ]
    # The human lines go to stderr.
    assert result.err.splitlines()[1:] == [
        f"specs/t.yaml:8: areas.box: {message}",
        f"built 0, up to date 0, failed {len(TASKS)}",
    ]


def test_a_failing_task(cli, project, monkeypatch):
    import tactilemake.tasks.nest

    def fails(ctx, params, layers):
        raise StageError(ctx.job.task, "no sheet is large enough for piece 1.1; use a larger sheet_width_mm")

    monkeypatch.setattr(tactilemake.tasks.nest, "run", fails)
    result, report = build_json(cli, project)
    assert result.code == 1
    by_name = {t["name"]: t for t in report["tasks"]}
    assert [t["status"] for t in report["tasks"]] == ["run"] * 4 + ["failed"] * 11
    nest = by_name["t:nest"]
    assert (nest["message"], nest["problems"]) == (
        "t:nest: no sheet is large enough for piece 1.1; use a larger sheet_width_mm",
        [],
    )
    assert by_name["t:sheets"]["message"] == NOT_RUN
    assert sorted(by_name["t:layers"]) == ["name", "seconds", "status"]  # only failures carry a message
    assert report["notes"] == [{"task": "t:layers", "file": "specs/t.yaml", "message": NOTE}]
    assert report["warnings"] == [LAYERS_WARNING]
    assert report["summary"] == "built 4, up to date 0, failed 11"


def test_a_usage_error(cli):
    result = cli("build", "--json", "-j", "x")
    report = json.loads(result.out)
    message = "tactilemake build: error: argument -j/--jobs: invalid int value: 'x'"
    assert (result.code, report, result.err) == (
        2,
        stopped(problem(None, None, None, message)),
        message + "\n",
    )


def test_a_missing_project(cli, tmp_path):
    result = cli("-C", str(tmp_path / "nowhere"), "build", "--json")
    message = f"{tmp_path / 'nowhere'}: project directory not found"
    assert (result.code, json.loads(result.out)) == (1, stopped(problem(None, None, None, message)))


def test_ctrl_c(cli, project, monkeypatch):
    def interrupted(args, project_dir):
        raise KeyboardInterrupt

    monkeypatch.setitem(cli_module.COMMANDS, "build", interrupted)
    result, report = build_json(cli, project)
    assert (result.code, report, result.err) == (
        130,
        stopped(problem(None, None, None, "interrupted")),
        "interrupted\n",
    )


def test_a_bug(cli, project, monkeypatch):
    def broken(args, project_dir):
        raise ZeroDivisionError("bug")

    monkeypatch.setitem(cli_module.COMMANDS, "build", broken)
    result, report = build_json(cli, project)
    (line,) = result.err.splitlines()
    assert result.code == 2
    assert report == stopped(problem(None, None, None, line))
    assert line.startswith("tactilemake: internal error (ZeroDivisionError: bug); this is a bug")
    Path(line.rsplit(" ", 1)[-1]).unlink()


def test_stdout_holds_only_the_report_even_if_something_prints(cli, project, monkeypatch):
    import tactilemake.engine.runner

    remove = tactilemake.engine.runner.remove_unplanned

    def chatty(*args):
        print("a stray print during the build")
        return remove(*args)

    monkeypatch.setattr(tactilemake.engine.runner, "remove_unplanned", chatty)
    result, report = build_json(cli, project)
    assert report["ok"]
    assert result.err.splitlines()[0] == "a stray print during the build"


# ---------------------------------------------------------------------------------------------
# warnings, again and again


def test_warnings_are_repeated_on_up_to_date_builds(cli, tmp_path):
    project = unnamed_project(tmp_path / "p")
    root = str(project.root)
    first = cli("-C", root, "build")
    assert first.code == 0
    said = [line for line in first.out.splitlines() if not line.startswith("built")]
    assert said == [*f"warning: specs/t.yaml: {UNNAMED}".splitlines(), *NOTES, *WARNINGS, *DRC_NOTES]
    warnings = [{"task": "t:areas", "file": "specs/t.yaml", "message": UNNAMED}, LAYERS_WARNING]
    # The no-op build (answered from out/.tactilemake-noop.json) says the warning again ...
    result, report = build_json(cli, project)
    assert {t["status"] for t in report["tasks"]} == {"up-to-date"}
    assert (report["warnings"], report["notes"]) == (warnings, [])
    assert result.err == f"warning: specs/t.yaml: {UNNAMED}\n{UP_TO_DATE}"
    assert cli("-C", root, "build").out == f"warning: specs/t.yaml: {UNNAMED}\n{UP_TO_DATE}"
    # ... and so does a build that goes through doit's checks, every task up to date.
    (project.root / "out" / ".tactilemake-noop.json").unlink()
    result, report = build_json(cli, project)
    assert {t["status"] for t in report["tasks"]} == {"up-to-date"}
    assert (report["warnings"], report["notes"]) == (warnings, [])
    # A build that reruns a later task only still says what the areas task said.
    project.edit('"box >2 bg"', '"box >3 bg"')
    result, report = build_json(cli, project)
    assert [t["name"] for t in report["tasks"] if t["status"] == "run"] == [
        t for t in TASKS[1:] if t not in UNLABELLED
    ]
    assert report["warnings"][0] == warnings[0]
    assert [w["task"] for w in report["warnings"]] == ["t:areas", "t:layers"]  # 3 layers now


def test_naming_the_area_silences_the_warning(cli, tmp_path):
    project = unnamed_project(tmp_path / "p")
    _, report = build_json(cli, project)
    assert [w["task"] for w in report["warnings"]] == ["t:areas", "t:layers"]
    project.edit("  box: [15, 15]\n", "  box: [15, 15]\n  unnamed_4: [44, 29]\n")
    _, report = build_json(cli, project)
    assert [w["task"] for w in report["warnings"]] == ["t:layers"]
    _, report = build_json(cli, project)
    assert [w["task"] for w in report["warnings"]] == ["t:layers"]
    assert {t["status"] for t in report["tasks"]} == {"up-to-date"}


def test_a_lost_remarks_record_reruns_its_task_to_say_it_again(cli, tmp_path):
    """A build killed between a task's receipt and its remarks record must not lose a warning."""
    project = unnamed_project(tmp_path / "p")
    build_json(cli, project)
    record = project.root / "out" / "t" / ".build" / "remarks.json"
    data = json.loads(record.read_text())
    assert sorted(data) == sorted(TASKS)
    assert data["t:areas"]["remarks"] == [["warning", UNNAMED]]
    assert data["t:layers"]["remarks"] == [["note", NOTE], ["warning", SMALL]]
    del data["t:areas"]
    record.write_text(json.dumps(data))
    (project.root / "out" / ".tactilemake-noop.json").unlink()
    _, report = build_json(cli, project)
    assert [t["name"] for t in report["tasks"] if t["status"] == "run"] == ["t:areas"]
    assert [w["message"] for w in report["warnings"]] == [UNNAMED, SMALL]
    assert json.loads(record.read_text())["t:areas"]["remarks"] == [["warning", UNNAMED]]


def test_clean_deletes_the_remarks_record(cli, tmp_path):
    project = unnamed_project(tmp_path / "p")
    build_json(cli, project)
    result = cli("-C", str(project.root), "clean", "--all")
    assert (result.code, result.out) == (0, "removed out/t/\n")


# ---------------------------------------------------------------------------------------------
# validate


def test_validate_lists_the_unnamed_areas_a_build_warns_about(cli, tmp_path, monkeypatch):
    import tactilemake.tasks.areas

    project = unnamed_project(tmp_path / "p")
    root = str(project.root)
    result = cli("-C", root, "validate")
    assert (result.code, result.out, result.err) == (
        0,
        f"warning: specs/t.yaml: {UNNAMED}\n1 spec valid\n",
        "",
    )
    assert not (project.root / "out").exists(), "validate builds nothing"
    # After a build, validate says the same, from what the areas task recorded: it runs no stage.
    assert cli("-C", root, "build").code == 0

    def no_run(*args):
        raise AssertionError("the areas stage ran again")

    monkeypatch.setattr(tactilemake.tasks.areas, "run", no_run)
    assert cli("-C", root, "validate").out == f"warning: specs/t.yaml: {UNNAMED}\n1 spec valid\n"
    # Another drawing: the record is not this one's, so the stage runs.
    project.edges.write_bytes(project.edges.read_bytes() + b"\0")
    result = cli("-C", root, "validate")
    assert result.code == 2 and "AssertionError: the areas stage ran again" in result.err
    Path(result.err.rsplit(" ", 1)[-1].strip()).unlink()


def test_validate_lists_every_unnamed_area(cli, tmp_path):
    border = tiny_edges()
    for c0 in (33, 45):  # two boxes in the right half, interiors 9 x 8 pixels
        border[25:35, [c0, c0 + 10]] = True
        border[[25, 34], c0 : c0 + 11] = True
    project = make_project(tmp_path / "p", border=border)
    result = cli("-C", str(project.root), "validate")
    assert result.out.splitlines() == [
        "warning: specs/t.yaml: 2 unnamed areas larger than merge_below_mm2 sit on layer 0; name them "
        "under 'areas' (seeds in the drawing's pixels) or close their borders:",
        "  unnamed_4: [37, 29]",
        "  unnamed_5: [49, 29]",
        "1 spec valid",
    ]


SVG_DRAWING = """\
<svg xmlns="http://www.w3.org/2000/svg" width="30mm" height="20mm" viewBox="0 0 30 20">
<rect x="0" y="0" width="30" height="20" fill="none" stroke="black" stroke-width="0.1"/>
<path d="M15 0 L15 20" fill="none" stroke="black" stroke-width="0.1"/>
<rect x="4" y="4" width="6" height="6" fill="none" stroke="black" stroke-width="0.1"/>
<rect x="20.3" y="11.1" width="2.6" height="1.9" fill="none" stroke="black" stroke-width="0.1"/>
</svg>
"""
SVG_SPEC = """\
title: Test
width_mm: 60
pixel_mm: 0.5
source:
  edges: edges.svg
areas:
  bg: [2, 2]
  right: [17, 3]
  box: [7, 7]
depth:
  - "right > bg"
  - "box >2 bg"
outputs:
  - kind: layered-depth-diagram
"""


def test_seeds_of_an_svg_are_in_its_user_units_and_paste_into_the_spec(cli, tmp_path):
    """4 pixels per user unit: the seed needs a decimal to fall into the pixel the stage chose."""
    project = Project(tmp_path / "p")
    (project.root / "specs").mkdir(parents=True)
    (project.root / "specs" / "edges.svg").write_text(SVG_DRAWING)
    project.write(SVG_SPEC)
    result = cli("-C", str(project.root), "validate")
    *warning, valid = result.out.splitlines()
    assert warning[0] == (
        "warning: specs/t.yaml: 1 unnamed area larger than merge_below_mm2 sits on layer 0; name it under "
        "'areas' (seeds in the drawing's user units) or close its borders:"
    )
    assert warning[1:] == ["  unnamed_4: [21.4, 12]"]
    assert valid == "1 spec valid"
    # Pasted as it is, the line names the area: no warning any more, and the build names it.
    project.edit("  box: [7, 7]\n", "  box: [7, 7]\n" + warning[1] + "\n")
    assert cli("-C", str(project.root), "validate").out == "1 spec valid\n"
    _, report = build_json(cli, project)
    assert report["ok"] and not [w for w in report["warnings"] if w["task"] == "t:areas"]
    areas = json.loads((project.output / "manifest.json").read_text())["heights"]
    assert areas["unnamed_4"] == 0


def test_a_pasted_name_never_takes_a_name_the_spec_uses(cli, tmp_path):
    project = unnamed_project(tmp_path / "p")
    project.edit("  bg: [5, 5]", "  unnamed_4: [5, 5]")
    project.edit('"right > bg"', '"right > unnamed_4"')
    project.edit('"box >2 bg"', '"box >2 unnamed_4"')
    assert "  unnamed_4_: [44, 29]" in cli("-C", str(project.root), "validate").out.splitlines()


@pytest.mark.parametrize("command", ["validate", "build"])
def test_no_unnamed_area_no_warning(cli, project, command):
    result = cli("-C", str(project.root), command)
    assert "unnamed" not in result.out + result.err
