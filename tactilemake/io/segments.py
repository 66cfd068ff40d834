"""The segmentation preview: a painting, lightened, with the contours of its areas drawn over
it and each area's label number printed on it, for a person writing corrections."""

from __future__ import annotations

import numpy as np

from tactilemake.core.strokefont import text_strokes, text_width

CONTOUR_RGB = (220, 0, 0)
TEXT_RGB = (0, 0, 0)
HALO_RGB = (255, 255, 255)


def label_points(labels: np.ndarray, n: int) -> np.ndarray:
    """(n, 2) float (x, y) of where to print labels 1..n: the centroid of the area's pixels
    (centres at + 0.5) if the pixel there belongs to it, else its pixel farthest from its edge;
    NaN for a label with no pixel."""
    from scipy import ndimage

    rows, cols = labels.shape
    flat = labels.ravel()
    counts = np.bincount(flat, minlength=n + 1).astype(np.float64)
    rr, cc = np.indices(labels.shape)
    with np.errstate(invalid="ignore", divide="ignore"):
        cy = np.bincount(flat, weights=rr.ravel() + 0.5, minlength=n + 1) / counts
        cx = np.bincount(flat, weights=cc.ravel() + 0.5, minlength=n + 1) / counts
    out = np.full((n, 2), np.nan)
    boxes = ndimage.find_objects(labels, max_label=n)
    for k in range(1, n + 1):
        if counts[k] == 0 or boxes[k - 1] is None:
            continue
        r, c = int(cy[k]), int(cx[k])
        if 0 <= r < rows and 0 <= c < cols and labels[r, c] == k:
            out[k - 1] = (cx[k], cy[k])
            continue
        sl = boxes[k - 1]
        mask = np.pad(labels[sl] == k, 1)
        dist = ndimage.distance_transform_edt(mask)
        i, j = np.unravel_index(int(np.argmax(dist)), dist.shape)
        out[k - 1] = (j - 1 + sl[1].start + 0.5, i - 1 + sl[0].start + 0.5)
    return out


def segments_image(painting: np.ndarray, labels: np.ndarray, *, long_px: int) -> np.ndarray:
    """(h, w, 3) uint8 preview, scaled so its long side is ``long_px``.

    ``painting`` (H, W, 3) uint8 and ``labels`` (H, W) 1..n have one shape. The painting is
    blended halfway to white; contours (pixels whose right or lower neighbour is another area,
    at the preview's scale) are red; numbers are black strokes on a white halo, their height a
    fiftieth of the long side (at least 9 pixels).
    """
    from PIL import Image, ImageDraw

    rows, cols = labels.shape
    if painting.shape[:2] != labels.shape:
        raise ValueError(f"painting {painting.shape[:2]} and labels {labels.shape} differ in size")
    f = long_px / max(rows, cols)
    size = (max(1, round(cols * f)), max(1, round(rows * f)))
    lab = np.asarray(Image.fromarray(labels.astype(np.int32)).resize(size, Image.Resampling.NEAREST))
    pic = np.asarray(Image.fromarray(painting).resize(size, Image.Resampling.BILINEAR), dtype=np.uint16)
    out = ((pic + 255) // 2).astype(np.uint8)
    edge = np.zeros(lab.shape, dtype=bool)
    edge[:, :-1] |= lab[:, :-1] != lab[:, 1:]
    edge[:-1, :] |= lab[:-1, :] != lab[1:, :]
    out[edge] = CONTOUR_RGB
    image = Image.fromarray(out)
    draw = ImageDraw.Draw(image)
    height = max(9.0, max(size) / 50)
    n = int(labels.max())
    points = label_points(lab, n)
    stroke = max(1, round(height / 7))
    for k in range(1, n + 1):
        x, y = points[k - 1]
        if np.isnan(x):
            continue
        text = str(k)
        # Keep the number inside the image.
        half_w, half_h = text_width(text, height) / 2 + stroke, height / 2 + stroke
        x = min(max(x, half_w), size[0] - half_w)
        y = min(max(y, half_h), size[1] - half_h)
        strokes = text_strokes(text, (x, y), height)
        for width, colour in ((stroke + 2 * max(1, stroke), HALO_RGB), (stroke, TEXT_RGB)):
            for line in strokes:
                draw.line(
                    [(round(px, 2), round(py, 2)) for px, py in line], fill=colour, width=width, joint="curve"
                )
    return np.asarray(image)
