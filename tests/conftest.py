"""Shared fixtures: a tiny project written into tmp_path, and the CLI run in-process."""

from __future__ import annotations

import json
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from tactilemake.cli import main
from tactilemake.core.files import NO_FSYNC_ENV

# Nothing a test writes has to outlive a power cut: skip fsync (tests/core/test_files.py checks it).
os.environ[NO_FSYNC_ENV] = "1"

#: The tiny project's spec. Line numbers matter: error tests quote them.
SPEC = """\
title: Test
pixel_mm: 0.5
source:
  edges: edges.png
areas:
  bg: [5, 5]
  right: [45, 20]
  box: [15, 15]
depth:
  - "right > bg"
  - "box >2 bg"
outputs:
  - kind: layered-depth-diagram
"""
#: Heights the tiny project's depth relations give.
HEIGHTS = {"bg": 0, "right": 1, "box": 2}
#: Task names of a one-output spec called t, in plan order.
TASKS = [
    "t:areas",
    "t:heights",
    "t:relief",
    "t:layers",
    "t:nest",
    "t:sheets",
    "t:layer-svgs",
    "t:guide",
    "t:labels",
    "t:label-tags",
    "t:tag-files",
    "t:drc-laser",
    "t:preview",
    "t:manifest",
    "t:description",
]
#: What a build of the tiny project warns about. Every build says it, the tasks up to date or not.
WARNINGS = [
    "warning: specs/t.yaml: 2 pieces too small for an engraved number on either face: 1.2, 2.1; "
    "the sheet files and the guide's sheet maps name them by position"
]
#: What a build of the tiny project notes. Only a build that runs the task says it.
NOTES = [
    "note: specs/t.yaml: 1 of 4 pieces carry their number on the face that is glued down, because "
    "nothing above would hide it on top: 1.1; they are cut mirrored, turn them over before gluing "
    "(the guide says so)"
]
#: What the design-rule check notes, after the warnings of the layers stage.
DRC_NOTES = ["note: specs/t.yaml: design-rule check (laser): 0 errors, 0 warnings"]
#: The tasks that nothing of an unlabelled spec's pieces or areas reaches: the labels (read from
#: the spec alone) and the tag files (the tiny project has no labels, so no tags either way).
UNLABELLED = ("t:labels", "t:tag-files")
#: What a real change of the spec's depth relations runs: every task after the areas but those.
CHANGED = [t for t in TASKS[1:] if t not in UNLABELLED]
#: All that a build of the tiny project prints when every task is up to date.
UP_TO_DATE = "".join(f"{w}\n" for w in WARNINGS) + f"built 0, up to date {len(TASKS)}, failed 0\n"
#: The tasks among TASKS that write an output's files (the rest fill the shared build cache).
WRITERS = [
    "t:sheets",
    "t:layer-svgs",
    "t:guide",
    "t:tag-files",
    "t:drc-laser",
    "t:preview",
    "t:manifest",
    "t:description",
]


def tiny_edges() -> np.ndarray:
    """(40, 60) bool, True on borders: a frame, a wall at col 30, a box in the left half.

    Areas: bg (left half outside the box), right (cols 31..58), box (rows 11..18, cols 11..19).
    """
    border = np.zeros((40, 60), dtype=bool)
    border[[0, -1], :] = True
    border[:, [0, -1]] = True
    border[:, 30] = True
    border[10:20, [10, 20]] = True
    border[[10, 19], 10:21] = True
    return border


def write_edges(path: Path, border: np.ndarray) -> None:
    """Save a border mask as an edge PNG: black borders on white, 8-bit grey."""
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(np.where(border, 0, 255).astype(np.uint8)).save(path)


#: The colour code of edge drawings (docs/spec.md): flat interior, border, bend interior, bend border.
WHITE, BLACK, CYAN, RED = (255, 255, 255), (0, 0, 0), (0, 255, 255), (255, 0, 0)


def colour_canvas(rows: int, cols: int) -> np.ndarray:
    """(rows, cols, 3) uint8: white, with a 1-pixel black frame."""
    rgb = np.full((rows, cols, 3), 255, dtype=np.uint8)
    rgb[[0, -1], :] = BLACK
    rgb[:, [0, -1]] = BLACK
    return rgb


