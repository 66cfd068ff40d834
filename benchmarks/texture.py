"""Height-guided DoG texture (stages/texture.py) against a plain FFT DoG bank, same run.

    python benchmarks/texture.py [--rows 3500] [--cols 2500] [--pixel-mm 0.12]

The guide is the madonna's height map (``out/madonna/.build/heightfield/height_mm.npy`` from a
build of ``specs/``, or a synthetic one: 60 Voronoi areas on 12 levels, 1 mm apart, and a
ramp) stretched to rows x cols with nearest neighbours; the image is specs/madonna/painting.png's
luminance resampled to the same grid. The reference is what the issue measured: 8 Gaussians of
the same sigmas by FFT (reflect-padded, one forward transform, eight inverse), no height guide.
CPU seconds by time.process_time (both threads of a BLAS or FFT count).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def guide_mm(rows: int, cols: int) -> tuple[np.ndarray, str]:
    from scipy import ndimage

    built = ROOT / "out" / "madonna" / ".build" / "heightfield" / "height_mm.npy"
    if built.is_file():
        h = np.load(built)
        r = (np.arange(rows) * h.shape[0] // rows)[:, None]
        c = (np.arange(cols) * h.shape[1] // cols)[None, :]
        return h[r, c].astype(np.float32), f"madonna height field ({h.shape[1]} x {h.shape[0]}) stretched"
    rng = np.random.default_rng(1)
    small = rng.integers(0, 12, (rows // 50, cols // 50))
    labels = ndimage.zoom(small, 50, order=0)[:rows, :cols]
    g = np.zeros((rows, cols), np.float32)
    g[: labels.shape[0], : labels.shape[1]] = labels
    g[rows // 2 : rows // 2 + 400, 500:1500] = np.linspace(0, 11, 1000)[None, :]
    return g, "synthetic blocks on 12 levels and a ramp"


def main() -> None:
    from PIL import Image
    from scipy import fft

    from tactilemake.stages.texture import band_sigmas_px, dog_bands, find_levels, luminance

    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=3500)
    ap.add_argument("--cols", type=int, default=2500)
    ap.add_argument("--pixel-mm", type=float, default=0.12)
    ap.add_argument("--finest-mm", type=float, default=0.25)
    args = ap.parse_args()
    rows, cols = args.rows, args.cols
    guide, what = guide_mm(rows, cols)
    painting = np.asarray(Image.open(ROOT / "specs" / "madonna" / "painting.png").convert("RGB"))
    lum = np.asarray(
        Image.fromarray(luminance(painting), mode="F").resize((cols, rows), Image.Resampling.BILINEAR)
    )
    sigmas = band_sigmas_px(args.pixel_mm, args.finest_mm)
    layer_mm = 1.0
    levels = find_levels(guide, 0.5 * layer_mm)
    print(
        f"{cols} x {rows}, {what}; {len(levels.values)} levels; sigmas (px) {[round(s, 2) for s in sigmas]}"
    )

    t = time.process_time()
    pad = int(3 * sigmas[-1])
    padded = np.pad(lum, pad, mode="reflect")
    spectrum = fft.rfft2(padded)
    ky = fft.fftfreq(padded.shape[0])[:, None] ** 2
    kx = fft.rfftfreq(padded.shape[1])[None, :] ** 2
    previous = lum
    for s in sigmas:
        blur = fft.irfft2(spectrum * np.exp(-2 * (np.pi * s) ** 2 * (ky + kx)), s=padded.shape)
        blur = blur[pad : pad + rows, pad : pad + cols]
        _band = previous - blur
        previous = blur
    reference = time.process_time() - t

    t = time.process_time()
    bands = dog_bands(lum, guide, sigmas, 0.5 * layer_mm)
    guided = time.process_time() - t
    assert len(bands) == 8
    print(f"plain FFT DoG, 8 bands: {reference:.2f} s CPU")
    print(f"height-guided DoG, 8 bands: {guided:.2f} s CPU ({guided / reference:.2f} x the plain FFT)")


if __name__ == "__main__":
    main()
