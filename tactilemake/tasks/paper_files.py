"""What the swell-paper writers of the painting pages share: a page drawing written as
``<stem>.svg``, ``key.svg`` when it has a key page, and ``<stem>.pdf`` holding both."""

from __future__ import annotations

from tactilemake.core.drawing import TactileDrawing
from tactilemake.tasks.base import TaskContext

#: The page's measures that go into each file's metadata beside the exhibit's identity.
METADATA_MEASURES = ("scale", "page")


def write_pages(ctx: TaskContext, drawing: TactileDrawing, stem: str, *, title: str) -> None:
    """Write ``drawing`` as ``<stem>.svg``, ``key.svg`` (when it has a key page) and ``<stem>.pdf``."""
    from tactilemake.io.drawing_pages import drawing_pages

    meta = {
        **ctx.metadata(),
        **{k: str(drawing.measures[k]) for k in METADATA_MEASURES if k in drawing.measures},
    }
    files = drawing_pages(
        drawing,
        title=title,
        key_title=f"{ctx.values['title']}: key",
        metadata=meta,
        author=ctx.values.get("artist") or "",
        subject=ctx.key,
    )
    ctx.write_text(f"{stem}.svg", files.page_svg)
    if files.key_svg is not None:
        ctx.write_text("key.svg", files.key_svg)
    ctx.write_bytes(f"{stem}.pdf", files.pdf)
