"""Source kind ``mesh``: a 3D object from a file (glTF/GLB, OBJ, STL, PLY, 3MF) or a folder of part
files, in given units and up axis, scaled to a size in mm, its parts merged, renamed or dropped.

The path may name a folder, which the generic file check of ``speclang.load`` cannot take, so
the kind declares no ``FILES``; the ``parts`` stage checks the path instead (``tasks/parts.py``).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, Field

from tactilemake.speclang.model import Frozen, PositiveMM, at_most

KEY = "mesh"
DRAWING = "mesh"
FILES: dict[str, tuple[str, ...]] = {}
SPEC_FIELDS: dict[str, tuple[Any, Any]] = {}

#: The files a mesh source may name (or a folder holds).
SUFFIXES = (".gltf", ".glb", ".obj", ".stl", ".ply", ".3mf")
#: How many millimetres one unit of the file is.
UNITS_MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4, "ft": 304.8}
#: The unit a format defines, where it defines one (glTF: metres; 3MF: millimetres by default).
FORMAT_UNITS = {".gltf": "m", ".glb": "m", ".3mf": "mm"}
#: The up axis a format defines (glTF: +y); others are taken as +z unless the spec says.
FORMAT_UP = {".gltf": "y", ".glb": "y"}

Axis = Literal["x", "y", "z", "-x", "-y", "-z"]


def _selectors(value: Any) -> Any:
    return [value] if isinstance(value, str) else value


Selectors = Annotated[
    list[Annotated[str, Field(min_length=1)]], BeforeValidator(_selectors), Field(min_length=1)
]


class Model(Frozen):
    """``source: {mesh: chair.gltf, size_mm: 280, parts: {seat: [node_3, node_4], drop: [label]}}``."""

    #: A 3D file or a folder of part files, relative to the spec.
    mesh: Annotated[str, Field(min_length=1)]
    #: Length of one file unit; default: the format's (glTF m, 3MF mm), required otherwise
    #: unless ``size_mm`` is given.
    units: Literal["mm", "cm", "m", "in", "ft"] | None = None
    #: The file's up axis, turned onto +z; default: the format's (glTF y), z otherwise.
    up: Axis | None = None
    #: Scale the object so that the longest side of its bounding box is this long.
    size_mm: Annotated[PositiveMM, at_most(10_000.0)] | None = None
    #: New part name -> the parts (or groups: parent nodes, folder files) merged into it;
    #: ``drop`` lists the parts left out.
    parts: dict[Annotated[str, Field(min_length=1, max_length=100)], Selectors] | None = None


def check(spec: Any) -> list[tuple[tuple[str | int, ...], str]]:
    """(location, message) of each problem that needs no file."""
    src = spec.source
    problems: list[tuple[tuple[str | int, ...], str]] = []
    suffix = "." + src.mesh.rsplit(".", 1)[-1].lower() if "." in src.mesh.rsplit("/", 1)[-1] else ""
    if src.units is None and src.size_mm is None and suffix not in FORMAT_UNITS:
        problems.append(
            (
                ("source", "mesh"),
                f"{src.mesh} does not say its units; give source.units "
                f"({', '.join(UNITS_MM)}) or source.size_mm",
            )
        )
    claimed: dict[str, str] = {}
    for name, selectors in (src.parts or {}).items():
        for k, sel in enumerate(selectors):
            if sel in claimed:
                other = claimed[sel]
                problems.append(
                    (
                        ("source", "parts", name, k),
                        f"{sel!r} is listed under {other!r} already; a part goes to one place",
                    )
                )
            claimed.setdefault(sel, name)
    return problems


def values(spec: Any) -> dict[str, Any]:
    src = spec.source
    return {
        "mesh": src.mesh,
        "units": src.units,
        "up": src.up,
        "size_mm": src.size_mm,
        "parts": {k: list(v) for k, v in (src.parts or {}).items()},
    }
