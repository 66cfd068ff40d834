"""PNG previews with the build's metadata in text chunks (no timestamps)."""

from __future__ import annotations

import io

import numpy as np


def png_bytes(image: np.ndarray, metadata: dict[str, str]) -> bytes:
    """Encode an (H, W) uint8 grey image; ``metadata`` goes into tEXt chunks."""
    from PIL import Image, PngImagePlugin

    info = PngImagePlugin.PngInfo()
    for key, value in metadata.items():
        info.add_text(key, value)
    buf = io.BytesIO()
    Image.fromarray(image).save(buf, format="PNG", pnginfo=info, optimize=False, compress_level=6)
    return buf.getvalue()
