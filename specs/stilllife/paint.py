"""Paint the still life of specs/stilllife.yaml: bottles, a jar, a bowl and a box on a table
against a wall, in Giorgio Morandi's muted colours, with shading and brush-like noise.

Run from the repository root: ``python specs/stilllife/paint.py``. It writes
``specs/stilllife/painting.png`` (the painting) and ``specs/stilllife/edges.png`` (the objects'
outlines, black on white, for the ``edges`` source), byte for byte the same on every run: the
scene is numbers, the noise comes from a fixed seed, and numpy alone paints it (Pillow only
encodes the PNGs). ``--seeds`` prints a seed point inside every area, in edge-drawing pixels.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
#: The painting's size in pixels, and the edge drawing's (finer: it sets the model's grid).
PAINTING_PX = (600, 800)  # (rows, cols)
EDGES_PX = (900, 1200)
SEED = 1964  # the year Morandi died

# Areas, painted back to front; each is (name, shape function of (u, v) in 0..1 -> bool mask).
TABLE_BACK, TABLE_FRONT = 0.52, 0.86


def _ellipse(u, v, cu, cv, ru, rv):
    return ((u - cu) / ru) ** 2 + ((v - cv) / rv) ** 2 <= 1.0


def _bottle(u, v):
    body = (np.abs(u - 0.27) <= 0.05) & (v >= 0.30) & (v <= 0.72)
    shoulder = _ellipse(u, v, 0.27, 0.31, 0.05, 0.04)
    neck = (np.abs(u - 0.27) <= 0.016) & (v >= 0.14) & (v <= 0.31)
    lip = (np.abs(u - 0.27) <= 0.021) & (v >= 0.13) & (v <= 0.16)
    return body | shoulder | neck | lip


def _jar(u, v):
    return ((np.abs(u - 0.395) <= 0.036) & (v >= 0.42) & (v <= 0.69)) | _ellipse(
        u, v, 0.395, 0.42, 0.036, 0.012
    )


def _bowl(u, v):
    rim = _ellipse(u, v, 0.47, 0.655, 0.095, 0.026)
    body = _ellipse(u, v, 0.47, 0.655, 0.095, 0.085) & (v >= 0.655)
    return rim | body


def _box_front(u, v):
    return (u >= 0.60) & (u <= 0.80) & (v >= 0.50) & (v <= 0.75)


def _box_top(u, v):
    t = (0.50 - v) / 0.06  # 0 at the front edge, 1 at the back edge
    return (t >= 0) & (t <= 1) & (u >= 0.60 + 0.04 * t) & (u <= 0.80 + 0.04 * t)


def _box_side(u, v):
    t = (u - 0.80) / 0.04  # 0 at the front edge, 1 at the back edge
    return (t >= 0) & (t <= 1) & (v >= 0.50 - 0.06 * t) & (v <= 0.75 - 0.06 * t)


AREAS = (
    ("wall", lambda u, v: v < TABLE_BACK),
    ("table", lambda u, v: (v >= TABLE_BACK) & (v < TABLE_FRONT)),
    ("table_edge", lambda u, v: v >= TABLE_FRONT),
    ("bottle", _bottle),
    ("jar", _jar),
    ("bowl", _bowl),
    ("box_front", _box_front),
    ("box_top", _box_top),
    ("box_side", _box_side),
)


def label_map(rows: int, cols: int) -> np.ndarray:
    """(rows, cols) int: index + 1 of the area each pixel shows (the last painted wins)."""
    v, u = np.mgrid[0:rows, 0:cols].astype(np.float64)
    u, v = (u + 0.5) / cols, (v + 0.5) / rows
    labels = np.zeros((rows, cols), dtype=np.int32)
    for k, (_, shape) in enumerate(AREAS, start=1):
        labels[shape(u, v)] = k
    return labels


def _strokes(rng: np.random.Generator, rows: int, cols: int, along: str) -> np.ndarray:
    """Brush-like noise: white noise smeared along one direction (long, thin strokes), unit std."""
    white = rng.standard_normal((rows, cols))
    fy = np.fft.fftfreq(rows)[:, None]
    fx = np.fft.fftfreq(cols)[None, :]
    long_, thin = 0.004, 0.06  # cycles per pixel: strokes ~250 px long, ~15 px wide
    fa, fb = (fx, fy) if along == "x" else (fy, fx)
    kernel = np.exp(-0.5 * ((fa / long_) ** 2 + (fb / thin) ** 2))
    out = np.real(np.fft.ifft2(np.fft.fft2(white) * kernel))
    return out / out.std()


def _cylinder(u, centre, half, light=-0.2):
    """Shading of an upright cylinder lit from the front-left: 0..1 across it."""
    t = np.clip((u - centre) / half, -1.0, 1.0)
    return np.sqrt(np.clip(1 - ((t - light) / (1 + abs(light))) ** 2, 0.0, 1.0))


def paint(rows: int, cols: int, seed: int = SEED) -> np.ndarray:
    """(rows, cols, 3) uint8: the painting."""
    rng = np.random.default_rng(seed)
    v, u = np.mgrid[0:rows, 0:cols].astype(np.float64)
    u, v = (u + 0.5) / cols, (v + 0.5) / rows
    labels = label_map(rows, cols)
    across, up = _strokes(rng, rows, cols, "x"), _strokes(rng, rows, cols, "y")
    img = np.zeros((rows, cols, 3))

    def fill(name: str, colour, shade, noise, amount=0.025):
        k = [a for a, _ in AREAS].index(name) + 1
        m = labels == k
        base = np.asarray(colour, dtype=float)
        img[m] = base[None, :] * shade[m][:, None] + amount * noise[m][:, None]

    one = np.ones((rows, cols))
    fill("wall", (0.80, 0.76, 0.68), one * 0.98, across)
    # The table top darkens towards the viewer: a constant vertical gradient (a horizontal plane).
    fill("table", (0.86, 0.78, 0.62), 1.0 - 0.9 * (v - TABLE_BACK), across)
    fill("table_edge", (0.62, 0.54, 0.42), one * 0.85, across)
    fill("bottle", (0.88, 0.84, 0.74), 0.55 + 0.45 * _cylinder(u, 0.27, 0.05), up)
    fill("jar", (0.52, 0.58, 0.62), 0.60 + 0.40 * _cylinder(u, 0.395, 0.036), up)
    bowl = 0.55 + 0.45 * _cylinder(u, 0.47, 0.095) * np.clip(1.2 - (v - 0.62) * 3, 0.5, 1.0)
    fill("bowl", (0.80, 0.66, 0.52), bowl, across)
    fill("box_front", (0.72, 0.62, 0.48), one * 0.92, up)
    # The lid lightens towards the back, the side darkens away from the light: two gradients.
    fill("box_top", (0.90, 0.82, 0.68), 0.80 + 5.0 * (0.50 - v), across)
    fill("box_side", (0.60, 0.52, 0.40), 0.95 - 12.0 * (u - 0.80), up)
    return np.round(np.clip(img, 0, 1) * 255).astype(np.uint8)


def edges(rows: int, cols: int) -> np.ndarray:
    """(rows, cols) uint8: black (0) where areas meet and along the frame, white (255) elsewhere."""
    labels = label_map(rows, cols)
    border = np.zeros((rows, cols), dtype=bool)
    border[:, 1:] |= labels[:, 1:] != labels[:, :-1]
    border[1:, :] |= labels[1:, :] != labels[:-1, :]
    border[[0, -1], :] = True
    border[:, [0, -1]] = True
    return np.where(border, 0, 255).astype(np.uint8)


def seeds(rows: int, cols: int) -> dict[str, tuple[int, int]]:
    """A pixel (x, y) deep inside every area of the edge drawing."""
    labels = label_map(rows, cols)
    out = {}
    for k, (name, _) in enumerate(AREAS, start=1):
        # The pixel farthest from the area's edge, by repeated erosion (numpy only); the
        # picture's edge counts as an edge.
        inner = np.pad(labels == k, 1)
        while True:
            eroded = inner.copy()
            eroded[1:, :] &= inner[:-1, :]
            eroded[:-1, :] &= inner[1:, :]
            eroded[:, 1:] &= inner[:, :-1]
            eroded[:, :-1] &= inner[:, 1:]
            if not eroded.any():
                break
            inner = eroded
        r, c = np.argwhere(inner)[len(np.argwhere(inner)) // 2]
        out[name] = (int(c) - 1, int(r) - 1)
    return out


def _png(array: np.ndarray, path: Path) -> None:
    from PIL import Image

    Image.fromarray(array).save(path, optimize=True)


def main(argv: list[str]) -> int:
    if "--seeds" in argv:
        for name, (x, y) in seeds(*EDGES_PX).items():
            print(f"  {name}: [{x}, {y}]")
        return 0
    _png(paint(*PAINTING_PX), HERE / "painting.png")
    _png(edges(*EDGES_PX), HERE / "edges.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
