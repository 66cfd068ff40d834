"""Points spread evenly over a triangle mesh's surface, area-weighted and reproducible.

The part cameras (PCA frame, skeleton) and the contacts between parts read a mesh through these
samples rather than through its vertices, whose density follows the tessellation (a CAD box has
8 vertices, a fillet hundreds).
"""

from __future__ import annotations

import numpy as np

#: Seed of the sampler: the same mesh gives the same points, run after run.
SEED = 20200101


def triangle_areas(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(m,) float64 area of every triangle, mm^2."""
    tri = np.asarray(vertices, dtype=np.float64)[np.asarray(faces, dtype=np.int64)]
    return 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)


def sample_surface(vertices: np.ndarray, faces: np.ndarray, count: int) -> np.ndarray:
    """``count`` points on the surface, each triangle getting points in proportion to its area.

    Parameters
    ----------
    vertices : (n, 3) float64 mm
    faces : (m, 3) int
    count : number of points (at least 1)

    Returns
    -------
    (count, 3) float64 mm. Triangles are chosen by stratified sampling of the cumulative area
    (point k at quantile (k + u_k) / count), so a triangle gets its share within one point; the
    point inside it is uniform. The generator is seeded: equal inputs give equal points.
    """
    if count < 1:
        raise ValueError(f"count must be at least 1, got {count}")
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    if f.ndim != 2 or f.shape[1] != 3 or len(f) == 0:
        raise ValueError(f"faces must be a non-empty (m, 3) array, got shape {f.shape}")
    area = triangle_areas(v, f)
    total = float(area.sum())
    rng = np.random.default_rng(SEED)
    if not total > 0:  # every triangle degenerate: the vertices are all there is
        return v[f[rng.integers(0, len(f), count), 0]]
    cum = np.cumsum(area) / total
    q = (np.arange(count) + rng.random(count)) / count
    pick = np.minimum(np.searchsorted(cum, q, side="right"), len(f) - 1)
    r1, r2 = rng.random(count), rng.random(count)
    s = np.sqrt(r1)
    a, b, c = (v[f[pick, k]] for k in range(3))
    return (1 - s)[:, None] * a + (s * (1 - r2))[:, None] * b + (s * r2)[:, None] * c
