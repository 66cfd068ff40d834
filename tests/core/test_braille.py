"""UEB grade 1, built in: exact cells, the indicators' rules, and agreement with liblouis."""

import shutil

import pytest

from tactilemake.core import braille
from tactilemake.core.braille import BrailleError, cell, dots_of, translate, ueb_grade1

WORDS = [
    "a", "x y", "I am", "3.5", "1,000", "12-15", "ABC def", "eMail", '"Quote"', "a/b", "cats & dogs",
    "Room 4e", "THE BIG RED DOG", "ok?", "#1", "50%", "mary's hand", "DNA-test", "1506",
    "Madonna of the Meadow", "THE BIG DOG.", "ABCdef", "McDonald", "(THE SKY)", "NO", "TV set",
    '"IT IS" he said', "1st", "3rd floor", "A", "item A: blue", "4:30", "x+y=z", "end; start", "- dash",
    "10 - 5", "Mary's veil", "the child John", "tree (left)", "Raphael, 1506", "St. John",
]  # fmt: skip


def test_cells_are_unicode_dots():
    assert cell(1) == "\u2801"
    assert cell(3, 4, 5, 6) == "\u283c"
    assert dots_of("\u283c") == (3, 4, 5, 6)
    with pytest.raises(ValueError, match="not a braille cell"):
        dots_of("a")


def test_letters_capitals_and_numbers_exactly():
    assert ueb_grade1("Sky 12") == "⠠⠎⠅⠽⠀⠼⠁⠃"
    assert ueb_grade1("NO") == "⠠⠠⠝⠕"
    assert ueb_grade1("Room 4e") == "⠠⠗⠕⠕⠍⠀⠼⠙⠰⠑"  # e after 4 would read as 5
    assert ueb_grade1("1st") == "⠼⠁⠎⠞"  # s is no digit: no grade 1 indicator
    assert ueb_grade1("3.5") == "⠼⠉⠲⠑"  # the point stays in the number
    assert ueb_grade1("12-15") == "⠼⠁⠃⠤⠼⠁⠑"


def test_capitals_passage_and_terminator():
    assert ueb_grade1("THE BIG DOG.") == "⠠⠠⠠⠞⠓⠑⠀⠃⠊⠛⠀⠙⠕⠛⠲⠠⠄"
    assert ueb_grade1("ABCdef") == "⠠⠠⠁⠃⠉⠠⠄⠙⠑⠋"
    assert ueb_grade1("TV set") == "⠠⠠⠞⠧⠀⠎⠑⠞"


def test_a_sign_without_braille_is_named():
    with pytest.raises(BrailleError) as err:
        ueb_grade1("5 €")
    assert str(err.value) == (
        "the built-in UEB grade 1 table has no sign for '€' (EURO SIGN); "
        "leave it out of the label, or name a liblouis table in the recipe"
    )
    with pytest.raises(BrailleError, match="no letter 'ü'"):
        ueb_grade1("Brücke")


def test_a_liblouis_table_without_liblouis_names_the_install(monkeypatch):
    monkeypatch.setattr(braille.shutil, "which", lambda name: None)
    with pytest.raises(BrailleError) as err:
        translate("Haus", "de-g2.ctb")
    assert str(err.value) == (
        "the braille table 'de-g2.ctb' needs liblouis, which is not installed; install liblouis: "
        "`apt-get install liblouis-bin` (Debian, Ubuntu), `brew install liblouis` (macOS)"
    )
    assert translate("Haus") == "⠠⠓⠁⠥⠎"  # the built-in table needs nothing


@pytest.mark.skipif(shutil.which("lou_translate") is None, reason="liblouis is not installed")
def test_built_in_grade1_agrees_with_liblouis():
    different = {w: (ueb_grade1(w), translate(w, "en-ueb-g1.ctb")) for w in WORDS}
    assert {w: pair for w, pair in different.items() if pair[0] != pair[1]} == {}


@pytest.mark.skipif(shutil.which("lou_translate") is None, reason="liblouis is not installed")
def test_liblouis_grade2_and_an_unknown_table():
    assert translate("the child", "en-ueb-g2.ctb") == "⠮⠀⠡"
    with pytest.raises(BrailleError, match=r"could not translate with the table 'xx-nothing\.ctb'"):
        translate("a", "xx-nothing.ctb")
