"""Hillshade: a height field lit from one direction, the way a relief looks under a desk lamp."""

from __future__ import annotations

import math

import numpy as np


def hillshade(
    z_mm: np.ndarray, pixel_mm: float, azimuth_deg: float = 315.0, altitude_deg: float = 45.0
) -> np.ndarray:
    """Lambertian shading of ``z_mm`` (row 0 at the far edge) in [0, 1], float32.

    The light comes from ``azimuth_deg`` (clockwise from the far edge, 315 = far left, the
    cartographers' default) at ``altitude_deg`` above the horizon."""
    z = np.asarray(z_mm, dtype=np.float32)
    dz_drow, dz_dcol = np.gradient(z, pixel_mm)
    # Surface normal in (x right, y towards the far edge, z up); rows grow towards the viewer.
    nx, ny = -dz_dcol, dz_drow
    az, alt = math.radians(azimuth_deg), math.radians(altitude_deg)
    lx, ly, lz = math.sin(az) * math.cos(alt), math.cos(az) * math.cos(alt), math.sin(alt)
    shade = (nx * lx + ny * ly + lz) / np.sqrt(nx * nx + ny * ny + 1.0)
    return np.clip(shade, 0.0, 1.0).astype(np.float32)
