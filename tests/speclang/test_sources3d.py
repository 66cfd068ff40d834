"""Mesh and CAD sources in a spec: every mistake is one line naming the file, line and field."""

import json
from pathlib import Path

import numpy as np
import pytest

CAD = """\
title: Stool
source:
  cad:
    seat:
      cylinder: {radius_mm: 150, height_mm: 30}
      at_mm: [0, 0, 435]
    leg:
      box: {size_mm: [30, 30, 420]}
      at_mm: [100, 0, 210]
      union: [foot]
    foot:
      sphere: {radius_mm: 20}
      tool: true
outputs:
  - kind: bas-relief
"""

CAD_ERRORS = [
    ("unknown-key", "      at_mm: [0, 0, 435]", "      at_m: [0, 0, 435]",
     "specs/s.yaml:6: source.cad.seat.at_m: unknown key 'at_m'; did you mean 'at_mm'? (allowed: at_mm, box, "
     "cone, cylinder, extrude, fillet_mm, label, loft, revolve, rotate_deg, sphere, subtract, tool, torus, "
     "union)"),
    ("unknown-part", "union: [foot]", "union: [fot]",
     "specs/s.yaml:10: source.cad.leg.union[0]: unknown part 'fot' (parts: seat, leg, foot)"),
    ("two-shapes", "      at_mm: [0, 0, 435]", "      sphere: {radius_mm: 3}",
     "specs/s.yaml:4: source.cad.seat: part 'seat' has 2 shapes (cylinder, sphere); give one per part"),
    ("no-shape", "      sphere: {radius_mm: 20}\n", "",
     "specs/s.yaml:11: source.cad.foot: part 'foot' has no shape; give one of box, cylinder, cone, sphere, "
     "torus, extrude, revolve, loft, or a union of other parts"),
    ("loop", "      tool: true", "      tool: true\n      subtract: [leg]",
     "specs/s.yaml:7: source.cad.leg: parts need each other in a loop: leg -> foot -> leg"),
    ("negative-radius", "radius_mm: 150", "radius_mm: -150",
     "specs/s.yaml:5: source.cad.seat.cylinder.radius_mm: must be greater than 0, got -150.0"),
    ("thin-torus", "      sphere: {radius_mm: 20}", "      torus: {major_radius_mm: 5, minor_radius_mm: 6}",
     "specs/s.yaml:12: source.cad.foot.torus: minor_radius_mm 6 must be less than major_radius_mm 5 "
     "(the ring would have no hole)"),
    ("crossing-polygon", "      sphere: {radius_mm: 20}",
     "      extrude: {polygon_mm: [[0, 0], [10, 10], [10, 0], [0, 10]], height_mm: 5}",
     "specs/s.yaml:12: source.cad.foot.extrude.polygon_mm: edge 0-1 crosses edge 2-3; "
     "an outline must not cross itself"),
    ("profile-left-of-axis", "      sphere: {radius_mm: 20}",
     "      revolve: {profile_mm: [[-1, 0], [5, 0], [5, 5]]}",
     "specs/s.yaml:12: source.cad.foot.revolve: profile_mm corner 0 has r = -1 < 0; "
     "the profile must lie at r >= 0 (the axis is r = 0)"),
    ("loft-going-down", "      sphere: {radius_mm: 20}",
     "      loft: {sections: [{z_mm: 5, circle_mm: 3}, {z_mm: 0, rect_mm: [2, 2]}]}",
     "specs/s.yaml:12: source.cad.foot.loft: section 1 is at z_mm 0, not above section 0 at 5"),
    ("placed-union", "      union: [foot]",
     "      union: [foot]\n    both:\n      union: [seat, leg]\n      at_mm: [1, 0, 0]",
     "specs/s.yaml:11: source.cad.both: part 'both' has no shape of its own to place; "
     "place the parts it joins"),
]  # fmt: skip


def write(root: Path, text: str, name: str = "s") -> None:
    (root / "specs").mkdir(parents=True, exist_ok=True)
    (root / "specs" / f"{name}.yaml").write_text(text, encoding="utf-8")


@pytest.mark.parametrize(
    ("old", "new", "message"), [e[1:] for e in CAD_ERRORS], ids=[e[0] for e in CAD_ERRORS]
)
def test_cad_spec_errors(cli, tmp_path, old, new, message):
    assert CAD.count(old) == 1
    write(tmp_path, CAD.replace(old, new))
    result = cli("-C", str(tmp_path), "validate")
    assert (result.code, result.err) == (1, message + "\n")


@pytest.mark.slow  # imports build123d
def test_validate_builds_the_scene_and_reports_what_the_kernel_refuses(cli, tmp_path):
    write(tmp_path, CAD.replace("      at_mm: [0, 0, 435]", "      at_mm: [0, 0, 435]\n      fillet_mm: 40"))
    result = cli("-C", str(tmp_path), "validate")
    assert (result.code, result.err) == (
        1,
        "specs/s.yaml:3: source.cad: part 'seat': fillet_mm 40 is too large for its edges; "
        "give a smaller radius\n",
    )


