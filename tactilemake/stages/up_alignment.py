"""Up-vector alignment of the part cameras (Panotopoulou et al. 2020, 4.5).

A part camera's view direction is fixed by its part; its rotation about that direction is not.
For every connection point ``a`` of part ``j`` the rotation ``theta`` is found at which the
horizontal offset of ``a`` from the part's reference centre is the same in the part's view as
in the master's: ``v . x'_j = v . x_M`` with ``v = a - c_j``. The reference centre is the
centroid when the part has one connection, the mean of its connection points otherwise.
Of the two rotations that solve it, the smaller is taken; where the part's view shows ``v``
shorter than ``|v . x_M|`` the offset cannot be matched and the nearest rotation is used. The
part's rotation is the mean over its connections.

The initial up (before the rotation) is the object's up seen in the part's view plane
(``part_cameras.initial_up``), which plays the part of Lopes et al.'s (2013) tangent field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class AlignedFrame:
    right: np.ndarray  # (3,) image +x of the part camera
    up: np.ndarray  # (3,) image +y
    centre: np.ndarray  # (3,) the reference centre
    angle_deg: float  # the rotation applied about the view direction


def rotation_for(v: np.ndarray, right: np.ndarray, up: np.ndarray, master_right: np.ndarray) -> float | None:
    """The smallest rotation (radians, x' = cos t x + sin t u) giving ``v . x' = v . x_M``, or
    None when ``v`` is seen end-on in the part view."""
    p, q = float(v @ right), float(v @ up)
    rho = math.hypot(p, q)
    if rho < 1e-9:
        return None
    w = float(v @ master_right)
    phi = math.atan2(q, p)
    delta = math.acos(max(-1.0, min(1.0, w / rho)))
    options = [_wrap(phi + delta), _wrap(phi - delta)]
    return min(options, key=lambda t: (abs(t), t))


def align_up(
    direction: np.ndarray,
    up: np.ndarray,
    centroid: np.ndarray,
    connections: list[np.ndarray],
    master_right: np.ndarray,
) -> AlignedFrame:
    """The aligned frame of one part camera.

    Parameters
    ----------
    direction : (3,) where the part camera looks
    up : (3,) its initial up, perpendicular to ``direction``
    centroid : (3,) mm, the part's centroid
    connections : the part's connection points, (3,) mm each
    master_right : (3,) the master camera's image +x
    """
    d = np.asarray(direction, dtype=np.float64)
    u = np.asarray(up, dtype=np.float64)
    x = np.cross(d, u)
    centre = np.asarray(centroid, dtype=np.float64) if len(connections) < 2 else np.mean(connections, axis=0)
    angles = [
        t
        for a in connections
        if (t := rotation_for(np.asarray(a) - centre, x, u, np.asarray(master_right))) is not None
    ]
    theta = float(np.mean(angles)) if angles else 0.0
    c, s = math.cos(theta), math.sin(theta)
    return AlignedFrame(c * x + s * u, -s * x + c * u, centre, math.degrees(theta))


def _wrap(t: float) -> float:
    """An angle in (-pi, pi]."""
    t = math.fmod(t + math.pi, 2 * math.pi)
    if t <= 0:
        t += 2 * math.pi
    return t - math.pi
