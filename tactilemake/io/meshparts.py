"""Read 3D files as named parts: glTF/GLB (nodes), OBJ (objects and groups), STL and PLY (one
part), 3MF (objects), or a folder of such files (one part per file, or per part of a file).

Readers return the file's own units and axes; scaling to millimetres and turning the up axis
onto +z is the parts stage's business.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tactilemake.core.errors import DrawingProblem

#: The suffixes read, lower case.
SUFFIXES = (".gltf", ".glb", ".obj", ".stl", ".ply", ".3mf")


@dataclass(frozen=True)
class RawPart:
    """One part as read: its name, (n, 3) float64 vertices, (m, 3) int64 faces, and the names of
    the groups it lies in (parent nodes, mesh names), which a spec may also select it by."""

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    groups: tuple[str, ...] = ()


def read_parts(path: Path) -> list[RawPart]:
    """The parts of a 3D file, or of every 3D file in a folder (sorted by name, not recursive).

    In a folder, a file holding one part gives a part named by the file's stem; a file of
    several parts gives ``<stem>/<part>`` (selectable by ``<stem>`` as a group).

    Raises
    ------
    DrawingProblem
        If a file cannot be read as what its suffix says, or the folder holds no 3D file.
    """
    if path.is_dir():
        files = sorted(p for p in path.iterdir() if p.is_file() and p.suffix.lower() in SUFFIXES)
        if not files:
            raise DrawingProblem(f"folder {path.name}/ holds no 3D file ({', '.join(SUFFIXES)})")
        out: list[RawPart] = []
        for file in files:
            parts = read_file(file)
            if len(parts) == 1:
                out.append(RawPart(file.stem, parts[0].vertices, parts[0].faces, (file.stem,)))
            else:
                out += [
                    RawPart(f"{file.stem}/{p.name}", p.vertices, p.faces, (file.stem, *p.groups))
                    for p in parts
                ]
        return out
    return read_file(path)


def read_file(path: Path) -> list[RawPart]:
    """The parts of one 3D file, chosen by its suffix."""
    suffix = path.suffix.lower()
    try:
        if suffix in (".gltf", ".glb"):
            from tactilemake.io.gltf import read_gltf

            return [RawPart(*p) for p in read_gltf(path)]
        if suffix == ".obj":
            return read_obj(path)
        if suffix == ".stl":
            return [RawPart(path.stem, *read_stl(path))]
        if suffix == ".ply":
            return [RawPart(path.stem, *read_ply(path))]
        if suffix == ".3mf":
            return read_3mf(path)
    except DrawingProblem:
        raise
    except (KeyError, IndexError, TypeError, ValueError, struct.error, UnicodeDecodeError) as exc:
        raise DrawingProblem(
            f"{path.name} is a damaged {suffix[1:].upper()} file ({type(exc).__name__}: {exc})"
        ) from None
    raise DrawingProblem(
        f"{path.name}: cannot read {suffix or 'files without a suffix'}; expected {', '.join(SUFFIXES)}"
    )


def read_obj(path: Path) -> list[RawPart]:
    """Wavefront OBJ: ``o`` objects and ``g`` groups become parts (a group inside an object is
    ``<object>/<group>``); faces before any of them form the part named by the file's stem.
    Polygons are split into fans; negative indices count back from the latest vertex."""
    vertices: list[tuple[float, float, float]] = []
    parts: dict[str, list[list[int]]] = {}
    groups: dict[str, tuple[str, ...]] = {}
    obj, group = "", ""
    current = path.stem
    with path.open("r", encoding="utf-8", errors="replace") as f:
        for line in f:
            words = line.split()
            if not words:
                continue
            head = words[0]
            if head == "v":
                vertices.append((float(words[1]), float(words[2]), float(words[3])))
            elif head == "o":
                obj, group = " ".join(words[1:]) or "object", ""
                current = obj
            elif head == "g":
                group = " ".join(words[1:])
                current = f"{obj}/{group}" if obj and group else (group or obj or path.stem)
            elif head == "f":
                n = len(vertices)
                idx = []
                for w in words[1:]:
                    i = int(w.split("/", 1)[0])
                    idx.append(i - 1 if i > 0 else n + i)
                if any(i < 0 or i >= n for i in idx):
                    raise DrawingProblem(f"{path.name}: a face names a vertex that is not defined before it")
                tris = parts.setdefault(current, [])
                groups.setdefault(current, (obj,) if obj and group else ())
                tris += [[idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1)]
    v = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    out = []
    for name, tris in parts.items():
        faces = np.asarray(tris, dtype=np.int64).reshape(-1, 3)
        used, inverse = np.unique(faces.ravel(), return_inverse=True)
        out.append(RawPart(name, v[used], inverse.reshape(-1, 3), groups[name]))
    return out


def read_stl(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Binary or ASCII STL: (n, 3) vertices (each triangle's own three) and (m, 3) faces."""
    data = path.read_bytes()
    if len(data) >= 84:
        (count,) = struct.unpack_from("<I", data, 80)
        if len(data) == 84 + 50 * count:  # binary, whatever its header says
            rec = np.frombuffer(
                data,
                dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                count=count,
                offset=84,
            )
            v = rec["v"].reshape(-1, 3).astype(np.float64)
            return v, np.arange(len(v), dtype=np.int64).reshape(-1, 3)
    if not data.lstrip()[:5].lower() == b"solid":
        raise DrawingProblem(
            f"{path.name} is neither a binary STL (its size does not fit its triangle count) nor an ASCII STL"
        )
    words = data.split()
    pts = [words[k + 1 : k + 4] for k, w in enumerate(words) if w == b"vertex"]
    v = np.asarray(pts, dtype=np.float64).reshape(-1, 3)
    if len(v) % 3:
        raise DrawingProblem(f"{path.name}: an ASCII STL facet does not have three vertices")
    return v, np.arange(len(v), dtype=np.int64).reshape(-1, 3)


