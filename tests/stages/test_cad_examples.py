"""The shipped CAD examples (specs/chair, table, mug, lamp) built at their written size: every part
a closed manifold, its volume within 1% of the analytic one where there is one."""

from math import pi
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from tactilemake.speclang.sources import cad
from tactilemake.stages.meshes import signed_volume
from tactilemake.stages.relief_mesh import check_solid

SPECS = Path(__file__).resolve().parents[2] / "specs"
#: build123d takes 2 s (up to 8 s on a busy machine) to import, and the four scenes some seconds more.
pytestmark = pytest.mark.slow


def filleted_box(a, b, c, r):
    """A box with every edge rounded by r: the inner box grown by a ball (Steiner's formula)."""
    a, b, c = a - 2 * r, b - 2 * r, c - 2 * r
    return a * b * c + 2 * (a * b + b * c + c * a) * r + pi * r * r * (a + b + c) + 4 / 3 * pi * r**3


def frustum(r1, r2, h):
    return pi * h / 3 * (r1 * r1 + r1 * r2 + r2 * r2)


def revolved(profile):
    """Pappus: the profile's area times the path of its centroid."""
    n = len(profile)
    a = cx = 0.0
    for i in range(n):
        (x0, y0), (x1, y1) = profile[i], profile[(i + 1) % n]
        cross = x0 * y1 - x1 * y0
        a += cross
        cx += (x0 + x1) * cross
    return abs(2 * pi * cx / 6)  # 2 pi * (area * centroid r), area * cx = sum / 6


LEG = pi * 16**2 * 430
TAPER = frustum(18, 25, 720)
ANALYTIC = {
    "chair": {
        "seat": filleted_box(420, 400, 30, 4),
        **{f"leg_{s}": LEG for s in ("front_left", "front_right", "back_left", "back_right")},
        "rail_left": 20 * 320 * 25,
        "rail_right": 20 * 320 * 25,
    },
    "table": {
        "top": (800 * 500 - 4 * 60 * 60 / 2) * 30,
        **{f"leg_{s}": TAPER for s in ("front_left", "front_right", "back_left", "back_right")},
    },
    "mug": {"body": pi * (40**2 * 95 - 36**2 * 89)},
    "lamp": {
        "base": frustum(80, 55, 30),
        "pole": pi * 8**2 * 320,
        "bulb": 4 / 3 * pi * 28**3,
        "shade": revolved([(136, 300), (140, 300), (74, 420), (70, 420)]),
    },
}
PARTS = {
    "chair": ["seat", "back", "leg_front_left", "leg_front_right", "leg_back_left", "leg_back_right",
              "rail_left", "rail_right"],
    "table": ["top", "leg_front_left", "leg_front_right", "leg_back_left", "leg_back_right"],
    "mug": ["body", "handle"],
    "lamp": ["base", "pole", "bulb", "shade"],
}  # fmt: skip


@pytest.fixture(scope="module")
def built():
    from tactilemake.stages.cad import build_scene

    out = {}
    for name in PARTS:
        data = yaml.safe_load((SPECS / f"{name}.yaml").read_text(encoding="utf-8"))
        model = cad.Model.model_validate(data["source"])
        scene = cad.values(SimpleNamespace(source=model))["cad"]
        out[name] = build_scene(scene, tolerance_mm=0.05, angular_tolerance_deg=5.0)
    return out


@pytest.mark.parametrize("example", sorted(PARTS))
def test_parts_closed_manifold_and_volumes(built, example):
    parts = built[example]
    assert [p[0] for p in parts] == PARTS[example]
    for name, vertices, faces, closed in parts:
        assert closed, name
        volume = check_solid(vertices, faces)  # manifold3d accepts it
        assert signed_volume(vertices, faces) == pytest.approx(volume, rel=1e-5)
        if name in ANALYTIC[example]:
            assert volume == pytest.approx(ANALYTIC[example][name], rel=0.01), name


def test_the_mug_handle_is_cut_back_to_the_body(built):
    _body, (_, handle, _, _) = built["mug"]
    # The handle starts where the tool cylinder (r = 39) ends, inside the body's wall (r = 40).
    r = (handle[:, 0] ** 2 + handle[:, 1] ** 2) ** 0.5
    assert r.min() == pytest.approx(39.0, abs=0.06)
    assert handle[:, 0].max() == pytest.approx(46 + 28 + 6, abs=0.06)
