"""Braille: Unified English Braille grade 1 built in, other tables through liblouis.

Text becomes a string of Unicode braille cells (U+2800 + the dot bits, dot n = bit n - 1), which
every medium draws its own way. Grade 1 (uncontracted) UEB is a small table and a few rules:

- letters a-z; a capital letter takes the capital indicator (dot 6), a word of two or more capitals
  the capitals word indicator, and three or more such words in a row a capitals passage, closed by
  the capitals terminator after its last word; a run of capitals followed by small letters in the
  same word is closed by the terminator too;
- a number starts with the numeric indicator (dots 3456) and uses a-j for its digits; a full stop or
  comma between digits stays in the number; a letter a-j right after a number takes the grade 1
  indicator (dots 56), so that it does not read as a digit;
- the common punctuation and signs of :data:`SIGNS`; a space is an empty cell.

Grade 2 and other languages go through liblouis (its ``lou_translate`` program), with the table a
recipe names (``en-ueb-g2.ctb``, ``de-g2.ctb``, ``fr-bfu-g2.ctb``, ``it-it-comp6.utb``...).
"""

from __future__ import annotations

import shutil
import subprocess
import unicodedata

from tactilemake.core.errors import TactileError

BLANK = "\u2800"


def cell(*dots: int) -> str:
    """The Unicode braille character with ``dots`` (1-8) raised."""
    return chr(0x2800 + sum(1 << (d - 1) for d in dots))


def dots_of(ch: str) -> tuple[int, ...]:
    """The raised dots (1-8) of one braille character."""
    bits = ord(ch) - 0x2800
    if not 0 <= bits < 256:
        raise ValueError(f"{ch!r} is not a braille cell")
    return tuple(d for d in range(1, 9) if bits >> (d - 1) & 1)


#: Letters a-z by their dots (the digits 1-9, 0 are a-j after the numeric indicator).
_LETTER_DOTS = (
    "1 12 14 145 15 124 1245 125 24 245 "  # a-j
    "13 123 134 1345 135 1234 12345 1235 234 2345 "  # k-t
    "136 1236 2456 1346 13456 1356"  # u-z
)
LETTERS: dict[str, str] = {
    letter: cell(*map(int, dots))
    for letter, dots in zip("abcdefghijklmnopqrstuvwxyz", _LETTER_DOTS.split(), strict=True)
}
DIGITS = {d: LETTERS[letter] for d, letter in zip("1234567890", "abcdefghij", strict=True)}

CAPITAL = cell(6)
CAPITALS_WORD = CAPITAL * 2
CAPITALS_PASSAGE = CAPITAL * 3
CAPITALS_END = cell(6) + cell(3)
NUMERIC = cell(3, 4, 5, 6)
GRADE1 = cell(5, 6)

#: Punctuation and signs (UEB). Double quotes open or close by where they stand.
SIGNS: dict[str, str] = {
    ",": cell(2),
    ";": cell(2, 3),
    ":": cell(2, 5),
    ".": cell(2, 5, 6),
    "!": cell(2, 3, 5),
    "?": cell(2, 3, 6),
    "'": cell(3),
    "\u2019": cell(3),
    "-": cell(3, 6),
    "(": cell(5) + cell(1, 2, 6),
    ")": cell(5) + cell(3, 4, 5),
    "/": cell(4, 5, 6) + cell(3, 4),
    "&": cell(4) + cell(1, 2, 3, 4, 6),
    "%": cell(4, 6) + cell(3, 5, 6),
    "#": cell(4, 5, 6) + cell(1, 4, 5, 6),
    "+": cell(5) + cell(2, 3, 5),
    "=": cell(5) + cell(2, 3, 5, 6),
    "*": cell(5) + cell(3, 5),
    "@": cell(4) + cell(1),
}
OPEN_QUOTE, CLOSE_QUOTE = cell(2, 3, 6), cell(3, 5, 6)


class BrailleError(TactileError):
    """Text the chosen braille table cannot write, or a table that needs liblouis where it is absent."""


def _caps_word(word: str) -> bool:
    letters = [ch for ch in word if ch.isalpha()]
    return len(letters) >= 1 and all(ch.isupper() for ch in letters)


