"""Read edge drawings into pixel states (Reichinger et al. 2011, section 4.4).

Every pixel is one of four states, drawn in four colours:

    white  flat interior     black  border (separates areas, ends bends)
    cyan   bend interior     red    bend border (separates areas inside a bend, keeps it whole)

A PNG uses these colours directly (a grey image has only white and black). An SVG is read
as a viewer shows it (:mod:`tactilemake.io.svgdrawing`): a fill paints the state of its colour,
as a PNG pixel of that colour would (black or dark: border, cyan: bend interior, red: bend
border, white or light: flat), by its fill rule, with holes; shapes of class "bend" are bend
interiors whatever their fill. Then every stroke is drawn over the fills as a 1-pixel border
line (red strokes, or class "bend-border", are bend borders; a later stroke wins where two
cross, as on screen). Drawing programs fill where a hand-written drawing strokes: potrace,
Inkscape's Trace Bitmap, writes each border as a black shape with holes.

A bend bends only between the flat areas it touches directly (cyan against white, or across
a red line): a black border around a bend is a cut, not a seam.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tactilemake.core.constants import BYTES_PER_PIXEL, MAX_IMAGE_PIXELS, MM_PER_INCH, SVG_PX_PER_INCH
from tactilemake.core.errors import DrawingProblem, ScaleProblem
from tactilemake.core.pixels import BEND, BEND_BORDER, BORDER, FLAT
from tactilemake.io.raster import closed, line_pixels, near_line_pixels, polygon_pixels
from tactilemake.io.svgdrawing import Paint, outline_rings, read_svg, subpaths


@dataclass(frozen=True)
class EdgeDrawing:
    """A rasterised edge drawing."""

    state: np.ndarray  # (H, W) uint8: FLAT, BORDER, BEND or BEND_BORDER per pixel
    pixel_mm: float  # size of one raster pixel on the object
    to_pixels: tuple[float, float, float]  # (scale, x0, y0): col = (x - x0) * scale

    def seed_pixel(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of a seed given in the drawing's own units."""
        scale, x0, y0 = self.to_pixels
        return math.floor((y - y0) * scale), math.floor((x - x0) * scale)

    @property
    def border(self) -> np.ndarray:
        """(H, W) bool: pixels that separate areas (either kind of border)."""
        return (self.state == BORDER) | (self.state == BEND_BORDER)


def classify_rgb(rgb: np.ndarray) -> np.ndarray:
    """Pixel states of an (H, W, 3) uint8 image by the colour code above.

    Each channel counts as on at 128 or more. Colours off the code fall back to
    lightness: dark (channel sum under 384) is a border, light an interior.
    """
    hi = rgb >= 128
    code = hi[..., 0].astype(np.uint8) << 2 | hi[..., 1].astype(np.uint8) << 1 | hi[..., 2]
    state = _STATE_OF_CODE[code]
    off = _OFF_CODE[code]
    if off.any():
        dark = rgb[off].astype(np.uint16).sum(axis=1) < 384
        state[off] = np.where(dark, BORDER, FLAT)
    return state


# (r, g, b) on/off -> state; None for colours off the code.
_CODES = {(1, 1, 1): FLAT, (0, 0, 0): BORDER, (0, 1, 1): BEND, (1, 0, 0): BEND_BORDER}
_STATE_OF_CODE = np.array([_CODES.get((c >> 2 & 1, c >> 1 & 1, c & 1), 0) for c in range(8)], np.uint8)
_OFF_CODE = np.array([(c >> 2 & 1, c >> 1 & 1, c & 1) not in _CODES for c in range(8)])


def _check_size(rows: int, cols: int, shown: str, fix: str) -> None:
    """Refuse a raster the build could not hold in memory, before allocating it."""
    if rows * cols > MAX_IMAGE_PIXELS:
        gb = rows * cols * BYTES_PER_PIXEL / 1e9
        raise DrawingProblem(
            f"{shown} is {cols} x {rows} pixels, over the limit of {MAX_IMAGE_PIXELS:,} pixels (building it "
            f"would take about {gb:.1f} GB of memory); {fix}"
        )


