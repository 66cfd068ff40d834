"""Paper sizes and the fit of a picture onto a page: the largest scale that keeps it inside the
margins, portrait or landscape, centred. Picture coordinates are mm with y up (the object's up);
page coordinates are mm with y down, as in SVG."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Paper sizes, portrait (width, height) mm: ISO A4, US letter, and 11 x 11.5 inch braille paper.
PAGES: dict[str, tuple[float, float]] = {
    "a4": (210.0, 297.0),
    "letter": (215.9, 279.4),
    "braille": (279.4, 292.1),
}


@dataclass(frozen=True)
class PageFit:
    """page = (ox + scale * x, oy - scale * y) for picture point (x, y)."""

    page_mm: tuple[float, float]  # (width, height) as laid out
    scale: float
    offset_mm: tuple[float, float]

    def place(self, xy: np.ndarray) -> np.ndarray:
        """(n, 2) picture mm -> (n, 2) page mm."""
        p = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        return np.column_stack(
            [self.offset_mm[0] + self.scale * p[:, 0], self.offset_mm[1] - self.scale * p[:, 1]]
        )

    def matrix(self) -> list[float]:
        """The fit as shapely's affine_transform matrix [a, b, d, e, xoff, yoff]."""
        return [self.scale, 0.0, 0.0, -self.scale, self.offset_mm[0], self.offset_mm[1]]


def fit_page(
    bounds: tuple[float, float, float, float],
    *,
    page: str,
    margin_mm: float,
    border_mm: float = 0.0,
    landscape: bool | None = None,
) -> PageFit:
    """Fit picture ``bounds`` (xmin, ymin, xmax, ymax, mm, y up) inside the page's margins.

    ``border_mm`` is page space the picture needs beyond its bounds at any scale (half an
    outline's width). ``landscape`` None picks the orientation with the larger scale (portrait
    on a tie).
    """
    if page not in PAGES:
        raise ValueError(f"unknown page {page!r} (known: {', '.join(PAGES)})")
    x0, y0, x1, y1 = bounds
    w, h = x1 - x0, y1 - y0
    if not (w > 0 or h > 0):
        raise ValueError(f"the picture has no size: bounds {bounds}")
    pw, ph = PAGES[page]
    best: PageFit | None = None
    for lw, lh, turned in ((pw, ph, False), (ph, pw, True)):
        if landscape is not None and turned != landscape:
            continue
        aw, ah = lw - 2 * (margin_mm + border_mm), lh - 2 * (margin_mm + border_mm)
        if aw <= 0 or ah <= 0:
            raise ValueError(f"margin_mm {margin_mm:g} leaves no room on a {pw:g} x {ph:g} mm page")
        s = min(aw / w if w > 0 else np.inf, ah / h if h > 0 else np.inf)
        ox = (lw - s * w) / 2 - s * x0
        oy = (lh + s * h) / 2 + s * y0
        fit = PageFit((lw, lh), float(s), (float(ox), float(oy)))
        if best is None or fit.scale > best.scale * (1 + 1e-9):
            best = fit
    assert best is not None
    return best
