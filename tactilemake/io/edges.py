"""Read edge drawings: a PNG (black borders on white) or an SVG whose strokes are borders."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tactilemake.constants import MAX_IMAGE_PIXELS, MM_PER_INCH, SVG_PX_PER_INCH
from tactilemake.errors import InputError

FIELD = "source.edges"


@dataclass(frozen=True)
class EdgeDrawing:
    """A rasterised edge drawing."""

    border: np.ndarray  # (H, W) bool, True on border pixels
    pixel_mm: float  # size of one raster pixel on the object
    to_pixels: tuple[float, float, float]  # (scale, x0, y0): col = (x - x0) * scale


def _check_size(rows: int, cols: int, shown: str) -> None:
    if rows * cols > MAX_IMAGE_PIXELS:
        raise InputError(
            FIELD,
            f"{shown} is {cols} x {rows} pixels, over the limit of {MAX_IMAGE_PIXELS:,} pixels; "
            "scale the drawing down or raise pixel_mm",
        )


def png_size(path: Path, shown: str) -> tuple[int, int]:
    """(rows, cols) of an image, read from its header only."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as im:
            cols, rows = im.size
    except (UnidentifiedImageError, OSError) as exc:
        raise InputError(FIELD, f"{shown} is not a readable image ({exc.__class__.__name__})") from None
    _check_size(rows, cols, shown)
    return rows, cols


def read_png_edges(path: Path, shown: str, *, width_mm: float | None, pixel_mm: float | None) -> EdgeDrawing:
    """Black (dark) pixels are borders; white pixels are area interiors."""
    from PIL import Image

    _rows, cols = png_size(path, shown)
    Image.MAX_IMAGE_PIXELS = None  # our own limit applies, checked above
    try:
        with Image.open(path) as im:
            grey = np.asarray(im.convert("L"))
    except OSError as exc:
        raise InputError(FIELD, f"{shown} is not a readable image ({exc})") from None
    if pixel_mm is None:
        assert width_mm is not None
        pixel_mm = width_mm / cols
    elif width_mm is not None and abs(width_mm - pixel_mm * cols) > 0.01 * width_mm:
        raise InputError(
            "width_mm",
            f"width_mm {width_mm:g} disagrees with pixel_mm {pixel_mm:g} x {cols} pixels = "
            f"{pixel_mm * cols:g} mm; give only one of them",
        )
    return EdgeDrawing(grey < 128, float(pixel_mm), (1.0, 0.0, 0.0))


def _polyline_pixels(points: np.ndarray) -> np.ndarray:
    """8-connected pixels of the polyline through ``points`` (n, 2) (x, y) in pixel units."""
    if len(points) == 1:
        return np.floor(points).astype(np.int64)
    delta = np.diff(points, axis=0)
    steps = np.maximum(np.ceil(np.abs(delta).max(axis=1)), 1).astype(np.int64)  # (n-1,)
    seg = np.repeat(np.arange(len(delta)), steps)
    start = np.cumsum(steps) - steps
    frac = (np.arange(steps.sum()) - np.repeat(start, steps)) / np.repeat(steps, steps)
    pts = points[seg] + delta[seg] * frac[:, None]
    pts = np.vstack([pts, points[-1:]])
    return np.floor(pts).astype(np.int64)


def read_svg_edges(path: Path, shown: str, *, width_mm: float | None, pixel_mm: float | None) -> EdgeDrawing:
    """Rasterise every stroked shape of an SVG as a 1-pixel, 8-connected border line.

    Seeds are given in the SVG's user units (its viewBox); the raster has ``pixel_mm``
    pixels and is ``width_mm`` wide (default: the SVG's own width).
    """
    import svgelements as se

    try:
        svg = se.SVG.parse(str(path), reify=True, ppi=SVG_PX_PER_INCH)
    except Exception as exc:  # svgelements raises many kinds on bad XML
        raise InputError(FIELD, f"{shown} is not a readable SVG ({exc.__class__.__name__}: {exc})") from None
    doc_w, doc_h = float(svg.width), float(svg.height)  # document size in CSS px
    if not (doc_w > 0 and doc_h > 0):
        raise InputError(
            FIELD, f"{shown} has no width and height; give the <svg> a width, height and viewBox"
        )
    own_mm = doc_w * MM_PER_INCH / SVG_PX_PER_INCH
    width_mm = width_mm or own_mm
    pixel_mm = pixel_mm or 0.2
    cols = max(1, round(width_mm / pixel_mm))
    scale = cols / doc_w  # raster px per document px
    rows = max(1, round(doc_h * scale))
    _check_size(rows, cols, shown)
    border = np.zeros((rows, cols), dtype=bool)
    for element in svg.elements():
        if not isinstance(element, se.Shape) or isinstance(element, se.SVG):
            continue
        if element.stroke is None or element.stroke.value is None:
            continue
        path_ = se.Path(element)
        for seg in path_:
            if isinstance(seg, se.Move) or seg.start is None or seg.end is None:
                continue
            length = seg.length(error=1e-3) * scale
            n = max(2, math.ceil(length) + 1)
            pts = np.asarray(seg.npoint(np.linspace(0.0, 1.0, n)), dtype=float) * scale
            pix = _polyline_pixels(pts)
            keep = (pix[:, 0] >= 0) & (pix[:, 0] < cols) & (pix[:, 1] >= 0) & (pix[:, 1] < rows)
            border[pix[keep, 1], pix[keep, 0]] = True
    # User units -> raster pixels, through the viewBox.
    vb = svg.viewbox
    if vb is not None and vb.width:
        unit = doc_w / vb.width * scale
        to_px = (unit, float(vb.x), float(vb.y))
    else:
        to_px = (scale, 0.0, 0.0)
    return EdgeDrawing(border, width_mm / cols, to_px)


def read_edges(path: Path, shown: str, *, width_mm: float | None, pixel_mm: float | None) -> EdgeDrawing:
    """Read a PNG or SVG edge drawing."""
    if path.suffix.lower() == ".svg":
        return read_svg_edges(path, shown, width_mm=width_mm, pixel_mm=pixel_mm)
    return read_png_edges(path, shown, width_mm=width_mm, pixel_mm=pixel_mm)
