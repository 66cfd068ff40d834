"""The master camera (Panotopoulou et al. 2020, 4.2): orthographic, its up the object's up (+z),
looking from the ring around the object in the direction whose image has the longest silhouette.

Silhouette length (Secord et al. 2011) favours views in which parts overlap least. It is the
length of the outline of the object's image against the background, holes included (a mug's
handle seen from the side adds the arcs around its hole; seen end-on in front of the body it
adds nothing). The ring is
sampled every ``step_deg`` over the front half (a view and its opposite have mirrored images and
equal silhouettes; the front one is kept), then the best sample's neighbourhood is refined by a
golden-section search down to ``tolerance_deg``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class MasterCamera:
    azimuth_deg: float  # 0 looks along +y at the object's front, 90 along +x
    direction: np.ndarray  # (3,) where it looks
    right: np.ndarray  # (3,) image +x
    up: np.ndarray  # (3,) image +y: the object's up
    silhouette_mm: float  # the longest silhouette found, object mm
    tried: tuple[tuple[float, float], ...]  # (azimuth, silhouette mm) of every view measured


def cluster_vertices(
    vertices: np.ndarray, faces: np.ndarray, *, cell_mm: float
) -> tuple[np.ndarray, np.ndarray]:
    """The mesh with its vertices merged per grid cell of ``cell_mm`` (Rossignac-Borrel vertex
    clustering): triangles smaller than a cell vanish, none moves more than a cell's diagonal.
    Measuring silhouettes on raster samples of that size, the outline stays within a sample."""
    keys = np.floor(vertices / cell_mm).astype(np.int64)
    _, first, index = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    f = index.reshape(-1)[faces]
    keep = (f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 2] != f[:, 0])
    return vertices[first], f[keep]


def master_camera(
    vertices: np.ndarray,
    faces: np.ndarray,
    *,
    step_deg: float = 10.0,
    tolerance_deg: float = 0.25,
    samples: int = 256,
) -> MasterCamera:
    """The ring view with the longest silhouette.

    Parameters
    ----------
    vertices : (n, 3) float64 mm, z up
    faces : (m, 3) int
    step_deg : spacing of the coarse samples on the ring
    tolerance_deg : the refined azimuth is within this of a local maximum between the samples
    samples : raster samples along the object's longest side for each measured view
    """
    from tactilemake.stages.zbuffer import render, ring_direction, silhouette_length

    if not 0 < step_deg <= 90:
        raise ValueError(f"step_deg must be in (0, 90], got {step_deg!r}")
    p = np.asarray(vertices, dtype=np.float64)
    size = float(np.max(p.max(axis=0) - p.min(axis=0)))
    px = size / samples
    p, faces = cluster_vertices(p, np.asarray(faces, dtype=np.int64), cell_mm=px)
    cache: dict[float, float] = {}

    def length(az: float) -> float:
        az = round(az, 6)
        if az not in cache:
            view = render(p, faces, ring_direction(az, 0.0), pixel_mm=px, margin_mm=2 * px)
            cache[az] = silhouette_length(view.height_mm, px, jump_mm=np.inf)
        return cache[az]

    coarse = [-90.0 + k * step_deg for k in range(math.ceil(180.0 / step_deg - 1e-9))]
    # Equal lengths: the azimuth nearest the front (0) wins, then the smaller.
    best = max(coarse, key=lambda a: (round(length(a), 6), -abs(a), -a))
    lo, hi = best - step_deg, best + step_deg
    g = (math.sqrt(5) - 1) / 2
    a, b = hi - g * (hi - lo), lo + g * (hi - lo)
    while hi - lo > tolerance_deg:
        if length(a) >= length(b):
            hi, b = b, a
            a = hi - g * (hi - lo)
        else:
            lo, a = a, b
            b = lo + g * (hi - lo)
    refined = max([best, a, b], key=lambda x: (round(length(x), 6), -abs(x - best)))
    az = ((refined + 180.0) % 360.0) - 180.0
    d = ring_direction(az, 0.0)
    up = np.array([0.0, 0.0, 1.0])
    right = np.cross(d, up)
    right /= np.linalg.norm(right)
    tried = tuple(sorted((k, v) for k, v in cache.items()))
    return MasterCamera(round(az, 4), d, right, up, cache[round(refined, 6)], tried)
