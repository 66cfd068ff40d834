"""STL and 3MF writers: they read back as the same closed solid, in mm, byte-identical per build."""

import io
import json
import zipfile

import numpy as np
import pytest

from tactilemake.core.surface import ReliefSurface
from tactilemake.io.mesh import stl_bytes, threemf_bytes
from tactilemake.io.verify import check_file
from tactilemake.stages.relief_mesh import check_solid, mesh_surface
from tactilemake.tasks import mesh, shade
from tactilemake.tasks.base import Job, TaskContext

META = {"title": "Still life <1>", "artist": "A & B", "spec": "still", "inputs-sha256": "ab" * 32}


def solid():
    r, c = np.mgrid[0:40, 0:60]
    z = (4 + np.hypot(r - 20, c - 30) < 12).astype(np.float32) * 2 + 4 + 0.01 * c
    return mesh_surface(z.astype(np.float32), 0.5, 0.05)[:2]


def test_stl_reads_back_watertight_with_the_same_volume():
    import trimesh

    v, f = solid()
    data = stl_bytes(v, f, META)
    check_file("relief.stl", data)
    assert data[:80].startswith(b"tactilemake mm still abababab")
    back = trimesh.load(io.BytesIO(data), file_type="stl")
    assert back.is_watertight and back.is_winding_consistent
    assert back.volume == pytest.approx(check_solid(v, f), rel=1e-5)
    assert stl_bytes(v, f, META) == data


def test_3mf_reads_back_in_millimetres_with_metadata():
    import trimesh

    v, f = solid()
    data = threemf_bytes(v, f, META, name="still")
    check_file("relief.3mf", data)
    model = zipfile.ZipFile(io.BytesIO(data)).read("3D/3dmodel.model").decode()
    assert 'unit="millimeter"' in model
    assert '<metadata name="Title">Still life &lt;1&gt;</metadata>' in model
    assert '<metadata name="Designer">A &amp; B</metadata>' in model
    back = trimesh.load(io.BytesIO(data), file_type="3mf").to_geometry()
    assert back.is_watertight
    assert back.volume == pytest.approx(check_solid(v, f), rel=1e-4)
    assert threemf_bytes(v, f, META, name="still") == data


@pytest.mark.parametrize(
    ("name", "damage", "message"),
    [
        ("a.stl", lambda d: d[:-1], "triangles announced"),
        ("a.stl", lambda d: d[: 84 + 4] + np.float32(np.nan).tobytes() + d[92:], "non-finite"),
        ("a.3mf", lambda d: d[: len(d) // 2], "not a 3MF package"),
    ],
)
def test_damaged_files_are_refused(name, damage, message):
    v, f = solid()
    data = stl_bytes(v, f, META) if name.endswith("stl") else threemf_bytes(v, f, META)
    with pytest.raises(ValueError, match=message):
        check_file(name, damage(data))


def test_3mf_with_broken_xml_is_refused():
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w") as z:
        z.writestr(
            "3D/3dmodel.model", "<model xmlns='http://schemas.microsoft.com/3dmanufacturing/core/2015/02'><a>"
        )
    with pytest.raises(ValueError, match="not well-formed XML"):
        check_file("a.3mf", out.getvalue())


def context(tmp_path, module, **params):
    job = Job(
        f"t:{module.NAME}",
        module.NAME,
        "t",
        "specs/t.yaml",
        {},
        module.Params(**params),
        {"name": "t", "title": "T", "artist": None, "year": None},
        (),
        (),
        str(tmp_path),
        "k",
    )
    return TaskContext(job, "key")


def surface():
    r, c = np.mgrid[0:81, 0:101]
    z = 5 + 3 * np.exp(-((r - 40) ** 2 + (c - 50) ** 2) / 300.0)
    return ReliefSurface(z.astype(np.float32), 0.2, 5.0)


def test_mesh_stage_writes_both_files_and_its_figures(tmp_path):
    import trimesh

    ctx = context(tmp_path, mesh)
    mesh.run(ctx, ctx.job.params, surface())
    assert sorted(ctx.written) == ["mesh.json", "relief.3mf", "relief.stl"]
    report = json.loads((tmp_path / "mesh.json").read_text())
    assert report["size_mm"] == [20.0, 16.0, 8.0]
    assert report["grid_triangles"] == 2 * 80 * 100
    assert report["max_error_mm"] <= 0.05
    back = trimesh.load(tmp_path / "relief.stl")
    assert back.is_watertight
    assert back.volume == pytest.approx(report["volume_mm3"], abs=0.1)
    # 20 x 16 mm of 5 mm base plus the bump's integral
    bump = float(np.trapezoid(np.trapezoid(surface().z_mm - 5.0, dx=0.2), dx=0.2))
    assert report["volume_mm3"] == pytest.approx(20 * 16 * 5 + bump, rel=2e-3)


def test_mesh_stage_writes_only_the_format_asked(tmp_path):
    ctx = context(tmp_path, mesh)
    ctx.job = Job(**{**ctx.job.__dict__, "format": "stl"})
    mesh.run(ctx, ctx.job.params, surface())
    assert sorted(ctx.written) == ["mesh.json", "relief.stl"]


def test_shade_lights_the_far_left_slope(tmp_path):
    from PIL import Image

    ctx = context(tmp_path, shade)
    shade.run(ctx, ctx.job.params, surface())
    image = np.asarray(Image.open(tmp_path / "shaded.png"))
    assert image.shape == (81, 101)
    # the bump's far-left flank faces the light, its near-right flank faces away; flat ground between
    flat = int(image[5, 5])
    assert image[35, 45] > flat > image[45, 55]
