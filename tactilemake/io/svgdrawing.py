"""What an SVG drawing shows: its visible shapes with their fill and stroke, in document pixels.

svgelements does the SVG work: it applies nested transforms (``reify``), clones ``<use>``
elements, resolves CSS (``style`` attributes and ``<style>`` sheets), inherited attributes and
units (pt, mm, in, px and the viewBox), and leaves out elements with ``display:none`` (a
hidden Inkscape layer is a ``<g inkscape:groupmode="layer" style="display:none">``) and the
contents of ``<defs>``, ``<clipPath>``, ``<mask>``, ``<pattern>`` and ``<marker>``. This module
adds what a viewer also hides: ``visibility:hidden`` or ``collapse``, ``opacity:0``, and fills
and strokes that are fully transparent or have no width. Text and images are not shapes here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tactilemake.core.constants import SVG_PX_PER_INCH
from tactilemake.core.errors import DrawingProblem

RGB = tuple[int, int, int]

#: The polyline a fill is scanned from stays this close to the curves, in units of the result
#: (raster pixels).
FLATNESS = 0.05


@dataclass(frozen=True)
class Paint:
    """One visible shape, in document order."""

    path: Any  # svgelements.Path in document px, transforms applied
    name: str  # its id, or its tag: for messages
    fill: RGB | None  # None: not filled (no fill, transparent, or a gradient or pattern)
    evenodd: bool  # fill-rule: evenodd (default nonzero)
    stroke: RGB | None  # None: not stroked
    classes: frozenset[str]


@dataclass(frozen=True)
class SvgDrawing:
    """The document size, its user units and the shapes it shows."""

    width: float  # document size in CSS px (96 per inch)
    height: float
    user: tuple[float, float, float]  # (unit, x0, y0): document x = (user x - x0) * unit, likewise y
    paints: tuple[Paint, ...]


def _opacity(values: dict[str, Any]) -> float:
    """The element's ``opacity`` (inherited from its group by svgelements), 1 when unreadable."""
    text = str(values.get("opacity", "1") or "1").strip()
    try:
        value = float(text[:-1]) / 100 if text.endswith("%") else float(text)
    except ValueError:
        return 1.0
    return value if math.isfinite(value) else 1.0


def _colour(paint: Any, raw: Any) -> RGB | None:
    """An svgelements Color as (r, g, b), or None when nothing is painted with it."""
    if paint is None or paint.value is None or paint.alpha == 0:
        return None
    if str(raw or "").strip().lower().startswith("url("):
        return None  # svgelements does not resolve gradients and patterns (it reads them as black)
    return int(paint.red), int(paint.green), int(paint.blue)


def _paint(element: Any) -> Paint | None:
    """The Paint of a shape, or None when a viewer shows nothing of it."""
    import svgelements as se

    values = element.values
    if str(values.get("visibility", "visible")).strip().lower() in ("hidden", "collapse"):
        return None
    if _opacity(values) <= 0:
        return None
    classes = frozenset(str(values.get("class", "") or "").split())
    fill = _colour(element.fill, values.get("fill"))
    stroke = _colour(element.stroke, values.get("stroke"))
    width = element.stroke_width
    if width is not None and not float(width) > 0:
        stroke = None
    if fill is None and stroke is None and "bend" not in classes:
        return None
    name = str(values.get("id") or element.__class__.__name__.lower())
    evenodd = str(values.get("fill-rule", "nonzero")).strip().lower() == "evenodd"
    return Paint(se.Path(element), name, fill, evenodd, stroke, classes)


def read_svg(path: Path, shown: str) -> SvgDrawing:
    """Parse an SVG; a file that is not one, or has no size, is a DrawingProblem."""
    import svgelements as se

    try:
        svg = se.SVG.parse(str(path), reify=True, ppi=SVG_PX_PER_INCH)
        if not isinstance(svg, se.SVG):
            raise DrawingProblem(f"{shown} has no <svg> root element; export the drawing as SVG")
        doc_w, doc_h = float(svg.width), float(svg.height)  # document size in CSS px
        box = svg.viewbox
        if box is not None and not (box.width > 0 and box.height > 0):
            raise DrawingProblem(f"{shown}: its viewBox has no area ({box}); give it a width and height")
        shapes = [e for e in svg.elements() if isinstance(e, se.Shape) and not isinstance(e, se.SVG)]
        paints = tuple(p for p in map(_paint, shapes) if p is not None)
    except DrawingProblem:
        raise
    except Exception as exc:  # svgelements raises many kinds on bad XML and bad sizes
        raise DrawingProblem(f"{shown} is not a readable SVG ({exc.__class__.__name__}: {exc})") from None
    if not (doc_w > 0 and doc_h > 0):
        raise DrawingProblem(f"{shown} has no width and height; give the <svg> a width, height and viewBox")
    # User units -> document px, the transform svgelements applied to the shapes (the viewBox
    # scale and the centring of preserveAspectRatio).
    m = se.Matrix(svg.viewbox_transform) if svg.viewbox is not None else se.Matrix()
    if abs(m.b) > 1e-12 or abs(m.c) > 1e-12 or abs(abs(m.a) - abs(m.d)) > 1e-9 * abs(m.a):
        raise DrawingProblem(
            f"{shown}: its viewBox is stretched unevenly; give the <svg> width and "
            "height in the proportions of its viewBox",
        )
    # x * a + e  =  (x - x0) * a  with  x0 = -e / a
    return SvgDrawing(doc_w, doc_h, (m.a, -m.e / m.a, -m.f / m.d), paints)


