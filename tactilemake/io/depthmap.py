"""Reader of depth maps and masks for correction layers: 16-bit (or 8-bit) PNG, TIFF, or .npy,
as values in [0, 1] (integers by their full scale, floats as they are)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

SUFFIXES = (".png", ".tif", ".tiff", ".npy")


def read_depth(path: Path, shown: str) -> np.ndarray:
    """(h, w) float64 in [0, 1]; ValueError (with ``shown`` in its message) if unreadable."""
    suffix = path.suffix.lower()
    if suffix == ".npy":
        try:
            a = np.load(path, allow_pickle=False)
        except (OSError, ValueError) as exc:
            raise ValueError(f"{shown} cannot be read as a .npy array ({exc})") from None
    else:
        from PIL import Image

        try:
            with Image.open(path) as im:
                if im.mode in ("RGB", "RGBA", "P", "LA", "CMYK", "YCbCr"):
                    im = im.convert("L")  # type: ignore[assignment]
                a = np.asarray(im)
        except OSError as exc:
            raise ValueError(f"{shown} cannot be read as an image ({exc})") from None
    if a.ndim != 2 or min(a.shape) < 1:
        raise ValueError(
            f"{shown} holds an array of shape {a.shape}; a depth map is one channel, (rows, cols)"
        )
    if a.dtype == np.bool_:
        return a.astype(np.float64)
    if np.issubdtype(a.dtype, np.integer):
        full = 255.0 if a.dtype == np.uint8 else 65535.0  # 8-bit, or 16-bit (PIL may give int32)
        return np.clip(a.astype(np.float64) / full, 0.0, 1.0)
    a = a.astype(np.float64)
    if not np.isfinite(a).all():
        raise ValueError(f"{shown} holds values that are not finite (nan or inf)")
    return np.clip(a, 0.0, 1.0)
