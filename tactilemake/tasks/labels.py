"""Stage ``labels``: the exhibit's label texts in braille, by the spec's language and the
recipe's table, for the stages that place them (see docs/labels.md).

A label comes from ``label:`` on an area or a CAD part, or from the top-level ``labels:``
table (any area or part, mesh parts too), which wins. The built-in table is UEB grade 1
(tactilemake.core.braille); any other needs liblouis, and a missing liblouis is said with the
command that installs it.
"""

from __future__ import annotations

import re
from typing import Annotated, Any

from pydantic import AfterValidator, Field

from tactilemake.core.braille import BUILT_IN, INSTALL_LIBLOUIS, BrailleError, louis_available, translate
from tactilemake.core.errors import InputProblem
from tactilemake.core.labelset import LabelSet, LabelText, Show
from tactilemake.speclang.model import StageParams, Text

NAME = "labels"
DOC = "label texts of the areas and parts, translated to braille"
MAKES = LabelSet


def _language(tag: str) -> str:
    if not re.fullmatch(r"[a-z]{2,3}(-[A-Za-z0-9]{2,8})*", tag):
        raise ValueError(f"language {tag!r} is not a language tag; write e.g. en, de, fr, it, es, nl, en-GB")
    return tag


#: The braille table a language gets when the recipe names none.
TABLES = {
    "en": BUILT_IN,
    "de": "de-g1.ctb",
    "fr": "fr-bfu-comp6.utb",
    "it": "it-it-comp6.utb",
    "es": "es-g1.ctb",
    "nl": "nl-NL-g0.utb",
}

SPEC_FIELDS = {
    "labels": (dict[Annotated[str, Field(min_length=1)], Annotated[Text, Field(min_length=1)]] | None, None),
    "language": (Annotated[str, AfterValidator(_language)], "en"),
}


class Params(StageParams):
    #: braille for the finger, print for a sighted helper, or both.
    show: Show = "both"
    #: Braille table: ueb-grade1 (built in), or a liblouis table such as en-ueb-g2.ctb or
    #: de-g2.ctb; by default the spec's language's (docs/labels.md).
    table: Annotated[str, Field(min_length=1, max_length=100, pattern=r"^[A-Za-z0-9_.,-]+$")] | None = None


class LabelProblem(InputProblem):
    """A label that cannot be written in braille, said at the spec field it came from."""

    def __init__(self, field: str, message: str):
        self.field = field
        super().__init__(message)


def sources(spec: Any) -> dict[str, tuple[str, str]]:
    """Name -> (text, spec field it came from), sorted by name."""
    m = spec.model
    found: dict[str, tuple[str, str]] = {}
    for name, area in (getattr(m, "areas", None) or {}).items():
        if area.label is not None:
            found[name] = (area.label, f"areas.{name}.label")
    cad = getattr(m.source, "cad", None)
    for name, part in (cad or {}).items():
        if getattr(part, "label", None) is not None:
            found[name] = (part.label, f"source.cad.{name}.label")
    for name, text in (getattr(m, "labels", None) or {}).items():
        found[name] = (text, f"labels.{name}")
    return dict(sorted(found.items()))


def values(spec: Any) -> dict[str, Any]:
    return {"labels": {k: list(v) for k, v in sources(spec).items()}, "language": spec.model.language}


def check(spec: Any) -> list[tuple[str, str, str]]:
    """A ``labels:`` entry names an area of the spec (parts are known only once the mesh is read:
    the stage that places them says so)."""
    m = spec.model
    areas = getattr(m, "areas", None)
    if not areas:
        return []
    return [
        (f"labels.{name}", f"labels.{name}", f"names no area; the areas are {', '.join(sorted(areas))}")
        for name in (m.labels or {})
        if name not in areas
    ]


def table_for(language: str, table: str | None) -> str:
    if table is not None:
        return table
    base = language.split("-")[0]
    if base not in TABLES:
        raise InputProblem(
            f"no braille table is known for language {language!r}; name one in the recipe's "
            "labels.table (a liblouis table, see `ls /usr/share/liblouis/tables`)"
        )
    return TABLES[base]


def run(ctx: Any, params: Params) -> LabelSet:
    v = ctx.values
    try:
        table = table_for(v["language"], params.table)
    except InputProblem as exc:
        raise LabelProblem("language", exc.message) from None
    if table != BUILT_IN and params.show != "print" and v["labels"] and not louis_available():
        raise LabelProblem(
            "language",
            f"the braille table {table!r} (language {v['language']!r}) needs liblouis, which is not "
            f"installed; {INSTALL_LIBLOUIS}; or write the labels in English for the built-in UEB grade 1",
        )
    labels = []
    for name, (text, field) in v["labels"].items():
        try:
            cells = translate(text, table) if params.show != "print" else ""
        except BrailleError as exc:
            raise LabelProblem(field, str(exc)) from None
        labels.append(LabelText(name, text, cells))
    if labels:
        ctx.note(f"{len(labels)} labels, braille table {table}")
    return LabelSet(tuple(labels), params.show, table, v["language"])