def states(*text: str) -> np.ndarray:
    """Pixel states from strings: '.' flat, '#' border, 'c' bend interior, 'r' bend border."""
    from tactilemake.core.pixels import BEND, BEND_BORDER, BORDER, FLAT

    code = {".": FLAT, "#": BORDER, "c": BEND, "r": BEND_BORDER}
    return np.array([[code[ch] for ch in line] for line in text], dtype=np.uint8)


def write_rgb(path: Path, rgb: np.ndarray) -> None:
    """Save an (H, W, 3) uint8 colour-coded edge drawing as an RGB PNG."""
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(np.ascontiguousarray(rgb, dtype=np.uint8)).save(path)


@dataclass
class Project:
    """A project folder with specs/t.yaml and specs/edges.png."""

    root: Path

    @property
    def spec(self) -> Path:
        return self.root / "specs" / "t.yaml"

    @property
    def edges(self) -> Path:
        return self.root / "specs" / "edges.png"

    @property
    def output(self) -> Path:
        return self.root / "out" / "t" / "layered-depth-diagram"

    def write(self, text: str) -> None:
        self.spec.write_text(text, encoding="utf-8")

    def edit(self, old: str, new: str) -> None:
        """Replace ``old``, which must occur exactly once, in the spec."""
        text = self.spec.read_text(encoding="utf-8")
        assert text.count(old) == 1, f"{old!r} occurs {text.count(old)} times in the spec"
        self.write(text.replace(old, new))

    def manifest(self, output: str = "layered-depth-diagram") -> dict:
        return json.loads((self.root / "out" / "t" / output / "manifest.json").read_text())


def make_project(root: Path, spec: str = SPEC, border: np.ndarray | None = None) -> Project:
    project = Project(root)
    write_edges(project.edges, tiny_edges() if border is None else border)
    project.write(spec)
    return project


def make_colour_project(root: Path, spec: str, rgb: np.ndarray) -> Project:
    """A project whose edge drawing is the colour-coded ``rgb`` (see :data:`WHITE` ...)."""
    project = Project(root)
    write_rgb(project.edges, rgb)
    project.write(spec)
    return project


@pytest.fixture
def project(tmp_path: Path) -> Project:
    """The tiny project (see SPEC and tiny_edges), not built yet."""
    return make_project(tmp_path / "proj")


@pytest.fixture(scope="session")
def tiny_build(tmp_path_factory) -> tuple[Path, Path]:
    """The tiny project built once a session: (where it was built, a copy of it as built)."""
    home = tmp_path_factory.mktemp("tiny-build") / "proj"
    make_project(home)
    assert main(["-C", str(home), "build"]) == 0
    pristine = home.with_name("as-built")
    shutil.copytree(home, pristine, symlinks=True)
    return home, pristine


def restore_build(tiny_build: tuple[Path, Path]) -> Project:
    """Put the tiny project back where it was built, as that build left it.

    Back in the same place, not copied elsewhere: the build's records name absolute paths, so a
    copy anywhere else would rebuild everything. The copy has new inodes, so the no-op record
    (out/.tactilemake-noop.json) no longer matches; the next build checks every task instead.
    """
    home, pristine = tiny_build
    if home.exists():
        shutil.rmtree(home)
    shutil.copytree(pristine, home, symlinks=True)
    return Project(home)


@pytest.fixture
def built(tiny_build, capsys) -> Project:
    """The tiny project, built (see :func:`restore_build`), its no-op record as fresh as right
    after the build: the state a test would have after building it itself."""
    project = restore_build(tiny_build)
    capsys.readouterr()
    assert main(["-C", str(project.root), "build"]) == 0
    assert capsys.readouterr().out == UP_TO_DATE
    return project


@dataclass
class Result:
    code: int
    out: str
    err: str

    def statuses(self) -> dict[str, str]:
        """Task name -> status, from the stdout of ``build --json``."""
        return {t["name"]: t["status"] for t in json.loads(self.out)["tasks"]}


@pytest.fixture
def cli(capsys):
    """Run ``tactilemake ARGS`` in-process; return its exit code and what it printed."""

    def run(*argv: str) -> Result:
        capsys.readouterr()
        code = main(list(argv))
        captured = capsys.readouterr()
        return Result(code, captured.out, captured.err)

    return run


def tree_bytes(folder: Path) -> dict[str, bytes]:
    """Relative path -> content of every file under ``folder``."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}
