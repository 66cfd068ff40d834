"""Read a painting (PNG, JPEG or TIFF) into RGB pixels, and the extra contours drawn over it
in an SVG whose user units are the painting's pixels; and its grey levels on an areas grid."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tactilemake.core.constants import BYTES_PER_PIXEL, MAX_IMAGE_PIXELS
from tactilemake.core.errors import DrawingProblem


def painting_size(path: Path, shown: str) -> tuple[int, int]:
    """(rows, cols) of the painting as a viewer shows it (EXIF rotation applied), from its header."""
    from PIL import Image, UnidentifiedImageError

    limit, Image.MAX_IMAGE_PIXELS = Image.MAX_IMAGE_PIXELS, None  # our own limit applies, just below
    try:
        with Image.open(path) as im:
            cols, rows = im.size
            if im.getexif().get(0x0112, 1) in (5, 6, 7, 8):  # orientation: turned a quarter
                rows, cols = cols, rows
    except (UnidentifiedImageError, OSError):
        raise DrawingProblem(
            f"{shown} cannot be read as an image (damaged, truncated or not a PNG, JPEG or TIFF); "
            "export it again"
        ) from None
    finally:
        Image.MAX_IMAGE_PIXELS = limit
    if rows * cols > MAX_IMAGE_PIXELS:
        gb = rows * cols * BYTES_PER_PIXEL / 1e9
        raise DrawingProblem(
            f"{shown} is {cols} x {rows} pixels, over the limit of {MAX_IMAGE_PIXELS:,} pixels (building it "
            f"would take about {gb:.1f} GB of memory); scale the painting down"
        )
    return rows, cols


def read_painting(path: Path, shown: str) -> np.ndarray:
    """(H, W, 3) uint8 RGB pixels as a viewer shows them: EXIF rotation applied, transparent
    pixels on white, grey and palette images as RGB."""
    from PIL import Image, ImageOps

    painting_size(path, shown)
    limit, Image.MAX_IMAGE_PIXELS = Image.MAX_IMAGE_PIXELS, None  # checked above
    try:
        with Image.open(path) as opened:
            im: Image.Image = ImageOps.exif_transpose(opened)
            if im.mode in ("RGBA", "LA", "PA") or "transparency" in im.info:
                white = Image.new("RGBA", im.size, (255, 255, 255, 255))
                im = Image.alpha_composite(white, im.convert("RGBA"))
            if im.mode in ("I", "I;16", "F"):  # 16-bit grey: keep the top 8 bits
                grey = np.asarray(im, dtype=np.float64)
                top = 65535.0 if grey.max() > 255 else 255.0
                g8 = np.clip(np.round(grey * (255.0 / top)), 0, 255).astype(np.uint8)
                return np.repeat(g8[:, :, None], 3, axis=2)
            return np.ascontiguousarray(np.asarray(im.convert("RGB"), dtype=np.uint8))
    except OSError as exc:
        raise DrawingProblem(f"{shown} cannot be read as an image ({exc}); export it again") from None
    finally:
        Image.MAX_IMAGE_PIXELS = limit


def read_contour_svg(path: Path, shown: str, *, limit: float) -> list[np.ndarray]:
    """Every visible shape of an SVG as (n, 2) float (x, y) polylines in its user units.

    A stroke is its path; a filled shape is its outline, closed. ``limit`` bounds the
    coordinates (a shape reaching further is a DrawingProblem, as it could not be drawn).
    """
    from tactilemake.io.raster import closed
    from tactilemake.io.svgdrawing import read_svg, subpaths

    drawing = read_svg(path, shown)
    unit, x0, y0 = drawing.user
    out: list[np.ndarray] = []
    for paint in drawing.paints:
        try:
            parts = subpaths(paint.path, 1.0 / unit, limit=limit + abs(x0) + abs(y0))
        except ValueError:
            raise DrawingProblem(
                f"{shown}: shape {paint.name!r} reaches far outside the painting; move or delete it"
            ) from None
        for part in parts:
            pts = part + np.array([x0, y0])
            out.append(closed(pts) if paint.fill is not None and paint.stroke is None else pts)
    return out


def read_grey(path: Path, shape: tuple[int, int], *, shown: str = "") -> np.ndarray:
    """(H, W) float32 grey levels 0..1 (ITU-R 601 luma) of the image, resampled to ``shape``.

    The image is stretched to the grid, as the areas were drawn or found over the whole painting.
    """
    from PIL import Image

    shown = shown or path.name
    painting_size(path, shown)  # readable, and within our own pixel limit
    limit, Image.MAX_IMAGE_PIXELS = Image.MAX_IMAGE_PIXELS, None
    try:
        with Image.open(path) as im:
            im.draft("L", (shape[1], shape[0]))  # JPEG: decode at a reduced size when that is enough
            grey = im.convert("L")
    except (OSError, Image.DecompressionBombError, ValueError) as exc:
        raise DrawingProblem(f"cannot read the painting {shown} ({exc})") from None
    finally:
        Image.MAX_IMAGE_PIXELS = limit
    rows, cols = shape
    if grey.size != (cols, rows):
        grey = grey.resize((cols, rows), Image.Resampling.BILINEAR)
    return (np.asarray(grey, dtype=np.float32) / np.float32(255.0)).astype(np.float32)
