"""Readers of 3D files as named parts: glTF/GLB nodes with their transforms, OBJ objects and
groups, STL, PLY, 3MF objects, folders; broken files give one clear line."""

import base64
import json
import struct
import zipfile

import numpy as np
import pytest

from tactilemake.core.errors import DrawingProblem
from tactilemake.io.meshparts import read_parts

TRI = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)


def gltf_doc(uri: str | None, nodes: list[dict], extra: dict | None = None) -> dict:
    """One triangle mesh (3 float positions, 3 ushort indices) used by the given nodes."""
    return {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": nodes,
        "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"},
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 6},
        ],
        "buffers": [{"byteLength": 44, **({"uri": uri} if uri else {})}],
        **(extra or {}),
    }


BIN = TRI.tobytes() + np.array([0, 1, 2], np.uint16).tobytes() + b"\0\0"
NODES = [
    {"name": "chair", "translation": [10, 0, 0], "children": [1, 2]},
    {"mesh": 0},  # unnamed: node_1
    {
        "name": "leg",
        "mesh": 0,
        "scale": [2, 2, 2],
        "rotation": [0, 0, 0.7071067811865476, 0.7071067811865476],
    },
]


def check_chair_parts(parts):
    assert [(p.name, p.groups) for p in parts] == [("node_1", ("chair", "tri")), ("leg", ("chair", "tri"))]
    np.testing.assert_allclose(parts[0].vertices, TRI + np.array([10, 0, 0]))
    # leg: scaled by 2, turned 90 degrees about z, then moved by its parent.
    np.testing.assert_allclose(parts[1].vertices, [[10, 0, 0], [10, 2, 0], [8, 0, 0]], atol=1e-12)
    assert parts[1].faces.tolist() == [[0, 1, 2]]


def test_gltf_nodes_with_their_transforms(tmp_path):
    (tmp_path / "m.bin").write_bytes(BIN)
    (tmp_path / "m.gltf").write_text(json.dumps(gltf_doc("m.bin", NODES)))
    check_chair_parts(read_parts(tmp_path / "m.gltf"))


def test_gltf_with_an_embedded_buffer(tmp_path):
    uri = "data:application/octet-stream;base64," + base64.b64encode(BIN).decode()
    (tmp_path / "m.gltf").write_text(json.dumps(gltf_doc(uri, NODES)))
    check_chair_parts(read_parts(tmp_path / "m.gltf"))


def test_glb(tmp_path):
    doc = json.dumps(gltf_doc(None, NODES)).encode()
    doc += b" " * (-len(doc) % 4)
    body = struct.pack("<II", len(doc), 0x4E4F534A) + doc + struct.pack("<II", len(BIN), 0x004E4942) + BIN
    (tmp_path / "m.glb").write_bytes(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)
    check_chair_parts(read_parts(tmp_path / "m.glb"))


def test_repeated_node_names_get_their_index(tmp_path):
    nodes = [{"name": "root", "children": [1, 2]}, {"name": "wheel", "mesh": 0}, {"name": "wheel", "mesh": 0}]
    (tmp_path / "m.bin").write_bytes(BIN)
    (tmp_path / "m.gltf").write_text(json.dumps(gltf_doc("m.bin", nodes)))
    assert [p.name for p in read_parts(tmp_path / "m.gltf")] == ["wheel", "wheel_2"]


@pytest.mark.parametrize(
    ("doc", "message"),
    [
        (gltf_doc("gone.bin", NODES), "m.gltf needs its buffer 'gone.bin', which is missing beside it"),
        (
            gltf_doc("m.bin", NODES, {"extensionsRequired": ["KHR_draco_mesh_compression"]}),
            "m.gltf is compressed with KHR_draco_mesh_compression, which tactilemake does not read; "
            "export it uncompressed",
        ),
        ({"asset": {"version": "1.0"}}, "m.gltf is not a glTF 2.0 file (asset.version must be 2.x)"),
        (
            {**gltf_doc("m.bin", NODES), "accessors": []},
            "m.gltf is a damaged GLTF file (IndexError: list index out of range)",
        ),
    ],
)
def test_broken_gltf(tmp_path, doc, message):
    (tmp_path / "m.bin").write_bytes(BIN)
    (tmp_path / "m.gltf").write_text(json.dumps(doc))
    with pytest.raises(DrawingProblem) as err:
        read_parts(tmp_path / "m.gltf")
    assert err.value.message == message


OBJ = """\
# a quad before any object, an object with two groups
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
f 1 2 3 4
o chair
g seat
f -5 -4 -1
g back
f 2/7/1 3//2 5
"""


