"""PNG images with the artwork and the build in text chunks (no timestamps)."""

from __future__ import annotations

import io
from collections.abc import Mapping

import numpy as np

#: The PNG keywords (PNG specification, 11.3.4.2) that the artwork's metadata keys go into;
#: Creation Time is "the time of original image creation", the year of the artwork.
PNG_KEYWORDS = {"title": "Title", "artist": "Author", "year": "Creation Time"}


def png_bytes(image: np.ndarray, metadata: Mapping[str, str], *, description: str = "") -> bytes:
    """Encode an (H, W) uint8 grey image with ``metadata`` in text chunks.

    ``title``, ``artist`` and ``year`` go into the registered keywords Title, Author and
    Creation Time; ``description`` into Description; the other keys (the build) into
    ``tactilemake:<key>``, after Software. Text that Latin-1 cannot hold goes into an iTXt
    chunk (UTF-8) instead of tEXt. Nothing depends on the clock.
    """
    from PIL import Image, PngImagePlugin

    text = {PNG_KEYWORDS[k]: v for k, v in metadata.items() if k in PNG_KEYWORDS}
    if description:
        text["Description"] = description
    text["Software"] = "tactilemake"
    text.update({f"tactilemake:{k}": v for k, v in metadata.items() if k not in PNG_KEYWORDS})
    info = PngImagePlugin.PngInfo()
    for key, value in text.items():
        info.add_text(key, value)
    buf = io.BytesIO()
    Image.fromarray(image).save(buf, format="PNG", pnginfo=info, optimize=False, compress_level=6)
    return buf.getvalue()
