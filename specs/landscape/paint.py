"""Paint the example landscape procedurally: sky with a sun and a cloud, two ranges of hills, a meadow, a
house with a roof, a door and a window, and two trees, with brush-like strokes of noise.

    python specs/landscape/paint.py            # writes specs/landscape/landscape.png

The same numbers always paint the same pixels (a fixed seed, no clock), so the committed PNG
can be checked against this script: ``python specs/landscape/paint.py --check``.
"""

from __future__ import annotations

import argparse
import io
import sys
from pathlib import Path

import numpy as np

ROWS, COLS = 480, 720
SEED = 20141118
HERE = Path(__file__).resolve().parent
OUT = HERE / "landscape.png"


def _smooth_noise(rng: np.random.Generator, shape: tuple[int, int], cell: int) -> np.ndarray:
    """(rows, cols) float noise in about [-1, 1], smooth over ``cell`` pixels (bilinear grid)."""
    rows, cols = shape
    gr, gc = rows // cell + 2, cols // cell + 2
    grid = rng.uniform(-1.0, 1.0, (gr, gc))
    y = np.arange(rows) / cell
    x = np.arange(cols) / cell
    y0, x0 = y.astype(int), x.astype(int)
    fy, fx = (y - y0)[:, None], (x - x0)[None, :]
    a = grid[y0][:, x0]
    b = grid[y0][:, x0 + 1]
    c = grid[y0 + 1][:, x0]
    d = grid[y0 + 1][:, x0 + 1]
    return a * (1 - fy) * (1 - fx) + b * (1 - fy) * fx + c * fy * (1 - fx) + d * fy * fx


def _strokes(rng: np.random.Generator, shape: tuple[int, int]) -> np.ndarray:
    """Brush-like texture: noise stretched along rows (horizontal strokes), in about [-1, 1]."""
    rows, cols = shape
    streak = rng.uniform(-1.0, 1.0, (rows, cols // 12 + 2))
    x = np.arange(cols) / 12
    x0 = x.astype(int)
    f = (x - x0)[None, :]
    along = streak[:, x0] * (1 - f) + streak[:, x0 + 1] * f
    return 0.6 * along + 0.4 * _smooth_noise(rng, shape, 9)


def paint() -> np.ndarray:
    """(ROWS, COLS, 3) uint8 RGB."""
    rng = np.random.default_rng(SEED)
    rr, cc = np.mgrid[0:ROWS, 0:COLS].astype(np.float64)
    img = np.zeros((ROWS, COLS, 3))

    def fill(mask: np.ndarray, rgb: tuple[float, float, float]) -> None:
        img[mask] = rgb

    # Sky: light blue, paler towards the horizon.
    t = (rr / ROWS)[..., None]
    img[:] = (1 - t) * np.array([120, 170, 225]) + t * np.array([200, 220, 240])
    fill((rr - 80) ** 2 + (cc - 590) ** 2 < 38**2, (250, 235, 150))  # sun
    # A cloud of three puffs, each a little brighter than the last.
    for y, x, radius, level in ((112, 250, 36, 226), (96, 300, 46, 238), (114, 352, 33, 250)):
        fill((rr - y) ** 2 + (cc - x) ** 2 < radius**2, (level, level, level + 4))
    # Far hills: a long gentle range, grey-blue.
    far = 230 + 28 * np.sin(cc / 95.0) + 14 * np.sin(cc / 37.0 + 1.0)
    fill(rr > far, (130, 150, 165))
    # Near hill: green, rising on the left.
    near = 300 - 70 * np.exp(-(((cc - 170) / 210.0) ** 2)) + 8 * np.sin(cc / 23.0)
    fill(rr > near, (80, 125, 60))
    # Meadow: light yellow-green foreground.
    meadow = 372 + 12 * np.sin(cc / 60.0 + 0.5)
    fill(rr > meadow, (175, 190, 95))
    # The house: wall, roof, door, window.
    wall = (cc >= 400) & (cc < 540) & (rr >= 300) & (rr < 400)
    fill(wall, (225, 205, 175))
    roof = (rr >= 230) & (rr < 300) & (np.abs(cc - 470) < (rr - 230) * 1.25 + 8)
    fill(roof, (150, 50, 40))
    fill((cc >= 425) & (cc < 455) & (rr >= 340) & (rr < 400), (70, 45, 30))  # door
    fill((cc >= 485) & (cc < 520) & (rr >= 325) & (rr < 360), (55, 70, 95))  # window
    # Two trees: trunk and round crown.
    for x, top, radius in ((140, 250, 52), (650, 290, 40)):
        fill((np.abs(cc - x) < 11) & (rr > top + radius * 0.6) & (rr < top + radius * 2.6), (95, 65, 40))
        fill((rr - top) ** 2 + (cc - x) ** 2 < radius**2, (40, 85, 45))
    # Brush strokes: a few grey levels of texture, as paint leaves it.
    img += 7.0 * _strokes(rng, (ROWS, COLS))[..., None]
    return np.clip(np.round(img), 0, 255).astype(np.uint8)


def png(rgb: np.ndarray) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(rgb).save(buf, format="PNG", optimize=True)
    return buf.getvalue()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with the committed PNG, write nothing")
    args = parser.parse_args(argv)
    from PIL import Image

    rgb = paint()
    if args.check:
        with Image.open(OUT) as im:
            same = np.array_equal(np.asarray(im.convert("RGB")), rgb)
        print("landscape.png matches the script" if same else "landscape.png differs from the script")
        return 0 if same else 1
    OUT.write_bytes(png(rgb))
    print(f"wrote {OUT} ({OUT.stat().st_size:,} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