def gltf(root: Path) -> None:
    """specs/chair.gltf: two named parts (seat, back) under a node 'chair', and a 'label'."""
    tri = (
        np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32).tobytes()
        + np.array([0, 1, 2], np.uint16).tobytes()
    )
    import base64

    doc = {
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0, 3]}],
        "nodes": [
            {"name": "chair", "children": [1, 2]},
            {"name": "seat", "mesh": 0},
            {"name": "back", "mesh": 0, "translation": [0, 1, 0]},
            {"name": "label", "mesh": 0, "translation": [0, 0, 1]},
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"},
        ],
        "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
        "buffers": [{"byteLength": 42, "uri": "data:;base64," + base64.b64encode(tri).decode()}],
    }
    (root / "specs").mkdir(parents=True, exist_ok=True)
    (root / "specs" / "chair.gltf").write_text(json.dumps(doc))


MESH = """\
title: Chair
source:
  mesh: chair.gltf
  size_mm: 100
  parts:
    frame: [chair]
    drop: [label]
outputs:
  - kind: bas-relief
"""

MESH_ERRORS = [
    ("missing-file", "mesh: chair.gltf", "mesh: sofa.gltf",
     "specs/s.yaml:3: source.mesh: file or folder not found: specs/sofa.gltf"),
    ("wrong-suffix", "mesh: chair.gltf", "mesh: s.yaml",
     "specs/s.yaml:3: source.mesh: specs/s.yaml is a .yaml; expected one of: .gltf, .glb, .obj, .stl, .ply, "
     ".3mf or a folder"),
    ("unknown-units", "  size_mm: 100", "  units: furlong",
     "specs/s.yaml:4: source.units: input should be 'mm', 'cm', 'm', 'in' or 'ft' (got 'furlong')"),
    ("bad-up", "  size_mm: 100", "  up: w",
     "specs/s.yaml:4: source.up: input should be 'x', 'y', 'z', '-x', '-y' or '-z' (got 'w')"),
    ("claimed-twice", "    drop: [label]", "    drop: [label, chair]",
     "specs/s.yaml:7: source.parts.drop[1]: 'chair' is listed under 'frame' already; "
     "a part goes to one place"),
    # Read from the file: validate reads it.
    ("part-not-in-file", "frame: [chair]", "frame: [chiar]",
     "specs/s.yaml:3: source.mesh: parts.frame: chair.gltf has no part 'chiar' (parts: seat, back, label; "
     "groups: chair)"),
]  # fmt: skip


@pytest.mark.parametrize(
    ("old", "new", "message"), [e[1:] for e in MESH_ERRORS], ids=[e[0] for e in MESH_ERRORS]
)
def test_mesh_spec_errors(cli, tmp_path, old, new, message):
    gltf(tmp_path)
    assert MESH.count(old) == 1
    write(tmp_path, MESH.replace(old, new))
    result = cli("-C", str(tmp_path), "validate")
    assert (result.code, result.err) == (1, message + "\n")


def test_stl_without_units_or_size(cli, tmp_path):
    (tmp_path / "specs").mkdir()
    (tmp_path / "specs" / "t.stl").write_bytes(b"solid t\nendsolid t\n")
    write(tmp_path, "title: T\nsource:\n  mesh: t.stl\noutputs:\n  - kind: bas-relief\n")
    result = cli("-C", str(tmp_path), "validate")
    assert (result.code, result.err) == (
        1,
        "specs/s.yaml:3: source.mesh: t.stl does not say its units; give source.units (mm, cm, m, in, ft) "
        "or source.size_mm\n",
    )


def test_non_finite_vertices_and_no_geometry(cli, tmp_path):
    (tmp_path / "specs").mkdir()
    (tmp_path / "specs" / "t.obj").write_text("v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n")
    (tmp_path / "specs" / "e.obj").write_text("v 0 0 0\n")
    write(tmp_path, "title: T\nsource:\n  mesh: t.obj\n  units: mm\noutputs:\n  - kind: bas-relief\n")
    result = cli("-C", str(tmp_path), "validate")
    assert (result.code, result.err) == (
        1,
        "specs/s.yaml:3: source.mesh: t.obj: part 't' has 1 vertices that are not finite numbers (NaN or "
        "infinity); repair or re-export the file\n",
    )
    write(tmp_path, "title: T\nsource:\n  mesh: e.obj\n  units: mm\noutputs:\n  - kind: bas-relief\n")
    result = cli("-C", str(tmp_path), "validate")
    assert (result.code, result.err) == (1, "specs/s.yaml:3: source.mesh: e.obj holds no mesh\n")
