"""Writer ``description-parts``: ``description.md`` (and its WAV) of an exhibit made of a 3D
object's parts: each part where it is seen from the front, its size in cm, front to back."""

from __future__ import annotations

from tactilemake.core.parts import PartedObject
from tactilemake.tasks.base import TaskContext
from tactilemake.tasks.description import FORMATS, TARGETS, Params, values, write

NAME = "description-parts"
DOC = "description.md of the object (its parts where they are, sizes, front to back) and its WAV"
READS = (PartedObject,)

__all__ = ["DOC", "FORMATS", "NAME", "READS", "TARGETS", "Params", "run", "values"]


def run(ctx: TaskContext, params: Params, parts: PartedObject) -> None:
    from tactilemake.stages.description import PartBox, describe_parts

    boxes = []
    for name in parts.names:
        v, _ = parts.part(name)
        if len(v):
            lo, hi = v.min(axis=0), v.max(axis=0)
            boxes.append(
                PartBox(
                    name,
                    (float(lo[0]), float(lo[1]), float(lo[2])),
                    (float(hi[0]), float(hi[1]), float(hi[2])),
                )
            )
    v = ctx.values
    text = describe_parts(
        title=v["title"],
        artist=v.get("artist"),
        year=v.get("year"),
        kind=ctx.job.kind,
        parts=boxes,
        labels=v.get("labels") or {},
    )
    write(ctx, params, text)
