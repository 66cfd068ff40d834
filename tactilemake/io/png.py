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


def png_text(data: bytes) -> dict[str, str]:
    """The text chunks of a PNG (tEXt, and uncompressed or compressed iTXt), keyword -> text;
    {} for bytes that are not a PNG. Standard library only: no image is decoded."""
    import struct
    import zlib

    if not data.startswith(b"\x89PNG\r\n\x1a\n"):
        return {}
    out: dict[str, str] = {}
    at = 8
    while at + 8 <= len(data):
        (length,) = struct.unpack(">I", data[at : at + 4])
        kind, body = data[at + 4 : at + 8], data[at + 8 : at + 8 + length]
        at += 12 + length
        if kind == b"tEXt" and b"\0" in body:
            key, _, value = body.partition(b"\0")
            out[key.decode("latin-1")] = value.decode("latin-1")
        elif kind == b"iTXt" and b"\0" in body:
            key, _, rest = body.partition(b"\0")
            compressed, rest = rest[:1] == b"\1", rest[2:]
            _lang, _, rest = rest.partition(b"\0")
            _translated, _, text = rest.partition(b"\0")
            try:
                out[key.decode("latin-1")] = (zlib.decompress(text) if compressed else text).decode("utf-8")
            except (zlib.error, UnicodeDecodeError):
                continue
        elif kind == b"IEND":
            break
    return out
