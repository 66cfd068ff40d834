"""Labels in the spec (``label:`` on areas and CAD parts, ``labels:``, ``language``) and the
``labels`` stage that gives each its braille."""

from __future__ import annotations

from types import SimpleNamespace

import pytest
from conftest import Project

from tactilemake.core.braille import louis_available
from tactilemake.core.errors import SpecError
from tactilemake.engine.project import load_one as load_spec
from tactilemake.recipes import load_recipes
from tactilemake.tasks import labels


def load(project: Project):
    return load_spec(project.spec, project.root, load_recipes(project.root))


def run(spec, **params):
    said: list[str] = []
    ctx = SimpleNamespace(values=labels.values(spec), note=said.append)
    return labels.run(ctx, labels.Params(**params)), said  # type: ignore[arg-type]


def test_area_labels_and_the_labels_table(project):
    project.edit("  box: [15, 15]\n", "  box: {seed: [15, 15], label: Red box}\n")
    project.edit("outputs:\n", "labels:\n  bg: The wall\nlanguage: en\noutputs:\n")
    made, said = run(load(project))
    assert [(lb.name, lb.text, lb.braille) for lb in made.labels] == [
        ("bg", "The wall", "⠠⠞⠓⠑⠀⠺⠁⠇⠇"),
        ("box", "Red box", "⠠⠗⠑⠙⠀⠃⠕⠭"),
    ]
    assert (made.show, made.table, made.language) == ("both", "ueb-grade1", "en")
    assert said == ["2 labels, braille table ueb-grade1"]
    assert made.get("box").text == "Red box" and made.get("right") is None


def test_the_labels_table_wins_over_the_area_entry(project):
    project.edit("  box: [15, 15]\n", "  box: {seed: [15, 15], label: Red box}\n")
    project.edit("outputs:\n", "labels:\n  box: Blue box\noutputs:\n")
    made, _ = run(load(project))
    assert [(lb.name, lb.text) for lb in made.labels] == [("box", "Blue box")]


def test_print_only_labels_carry_no_braille(project):
    project.edit("outputs:\n", "labels:\n  box: Box\noutputs:\n")
    made, _ = run(load(project), show="print")
    assert [(lb.text, lb.braille) for lb in made.labels] == [("Box", "")]
    assert made.print and not made.braille


def test_a_label_naming_no_area_is_a_spec_error(project):
    project.edit("outputs:\n", "labels:\n  boxx: Box\noutputs:\n")
    with pytest.raises(SpecError) as info:
        load(project)
    assert str(info.value) == "specs/t.yaml:13: labels.boxx: names no area; the areas are bg, box, right"


def test_a_language_tag_is_checked_at_load(project):
    project.edit("outputs:\n", "language: English\noutputs:\n")
    with pytest.raises(SpecError) as info:
        load(project)
    said = "language 'English' is not a language tag; write e.g. en, de, fr, it, es, nl, en-GB"
    assert said in str(info.value)


def test_a_letter_the_built_in_table_lacks_names_the_label_field(project):
    project.edit("  box: [15, 15]\n", "  box: {seed: [15, 15], label: Café}\n")
    with pytest.raises(labels.LabelProblem) as info:
        run(load(project))
    assert info.value.field == "areas.box.label"
    assert "the built-in UEB grade 1 table has no letter 'é'" in info.value.message


def test_an_unknown_language_asks_for_a_table(project):
    project.edit("outputs:\n", "language: fi\nlabels:\n  box: Laatikko\noutputs:\n")
    with pytest.raises(labels.LabelProblem) as info:
        run(load(project))
    assert info.value.field == "language"
    assert info.value.message == (
        "no braille table is known for language 'fi'; name one in the recipe's labels.table "
        "(a liblouis table, see `ls /usr/share/liblouis/tables`)"
    )


@pytest.mark.skipif(not louis_available(), reason="liblouis (lou_translate) is not installed")
def test_german_labels_go_through_liblouis(project):
    project.edit("outputs:\n", "language: de\nlabels:\n  box: Kiste\noutputs:\n")
    made, _ = run(load(project))
    assert made.table == "de-g1.ctb"
    assert made.labels[0].braille == "⠅⠊⠾⠑"  # German braille writes "st" as one cell, even uncontracted


def test_labels_do_not_enter_the_areas_stage(project):
    """A new label reruns no geometry: the areas stage's values do not hold it."""
    from tactilemake.tasks import areas

    before = areas.values(load(project))
    project.edit("  box: [15, 15]\n", "  box: {seed: [15, 15], label: Red box}\n")
    assert areas.values(load(project)) == before


def test_a_table_that_needs_liblouis_says_how_to_install_it(project, monkeypatch):
    monkeypatch.setattr(labels, "louis_available", lambda: False)
    project.edit("outputs:\n", "language: de\nlabels:\n  box: Kiste\noutputs:\n")
    with pytest.raises(labels.LabelProblem) as info:
        run(load(project))
    assert info.value.field == "language"
    assert info.value.message == (
        "the braille table 'de-g1.ctb' (language 'de') needs liblouis, which is not installed; install "
        "liblouis: `apt-get install liblouis-bin` (Debian, Ubuntu), `brew install liblouis` (macOS); or "
        "write the labels in English for the built-in UEB grade 1"
    )
