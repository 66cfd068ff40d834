"""Part cameras (Panotopoulou et al. 2020, 4.3): per part an orthographic view along one of its
principal axes, the axis of the part's skeleton excluded.

For each part: a PCA frame of its surface samples; its skeleton (``stages.skeleton``); the PCA
axis nearest the skeleton's direction is rejected (the cross sections are taken across the
skeleton, and must face the camera); of the other two, the axis normal to the largest face of
the frame-aligned bounding box is the view axis, its sign chosen so that the part camera looks
into the master camera's half space. The part is centred in its view (its image coordinates are
taken about its centroid).

Principal axes of equal variance (a cylinder's two cross axes) are not defined by the data; they
are replaced by the object's own directions projected into their plane, in the order up (+z),
the master view, the master's right, so that equal inputs give canonical, stable views.
Faces of equal area (within ``TIE``) are told apart the same way: the axis nearer the master view,
then the one nearer the vertical.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactilemake.stages.skeleton import REVOLUTION, Skeleton, extract_skeleton, principal_axes

#: Face areas closer than this ratio are a tie.
TIE = 0.98
#: A view axis this close to perpendicular to the master view (cosine) takes its sign from the
#: vertical instead (seen from above), then from the master's right.
SIDEWAYS = 0.05
#: A preferred direction whose projection into a group of equal axes is shorter than this is
#: nearly perpendicular to it, and not used to fix them.
SPAN_MIN = 0.3


@dataclass(frozen=True)
class PartCamera:
    name: str
    centroid: np.ndarray  # (3,) mm, area-weighted centroid of the surface
    axes: np.ndarray  # (3, 3) the PCA frame as rows, largest variance first
    extents_mm: np.ndarray  # (3,) bounding box side along each axis
    skeleton: Skeleton
    rejected: int  # the axis nearest the skeleton
    chosen: int  # the view axis
    direction: np.ndarray  # (3,) where the camera looks
    up: np.ndarray  # (3,) the initial up: +z in the view plane, else the master's view direction


def part_camera(
    name: str,
    samples: np.ndarray,
    vertices: np.ndarray,
    faces: np.ndarray,
    *,
    master_direction: np.ndarray,
    master_right: np.ndarray,
) -> PartCamera:
    """The camera of one part from its surface samples (n, 3), its vertices (m, 3) mm and faces."""
    centroid, var, axes = principal_axes(vertices, faces)
    d_m = np.asarray(master_direction, dtype=np.float64)
    prefer = [np.array([0.0, 0.0, 1.0]), d_m, np.asarray(master_right, dtype=np.float64)]
    axes = _canonical(var, axes, prefer)
    skeleton = extract_skeleton(samples, axes=axes, variances=var)
    v = np.asarray(vertices, dtype=np.float64)
    proj = v @ axes.T
    extents = proj.max(axis=0) - proj.min(axis=0)
    rejected = int(np.argmax(np.abs(axes @ skeleton.direction)))
    rest = [k for k in range(3) if k != rejected]
    face = {k: float(np.prod([extents[j] for j in range(3) if j != k])) for k in rest}
    a, b = rest
    if min(face[a], face[b]) >= TIE * max(face[a], face[b]):
        # A tie: the axis nearer the master view, then nearer the vertical.
        chosen = max(
            rest, key=lambda k: (round(float(abs(axes[k] @ d_m)), 9), round(float(abs(axes[k][2])), 9), -k)
        )
    else:
        chosen = max(rest, key=lambda k: face[k])
    d = axes[chosen].copy()
    side = float(d @ d_m)
    if abs(side) > SIDEWAYS:
        d *= np.sign(side)
    elif abs(d[2]) > SIDEWAYS:
        d *= -np.sign(d[2])  # seen from above
    else:
        d *= np.sign(float(d @ prefer[2])) or 1.0
    return PartCamera(name, centroid, axes, extents, skeleton, rejected, chosen, d, initial_up(d, d_m))


def initial_up(direction: np.ndarray, master_direction: np.ndarray) -> np.ndarray:
    """The up of a part camera before alignment: the object's up seen in its view plane, or, for a
    view from (nearly) straight above or below, the master's view direction (far side up)."""
    d = np.asarray(direction, dtype=np.float64)
    z = np.array([0.0, 0.0, 1.0])
    u = z - (z @ d) * d
    if np.linalg.norm(u) < 0.3:
        m = np.asarray(master_direction, dtype=np.float64)
        u = m - (m @ d) * d
    return u / np.linalg.norm(u)


def _canonical(var: np.ndarray, axes: np.ndarray, prefer: list[np.ndarray]) -> np.ndarray:
    """Replace the axes of each group of equal variances by preferred directions in their span."""
    out = axes.copy()
    k = 0
    while k < 3:
        j = k
        while j + 1 < 3 and var[j + 1] >= REVOLUTION * var[k]:
            j += 1
        if j > k:
            span = axes[k : j + 1]
            basis: list[np.ndarray] = []
            for want in [*prefer, *span]:
                w = span.T @ (span @ want)  # projected into the group's span
                for b in basis:
                    w = w - (w @ b) * b
                n = float(np.linalg.norm(w))
                if n > SPAN_MIN:
                    basis.append(w / n)
                if len(basis) == j - k + 1:
                    break
            out[k : j + 1] = np.array(basis)
        k = j + 1
    return out
