"""Read edge drawings into pixel states (Reichinger et al. 2011, section 4.4).

Every pixel is one of four states, drawn in four colours:

    white  flat interior     black  border (separates areas, ends bends)
    cyan   bend interior     red    bend border (separates areas inside a bend, keeps it whole)

A PNG uses these colours directly (a grey image has only white and black). In an SVG,
strokes are borders (red strokes, or class "bend-border", are bend borders; a later stroke
wins where two cross, as on screen) and shapes filled cyan (or of class "bend") are bend
interiors.

A bend bends only between the flat areas it touches directly (cyan against white, or across
a red line): a black border around a bend is a cut, not a seam.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tactilemake.core.constants import BYTES_PER_PIXEL, MAX_IMAGE_PIXELS, MM_PER_INCH, SVG_PX_PER_INCH
from tactilemake.core.errors import DrawingProblem, ScaleProblem
from tactilemake.core.pixels import BEND, BEND_BORDER, BORDER, FLAT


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


def _classes(element) -> set[str]:
    return set(str(element.values.get("class", "") or "").split())


def _is_bend_fill(element) -> bool:
    fill = element.fill
    cyan = fill is not None and fill.value is not None and fill.hex[:7].lower() == "#00ffff"
    return cyan or "bend" in _classes(element)


def _is_bend_border(element) -> bool:
    stroke = element.stroke
    red = stroke is not None and stroke.value is not None and stroke.hex[:7].lower() == "#ff0000"
    return red or "bend-border" in _classes(element)


def _subpaths(path, scale: float, limit: float = math.inf) -> list[np.ndarray]:
    """Each subpath of an svgelements Path as an (n, 2) polyline in raster pixels.

    A segment reaching more than ``limit`` raster pixels away from the page raises ValueError:
    drawn point by point it would need memory without bound.
    """
    import svgelements as se

    out: list[np.ndarray] = []
    current: list[np.ndarray] = []
    for seg in path:
        if isinstance(seg, se.Move):
            if current:
                out.append(np.vstack(current))
            current = []
            continue
        if seg.start is None or seg.end is None:
            continue
        x0, y0, x1, y1 = (v * scale for v in seg.bbox())
        if not (max(-x0, -y0, x1, y1) <= limit):
            raise ValueError(x0, y0, x1, y1)
        n = max(2, math.ceil(seg.length(error=1e-3) * scale) + 1)
        current.append(np.asarray(seg.npoint(np.linspace(0.0, 1.0, n)), dtype=float) * scale)
    if current:
        out.append(np.vstack(current))
    return out


def polygon_mask(ring: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Pixels whose centres lie inside the (n, 2) (x, y) polygon ``ring``."""
    from skimage.draw import polygon

    mask = np.zeros(shape, dtype=bool)
    rr, cc = polygon(ring[:, 1] - 0.5, ring[:, 0] - 0.5, shape)
    mask[rr, cc] = True
    return mask


def read_svg_edges(path: Path, shown: str, *, width_mm: float | None, pixel_mm: float | None) -> EdgeDrawing:
    """Rasterise every stroked shape of an SVG as a 1-pixel, 8-connected border line.

    Seeds are given in the SVG's user units (its viewBox); the raster has ``pixel_mm``
    pixels and is ``width_mm`` wide (default: the SVG's own width).
    """
    import svgelements as se

    try:
        svg = se.SVG.parse(str(path), reify=True, ppi=SVG_PX_PER_INCH)
        if not isinstance(svg, se.SVG):
            raise DrawingProblem(f"{shown} has no <svg> root element; export the drawing as SVG")
        doc_w, doc_h = float(svg.width), float(svg.height)  # document size in CSS px
        box = svg.viewbox
        if box is not None and not (box.width > 0 and box.height > 0):
            raise DrawingProblem(f"{shown}: its viewBox has no area ({box}); give it a width and height")
    except DrawingProblem:
        raise
    except Exception as exc:  # svgelements raises many kinds on bad XML and bad sizes
        raise DrawingProblem(f"{shown} is not a readable SVG ({exc.__class__.__name__}: {exc})") from None
    if not (doc_w > 0 and doc_h > 0):
        raise DrawingProblem(f"{shown} has no width and height; give the <svg> a width, height and viewBox")
    own_mm = doc_w * MM_PER_INCH / SVG_PX_PER_INCH
    width_mm = width_mm or own_mm
    pixel_mm = pixel_mm or 0.2
    cols = max(1, round(width_mm / pixel_mm))
    scale = cols / doc_w  # raster px per document px
    rows = max(1, round(doc_h * scale))
    _check_size(rows, cols, shown, "raise pixel_mm or lower width_mm")
    state = np.zeros((rows, cols), dtype=np.uint8)
    shapes = [e for e in svg.elements() if isinstance(e, se.Shape) and not isinstance(e, se.SVG)]
    reach = 3.0 * max(rows, cols)  # paths may overhang the page, but not without bound

    def lines_of(element) -> list[np.ndarray]:
        try:
            return _subpaths(se.Path(element), scale, reach)
        except ValueError as exc:
            what = element.values.get("id") or element.__class__.__name__.lower()
            x0, y0, x1, y1 = (v * width_mm / cols for v in exc.args)
            raise DrawingProblem(
                f"{shown}: {what} reaches far outside the page, from ({x0:.4g}, {y0:.4g}) to "
                f"({x1:.4g}, {y1:.4g}) mm; crop the drawing to its page or remove the stray path"
            ) from None

    # Bend fills first, so that strokes drawn over them stay borders.
    for element in shapes:
        if _is_bend_fill(element):
            inside = np.zeros((rows, cols), dtype=bool)
            for ring in lines_of(element):
                inside ^= polygon_mask(ring, (rows, cols))  # even-odd within one shape
            state[inside] = BEND
    for element in shapes:
        if element.stroke is None or element.stroke.value is None:
            continue
        kind = BEND_BORDER if _is_bend_border(element) else BORDER
        for line in lines_of(element):
            pix = _polyline_pixels(line)
            keep = (pix[:, 0] >= 0) & (pix[:, 0] < cols) & (pix[:, 1] >= 0) & (pix[:, 1] < rows)
            # Painter's order, as the SVG shows it: a red stroke drawn over a black one is a seam.
            state[pix[keep, 1], pix[keep, 0]] = kind
    # User units -> raster pixels, through the transform svgelements applied to the strokes
    # (viewBox scale and the centring of preserveAspectRatio).
    m = se.Matrix(svg.viewbox_transform) if svg.viewbox is not None else se.Matrix()
    if abs(m.b) > 1e-12 or abs(m.c) > 1e-12 or abs(abs(m.a) - abs(m.d)) > 1e-9 * abs(m.a):
        raise DrawingProblem(
            f"{shown}: its viewBox is stretched unevenly; give the <svg> width and "
            "height in the proportions of its viewBox",
        )
    # col = (x * a + e) * scale  =  (x - x0) * unit  with  unit = a * scale, x0 = -e / a
    to_px = (m.a * scale, -m.e / m.a, -m.f / m.d)
    return EdgeDrawing(state, width_mm / cols, to_px)


def read_edges(path: Path, shown: str, *, width_mm: float | None, pixel_mm: float | None) -> EdgeDrawing:
    """Read a PNG or SVG edge drawing."""
    if path.suffix.lower() == ".svg":
        return read_svg_edges(path, shown, width_mm=width_mm, pixel_mm=pixel_mm)
    return read_png_edges(path, shown, width_mm=width_mm, pixel_mm=pixel_mm)
