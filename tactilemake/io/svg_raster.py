"""An SVG page rasterised to a grey image (a preview of what will be raised), through CairoSVG."""

from __future__ import annotations

import io

import numpy as np


def svg_grey(svg: str, *, width_px: int) -> np.ndarray:
    """(H, W) uint8: the page drawn ``width_px`` wide, white paper, black raised shapes."""
    import cairosvg
    from PIL import Image

    if width_px < 1:
        raise ValueError(f"width_px must be at least 1, got {width_px}")
    png = cairosvg.svg2png(bytestring=svg.encode("utf-8"), output_width=width_px, background_color="white")
    with Image.open(io.BytesIO(png)) as im:
        return np.asarray(im.convert("L"))
