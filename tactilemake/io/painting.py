"""Read a painting's grey levels onto the grid of the areas made from it."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tactilemake.core.constants import MAX_IMAGE_PIXELS
from tactilemake.core.errors import DrawingProblem


def read_grey(path: Path, shape: tuple[int, int], *, shown: str = "") -> np.ndarray:
    """(H, W) float32 grey levels 0..1 (ITU-R 601 luma) of the image, resampled to ``shape``.

    The image is stretched to the grid, as the areas were drawn or found over the whole painting.
    """
    from PIL import Image

    shown = shown or path.name
    Image.MAX_IMAGE_PIXELS = MAX_IMAGE_PIXELS
    try:
        with Image.open(path) as im:
            im.draft("L", (shape[1], shape[0]))  # JPEG: decode at a reduced size when that is enough
            grey = im.convert("L")
    except (OSError, Image.DecompressionBombError, ValueError) as exc:
        raise DrawingProblem(f"cannot read the painting {shown} ({exc})") from None
    rows, cols = shape
    if grey.size != (cols, rows):
        grey = grey.resize((cols, rows), Image.Resampling.BILINEAR)
    return (np.asarray(grey, dtype=np.float32) / np.float32(255.0)).astype(np.float32)