def subpaths(path: Any, scale: float, limit: float = math.inf) -> list[np.ndarray]:
    """Each subpath of an svgelements Path as an (n, 2) polyline, scaled by ``scale``.

    Curves are sampled at steps of at most about one unit of the result. A segment reaching
    more than ``limit`` away from the origin's quadrant raises ValueError with its scaled
    bounding box: drawn point by point it would need memory without bound.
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


def outline_rings(path: Any, scale: float, limit: float = math.inf) -> list[np.ndarray]:
    """Each subpath of an svgelements Path as an (n, 2) ring for filling, scaled by ``scale``.

    Lines and quadratic curves are raised to cubic Béziers exactly and arcs are split into
    them, so all segments are sampled at once, each in as many equal steps of its parameter
    as keep the polyline within ``FLATNESS`` of the curve: by Wang's formula, a cubic with
    control points P0..P3 needs ``sqrt(3/4 * max|P[i] - 2 P[i+1] + P[i+2]| / FLATNESS)``
    (a line, one). ``limit`` as in :func:`subpaths`, checked against the control points'
    bounding box, which holds the curve. (Strokes keep :func:`subpaths`, which samples by arc
    length, so that stroke-only drawings read exactly as before.)
    """
    import svgelements as se

    ctrl: list[tuple[complex, complex, complex, complex]] = []  # cubic control points, path order
    owner: list[int] = []  # subpath of each
    sub = -1
    for seg in path:
        if isinstance(seg, se.Move):
            sub += 1
            continue
        if seg.start is None or seg.end is None:
            continue
        if sub < 0:
            sub = 0
        p0, p3 = complex(*seg.start), complex(*seg.end)
        if isinstance(seg, se.CubicBezier):
            ctrl.append((p0, complex(*seg.control1), complex(*seg.control2), p3))
        elif isinstance(seg, se.QuadraticBezier):
            k = complex(*seg.control)
            ctrl.append((p0, p0 + 2 * (k - p0) / 3, p3 + 2 * (k - p3) / 3, p3))
        elif isinstance(seg, se.Arc):
            for cubic in seg.as_cubic_curves():
                q0, q1, q2, q3 = cubic.start, cubic.control1, cubic.control2, cubic.end
                ctrl.append((complex(*q0), complex(*q1), complex(*q2), complex(*q3)))
                owner.append(sub)
            continue
        else:  # Line, Close
            ctrl.append((p0, p0 + (p3 - p0) / 3, p0 + 2 * (p3 - p0) / 3, p3))
        owner.append(sub)
    if not ctrl:
        return []
    c = np.array(ctrl, dtype=complex) * scale  # (m, 4) complex: x + iy
    xs, ys = c.real, c.imag
    reach = np.maximum.reduce([-xs.min(axis=1), -ys.min(axis=1), xs.max(axis=1), ys.max(axis=1)])
    far = ~(reach <= limit)
    if far.any():
        k = int(np.argmax(far))
        raise ValueError(xs[k].min(), ys[k].min(), xs[k].max(), ys[k].max())
    bend = np.abs(c[:, :2] - 2 * c[:, 1:3] + c[:, 2:]).max(axis=1)  # (m,) largest second difference
    steps = np.maximum(1, np.ceil(np.sqrt(0.75 * bend / FLATNESS))).astype(np.int64)  # (m,)
    count = steps + 1  # points per segment, both ends included
    seg = np.repeat(np.arange(len(c)), count)
    t = (np.arange(len(seg)) - np.repeat(np.cumsum(count) - count, count)) / np.repeat(steps, count)
    u = 1 - t
    q = c[seg]
    z = u**3 * q[:, 0] + 3 * u * u * t * q[:, 1] + 3 * u * t * t * q[:, 2] + t**3 * q[:, 3]
    pts = np.column_stack([z.real, z.imag])
    cut = np.flatnonzero(np.diff(np.asarray(owner)[seg])) + 1
    return np.split(pts, cut)