def ueb_grade1(text: str) -> str:
    """``text`` in uncontracted Unified English Braille, as Unicode braille cells."""
    text = unicodedata.normalize("NFC", text)
    words = text.split()
    passage = [False] * len(words)
    start = 0
    while start < len(words):
        end = start
        while end < len(words) and _caps_word(words[end]) and sum(ch.isalpha() for ch in words[end]) >= 1:
            end += 1
        if end - start >= 3:
            passage[start:end] = [True] * (end - start)
            start = end
        else:
            start = max(end, start + 1)
    out: list[str] = []
    for i, word in enumerate(words):
        in_passage = passage[i]
        prefix = CAPITALS_PASSAGE if in_passage and (i == 0 or not passage[i - 1]) else ""
        suffix = CAPITALS_END if in_passage and (i + 1 == len(words) or not passage[i + 1]) else ""
        out.append(prefix + _word(word, in_passage) + suffix)
    return BLANK.join(out)


def _word(word: str, in_passage: bool) -> str:
    out: list[str] = []
    i, n = 0, len(word)
    number = False  # in numeric mode
    while i < n:
        ch = word[i]
        if ch.isdigit():
            if not number:
                out.append(NUMERIC)
                number = True
            out.append(DIGITS[ch])
            i += 1
            continue
        if number and ch in ".," and i + 1 < n and word[i + 1].isdigit():
            out.append(SIGNS[ch])
            i += 1
            continue
        if ch.isalpha():
            j = i
            while j < n and word[j].isalpha():
                j += 1
            out.append(_letters(word[i:j], in_passage, after_number=number))
            number = False
            i = j
            continue
        number = False
        if ch == '"':
            opening = i == 0 or not (word[i - 1].isalnum() or word[i - 1] in ".,;:!?)")
            out.append(OPEN_QUOTE if opening else CLOSE_QUOTE)
        elif ch in SIGNS:
            out.append(SIGNS[ch])
        else:
            raise BrailleError(
                f"the built-in UEB grade 1 table has no sign for {ch!r} ({unicodedata.name(ch, 'unnamed')}); "
                "leave it out of the label, or name a liblouis table in the recipe"
            )
        i += 1
    return "".join(out)


def _letters(run: str, in_passage: bool, after_number: bool) -> str:
    for ch in run:
        if ch.lower() not in LETTERS:
            raise BrailleError(
                f"the built-in UEB grade 1 table has no letter {ch!r}; name a liblouis table for "
                "this language in the recipe (e.g. de-g1.ctb, fr-bfu-comp6.utb)"
            )
    out = GRADE1 if after_number and run[0].lower() in "abcdefghij" else ""
    if in_passage:
        return out + "".join(LETTERS[ch.lower()] for ch in run)
    upper = 0
    while upper < len(run) and run[upper].isupper():
        upper += 1
    if upper >= 2:
        # a capitals word: closed by the terminator when small letters follow in the same run
        head = CAPITALS_WORD + "".join(LETTERS[ch.lower()] for ch in run[:upper])
        rest = run[upper:]
        return out + head + (CAPITALS_END + _letters(rest, False, False) if rest else "")
    return out + "".join((CAPITAL if ch.isupper() else "") + LETTERS[ch.lower()] for ch in run)


#: What a spec's label table can be: the built-in table's name, or a liblouis table file.
BUILT_IN = "ueb-grade1"
INSTALL_LIBLOUIS = (
    "install liblouis: `apt-get install liblouis-bin` (Debian, Ubuntu), `brew install liblouis` (macOS)"
)


def louis_available() -> bool:
    return shutil.which("lou_translate") is not None


def translate(text: str, table: str = BUILT_IN) -> str:
    """``text`` as Unicode braille cells with ``table``: the built-in ``ueb-grade1`` or a liblouis
    table such as ``en-ueb-g2.ctb``."""
    if table == BUILT_IN:
        return ueb_grade1(text)
    program = shutil.which("lou_translate")
    if program is None:
        raise BrailleError(
            f"the braille table {table!r} needs liblouis, which is not installed; {INSTALL_LIBLOUIS}"
        )
    result = subprocess.run(
        [program, "--forward", f"unicode.dis,{table}"],
        input=" ".join(text.split()),
        capture_output=True,
        text=True,
        encoding="utf-8",
        check=False,
        timeout=60,
    )
    # lou_translate exits 0 even when the table does not compile: it then writes nothing.
    if result.returncode != 0 or (text.strip() and not result.stdout.strip()):
        detail = result.stderr.strip().splitlines()
        raise BrailleError(
            f"liblouis could not translate with the table {table!r}"
            + (f" ({detail[-1]})" if detail else "")
            + "; check the table's name with `ls /usr/share/liblouis/tables`"
        )
    return result.stdout.rstrip("\n").replace(" ", BLANK)