def png_size(path: Path, shown: str) -> tuple[int, int]:
    """(rows, cols) of an image, read from its header only."""
    from PIL import Image, UnidentifiedImageError

    limit, Image.MAX_IMAGE_PIXELS = Image.MAX_IMAGE_PIXELS, None  # our own limit applies, just below
    try:
        with Image.open(path) as im:
            cols, rows = im.size
    except (UnidentifiedImageError, OSError):
        raise DrawingProblem(
            f"{shown} cannot be read as an image (damaged, truncated or not a PNG); export it again"
        ) from None
    finally:
        Image.MAX_IMAGE_PIXELS = limit
    _check_size(rows, cols, shown, "scale the image down")
    return rows, cols


def read_png_edges(path: Path, shown: str, *, width_mm: float | None, pixel_mm: float | None) -> EdgeDrawing:
    """Black (dark) pixels are borders; white pixels are area interiors."""
    from PIL import Image

    _rows, cols = png_size(path, shown)
    limit, Image.MAX_IMAGE_PIXELS = Image.MAX_IMAGE_PIXELS, None  # our own limit applies, checked above
    try:
        with Image.open(path) as im:
            if im.mode in ("RGBA", "LA", "PA") or "transparency" in im.info:
                # Transparent pixels count as white paper, whatever colour they store.
                white = Image.new("RGBA", im.size, (255, 255, 255, 255))
                im = Image.alpha_composite(white, im.convert("RGBA"))  # type: ignore[assignment]
            if im.mode in ("1", "L", "I", "I;16", "F"):
                state = np.where(np.asarray(im.convert("L")) < 128, BORDER, FLAT).astype(np.uint8)
            else:
                state = classify_rgb(np.asarray(im.convert("RGB")))
    except OSError as exc:
        raise DrawingProblem(f"{shown} cannot be read as an image ({exc}); export it again") from None
    finally:
        Image.MAX_IMAGE_PIXELS = limit
    if pixel_mm is None:
        assert width_mm is not None
        pixel_mm = width_mm / cols
    elif width_mm is not None and abs(width_mm - pixel_mm * cols) > 0.01 * width_mm:
        raise ScaleProblem(
            f"width_mm {width_mm:g} disagrees with pixel_mm {pixel_mm:g} x {cols} pixels = "
            f"{pixel_mm * cols:g} mm; give only one of them",
        )
    return EdgeDrawing(state, float(pixel_mm), (1.0, 0.0, 0.0))


#: A black shape whose mean width (twice its area over its perimeter) is under this many
#: pixels is thin: pixel centres along it may fall just outside it, leaving gaps.
THIN_PX = 1.5
#: A thin black shape also paints the pixels whose centres lie this close to its outline.
#: Under half a pixel, so an outline along pixel edges adds nothing (a PNG traced with
#: ``potrace -a 0`` comes back as its own pixels), and enough to keep a band 0.1 pixel wide
#: 8-connected at any angle.
NEAR_PX = 0.45


def _fill_state(paint: Paint) -> int | None:
    """The pixel state a shape's fill paints (by class "bend", then by colour), or None."""
    if "bend" in paint.classes:
        return BEND
    if paint.fill is None:
        return None
    return int(classify_rgb(np.array([[paint.fill]], dtype=np.uint8))[0, 0])


def _stroke_state(paint: Paint) -> int:
    return BEND_BORDER if paint.stroke == (255, 0, 0) or "bend-border" in paint.classes else BORDER


def _fill(state: np.ndarray, rings: list[np.ndarray], kind: int, *, evenodd: bool) -> None:
    """Paint the pixels whose centres a shape covers; a thin border shape, also those near its outline."""
    inside = polygon_pixels(rings, state.shape, evenodd=evenodd)
    state[inside] = kind
    if kind not in (BORDER, BEND_BORDER) or not rings:
        return
    perimeter = sum(float(np.hypot(*np.diff(closed(r), axis=0).T).sum()) for r in rings)
    if 2 * len(inside[0]) < THIN_PX * perimeter:
        for ring in rings:
            state[near_line_pixels(closed(ring), NEAR_PX, state.shape)] = kind


