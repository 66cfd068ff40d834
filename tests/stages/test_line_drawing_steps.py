"""The steps of the tactile line drawing on small exact inputs: skeletons, the master and part
cameras, sections and their flattening, contacts and cycles, up-vector alignment, compositing,
silhouettes, outlines and gaps, the page fit."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
import trimesh

from tactilemake.stages.compositing import PartView, compose, depth_order
from tactilemake.stages.cross_sections import flatten_rotation, flattened_section, section_lines
from tactilemake.stages.master_camera import master_camera
from tactilemake.stages.mesh_samples import sample_surface
from tactilemake.stages.page_layout import fit_page
from tactilemake.stages.part_cameras import part_camera
from tactilemake.stages.part_contacts import find_contacts
from tactilemake.stages.part_outlines import outlines_and_gaps, smallest_gap, smallest_spacing
from tactilemake.stages.silhouette import silhouette
from tactilemake.stages.skeleton import extract_skeleton, principal_axes
from tactilemake.stages.up_alignment import align_up, rotation_for


def box(size, at=(0.0, 0.0, 0.0)):
    m = trimesh.creation.box(extents=size)
    return np.asarray(m.vertices) + np.asarray(at), np.asarray(m.faces)


def skeleton_of(v, f):
    _, var, axes = principal_axes(v, f)
    return extract_skeleton(sample_surface(v, f, 3000), axes=axes, variances=var)


def test_principal_axes_of_a_box_are_exact():
    c, var, axes = principal_axes(*box((40.0, 10.0, 4.0), at=(1.0, 2.0, 3.0)))
    assert np.allclose(c, [1, 2, 3])
    assert np.allclose(np.abs(axes), np.eye(3), atol=1e-12)
    assert var[0] > var[1] > var[2]


def test_skeleton_of_a_bar_is_its_axis_end_to_end():
    sk = skeleton_of(*box((100.0, 8.0, 6.0)))
    assert sk.kind == "principal-axis"
    assert np.allclose(np.abs(sk.direction), [1, 0, 0], atol=1e-9)
    assert sk.length_mm == pytest.approx(100.0, abs=1.0)


def test_skeleton_of_a_bent_tube_follows_the_bend():
    m = trimesh.creation.torus(major_radius=30.0, minor_radius=4.0, major_sections=64, minor_sections=16)
    v = np.asarray(m.vertices)
    keep = np.all(v[m.faces][:, :, 1] >= 0, axis=1)  # the half with y >= 0: a C
    sk = skeleton_of(v, np.asarray(m.faces)[keep])
    assert sk.kind == "principal-curve"
    radius = np.hypot(sk.points[:, 0], sk.points[:, 1])
    assert np.median(np.abs(radius - 30.0)) < 2.0  # on the tube's centre line, not across the C


def test_skeleton_of_a_disc_is_its_axis_of_revolution():
    m = trimesh.creation.cylinder(radius=40.0, height=6.0, sections=96)
    sk = skeleton_of(np.asarray(m.vertices), np.asarray(m.faces))
    assert sk.kind == "axis"
    assert np.allclose(np.abs(sk.direction), [0, 0, 1], atol=1e-9)
    assert sk.length_mm == pytest.approx(6.0, abs=0.2)


def test_part_camera_views_a_leg_from_the_master_side_and_a_plate_from_above():
    d_m, r_m = np.array([0.0, 1.0, 0.0]), np.array([1.0, 0.0, 0.0])
    leg = trimesh.creation.cylinder(radius=3.0, height=80.0, sections=32)
    lv, lf = np.asarray(leg.vertices), np.asarray(leg.faces)
    cam = part_camera("leg", sample_surface(lv, lf, 2000), lv, lf, master_direction=d_m, master_right=r_m)
    assert np.allclose(cam.direction, d_m, atol=1e-9)  # the skeleton (z) rejected; a tie: the master's view
    pv, pf = box((60.0, 40.0, 3.0))
    cam = part_camera("seat", sample_surface(pv, pf, 2000), pv, pf, master_direction=d_m, master_right=r_m)
    assert np.allclose(cam.direction, [0, 0, -1])  # the largest face, seen from above
    assert np.allclose(cam.up, d_m)  # far side up


def test_flatten_rotation_turns_the_normal_towards_the_camera():
    d = np.array([0.0, 1.0, 0.0])
    for n in ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.3, -0.8, 0.5]):
        rot = flatten_rotation(np.array(n), d)
        n = np.array(n) / np.linalg.norm(n)
        n = n if n @ -d >= 0 else -n
        assert np.allclose(rot @ n, -d)
        assert np.linalg.det(rot) == pytest.approx(1.0)
    assert np.allclose(flatten_rotation(-d, d), np.eye(3))


def test_flattened_section_of_a_bar_is_its_true_cross_section():
    v, f = box((100.0, 8.0, 6.0))
    d = np.array([0.0, 1.0, 0.0])  # seen from the front, the section across x turned to face it

    def project(p):
        return np.asarray(p)[:, [0, 2]]

    sec = flattened_section(v, f, np.array([20.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]), d, project)
    assert sec.area == pytest.approx(48.0)
    x0, z0, x1, z1 = sec.bounds
    assert (x1 - x0, z1 - z0) == pytest.approx((8.0, 6.0))  # 8 deep turned into the view plane
    assert sec.centroid.x == pytest.approx(20.0)


def test_section_lines_keep_the_gap_from_the_sections_in_front():
    fills = [shapely.Point(0, 5.0 * k).buffer(6.0, quad_segs=32) for k in range(4)]
    lines = section_lines(fills, gap_mm=2.5, line_mm=0.5)
    assert lines[-1].length == pytest.approx(fills[-1].exterior.length)  # the front one whole
    for k in range(3):
        assert 0 < lines[k].length < fills[k].exterior.length
        for j in range(k + 1, 4):
            assert lines[k].distance(lines[j]) >= 3.0 - 1e-6
    assert smallest_spacing(lines, line_mm=0.5, reach_mm=10.0) >= 2.5 - 1e-6


def test_contacts_break_a_cycle_at_its_weakest_and_bridge_a_loose_part():
    parts = [
        box((10, 10, 10), (0, 0, 0)),
        box((10, 10, 10), (10, 0, 0)),  # shares a 10 x 10 face with 0
        box((20, 10, 4), (5, 0, 7)),  # lies on 0 and 1
        box((4, 4, 4), (40, 0, 0)),  # touches nothing, 23 mm from part 1
    ]
    samples = [sample_surface(v, f, 4000) for v, f in parts]
    areas = [float(trimesh.Trimesh(v, f).area) / 4000 for v, f in parts]
    contacts = find_contacts(samples, areas, contact_mm=0.5)
    pairs = {(c.a, c.b): c for c in contacts}
    assert set(pairs) == {(0, 1), (0, 2), (1, 2), (1, 3)}
    assert pairs[(1, 3)].near and pairs[(1, 3)].gap_mm == pytest.approx(23.0, abs=0.5)
    dropped = [k for k, c in pairs.items() if not c.in_tree]
    assert len(dropped) == 1
    assert pairs[dropped[0]].area_mm2 == min(pairs[k].area_mm2 for k in [(0, 1), (0, 2), (1, 2)])
    assert np.allclose(pairs[(0, 1)].point, [5, 0, 0], atol=0.3)


def test_rotation_matches_the_master_offset():
    right, up = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    master_right = np.array([math.cos(math.radians(40)), math.sin(math.radians(40)), 0.0])
    v = np.array([10.0, 0.0, 0.0])
    t = rotation_for(v, right, up, master_right)
    assert t == pytest.approx(-math.radians(40))  # of +-40, the first on a tie
    x_new = math.cos(t) * right + math.sin(t) * up
    assert v @ x_new == pytest.approx(v @ master_right)
    frame = align_up(np.array([0.0, 1.0, 0.0]), up, np.zeros(3), [v, -v], master_right)
    assert frame.angle_deg == pytest.approx(-40.0)
    assert frame.right @ frame.up == pytest.approx(0.0)


def test_compose_makes_connection_points_coincide():
    a = PartView(np.array([1.0, 0, 0]), np.array([0, 0, 1.0]), np.zeros(3), np.zeros(2))
    b = PartView(np.array([0, 1.0, 0]), np.array([0, 0, 1.0]), np.array([5.0, 5.0, 5.0]), np.zeros(2))
    p = np.array([2.0, 3.0, 4.0])
    out = compose([a, b], [(0, 1, p)], root=0)
    assert np.allclose(out[0].project(p), out[1].project(p))
    assert np.allclose(out[0].offset, 0)
    assert depth_order(
        [box((1, 1, 1), (0, 5, 0))[0], box((1, 1, 1), (0, 9, 0))[0]], np.array([0, 1.0, 0])
    ) == [1, 0]


def test_silhouette_is_exact_and_keeps_holes():
    v, f = box((4.0, 2.0, 1.0))
    assert silhouette(v[:, :2], f).area == pytest.approx(8.0)
    m = trimesh.creation.torus(major_radius=10.0, minor_radius=3.0, major_sections=48, minor_sections=12)
    sil = silhouette(np.asarray(m.vertices)[:, :2], np.asarray(m.faces))
    assert sil.geom_type == "Polygon" and len(sil.interiors) == 1
    union = shapely.union_all(shapely.polygons(np.asarray(m.vertices)[:, :2][np.asarray(m.faces)]))
    assert sil.symmetric_difference(union).area < 1e-4 * sil.length  # corners on a 1e-4 grid


def test_front_part_keeps_its_outline_and_the_gap_holds():
    back, front = shapely.box(0, 0, 40, 40), shapely.box(30, 10, 60, 30)
    ink = outlines_and_gaps([back, front], [[], []], [0, 1], outline_mm=1.0, gap_mm=3.0, line_mm=0.5)
    assert ink[1].visible_fraction == 1.0
    # The back square loses its right side's middle: 20 mm plus 3.5 mm either side of it.
    assert ink[0].visible_fraction == pytest.approx((160 - 20 - 2 * 3.5) / 160, abs=0.01)
    gap = smallest_gap([ink[0].outline, ink[1].outline], reach_mm=10)
    assert 3.0 <= gap < 3.05


def test_fit_page_takes_the_larger_orientation():
    fit = fit_page((0.0, 0.0, 100.0, 50.0), page="a4", margin_mm=10.0)
    assert fit.page_mm == (297.0, 210.0)
    assert fit.scale == pytest.approx(2.77)
    corners = fit.place(np.array([[0.0, 0.0], [100.0, 50.0]]))
    assert np.allclose(corners, [[10.0, 174.25], [287.0, 35.75]])
    assert fit_page((0, 0, 10, 10), page="braille", margin_mm=0).scale == pytest.approx(27.94)
    with pytest.raises(ValueError, match="unknown page 'a5' \\(known: a4, letter, braille\\)"):
        fit_page((0, 0, 1, 1), page="a5", margin_mm=0)


def test_master_camera_faces_a_plate_front_on():
    v, f = box((100.0, 2.0, 50.0))
    cam = master_camera(v, f)
    assert abs(cam.azimuth_deg) < 1.0
    assert np.allclose(cam.up, [0, 0, 1])
    # zbuffer.silhouette_length counts sample edges times pi / 4 (the mean over all directions):
    # the 100 x 50 outline, axis-aligned here, measures 300 * pi / 4.
    assert cam.silhouette_mm == pytest.approx(300.0 * math.pi / 4, rel=0.02)
