"""Stage ``parts``: a 3D source (a mesh file or folder, or a CAD scene) -> the part-segmented object
in millimetres, z up (``core.parts.PartedObject``), built once and cached for every output."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

from tactilemake.core.errors import DrawingProblem, InputProblem
from tactilemake.core.parts import PartedObject
from tactilemake.speclang.model import PositiveMM, StageParams, at_least, at_most
from tactilemake.speclang.sources import cad, mesh
from tactilemake.tasks.base import TaskContext

NAME = "parts"
DOC = "3D source (mesh file, folder of parts, CAD scene) -> named part meshes in mm, z up"
MAKES = PartedObject


class Params(StageParams):
    #: CAD tessellation: largest distance of the triangles from the true surface.
    tolerance_mm: Annotated[PositiveMM, at_least(0.001), at_most(10.0)] = 0.05
    #: CAD tessellation: largest angle between neighbouring triangles of a curved face.
    angular_tolerance_deg: Annotated[PositiveMM, at_least(0.5), at_most(45.0)] = 5.0


def _kind(spec: Any) -> str:
    src = spec.model.source
    return "cad" if isinstance(src, cad.Model) else "mesh" if isinstance(src, mesh.Model) else ""


def values(spec: Any) -> dict[str, Any]:
    kind = _kind(spec)
    if kind == "cad":
        return {"kind": "cad", **cad.values(spec.model)}
    if kind == "mesh":
        # The file or folder as the project sees it: run() reads it from there (a folder is not in files()).
        where = spec.resolve(spec.model.source.mesh)
        path = str(where.relative_to(spec.project)) if where.is_relative_to(spec.project) else str(where)
        return {"kind": "mesh", **mesh.values(spec.model), "path": path}
    return {"kind": kind}


def files(spec: Any) -> list[Path]:
    """The mesh file and the buffers a .gltf names, or every 3D file of a folder."""
    if _kind(spec) != "mesh":
        return []
    path = spec.resolve(spec.model.source.mesh)
    found = (
        sorted(p for p in path.iterdir() if p.is_file() and p.suffix.lower() in mesh.SUFFIXES)
        if path.is_dir()
        else [path]
    )
    out: list[Path] = []
    for p in found:
        out.append(p)
        if p.suffix.lower() == ".gltf":
            out += _gltf_buffers(p)
    return list(dict.fromkeys(out))


def _gltf_buffers(path: Path) -> list[Path]:
    """The buffer files beside a .gltf that it names (its geometry lives there)."""
    from urllib.parse import unquote

    try:
        doc = json.loads(path.read_bytes())
        uris = [b.get("uri") for b in doc.get("buffers", [])]
    except (OSError, ValueError, AttributeError, TypeError):
        return []  # the reader reports what is wrong with the file
    found = []
    for uri in uris:
        if isinstance(uri, str) and not uri.startswith("data:"):
            p = (path.parent / unquote(uri)).resolve()
            if p.is_file() and p.is_relative_to(path.parent.resolve()):
                found.append(p)
    return found


def check(spec: Any) -> list[tuple[str, str, str]]:
    """The mesh path: relative, inside the project, a 3D file of a known suffix or a folder."""
    if _kind(spec) != "mesh":
        return []
    rel = spec.model.source.mesh
    field = "source.mesh"
    if Path(rel).is_absolute():
        return [(field, field, f"{rel!r} is absolute; write it relative to the spec file")]
    full = spec.resolve(rel)
    if not full.is_relative_to(spec.project):
        return [
            (
                field,
                field,
                f"{rel!r} escapes the project directory {str(spec.project)!r}; "
                "keep inputs inside the project",
            )
        ]
    shown = str(full.relative_to(spec.project))
    if full.is_dir():
        if not any(p.is_file() and p.suffix.lower() in mesh.SUFFIXES for p in full.iterdir()):
            return [(field, field, f"folder {shown}/ holds no 3D file ({', '.join(mesh.SUFFIXES)})")]
        return []
    if not full.is_file():
        return [(field, field, f"file or folder not found: {shown}")]
    if full.suffix.lower() not in mesh.SUFFIXES:
        return [
            (
                field,
                field,
                f"{shown} is a {full.suffix or 'file without extension'}; "
                f"expected one of: {', '.join(mesh.SUFFIXES)} or a folder",
            )
        ]
    return []


def validate(spec: Any) -> list[InputProblem]:
    """Read the mesh: geometry there, finite, every part the map names present."""
    if _kind(spec) != "mesh":
        return []
    try:
        read_mesh_source(spec.resolve(spec.model.source.mesh), values(spec))
    except InputProblem as exc:
        return [exc]
    return []


def read_mesh_source(path: Path, v: dict[str, Any]) -> PartedObject:
    """A mesh source as a PartedObject: read, its up axis turned onto +z, in mm, parts mapped."""
    import numpy as np

    from tactilemake.io.meshparts import read_parts
    from tactilemake.stages.meshes import is_closed, map_parts, up_rotation, weld

    shown = path.name + ("/" if path.is_dir() else "")
    raw = read_parts(path)
    if not raw:
        raise DrawingProblem(f"{shown} holds no mesh")
    for p in raw:
        bad = int((~np.isfinite(p.vertices)).any(axis=1).sum())
        if bad:
            raise DrawingProblem(
                f"{shown}: part {p.name!r} has {bad} vertices that are not finite numbers (NaN or infinity); "
                "repair or re-export the file"
            )
    suffix = "" if path.is_dir() else path.suffix.lower()
    units = v["units"] or mesh.FORMAT_UNITS.get(suffix)
    up = v["up"] or mesh.FORMAT_UP.get(suffix, "z")
    groups = map_parts([p.name for p in raw], [p.groups for p in raw], v["parts"], source=shown)
    rot = up_rotation(up)
    parts: list[tuple[str, Any, Any]] = []
    for name, members in groups:
        vs: list[Any] = []
        fs: list[Any] = []
        n = 0
        for k in members:
            vs.append(raw[k].vertices @ rot.T)
            fs.append(raw[k].faces + n)
            n += len(raw[k].vertices)
        parts.append((name, np.concatenate(vs), np.concatenate(fs)))
    parts = [p for p in parts if len(p[2])]
    if not parts:
        raise DrawingProblem(f"{shown} holds no triangles (points and lines only, or empty meshes)")
    allv = np.concatenate([p[1] for p in parts])
    extent = allv.max(axis=0) - allv.min(axis=0)
    if not extent.max() > 0:
        raise DrawingProblem(f"{shown}: every vertex lies at one point; the object has no size")
    # The kind's check asks for units or size_mm where the file gives no units.
    scale = v["size_mm"] / float(extent.max()) if v["size_mm"] is not None else mesh.UNITS_MM[str(units)]
    out, closed = [], []
    for name, pv, pf in parts:
        wv, wf = weld(pv * scale, pf, tolerance_mm=1e-6 * max(1.0, float(extent.max()) * scale))
        out.append((name, wv, wf))
        closed.append(is_closed(wf))
    return PartedObject.from_parts(out, closed, source=shown)


def run(ctx: TaskContext, params: Params) -> PartedObject:
    v = ctx.values
    if v["kind"] == "cad":
        from tactilemake.stages.cad import build_scene

        built = build_scene(
            v["cad"], tolerance_mm=params.tolerance_mm, angular_tolerance_deg=params.angular_tolerance_deg
        )
        scale = 1.0
        if v["size_mm"] is not None:
            import numpy as np

            allv = np.concatenate([vs for _, vs, _, _ in built])
            scale = v["size_mm"] / float((allv.max(axis=0) - allv.min(axis=0)).max())
        return PartedObject.from_parts(
            [(n, vs * scale, fs) for n, vs, fs, _ in built], [c for *_, c in built], source="cad scene"
        )
    obj = read_mesh_source(Path(ctx.job.project) / v["path"], v)
    open_parts = [n for n, c in zip(obj.names, obj.closed, strict=True) if not c]
    if open_parts:
        ctx.note(
            f"{len(open_parts)} of {len(obj.names)} parts of {obj.source} are not closed surfaces "
            f"({', '.join(open_parts)}); fine for views and reliefs, not for a volume"
        )
    return obj
