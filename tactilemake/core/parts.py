"""The part-segmented object: named triangle meshes in millimetres, z up.

Every 3D source (a mesh file, a folder of part files, a CAD scene in the spec) becomes one
:class:`PartedObject`; the stages that draw or carve 3D objects (bas-relief, tactile line
drawings of parts) read it, whatever the source was.

Coordinates: millimetres, right-handed, +z up (the source's ``up`` axis is turned onto +z
when it is read), the object's front facing -y (a "front" view looks along +y).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tactilemake.core.artifact import Artifact


@dataclass(frozen=True, eq=False)
class PartedObject(Artifact):
    """Named parts, each a triangle mesh; all parts' arrays concatenated.

    Part ``k`` owns vertices ``vertices[vertex_start[k]:vertex_start[k + 1]]`` and faces
    ``faces[face_start[k]:face_start[k + 1]]``, whose indices count from the part's first
    vertex (so a part's mesh is a slice, not a renumbering).
    """

    name = "parts"
    arrays = ("vertices", "faces", "vertex_start", "face_start")

    names: tuple[str, ...]  # part names, unique, in a stable order
    vertices: np.ndarray  # (N, 3) float64 mm
    faces: np.ndarray  # (M, 3) int32, indices into the part's own vertices
    vertex_start: np.ndarray  # (P + 1,) int64 offsets into vertices
    face_start: np.ndarray  # (P + 1,) int64 offsets into faces
    closed: tuple[bool, ...]  # per part: every edge shared by exactly two faces (a volume)
    source: str = ""  # what it was read from, for messages ("SheenChair.gltf", "cad scene")
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)  # the object's up axis (always +z once read)

    @classmethod
    def from_parts(
        cls,
        parts: list[tuple[str, np.ndarray, np.ndarray]],
        closed: list[bool] | None = None,
        source: str = "",
    ) -> PartedObject:
        """Build from ``[(name, (n, 3) vertices mm, (m, 3) faces)]``."""
        names = tuple(p[0] for p in parts)
        if len(set(names)) != len(names):
            raise ValueError(f"part names repeat: {names}")
        verts = [np.asarray(p[1], dtype=np.float64).reshape(-1, 3) for p in parts]
        faces = [np.asarray(p[2], dtype=np.int32).reshape(-1, 3) for p in parts]
        vstart = np.concatenate([[0], np.cumsum([len(v) for v in verts])]).astype(np.int64)
        fstart = np.concatenate([[0], np.cumsum([len(f) for f in faces])]).astype(np.int64)
        return cls(
            names,
            np.concatenate(verts) if verts else np.zeros((0, 3)),
            np.concatenate(faces) if faces else np.zeros((0, 3), dtype=np.int32),
            vstart,
            fstart,
            tuple(closed) if closed is not None else tuple(False for _ in names),
            source,
        )

    def part(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """((n, 3) float64 vertices mm, (m, 3) int32 faces) of one part."""
        k = self.names.index(name)
        v = self.vertices[self.vertex_start[k] : self.vertex_start[k + 1]]
        f = self.faces[self.face_start[k] : self.face_start[k + 1]]
        return v, f

    def merged(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """All parts as one mesh: vertices (N, 3), faces (M, 3) indexing them, and the part
        index of each face (M,) int32."""
        counts = np.diff(self.face_start)
        offset = np.repeat(self.vertex_start[:-1], counts)
        faces = self.faces.astype(np.int64) + offset[:, None]
        part = np.repeat(np.arange(len(self.names), dtype=np.int32), counts)
        return self.vertices, faces, part

    @property
    def bounds_mm(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """((xmin, ymin, zmin), (xmax, ymax, zmax)) of every vertex."""
        lo, hi = self.vertices.min(axis=0), self.vertices.max(axis=0)
        return (tuple(float(x) for x in lo), tuple(float(x) for x in hi))  # type: ignore[return-value]

    @property
    def triangles(self) -> int:
        return int(self.faces.shape[0])

    def to_json(self) -> dict[str, Any]:
        return {
            "names": list(self.names),
            "closed": list(self.closed),
            "source": self.source,
            "up": list(self.up),
            "triangles": [int(n) for n in np.diff(self.face_start)],
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> PartedObject:
        return cls(
            tuple(data["names"]),
            np.asarray(arrays["vertices"], dtype=np.float64),
            np.asarray(arrays["faces"], dtype=np.int32),
            np.asarray(arrays["vertex_start"], dtype=np.int64),
            np.asarray(arrays["face_start"], dtype=np.int64),
            tuple(bool(c) for c in data["closed"]),
            str(data["source"]),
            tuple(float(u) for u in data["up"]),  # type: ignore[arg-type]
        )