def read_svg_edges(path: Path, shown: str, *, width_mm: float | None, pixel_mm: float | None) -> EdgeDrawing:
    """Rasterise an SVG's fills by their colour, then its strokes as 1-pixel border lines over them.

    Seeds are given in the SVG's user units (its viewBox); the raster has ``pixel_mm``
    pixels and is ``width_mm`` wide (default: the SVG's own width).
    """
    svg = read_svg(path, shown)
    own_mm = svg.width * MM_PER_INCH / SVG_PX_PER_INCH
    width_mm = width_mm or own_mm
    pixel_mm = pixel_mm or 0.2
    cols = max(1, round(width_mm / pixel_mm))
    scale = cols / svg.width  # raster px per document px
    rows = max(1, round(svg.height * scale))
    _check_size(rows, cols, shown, "raise pixel_mm or lower width_mm")
    state = np.zeros((rows, cols), dtype=np.uint8)
    reach = 3.0 * max(rows, cols)  # paths may overhang the page, but not without bound

    def lines_of(paint: Paint, flatten: Callable[..., list[np.ndarray]] = subpaths) -> list[np.ndarray]:
        try:
            return flatten(paint.path, scale, reach)
        except ValueError as exc:
            x0, y0, x1, y1 = (v * width_mm / cols for v in exc.args)
            raise DrawingProblem(
                f"{shown}: {paint.name} reaches far outside the page, from ({x0:.4g}, {y0:.4g}) to "
                f"({x1:.4g}, {y1:.4g}) mm; crop the drawing to its page or remove the stray path"
            ) from None

    def draw(line: np.ndarray, kind: int) -> None:
        pix = line_pixels(line)
        keep = (pix[:, 0] >= 0) & (pix[:, 0] < cols) & (pix[:, 1] >= 0) & (pix[:, 1] < rows)
        state[pix[keep, 1], pix[keep, 0]] = kind

    # Fills first, in painter's order, so that strokes drawn over them stay borders.
    for paint in svg.paints:
        kind = _fill_state(paint)
        if kind is None:
            continue
        _fill(state, lines_of(paint, outline_rings), kind, evenodd=paint.evenodd)
    for paint in svg.paints:
        if paint.stroke is None:
            continue
        kind = _stroke_state(paint)
        for line in lines_of(paint):
            # Painter's order, as the SVG shows it: a red stroke drawn over a black one is a seam.
            draw(line, kind)
    if not ((state == BORDER) | (state == BEND_BORDER)).any():
        raise DrawingProblem(_no_border(shown, svg.paints))
    unit, x0, y0 = svg.user
    # col = (x * unit + e) * scale  =  (x - x0) * unit * scale
    return EdgeDrawing(state, width_mm / cols, (unit * scale, x0, y0))


def _no_border(shown: str, paints: tuple[Paint, ...]) -> str:
    """Why an SVG gave no border pixel, and what to do."""
    rule = "strokes of any colour and fills of black (#000000) or another dark colour are borders"
    drawn = sum(p.stroke is not None or _fill_state(p) in (BORDER, BEND_BORDER) for p in paints)
    if drawn:
        lie = "shapes lie" if drawn > 1 else "shape lies"
        return (
            f"no border found in {shown}: {rule}, and its {drawn} border {lie} outside its page or "
            "under light fills; move them onto the page (the viewBox)"
        )
    found = "it shows no shape"
    if paints:
        found = f"none of its {len(paints)} visible shapes is stroked or filled dark"
    return (
        f"no border found in {shown}: {rule}, and {found} (hidden layers, text and images do not "
        "count); draw the borders as lines or black shapes in a visible layer"
    )


def read_edges(path: Path, shown: str, *, width_mm: float | None, pixel_mm: float | None) -> EdgeDrawing:
    """Read a PNG or SVG edge drawing."""
    if path.suffix.lower() == ".svg":
        return read_svg_edges(path, shown, width_mm=width_mm, pixel_mm=pixel_mm)
    return read_png_edges(path, shown, width_mm=width_mm, pixel_mm=pixel_mm)
