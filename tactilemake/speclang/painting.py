"""The spec field ``painting``: the painting image that stages read grey levels or colours from.

Declared here once, so that every stage that reads it passes the very same declaration
(``catalog.spec_fields`` requires one declaration per name): a path relative to the spec,
resampled by each stage to the grid of the areas it works on.
"""

from __future__ import annotations

from pathlib import Path

#: ``painting: <path>``, or None when the spec gives none.
PAINTING_FIELD = (Path | None, None)
#: File suffixes a painting may have.
PAINTING_SUFFIXES = (".png", ".jpg", ".jpeg", ".tif", ".tiff")
