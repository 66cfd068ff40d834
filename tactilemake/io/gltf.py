"""Read glTF 2.0 (``.gltf`` with its buffers, or ``.glb``): every node that carries a mesh is one
part, its triangles placed by the node's world transform, in the file's units (metres) and axes
(+y up)."""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path
from typing import Any

import numpy as np

from tactilemake.core.errors import DrawingProblem

_COMPONENTS: dict[int, type] = {
    5120: np.int8,
    5121: np.uint8,
    5122: np.int16,
    5123: np.uint16,
    5125: np.uint32,
    5126: np.float32,
}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
_GLB_MAGIC = 0x46546C67  # "glTF"


def read_gltf(path: Path) -> list[tuple[str, np.ndarray, np.ndarray, tuple[str, ...]]]:
    """The parts of a glTF or GLB file, in scene order (depth first): (name, (n, 3) float64
    vertices, (m, 3) int64 faces, groups).

    A node's part name is its ``name``, or ``node_<index>`` when it has none; a name that an
    earlier node already took gets ``_<index>`` appended. ``groups`` of a part are the names of
    the node's ancestors and of its mesh, so a spec can select parts by a parent node.

    Raises
    ------
    DrawingProblem
        If the file is no glTF 2.0, a buffer is missing, or the geometry is compressed.
    """
    shown = path.name
    data = path.read_bytes()
    binary: bytes | None = None
    if data[:4] == struct.pack("<I", _GLB_MAGIC):
        doc, binary = _split_glb(data, shown)
    else:
        try:
            doc = json.loads(data)
        except ValueError as exc:
            raise DrawingProblem(f"{shown} is not a glTF file (not JSON: {exc})") from None
    if not isinstance(doc, dict) or not str(doc.get("asset", {}).get("version", "")).startswith("2"):
        raise DrawingProblem(f"{shown} is not a glTF 2.0 file (asset.version must be 2.x)")
    for ext in doc.get("extensionsRequired", []):
        if ext in ("KHR_draco_mesh_compression", "EXT_meshopt_compression"):
            raise DrawingProblem(
                f"{shown} is compressed with {ext}, which tactilemake does not read; export it uncompressed"
            )
    return _Reader(doc, path, binary).parts()


def _split_glb(data: bytes, shown: str) -> tuple[Any, bytes | None]:
    if len(data) < 20:
        raise DrawingProblem(f"{shown} is a truncated GLB file")
    _magic, version, length = struct.unpack_from("<III", data, 0)
    if version != 2:
        raise DrawingProblem(f"{shown} is a GLB file of version {version}; only glTF 2.0 is read")
    pos, doc, binary = 12, None, None
    while pos + 8 <= min(length, len(data)):
        size, kind = struct.unpack_from("<II", data, pos)
        chunk = data[pos + 8 : pos + 8 + size]
        if kind == 0x4E4F534A:  # JSON
            try:
                doc = json.loads(chunk)
            except ValueError as exc:
                raise DrawingProblem(f"{shown}: the GLB's JSON chunk does not parse ({exc})") from None
        elif kind == 0x004E4942 and binary is None:  # BIN
            binary = chunk
        pos += 8 + size + (-size % 4)
    if doc is None:
        raise DrawingProblem(f"{shown} is a GLB file without a JSON chunk")
    return doc, binary


