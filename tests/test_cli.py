"""The command line: exact user-facing error texts, exit codes, and the small commands.

A spec error prints ``specs/t.yaml:LINE: FIELD: message`` on stderr, one line per problem,
exits 1 and shows no traceback. Errors the loader finds stop ``build`` before anything runs;
errors only the edge image can show (seeds, unreadable or oversized images) are found by
``validate`` and, during ``build``, by the areas stage.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import SPEC, TASKS, make_project, tiny_edges, write_edges

from tactilemake import cli as cli_module
from tactilemake.recipes import load_recipes
from tactilemake.speclang.areas import Area

TOP_KEYS = (
    "areas, artist, corrections, depth, labels, language, name, outputs, painting, part_order, pixel_mm, "
    "planes, source, textures, title, "
    "width_mm, year"
)
LDD = load_recipes().recipes["layered-depth-diagram"]
KINDS = ", ".join(sorted(load_recipes().recipes))
OUTPUT_KEYS = ", ".join(sorted({"kind", "name", *LDD.parameter_names("edges")}))
AREA_KEYS = ", ".join(sorted(Area.model_fields))
HINT = "write 'a > b', 'a >2 b', 'a <1 b' or 'a = b'"

# (test id, text in SPEC, replacement, the whole of stderr without its final newline)
LOAD_ERRORS = [
    (
        "unknown-key",
        "title: Test",
        "titel: Test",
        f"specs/t.yaml:1: titel: unknown key 'titel'; did you mean 'title'? (allowed: {TOP_KEYS})\n"
        "specs/t.yaml:1: title: required field is missing",
    ),
    (
        "unknown-key-in-source",
        "  edges: edges.png",
        "  edges: edges.png\n  imag: painting.png",
        "specs/t.yaml:5: source.imag: unknown key 'imag'; did you mean 'image'? (allowed: edges, image)",
    ),
    (
        "unknown-key-in-area",
        "  bg: [5, 5]",
        "  bg: {seed: [5, 5], min_layr: 1}",
        "specs/t.yaml:6: areas.bg.min_layr: unknown key 'min_layr'; did you mean 'min_layer'? "
        f"(allowed: {AREA_KEYS})",
    ),
    (
        "unknown-key-in-output",
        "  - kind: layered-depth-diagram",
        "  - kind: layered-depth-diagram\n    layer_m: 2",
        "specs/t.yaml:14: outputs[0].layer_m: unknown key 'layer_m'; did you mean 'layer_mm'? "
        f"(allowed: {OUTPUT_KEYS})",
    ),
    (
        "wrong-type",
        "pixel_mm: 0.5",
        "pixel_mm: fine",
        "specs/t.yaml:2: pixel_mm: expected a number, got 'fine'",
    ),
    (
        "not-positive",
        "pixel_mm: 0.5",
        "pixel_mm: -1",
        "specs/t.yaml:2: pixel_mm: must be at least 0.01, got -1.0",
    ),
    (
        "boolean-for-a-number",
        "  - kind: layered-depth-diagram",
        "  - kind: layered-depth-diagram\n    layer_mm: true",
        "specs/t.yaml:14: outputs[0].layer_mm: expected a number, got True",
    ),
    (
        "parameter-out-of-range",
        "  - kind: layered-depth-diagram",
        "  - kind: layered-depth-diagram\n    kerf_mm: -0.1",
        "specs/t.yaml:14: outputs[0].kerf_mm: must be at least 0, got -0.1",
    ),
    (
        "duplicate-key",
        "pixel_mm: 0.5",
        "pixel_mm: 0.5\npixel_mm: 0.4",
        "specs/t.yaml:3: pixel_mm: duplicate key (first given at line 2)",
    ),
    (
        "wrong-type-in-output",
        "  - kind: layered-depth-diagram",
        "  - kind: layered-depth-diagram\n    layer_mm: thick",
        "specs/t.yaml:14: outputs[0].layer_mm: expected a number, got 'thick'",
    ),
    (
        "seed-with-one-number",
        "  bg: [5, 5]",
        "  bg: [5]",
        "specs/t.yaml:6: areas.bg[1]: required field is missing",
    ),
    (
        "depth-not-a-string",
        '  - "box >2 bg"',
        "  - 3",
        "specs/t.yaml:11: depth[1]: input should be a valid string (got 3)",
    ),
    (
        "unknown-output-kind",
        "kind: layered-depth-diagram",
        "kind: relief",
        f"specs/t.yaml:13: outputs[0]: unknown output kind 'relief' (known: {KINDS})",
    ),
    (
        "no-pixel-size",
        "pixel_mm: 0.5\n",
        "",
        "specs/t.yaml:1: pixel_mm: give pixel_mm, width_mm or both",
    ),
    (
        "missing-edge-file",
        "edges: edges.png",
        "edges: nothere.png",
        "specs/t.yaml:4: source.edges: file not found: specs/nothere.png",
    ),
    (
        "absolute-path",
        "edges: edges.png",
        "edges: /etc/hostname.png",
        "specs/t.yaml:4: source.edges: '/etc/hostname.png' is absolute; write it relative to the spec file",
    ),
    (
        "edge-file-of-wrong-kind",
        "edges: edges.png",
        "edges: t.yaml",
        "specs/t.yaml:4: source.edges: specs/t.yaml is a .yaml; expected one of: .png, .svg",
    ),
    (
        "unknown-area",
        '"box >2 bg"',
        '"boxx >2 bg"',
        "specs/t.yaml:11: depth[1]: unknown area 'boxx' (did you mean 'box'? known: bg, right, box)",
    ),
    (
        "malformed-relation",
        '"box >2 bg"',
        '"box >> bg"',
        f"specs/t.yaml:11: depth[1]: cannot read 'box >> bg'; {HINT} with area names on both sides",
    ),
    (
        "relation-with-zero-depth",
        '"box >2 bg"',
        '"box >0 bg"',
        "specs/t.yaml:11: depth[1]: depth difference in 'box >0 bg' must be at least 1 layer; "
        "use '=' for same height",
    ),
    (
        "relation-to-itself",
        '"box >2 bg"',
        '"box > box"',
        "specs/t.yaml:11: depth[1]: relation 'box > box' relates an area to itself",
    ),
    (
        "depth-cycle",
        '  - "box >2 bg"',
        '  - "box >2 bg"\n  - "bg > right"',
        "specs/t.yaml:10: depth: depth relations form a cycle through bg, right; "
        "relations depth[0], depth[2]; remove or reverse one of them",
    ),
    (
        "depth-cycle-of-three",
        '  - "box >2 bg"',
        '  - "box > right"\n  - "bg <1 box"',
        "specs/t.yaml:10: depth: depth relations form a cycle through bg, box, right; "
        "relations depth[0], depth[1], depth[2]; remove or reverse one of them",
    ),
    (
        "depth-cycle-catching-more-areas",
        '  - "box >2 bg"',
        '  - "bg > right"\n  - "right > box"\n  - "box > right"',
        "specs/t.yaml:10: depth: depth relations form a cycle through bg, right "
        "(all areas caught in it: bg, box, right); relations depth[0], depth[1], depth[2], depth[3]; "
        "remove or reverse one of them",
    ),
    (
        "two-outputs-one-folder",
        "  - kind: layered-depth-diagram",
        "  - kind: layered-depth-diagram\n  - kind: layered-depth-diagram\n    layer_mm: 2",
        "specs/t.yaml:14: outputs[1]: two outputs write to 'layered-depth-diagram' (outputs[0] too); "
        "give each a distinct 'name'",
    ),
]


@pytest.mark.parametrize("command", ["validate", "build"])
@pytest.mark.parametrize(
    ("old", "new", "message"), [e[1:] for e in LOAD_ERRORS], ids=[e[0] for e in LOAD_ERRORS]
)
def test_spec_error(cli, project, command, old, new, message):
    project.edit(old, new)
    result = cli("-C", str(project.root), command)
    assert result.code == 1
    assert result.err == message + "\n"
    assert result.out == ""
    assert not (project.root / "out").exists(), "nothing may run for a spec that does not load"


@pytest.mark.parametrize("command", ["validate", "build"])
def test_path_escaping_the_project(cli, project, command):
    write_edges(project.root.parent / "outside.png", tiny_edges())
    project.edit("edges: edges.png", "edges: ../../outside.png")
    result = cli("-C", str(project.root), command)
    assert result.code == 1
    assert result.err == (
        f"specs/t.yaml:4: source.edges: '../../outside.png' escapes the project directory "
        f"{str(project.root)!r}; keep inputs inside the project\n"
    )


@pytest.mark.parametrize("command", ["validate", "build"])
def test_symlink_out_of_the_project_escapes_too(cli, project, command):
    """A link inside the project must not smuggle in a file from outside it."""
    write_edges(project.root.parent / "outside.png", tiny_edges())
    project.edges.unlink()
    project.edges.symlink_to(project.root.parent / "outside.png")
    result = cli("-C", str(project.root), command)
    assert result.code == 1
    assert result.err == (
        f"specs/t.yaml:4: source.edges: 'edges.png' escapes the project directory "
        f"{str(project.root)!r}; keep inputs inside the project\n"
    )


# Errors the edge image shows: (test id, text in SPEC, replacement, message line).
INPUT_ERRORS = [
    (
        "seed-outside-right",
        "  right: [45, 20]",
        "  right: [60, 20]",
        "specs/t.yaml:7: areas.right: seed lies outside the edge image (60 x 40 pixels); move it inside",
    ),
    (
        "seed-outside-negative",
        "  bg: [5, 5]",
        "  bg: [-0.5, 5]",
        "specs/t.yaml:6: areas.bg: seed lies outside the edge image (60 x 40 pixels); move it inside",
    ),
    (
        "seed-on-border",
        "  box: [15, 15]",
        "  box: [10.5, 15]",
        "specs/t.yaml:8: areas.box: seed lies on a border pixel; move it into the interior of the area",
    ),
    (
        "two-seeds-one-area",
        "  box: [15, 15]",
        "  box: [15, 15]\n  box2: [18, 17]",
        "specs/t.yaml:9: areas.box2: seed lies in the same area as 'box'; "
        "an unbroken border must separate them",
    ),
    (
        "width-disagrees-with-pixel-size",
        "pixel_mm: 0.5",
        "pixel_mm: 0.5\nwidth_mm: 100",
        "specs/t.yaml:3: width_mm: width_mm 100 disagrees with pixel_mm 0.5 x 60 pixels = 30 mm; "
        "give only one of them",
    ),
]


def assert_build_failed_in_areas(result, message: str) -> None:
    assert result.code == 1
    lines = result.out.splitlines()
    assert lines[0].startswith("FAILED t:areas (")
    assert lines[1:] == [message, f"built 0, up to date 0, failed {len(TASKS)}"]
    assert "Traceback" not in result.out + result.err


@pytest.mark.parametrize(
    ("old", "new", "message"), [e[1:] for e in INPUT_ERRORS], ids=[e[0] for e in INPUT_ERRORS]
)
def test_input_error_in_validate(cli, project, old, new, message):
    project.edit(old, new)
    result = cli("-C", str(project.root), "validate")
    assert result.code == 1
    assert result.err == message + "\n"
    assert result.out == ""


@pytest.mark.parametrize(
    ("old", "new", "message"), [e[1:] for e in INPUT_ERRORS], ids=[e[0] for e in INPUT_ERRORS]
)
def test_input_error_in_build(cli, project, old, new, message):
    project.edit(old, new)
    assert_build_failed_in_areas(cli("-C", str(project.root), "build"), message)


def test_validate_reports_every_bad_seed(cli, project):
    project.edit("  bg: [5, 5]", "  bg: [0, 5]")
    project.edit("  right: [45, 20]", "  right: [45, 99]")
    result = cli("-C", str(project.root), "validate")
    assert result.err == (
        "specs/t.yaml:6: areas.bg: seed lies on a border pixel; move it into the interior of the area\n"
        "specs/t.yaml:7: areas.right: seed lies outside the edge image (60 x 40 pixels); move it inside\n"
    )


def test_a_failed_stage_fails_again_until_the_spec_is_fixed(cli, project):
    project.edit("  box: [15, 15]", "  box: [10.5, 15]")
    root = str(project.root)
    message = "specs/t.yaml:8: areas.box: seed lies on a border pixel; move it into the interior of the area"
    assert_build_failed_in_areas(cli("-C", root, "build"), message)
    assert_build_failed_in_areas(cli("-C", root, "build"), message)
    project.edit("  box: [10.5, 15]", "  box: [15, 15]")
    result = cli("-C", root, "build")
    assert result.code == 0
    assert result.out.splitlines()[-1] == f"built {len(TASKS)}, up to date 0, failed 0"


@pytest.mark.parametrize(
    ("content", "reason"),
    [
        (b"this is not a picture\n", " (damaged, truncated or not a PNG); export it again"),
        (b"", " (damaged, truncated or not a PNG); export it again"),
        ("truncated", " (image file is truncated); export it again"),
    ],
    ids=["text", "empty", "truncated"],
)
def test_unreadable_edge_image(cli, project, content, reason):
    data = project.edges.read_bytes()
    project.edges.write_bytes(data[:60] if content == "truncated" else content)
    message = f"specs/t.yaml:4: source.edges: edges.png cannot be read as an image{reason}"
    root = str(project.root)
    result = cli("-C", root, "validate")
    assert (result.code, result.err) == (1, message + "\n")
    assert_build_failed_in_areas(cli("-C", root, "build"), message)


def test_image_over_the_pixel_limit(cli, project, monkeypatch):
    import tactilemake.io.edges

    root = str(project.root)
    monkeypatch.setattr(tactilemake.io.edges, "MAX_IMAGE_PIXELS", 60 * 40 - 1)
    message = (
        "specs/t.yaml:4: source.edges: edges.png is 60 x 40 pixels, over the limit of 2,399 pixels "
        "(building it would take about 0.0 GB of memory); scale the image down"
    )
    result = cli("-C", root, "validate")
    assert (result.code, result.err) == (1, message + "\n")
    assert_build_failed_in_areas(cli("-C", root, "build"), message)
    monkeypatch.setattr(tactilemake.io.edges, "MAX_IMAGE_PIXELS", 60 * 40)
    assert cli("-C", root, "validate").code == 0


def test_validate_ok(cli, project):
    result = cli("-C", str(project.root), "validate")
    assert (result.code, result.out, result.err) == (0, "1 spec valid\n", "")


def test_targets_are_relative_to_the_project(cli, project, tmp_path, monkeypatch):
    """Like make -C: specs/ and named spec files are found in the project, wherever we are."""
    monkeypatch.chdir(tmp_path)
    assert cli("-C", str(project.root), "validate").out == "1 spec valid\n"
    assert cli("-C", str(project.root), "validate", "specs/t.yaml").out == "1 spec valid\n"
    assert cli("-C", str(project.root), "validate", str(project.spec)).out == "1 spec valid\n"
    monkeypatch.chdir(project.root)
    assert cli("validate").out == "1 spec valid\n"


def test_missing_spec_target(cli, project):
    result = cli("-C", str(project.root), "build", "specs/nope.yaml")
    assert (result.code, result.out, result.err) == (1, "", "specs/nope.yaml: no such spec file or folder\n")


def test_folder_without_specs(cli, tmp_path):
    (tmp_path / "specs").mkdir()
    result = cli("-C", str(tmp_path), "build")
    assert (result.code, result.err) == (1, "specs: no *.yaml specs found\n")


def test_missing_project_directory(cli, tmp_path):
    result = cli("-C", str(tmp_path / "nowhere"), "build")
    assert (result.code, result.err) == (1, f"{tmp_path / 'nowhere'}: project directory not found\n")


def test_two_specs_with_one_name(cli, project):
    (project.root / "specs" / "u.yaml").write_text("name: t\n" + SPEC)
    result = cli("-C", str(project.root), "validate")
    assert result.code == 1
    assert result.err == (
        "specs/u.yaml: name: spec name 't' is used by specs/t.yaml too; "
        "names must be unique (they name the out/ folder)\n"
    )


def test_errors_of_several_specs_are_all_printed(cli, project):
    (project.root / "specs" / "u.yaml").write_text(SPEC.replace("title: Test", "titl: Test"))
    project.edit('"box >2 bg"', '"box >2 bgg"')
    result = cli("-C", str(project.root), "validate")
    assert result.code == 1
    assert result.err.splitlines() == [
        "specs/t.yaml:11: depth[1]: unknown area 'bgg' (did you mean 'bg'? known: bg, right, box)",
        f"specs/u.yaml:1: titl: unknown key 'titl'; did you mean 'title'? (allowed: {TOP_KEYS})",
        "specs/u.yaml:1: title: required field is missing",
    ]


def test_help(cli):
    with pytest.raises(SystemExit) as info:
        cli("--help")
    assert info.value.code == 0


def test_unknown_command_is_a_usage_error(cli):
    with pytest.raises(SystemExit) as info:
        cli("bild")
    assert info.value.code == 2


def test_list(cli, project):
    result = cli("-C", str(project.root), "list")
    assert result.code == 0
    assert (
        result.out == "t  (specs/t.yaml)  Test\n  layered-depth-diagram    -> out/t/layered-depth-diagram/\n"
    )


def test_graph(cli, project):
    """One line per task with its upstream tasks, then its targets relative to the project.

    What the plan holds is tested in tests/build/test_plan.py; here how it is printed.
    """
    from tactilemake.engine.plan import plan_spec
    from tactilemake.engine.project import load_one as load_spec

    recipes = load_recipes(project.root)
    tasks = plan_spec(load_spec(project.spec, project.root, recipes), recipes)
    root = f"{project.root.resolve()}/"
    expected = []
    for task in tasks:
        expected.append(f"{task.name}  <- {', '.join(task.upstream) or '-'}")
        expected += [f"    {t.removeprefix(root)}" for t in task.targets]
    result = cli("-C", str(project.root), "graph")
    assert result.code == 0
    lines = result.out.splitlines()
    assert lines == expected
    assert lines[0] == "t:areas  <- -"
    assert lines[1].startswith("    out/t/.build/areas/")
    assert "    out/t/layered-depth-diagram/layers/" in lines
    assert [line.split("  <- ")[0] for line in lines if not line.startswith(" ")] == TASKS
    assert not (project.root / "out").exists(), "graph must not build"


def test_graph_of_a_task_shows_it_and_what_it_needs(cli, project):
    result = cli("-C", str(project.root), "graph", "t:heights")
    assert (result.code, result.out) == (
        0,
        "t:areas  <- -\n"
        "    out/t/.build/areas/labels.npy\n"
        "    out/t/.build/areas/cut_bits.npy\n"
        "    out/t/.build/areas/areas.json\n"
        "t:heights  <- t:areas\n"
        "    out/t/.build/heights/heights.json\n",
    )


def test_build_of_a_task_builds_it_and_what_it_needs_only(cli, built):
    root = str(built.root)
    built.edit('"box >2 bg"', '"box >3 bg"')
    result = cli("-C", root, "build", "--json", "t:nest")
    assert result.code == 0
    assert result.statuses() == {
        "t:areas": "up-to-date",
        "t:heights": "run",
        "t:relief": "run",
        "t:layers": "run",
        "t:nest": "run",
    }
    assert built.manifest()["heights"] == {"bg": 0, "right": 1, "box": 2}, "the manifest waits"
    # A later full build brings the rest up to date; the files of other tasks were kept meanwhile.
    assert cli("-C", root, "build", "--json").statuses() == {
        **dict.fromkeys(TASKS[:5], "up-to-date"),
        **dict.fromkeys(TASKS[5:], "run"),
    }
    assert built.manifest()["heights"] == {"bg": 0, "right": 1, "box": 3}


def test_a_stage_name_names_its_variants_too(cli, project):
    second = "  - kind: layered-depth-diagram\n    name: thick\n    layer_mm: 2\n"
    project.edit("  - kind: layered-depth-diagram\n", "  - kind: layered-depth-diagram\n" + second)
    lines = cli("-C", str(project.root), "graph", "t:manifest").out.splitlines()
    assert [line.split("  <- ")[0] for line in lines if not line.startswith(" ")] == [
        "t:areas",
        "t:heights",
        "t:relief",
        "t:layers",
        "t:nest",
        "t:manifest",
        "t:layers@thick",  # the thicker sheet's wider smallest feature
        "t:nest@thick",
        "t:manifest@thick",
    ]


@pytest.mark.parametrize("command", ["build", "graph"])
def test_an_unknown_task_lists_the_known_ones(cli, project, command):
    result = cli("-C", str(project.root), command, "t:nset")
    assert (result.code, result.out) == (1, "")
    assert result.err == f"t:nset: no such task (did you mean 't:nest'?); the tasks are: {', '.join(TASKS)}\n"
    result = cli("-C", str(project.root), command, "madonna:nest")
    assert result.err == f"madonna:nest: no such task; the tasks are: {', '.join(TASKS)}\n"
    assert not (project.root / "out").exists()


def test_a_folder_that_looks_like_a_task_name_is_a_folder_of_specs(cli, project):
    (project.root / "t:areas").mkdir()
    (project.root / "t:areas" / "u.yaml").write_text(
        project.spec.read_text().replace("edges.png", "../specs/edges.png")
    )
    assert cli("-C", str(project.root), "validate", "t:areas").out == "1 spec valid\n"
    lines = cli("-C", str(project.root), "graph", "t:areas").out.splitlines()
    assert [line.split("  <- ")[0] for line in lines if not line.startswith(" ")] == [
        name.replace("t:", "u:") for name in TASKS
    ]


def test_clean_removes_what_was_built_and_the_next_build_redoes_it(cli, built):
    root = str(built.root)
    result = cli("-C", root, "clean", "--all")
    assert (result.code, result.out) == (0, "removed out/t/\n")
    assert not (built.root / "out" / "t").exists()
    assert cli("-C", root, "clean", "--all").out == ""
    assert cli("-C", root, "build", "--json").statuses() == dict.fromkeys(TASKS, "run")


def test_clean_of_named_specs_needs_no_all(cli, built):
    result = cli("-C", str(built.root), "clean", "specs/t.yaml")
    assert (result.code, result.out) == (0, "removed out/t/\n")


def test_clean_without_a_spec_refuses_without_a_terminal(cli, built):
    result = cli("-C", str(built.root), "clean")
    assert (result.code, result.out) == (1, "")
    assert result.err == (
        "clean without a spec deletes what every spec in specs/ built; pass --all to do so, or name the "
        "specs to clean (tactilemake clean specs/madonna.yaml)\n"
    )
    assert (built.output / "manifest.json").exists()


def test_clean_all_and_a_spec_is_a_mistake(cli, built):
    result = cli("-C", str(built.root), "clean", "--all", "specs/t.yaml")
    assert (result.code, result.err) == (1, "clean: give either --all or spec files and folders, not both\n")


@pytest.mark.parametrize(
    ("answer", "deleted"), [("y\n", True), ("yes\n", True), ("\n", False), ("n\n", False)]
)
def test_clean_without_a_spec_asks_at_a_terminal(cli, built, monkeypatch, answer, deleted):
    import io

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    monkeypatch.setattr("sys.stdin", Terminal(answer))
    result = cli("-C", str(built.root), "clean")
    question = "delete everything built for every spec in specs/ (out/t/)? [y/N] "
    assert (result.code, result.out) == (
        (0, question + "removed out/t/\n") if deleted else (1, question + "nothing deleted\n")
    )
    assert (built.output / "manifest.json").exists() != deleted


def test_ctrl_c_exits_130(cli, project, monkeypatch):
    def interrupted(args, project_dir):
        raise KeyboardInterrupt

    monkeypatch.setitem(cli_module.COMMANDS, "build", interrupted)
    result = cli("-C", str(project.root), "build")
    assert (result.code, result.err) == (130, "interrupted\n")


def test_a_bug_is_one_line_and_a_log_not_a_traceback(cli, project, monkeypatch):
    """A bug is one line for the user, exit 2, and its traceback in a log file to report."""

    def broken(args, project_dir):
        raise ZeroDivisionError("bug")

    monkeypatch.setitem(cli_module.COMMANDS, "build", broken)
    result = cli("-C", str(project.root), "build")
    assert result.code == 2
    (line,) = result.err.splitlines()
    assert line.startswith(
        "tactilemake: internal error (ZeroDivisionError: bug); this is a bug, please report it with "
    )
    log = Path(line.rsplit(" ", 1)[-1])
    assert "raise ZeroDivisionError" in log.read_text()
    log.unlink()


def test_second_project_in_one_process(cli, tmp_path):
    """Nothing cached in the process leaks from one project into another."""
    a = make_project(tmp_path / "a")
    b = make_project(tmp_path / "b", SPEC.replace('"box >2 bg"', '"box >3 bg"'))
    assert cli("-C", str(a.root), "build").code == 0
    assert cli("-C", str(b.root), "build").code == 0
    assert a.manifest()["heights"] == {"bg": 0, "right": 1, "box": 2}
    assert b.manifest()["heights"] == {"bg": 0, "right": 1, "box": 3}


HEAVY = ("build123d", "OCP", "trimesh", "skimage", "scipy", "manifold3d")
IMPORTS = """
import sys
from tactilemake.cli import main
try:
    code = main({argv!r})
except SystemExit as exc:
    code = exc.code
print(code, sorted({{m.split(".")[0] for m in sys.modules}} & set({heavy!r})))
"""


@pytest.mark.parametrize(
    "argv", [["--help"], ["build"], ["build", "--json"]], ids=["help", "no-op", "no-op-json"]
)
def test_help_and_a_no_op_build_import_nothing_heavy(built, argv):
    import subprocess
    import sys

    if argv[0] == "build":
        argv = ["-C", str(built.root), *argv]
    code = IMPORTS.format(argv=argv, heavy=HEAVY)
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines()[-1] == "0 []"
