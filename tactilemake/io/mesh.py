"""Solids as files: binary STL and 3MF, both in millimetres, both byte-for-byte deterministic.

3MF is written here rather than through trimesh, whose writer stamps a random UUID on every
object (two builds would differ) and takes about 15 s per million triangles; this writer takes
the 3MF core specification's minimal package: the model, its relationship and content types.
"""

from __future__ import annotations

import io
import zipfile
from collections.abc import Mapping
from xml.sax.saxutils import escape, quoteattr

import numpy as np

_STAMP = (1980, 1, 1, 0, 0, 0)  # zip entries carry no build time


def stl_bytes(vertices: np.ndarray, faces: np.ndarray, metadata: Mapping[str, str]) -> bytes:
    """Binary STL: an 80-byte header naming the exhibit, then one record per triangle."""
    head = f"tactilemake mm {metadata.get('spec', '')} {metadata.get('inputs-sha256', '')[:16]}"
    header = head.encode("ascii", "replace")[:80].ljust(80, b" ")
    tri = np.asarray(vertices, dtype=np.float64)[faces]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    length = np.linalg.norm(normal, axis=1, keepdims=True)
    normal = np.divide(normal, length, out=np.zeros_like(normal), where=length > 0)
    record = np.zeros(len(faces), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    record["n"] = normal
    record["v"] = tri
    return header + np.uint32(len(faces)).astype("<u4").tobytes() + record.tobytes()


def _rows(fmt: str, values: np.ndarray) -> str:
    """One line of ``fmt`` per row (one formatting call: five times faster than savetxt)."""
    return (fmt * len(values)) % tuple(values.ravel().tolist())


def threemf_bytes(
    vertices: np.ndarray, faces: np.ndarray, metadata: Mapping[str, str], name: str = "relief"
) -> bytes:
    """A 3MF package holding one object, unit millimetre, with the build's metadata."""
    meta = "".join(
        f"<metadata name={quoteattr(key)}>{escape(str(value))}</metadata>\n"
        for key, value in (
            ("Title", metadata.get("title", name)),
            ("Designer", metadata.get("artist", "")),
            ("Application", metadata.get("generator", "tactilemake")),
            ("tactilemake:spec", metadata.get("spec", "")),
            ("tactilemake:inputs-sha256", metadata.get("inputs-sha256", "")),
        )
        if value
    )
    model = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<model unit="millimeter" xml:lang="en-US" '
        'xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02" '
        'xmlns:tactilemake="https://tactilemake.invalid/3mf">\n'
        f'{meta}<resources>\n<object id="1" type="model" name={quoteattr(name)}>\n<mesh>\n<vertices>\n'
        + _rows('<vertex x="%.4f" y="%.4f" z="%.4f"/>\n', np.asarray(vertices, dtype=np.float64))
        + "</vertices>\n<triangles>\n"
        + _rows('<triangle v1="%d" v2="%d" v3="%d"/>\n', np.asarray(faces, dtype=np.int64))
        + "</triangles>\n</mesh>\n</object>\n</resources>\n"
        + '<build>\n<item objectid="1"/>\n</build>\n</model>\n'
    )
    types = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
        '<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
        '<Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>'
        "</Types>\n"
    )
    rels = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
        '<Relationship Target="/3D/3dmodel.model" Id="rel0" '
        'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/>'
        "</Relationships>\n"
    )
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w") as package:
        for path, text in (
            ("[Content_Types].xml", types),
            ("_rels/.rels", rels),
            ("3D/3dmodel.model", model),
        ):
            entry = zipfile.ZipInfo(path, date_time=_STAMP)
            entry.compress_type = zipfile.ZIP_DEFLATED
            entry.external_attr = 0o644 << 16
            package.writestr(entry, text.encode("utf-8"), compresslevel=1)
    return out.getvalue()
