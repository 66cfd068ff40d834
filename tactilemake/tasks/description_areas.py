"""Writer ``description-areas``: ``description.md`` (and its WAV) of an exhibit made of a
picture's areas without layers: where each named area lies, its labels, how to explore it."""

from __future__ import annotations

from tactilemake.core.artifacts import AreaMap
from tactilemake.tasks.base import TaskContext
from tactilemake.tasks.description import FORMATS, TARGETS, Params, describe, values, write

NAME = "description-areas"
DOC = "description.md of the exhibit (where the named areas lie, labels) and its WAV"
READS = (AreaMap,)

__all__ = ["DOC", "FORMATS", "NAME", "READS", "TARGETS", "Params", "run", "values"]


def run(ctx: TaskContext, params: Params, areas: AreaMap) -> None:
    write(ctx, params, describe(ctx, areas, None))
