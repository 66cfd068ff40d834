"""description.md and description.wav of the shipped madonna, built in a copy of specs/."""

from __future__ import annotations

import shutil
import wave
from pathlib import Path
from types import SimpleNamespace

import pytest

from tactilemake.cli import main
from tactilemake.io.speech import espeak_version, speak_wav
from tactilemake.tasks.base import Job, TaskContext
from tactilemake.tasks.description import NO_SPEECH, Params, labels_of, write
from tests.conftest import make_project

SPECS = Path(__file__).resolve().parents[1] / "specs"


@pytest.fixture(scope="module")
def madonna(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("describe")
    shutil.copytree(SPECS, root / "specs")
    assert main(["-C", str(root), "build", "madonna:description"]) == 0
    return root / "out" / "madonna" / "layered-depth-diagram"


@pytest.mark.slow
def test_madonna_sky_at_the_back_children_in_front(madonna: Path) -> None:
    text = (madonna / "description.md").read_text(encoding="utf-8")
    assert text.startswith("# Madonna of the Meadow (tactile study)\n\n- Artist: after Raphael")
    order = text.split("## Front to back\n\n")[1].split("\n\n")[1].splitlines()
    assert order[-1] == "9. At the back (layer 0): Sky."  # a labelled area is named by its label
    front = " ".join(order[:3])  # the three nearest layers
    for part in ("john head", "St John", "john leg", "christ head", "Christ child", "christ arm"):
        assert part in front, part
    assert "Sky" not in front
    assert "- Upper centre: Sky, Veil" in text  # the largest area of a place first


@pytest.mark.slow
@pytest.mark.skipif(espeak_version() is None, reason="espeak-ng is not installed")
def test_madonna_is_spoken(madonna: Path) -> None:
    with wave.open(str(madonna / "description.wav")) as w:
        seconds = w.getnframes() / w.getframerate()
    assert 100 < seconds < 250  # about 420 words at 160 a minute: 160 s


@pytest.mark.skipif(espeak_version() is None, reason="espeak-ng is not installed")
def test_espeak_gives_the_same_bytes_twice() -> None:
    one = speak_wav("Sky at the back. The children in front.")
    assert one == speak_wav("Sky at the back. The children in front.")
    assert one[:4] == b"RIFF" and one[8:12] == b"WAVE"


def _ctx(tmp_path: Path, values: dict) -> TaskContext:
    job = Job(
        "t:description", "description", "t", "specs/t.yaml", {}, None, values, (), (), str(tmp_path), "k"
    )
    return TaskContext(job, "inputs-key")


def test_without_espeak_the_description_says_so_and_no_wav(tmp_path: Path) -> None:
    ctx = _ctx(tmp_path, {"title": "T", "espeak": None})
    write(ctx, Params(), "# T\n")
    assert ctx.written == ["description.md"]
    assert ctx.remarks == []  # the build says the same with espeak-ng or without
    assert (tmp_path / "description.md").read_text() == f"# T\n\n{NO_SPEECH}\n"
    assert NO_SPEECH.startswith("No spoken version (description.wav) was made: espeak-ng was not installed")
    write(ctx, Params(speak=False), "# T\n")
    assert (tmp_path / "description.md").read_text() == "# T\n"
    ctx = _ctx(tmp_path, {"title": "T", "espeak": "eSpeak NG 1.51"})
    write(ctx, Params(speak=False), "# T\n")
    assert (ctx.written, ctx.remarks) == (["description.md"], [])


def test_labels_top_level_wins_over_an_entry() -> None:
    model = SimpleNamespace(
        areas={
            "sky": SimpleNamespace(label="Sky"),
            "sea": SimpleNamespace(label="Sea"),
            "x": SimpleNamespace(label=None),
        },
        labels={"sea": "The sea", "boat": "Boat"},
        source=SimpleNamespace(edges="e.svg", cad=None),
    )
    assert labels_of(SimpleNamespace(model=model)) == {"boat": "Boat", "sea": "The sea", "sky": "Sky"}


LABELLED = """\
title: Labelled
pixel_mm: 0.5
source:
  edges: edges.png
areas:
  bg: {seed: [5, 5], label: "Ground"}
  right: {seed: [45, 20], label: "Right side"}
  box: [15, 15]
labels:
  right: "The right"
depth:
  - "right > bg"
  - "box >2 bg"
outputs:
  - kind: layered-depth-diagram
    speak: false
"""


def test_the_spec_labels_name_the_areas(tmp_path: Path) -> None:
    project = make_project(tmp_path / "proj", LABELLED)
    assert main(["-C", str(project.root), "build", "t:description"]) == 0
    text = (project.output / "description.md").read_text(encoding="utf-8")
    assert (
        "1. In front (layer 2): box.\n2. Then (layer 1): The right.\n3. At the back (layer 0): Ground.\n"
        in text
    )
    assert text.endswith("The labels the spec gives, as they read on the exhibit:\n\n- Ground\n- The right\n")
    assert not (project.output / "description.wav").exists()  # speak: false
