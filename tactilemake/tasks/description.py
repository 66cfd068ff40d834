"""Writer ``description``: ``description.md`` of an exhibit made of a picture's areas stacked in
layers (named areas where they lie, front to back, labels, how to explore it), and
``description.wav``, the same spoken by espeak-ng when it is on PATH.

``description-areas`` (areas without depth) and ``description-parts`` (a 3D object's parts) are
its siblings for the other kinds; this module holds what the three share.
"""

from __future__ import annotations

from typing import Annotated, Any

from tactilemake.core.artifacts import AreaMap, Heights
from tactilemake.speclang.model import Flag, PositiveCount, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "description"
DOC = "description.md of the exhibit (where the areas lie, front to back, labels) and its WAV"
READS = (AreaMap, Heights)
TARGETS = ("description.md",)
FORMATS = ("md",)


#: The note ending description.md when it should be spoken and espeak-ng is not on PATH.
NO_SPEECH = (
    "No spoken version (description.wav) was made: espeak-ng was not installed for this build "
    "(Debian: apt-get install espeak-ng)."
)


class Params(StageParams):
    #: Also write description.wav, spoken by espeak-ng, when it is on PATH.
    speak: Flag = True
    #: espeak-ng's speaking rate.
    words_per_minute: Annotated[PositiveCount, at_least(80), at_most(450)] = 160
    #: espeak-ng voice (``en``, ``en-gb``, ``de``, ``fr``...); default: the spec's language.
    voice: str | None = None


def labels_of(spec: Any) -> dict[str, str]:
    """Area or part name -> label text, as the ``labels`` stage reads them from the spec (an
    entry's own ``label:``, the top-level ``labels:`` winning; docs/labels.md)."""
    from tactilemake.tasks.labels import sources

    return {name: text for name, (text, _) in sources(spec).items()}


def values(spec: Any) -> dict[str, Any]:
    from tactilemake.io.speech import espeak_version

    language = getattr(spec.model, "language", None) or "en"
    # espeak-ng's version enters the key: installing it (or another version) speaks again.
    return {
        **identity_values(spec),
        "labels": labels_of(spec),
        "language": language,
        "espeak": espeak_version(),
    }


def write(ctx: TaskContext, params: Params, text: str) -> None:
    """Write description.md and, when asked and espeak-ng is there, description.wav. Without
    espeak-ng the description itself says so (not the build's output, which stays the same
    with it or without)."""
    if params.speak and ctx.values.get("espeak") is None:
        text += f"\n{NO_SPEECH}\n"
    ctx.write_text("description.md", text)
    if not params.speak or ctx.values.get("espeak") is None:
        return
    from tactilemake.io.speech import speak_wav
    from tactilemake.stages.description import speech_text

    voice = params.voice or ctx.values.get("language") or "en"
    try:
        wav = speak_wav(speech_text(text), voice=voice, words_per_minute=params.words_per_minute)
    except OSError as exc:
        ctx.warn(f"description.wav not written: {exc}")
        return
    ctx.write_bytes("description.wav", wav)


def area_words(areas: AreaMap) -> tuple[list[Any], int]:
    """The named areas with their centroids, and how many areas are unnamed."""
    from tactilemake.stages.description import AreaWords, area_centroids

    at = area_centroids(areas.labels)
    named = [
        AreaWords(a.name, at[k], a.area_mm2, a.bend)
        for k, a in enumerate(areas.table, start=1)
        if a.named and k in at
    ]
    return named, sum(1 for a in areas.table if not a.named)


def describe(ctx: TaskContext, areas: AreaMap, heights: Heights | None) -> str:
    from tactilemake.stages.description import describe_areas

    v = ctx.values
    named, unnamed = area_words(areas)
    return describe_areas(
        title=v["title"],
        artist=v.get("artist"),
        year=v.get("year"),
        kind=ctx.job.kind,
        width_mm=areas.width_mm,
        height_mm=areas.height_mm,
        areas=named,
        heights=None if heights is None else heights.heights,
        labels=v.get("labels") or {},
        unnamed=unnamed,
    )


def run(ctx: TaskContext, params: Params, areas: AreaMap, heights: Heights) -> None:
    write(ctx, params, describe(ctx, areas, heights))