class _Reader:
    def __init__(self, doc: dict[str, Any], path: Path, binary: bytes | None):
        self.doc, self.path, self.binary = doc, path, binary
        self.buffers: dict[int, bytes] = {}

    def parts(self) -> list[tuple[str, np.ndarray, np.ndarray, tuple[str, ...]]]:
        nodes = self.doc.get("nodes", [])
        scenes = self.doc.get("scenes", [])
        if scenes:
            roots = scenes[self.doc.get("scene", 0)].get("nodes", [])
        else:  # no scene: every node that is nobody's child
            children = {c for n in nodes for c in n.get("children", [])}
            roots = [i for i in range(len(nodes)) if i not in children]
        taken: set[str] = set()
        out: list[tuple[str, np.ndarray, np.ndarray, tuple[str, ...]]] = []
        stack: list[tuple[int, np.ndarray, tuple[str, ...]]] = [(i, np.eye(4), ()) for i in reversed(roots)]
        seen = 0
        while stack:
            index, parent, ancestors = stack.pop()
            seen += 1
            if seen > 1_000_000:
                raise DrawingProblem(f"{self.path.name}: the node hierarchy loops")
            node = nodes[index]
            world = parent @ _local(node)
            name = str(node.get("name") or f"node_{index}")
            if "mesh" in node:
                part_name = name if name not in taken else f"{name}_{index}"
                taken.add(part_name)
                mesh = self.doc["meshes"][node["mesh"]]
                vertices, faces = self._mesh(mesh, world)
                groups: tuple[str, ...] = (*ancestors, *([mesh["name"]] if mesh.get("name") else []))
                out.append((part_name, vertices, faces, groups))
            for child in reversed(node.get("children", [])):
                stack.append((child, world, (*ancestors, name)))
        return out

    def _mesh(self, mesh: dict[str, Any], world: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        verts, faces, n = [], [], 0
        for prim in mesh.get("primitives", []):
            mode = prim.get("mode", 4)
            if mode not in (4, 5, 6) or "POSITION" not in prim.get("attributes", {}):
                continue  # points and lines carry no surface
            if "KHR_draco_mesh_compression" in prim.get("extensions", {}):
                raise DrawingProblem(
                    f"{self.path.name} holds Draco-compressed meshes, which tactilemake does not read; "
                    "export it uncompressed"
                )
            p = self._accessor(prim["attributes"]["POSITION"]).astype(np.float64)
            if "indices" in prim:
                idx = self._accessor(prim["indices"]).astype(np.int64).ravel()
            else:
                idx = np.arange(len(p), dtype=np.int64)
            if mode == 5:  # strip: every other triangle turned back
                k = np.arange(len(idx) - 2)
                tri = np.stack([idx[k], idx[k + 1 + k % 2], idx[k + 2 - k % 2]], axis=1)
            elif mode == 6:  # fan
                k = np.arange(1, len(idx) - 1)
                tri = np.stack([np.full_like(k, idx[0]), idx[k], idx[k + 1]], axis=1)
            else:
                tri = idx[: len(idx) // 3 * 3].reshape(-1, 3)
            if tri.size and (tri.min() < 0 or tri.max() >= len(p)):
                raise DrawingProblem(
                    f"{self.path.name}: mesh {mesh.get('name', '')!r} has indices past its vertices"
                )
            placed = p @ world[:3, :3].T + world[:3, 3]
            if np.linalg.det(world[:3, :3]) < 0:  # a mirroring transform turns faces inside out
                tri = tri[:, ::-1]
            verts.append(placed)
            faces.append(tri + n)
            n += len(p)
        if not verts:
            return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
        return np.concatenate(verts), np.concatenate(faces)

    def _accessor(self, index: int) -> np.ndarray:
        acc = self.doc["accessors"][index]
        if "sparse" in acc:
            raise DrawingProblem(f"{self.path.name} uses sparse accessors, which tactilemake does not read")
        dtype = np.dtype(_COMPONENTS[acc["componentType"]]).newbyteorder("<")
        width = _WIDTH[acc["type"]]
        count = acc["count"]
        if "bufferView" not in acc:
            return np.zeros((count, width), dtype=dtype)
        view = self.doc["bufferViews"][acc["bufferView"]]
        buf = self._buffer(view["buffer"])
        start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        item = dtype.itemsize * width
        stride = view.get("byteStride") or item
        end = start + stride * (count - 1) + item if count else start
        if end > len(buf):
            raise DrawingProblem(f"{self.path.name}: an accessor reads past the end of its buffer")
        raw = np.ndarray(
            (count, width), dtype=dtype, buffer=buf, offset=start, strides=(stride, dtype.itemsize)
        )
        out = np.array(raw)
        if acc.get("normalized") and dtype.kind in "iu":
            out = out.astype(np.float64) / np.iinfo(dtype).max  # type: ignore[type-var]
            out = np.maximum(out, -1.0) if dtype.kind == "i" else out
        return out

    def _buffer(self, index: int) -> bytes:
        if index in self.buffers:
            return self.buffers[index]
        spec = self.doc["buffers"][index]
        uri = spec.get("uri")
        if uri is None:
            if self.binary is None:
                raise DrawingProblem(
                    f"{self.path.name}: buffer {index} has no uri and there is no GLB binary chunk"
                )
            data = self.binary
        elif uri.startswith("data:"):
            data = base64.b64decode(uri.split(",", 1)[1])
        else:
            from urllib.parse import unquote

            file = (self.path.parent / unquote(uri)).resolve()
            if not file.is_relative_to(self.path.parent.resolve()):
                raise DrawingProblem(f"{self.path.name}: buffer {uri!r} lies outside the file's folder")
            if not file.is_file():
                raise DrawingProblem(f"{self.path.name} needs its buffer {uri!r}, which is missing beside it")
            data = file.read_bytes()
        self.buffers[index] = data
        return data


def _local(node: dict[str, Any]) -> np.ndarray:
    """(4, 4) local transform of a node: its matrix, or translation * rotation * scale."""
    if "matrix" in node:
        return np.asarray(node["matrix"], dtype=np.float64).reshape(4, 4).T  # column-major
    m = np.eye(4)
    x, y, z, w = node.get("rotation", (0.0, 0.0, 0.0, 1.0))
    rot = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    m[:3, :3] = rot * np.asarray(node.get("scale", (1.0, 1.0, 1.0)), dtype=np.float64)
    m[:3, 3] = node.get("translation", (0.0, 0.0, 0.0))
    return m