def read_ply(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """PLY (ASCII or binary), through trimesh: (n, 3) vertices and (m, 3) triangle faces."""
    import trimesh

    mesh: Any = trimesh.load(path, file_type="ply", force="mesh", process=False)
    vertices = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))), dtype=np.float64).reshape(-1, 3)
    faces = getattr(mesh, "faces", None)  # a point cloud has none: its part is dropped as empty
    return vertices, np.asarray(faces if faces is not None else np.zeros((0, 3)), dtype=np.int64).reshape(
        -1, 3
    )


_NS = "{http://schemas.microsoft.com/3dmanufacturing/core/2015/02}"


def read_3mf(path: Path) -> list[RawPart]:
    """3MF: each build item is a part, named by its object's ``name`` (or ``object_<id>``),
    components and the item's transform applied; millimetres unless the model says otherwise
    (the caller's ``units`` decides)."""
    import xml.etree.ElementTree as ET
    import zipfile

    with zipfile.ZipFile(path) as z:
        names = [n for n in z.namelist() if n.lower().endswith(".model")]
        main = next((n for n in names if n.lower() == "3d/3dmodel.model"), names[0] if names else None)
        if main is None:
            raise DrawingProblem(f"{path.name} holds no 3D model (3D/3dmodel.model)")
        root = ET.fromstring(z.read(main))
    objects = {o.get("id"): o for o in root.iter(f"{_NS}object")}

    def geometry(oid: str, depth: int = 0) -> tuple[np.ndarray, np.ndarray]:
        if depth > 32:
            raise DrawingProblem(f"{path.name}: components nest deeper than 32 (a loop?)")
        obj = objects[oid]
        mesh = obj.find(f"{_NS}mesh")
        vs, fs, n = [], [], 0
        if mesh is not None:
            v = np.array(
                [[float(e.get(k) or "nan") for k in "xyz"] for e in mesh.iter(f"{_NS}vertex")],
                dtype=np.float64,
            ).reshape(-1, 3)
            f = np.array(
                [[int(e.get(k) or -1) for k in ("v1", "v2", "v3")] for e in mesh.iter(f"{_NS}triangle")],
                dtype=np.int64,
            ).reshape(-1, 3)
            if f.size and (f.min() < 0 or f.max() >= len(v)):
                raise DrawingProblem(
                    f"{path.name}: object {oid} has triangles naming vertices it does not have"
                )
            vs.append(v)
            fs.append(f)
            n = len(v)
        comps = obj.find(f"{_NS}components")
        for c in comps if comps is not None else []:
            cv, cf = geometry(c.get("objectid", ""), depth + 1)
            m = _transform(c.get("transform"))
            vs.append(cv @ m[:3, :3].T + m[:3, 3])
            fs.append(cf + n)
            n += len(cv)
        if not vs:
            return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
        return np.concatenate(vs), np.concatenate(fs)

    out, taken = [], set()
    build = root.find(f"{_NS}build")
    for item in build if build is not None else []:
        oid = item.get("objectid", "")
        v, f = geometry(oid)
        m = _transform(item.get("transform"))
        name = objects[oid].get("name") or f"object_{oid}"
        if name in taken:
            name = f"{name}_{oid}"
        taken.add(name)
        out.append(RawPart(name, v @ m[:3, :3].T + m[:3, 3], f))
    return out


def _transform(text: str | None) -> np.ndarray:
    """3MF's 12 numbers (row vectors, 4x3) as a (4, 4) column-vector matrix."""
    m = np.eye(4)
    if text:
        a = np.asarray([float(x) for x in text.split()], dtype=np.float64).reshape(4, 3)
        m[:3, :3] = a[:3].T
        m[:3, 3] = a[3]
    return m