def test_obj_objects_and_groups(tmp_path):
    (tmp_path / "c.obj").write_text(OBJ)
    parts = read_parts(tmp_path / "c.obj")
    assert [(p.name, p.groups, p.faces.tolist()) for p in parts] == [
        ("c", (), [[0, 1, 2], [0, 2, 3]]),
        ("chair/seat", ("chair",), [[0, 1, 2]]),
        ("chair/back", ("chair",), [[0, 1, 2]]),
    ]
    np.testing.assert_array_equal(parts[1].vertices, [[0, 0, 0], [1, 0, 0], [0, 0, 1]])


def test_obj_face_before_its_vertex(tmp_path):
    (tmp_path / "c.obj").write_text("v 0 0 0\nf 1 2 3\n")
    with pytest.raises(DrawingProblem) as err:
        read_parts(tmp_path / "c.obj")
    assert err.value.message == "c.obj: a face names a vertex that is not defined before it"


def test_stl_binary_and_ascii(tmp_path):
    rec = np.zeros(1, dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    rec["v"][0] = TRI
    (tmp_path / "b.stl").write_bytes(b"solid but binary".ljust(80) + struct.pack("<I", 1) + rec.tobytes())
    (tmp_path / "a.stl").write_text(
        "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
        "endloop\nendfacet\nendsolid t\n"
    )
    for name in ("a", "b"):
        (part,) = read_parts(tmp_path / f"{name}.stl")
        assert part.name == name and part.faces.tolist() == [[0, 1, 2]]
        np.testing.assert_array_equal(part.vertices, TRI)
    (tmp_path / "c.stl").write_bytes(b"\x01" * 90)
    with pytest.raises(DrawingProblem) as err:
        read_parts(tmp_path / "c.stl")
    assert err.value.message == (
        "c.stl is neither a binary STL (its size does not fit its triangle count) nor an ASCII STL"
    )


def test_ply(tmp_path):
    import trimesh

    box = trimesh.creation.box(extents=(1, 2, 3))
    (tmp_path / "box.ply").write_bytes(box.export(file_type="ply"))
    (part,) = read_parts(tmp_path / "box.ply")
    assert part.name == "box" and len(part.faces) == 12
    np.testing.assert_allclose(part.vertices.max(axis=0), [0.5, 1, 1.5])
    cloud = trimesh.PointCloud(np.eye(3))
    (tmp_path / "cloud.ply").write_bytes(cloud.export(file_type="ply"))
    (part,) = read_parts(tmp_path / "cloud.ply")
    assert part.faces.shape == (0, 3)  # no surface: the parts stage drops it, or says "no triangles"


MODEL = """<?xml version="1.0" encoding="UTF-8"?>
<model unit="millimeter" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">
 <resources>
  <object id="1" type="model" name="seat"><mesh>
   <vertices><vertex x="0" y="0" z="0"/><vertex x="1" y="0" z="0"/><vertex x="0" y="1" z="0"/></vertices>
   <triangles><triangle v1="0" v2="1" v3="2"/></triangles>
  </mesh></object>
  <object id="2" type="model"><components>
   <component objectid="1" transform="1 0 0 0 1 0 0 0 1 0 0 5"/>
  </components></object>
 </resources>
 <build><item objectid="1"/><item objectid="2" transform="2 0 0 0 2 0 0 0 2 1 0 0"/></build>
</model>"""


def test_3mf_objects_components_and_transforms(tmp_path):
    with zipfile.ZipFile(tmp_path / "m.3mf", "w") as z:
        z.writestr("3D/3dmodel.model", MODEL)
    seat, other = read_parts(tmp_path / "m.3mf")
    assert (seat.name, other.name) == ("seat", "object_2")
    np.testing.assert_array_equal(seat.vertices, TRI)
    # component moved up by 5, then the item scaled by 2 and moved by 1 in x
    np.testing.assert_array_equal(other.vertices, [[1, 0, 10], [3, 0, 10], [1, 2, 10]])


def test_folder_of_part_files(tmp_path):
    folder = tmp_path / "chair"
    folder.mkdir()
    (folder / "seat.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (folder / "legs.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\no front\nf 1 2 3\no back\nf 3 2 1\n")
    (folder / "notes.txt").write_text("not a mesh")
    parts = read_parts(folder)
    assert [(p.name, p.groups) for p in parts] == [
        ("legs/front", ("legs",)),
        ("legs/back", ("legs",)),
        ("seat", ("seat",)),
    ]
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(DrawingProblem) as err:
        read_parts(empty)
    assert err.value.message == "folder empty/ holds no 3D file (.gltf, .glb, .obj, .stl, .ply, .3mf)"
