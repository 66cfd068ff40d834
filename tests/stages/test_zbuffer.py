"""The z-buffer and orthographic views: exact on planes, on analytic boxes and spheres to the
tessellation's own error, and the automatic view choosing the side with the longest silhouette."""

import numpy as np
import pytest

from tactilemake.stages.zbuffer import (
    best_view,
    camera,
    rasterise,
    render,
    ring_direction,
    silhouette_length,
)


def box_mesh(lo, hi):
    """A closed box from corner ``lo`` to ``hi`` (12 triangles, outward)."""
    import trimesh

    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    box = trimesh.creation.box(extents=hi - lo)
    box.apply_translation((lo + hi) / 2)
    return np.asarray(box.vertices), np.asarray(box.faces)


def test_two_triangles_of_a_plane_give_the_plane_exactly():
    # z = 1 + 0.5 col + 0.25 row over the square [1, 4] x [1, 3] (col, row).
    corners = [(1, 1), (4, 1), (4, 3), (1, 3)]
    pts = [(c, r, 1 + 0.5 * c + 0.25 * r) for c, r in corners]
    tri = np.array([[pts[0], pts[1], pts[2]], [pts[0], pts[2], pts[3]]], float)
    height, face = rasterise(tri, (5, 6))
    expected = np.full((5, 6), -np.inf)
    rr, cc = np.mgrid[1:4, 1:5]
    expected[1:4, 1:5] = 1 + 0.5 * cc + 0.25 * rr
    np.testing.assert_allclose(height, expected, rtol=0, atol=1e-12)
    # The diagonal from (1, 1) to (4, 3) passes through no sample but its ends: every sample
    # strictly above it is the second triangle's, below it the first's; ties take the larger index.
    assert face.tolist() == [
        [-1, -1, -1, -1, -1, -1],
        [-1, 1, 0, 0, 0, -1],
        [-1, 1, 1, 0, 0, -1],
        [-1, 1, 1, 1, 1, -1],
        [-1, -1, -1, -1, -1, -1],
    ]


def test_the_nearer_of_two_overlapping_triangles_wins():
    far = [[0, 0, 1.0], [4, 0, 1.0], [0, 4, 1.0]]
    near = [[0, 0, 2.0], [4, 0, 2.0], [0, 4, 2.0]]
    for order in ([far, near], [near, far]):
        height, face = rasterise(np.array(order, float), (5, 5))
        assert height[0, 0] == 2.0 and height[2, 2] == 2.0 and height[3, 3] == -np.inf
        assert face[1, 1] == [t[0][2] for t in order].index(2.0)


def test_edge_on_and_outside_triangles_cover_nothing():
    tri = np.array([[[0, 0, 1], [2, 2, 1], [4, 4, 1]], [[-9, -9, 1], [-5, -9, 1], [-9, -5, 1]]], float)
    height, face = rasterise(tri, (5, 5))
    assert np.isneginf(height).all() and (face == -1).all()


def brute_force(tri, shape):
    """Every sample against every triangle: the largest plane height where the sample lies inside."""
    rows, cols = shape
    rr, cc = np.mgrid[0:rows, 0:cols].astype(float)
    best = np.full(shape, -np.inf)
    for (x0, y0, z0), (x1, y1, z1), (x2, y2, z2) in tri:
        det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
        if abs(det) < 1e-12:
            continue
        l1 = ((cc - x0) * (y2 - y0) - (rr - y0) * (x2 - x0)) / det
        l2 = ((x1 - x0) * (rr - y0) - (y1 - y0) * (cc - x0)) / det
        inside = (l1 >= -1e-9) & (l2 >= -1e-9) & (l1 + l2 <= 1 + 1e-9)
        z = z0 + l1 * (z1 - z0) + l2 * (z2 - z0)
        best = np.where(inside, np.maximum(best, z), best)
    return best


def test_scan_lines_agree_with_testing_every_sample():
    rng = np.random.default_rng(7)
    tri = rng.uniform(-5, 45, size=(60, 3, 3))
    # Long slivers across the whole grid, as a bottom fan or a far ground plane makes them.
    sliver = np.array(
        [[[0.2, 0.3, 1], [39.7, 20.1, 2], [39.9, 21.0, 3]], [[20, -3, 5], [20.4, 44, 5], [20.5, 44, 6]]]
    )
    tri = np.concatenate([tri, sliver])
    height, _ = rasterise(tri, (40, 40))
    np.testing.assert_allclose(height, brute_force(tri, (40, 40)), rtol=0, atol=1e-9)


def test_chunks_give_the_same_picture(monkeypatch):
    from tactilemake.stages import zbuffer

    rng = np.random.default_rng(4)
    tri = rng.uniform(0, 60, size=(300, 3, 3))
    whole = rasterise(tri, (64, 64))
    monkeypatch.setattr(zbuffer, "CHUNK", 1000)
    chunked = rasterise(tri, (64, 64))
    np.testing.assert_array_equal(whole[0], chunked[0])
    np.testing.assert_array_equal(whole[1], chunked[1])


@pytest.mark.parametrize(
    ("direction", "right", "up"),
    [
        ((0, 1, 0), (1, 0, 0), (0, 0, 1)),  # front: +x to the right, z up
        ((1, 0, 0), (0, -1, 0), (0, 0, 1)),  # from the object's left: its front (-y) to the right
        ((0, 0, -1), (1, 0, 0), (0, 1, 0)),  # top: the far side (+y) at the top of the picture
    ],
)
def test_camera_frames(direction, right, up):
    r, u, f = camera(np.array(direction, float))
    np.testing.assert_allclose(r, right, atol=1e-12)
    np.testing.assert_allclose(u, up, atol=1e-12)
    np.testing.assert_allclose(f, direction, atol=1e-12)


def test_box_at_known_distances_is_exact():
    # A box 20 x 30 x 10 mm seen from the front (looking along +y), behind a thin plate 4 mm in
    # front of it that covers its left half: heights are distances from the farthest point.
    bv, bf = box_mesh((0, 0, 0), (20, 10, 30))
    pv, pf = box_mesh((0, -6, 0), (10, -4, 30))
    v = np.concatenate([bv, pv])
    f = np.concatenate([bf, pf + len(bv)])
    view = render(v, f, np.array([0.0, 1.0, 0.0]), pixel_mm=0.5, margin_mm=1.0)
    h = view.height_mm
    assert view.origin_mm == (-1.0, -1.0)
    assert h.shape == (65, 45)  # (30 + 2) / 0.5 + 1 rows, (20 + 2) / 0.5 + 1 columns
    x = -1 + np.arange(45) * 0.5
    y = -1 + (64 - np.arange(65)) * 0.5
    inside_x, inside_y = (x >= 0) & (x <= 20), (y >= 0) & (y <= 30)
    cover = inside_y[:, None] & inside_x[None, :]
    assert (np.isfinite(h) == cover).all()
    plate = inside_y[:, None] & ((x >= 0) & (x <= 10))[None, :]
    # Farthest point y = 10; the plate's face at y = -6 is 16 mm nearer, the box's face 10 mm.
    assert (h[plate] == 16.0).all()
    assert (h[cover & ~plate] == 10.0).all()


def test_sphere_within_its_tessellation_error():
    import trimesh

    radius = 40.0
    sphere = trimesh.creation.icosphere(subdivisions=5, radius=radius)
    v, f = np.asarray(sphere.vertices), np.asarray(sphere.faces)
    # The farthest a triangle lies inside the sphere: at its centroid.
    centroid = np.linalg.norm(v[f].mean(axis=1), axis=1)
    sag = radius - centroid.min()
    view = render(v, f, np.array([0.0, 0.0, -1.0]), pixel_mm=0.25, margin_mm=2.0)
    rows, cols = view.height_mm.shape
    x = view.origin_mm[0] + np.arange(cols) * 0.25
    y = view.origin_mm[1] + (rows - 1 - np.arange(rows)) * 0.25
    r2 = x[None, :] ** 2 + y[:, None] ** 2
    # Heights count from the farthest point, the lowest vertex (z = -40 on the icosphere).
    exact = np.sqrt(np.maximum(radius**2 - r2, 0)) - v[:, 2].min()
    inner = r2 < (radius - 2) ** 2  # away from the rim, where a sample may fall off the polygon
    err = np.abs(view.height_mm[inner] - exact[inner])
    # A triangle lies at most ``sag`` inside the sphere along the normal; seen along z that is
    # sag / cos(slope), with cos(slope) = sqrt(R^2 - r^2) / R.
    bound = sag * radius / np.sqrt(radius**2 - r2[inner])
    assert (err <= bound + 1e-9).all()
    assert err.max() > 0.5 * bound.max()  # and the bound is tight, not loose
    assert sag < 0.08  # the test means something: the icosphere is within 0.08 mm
    outside = r2 > radius**2 + 1e-9
    assert np.isneginf(view.height_mm[outside]).all()


@pytest.mark.parametrize("direction", [(0, 1, 0), (0.3, -0.5, -0.8)])
def test_culling_back_faces_of_closed_meshes_changes_no_height(direction):
    import trimesh

    mesh = trimesh.creation.annulus(r_min=10, r_max=25, height=15, sections=48)  # closed, not convex
    v, f = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    d = np.array(direction, float)
    plain = render(v, f, d, pixel_mm=0.5, margin_mm=1)
    culled = render(v, f, d, pixel_mm=0.5, margin_mm=1, cull=np.ones(len(f), bool))
    np.testing.assert_array_equal(plain.height_mm, culled.height_mm)
    # Every face seen is one turned towards the camera.
    seen = np.unique(culled.face[culled.face >= 0])
    t = v[f[seen]]
    assert (np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]) @ (d / np.linalg.norm(d)) <= 0).all()


def test_oversized_view_is_refused_with_the_size():
    from tactilemake.core.errors import DrawingProblem

    v, f = box_mesh((0, 0, 0), (1000, 10, 1000))
    with pytest.raises(DrawingProblem) as err:
        render(v, f, np.array([0.0, 1.0, 0.0]), pixel_mm=0.1, margin_mm=0, max_samples=1_000_000)
    assert err.value.message == (
        "the view is 1000 x 1000 mm, 10001 x 10001 samples at 0.1 mm, more than 1,000,000; "
        "raise pixel_mm or make the object smaller"
    )


def test_silhouette_of_a_disc_is_its_circumference():
    n = 801
    yy, xx = np.mgrid[0:n, 0:n] - n // 2
    height = np.where(xx**2 + yy**2 <= 300**2, 1.0, -np.inf)
    assert silhouette_length(height, 0.1, jump_mm=1.0) == pytest.approx(2 * np.pi * 30.0, rel=0.03)


def test_silhouette_counts_inner_occluding_contours():
    height = np.full((10, 10), -np.inf)
    height[2:8, 2:8] = 1.0
    outer = silhouette_length(height, 1.0, jump_mm=0.5)
    height[2:8, 5:8] = 3.0  # a step of 2 along one line of 6 samples
    assert silhouette_length(height, 1.0, jump_mm=0.5) == pytest.approx(outer + 6 * np.pi / 4)


@pytest.mark.parametrize(("size", "best"), [((100, 10, 10), 0.0), ((10, 100, 10), 90.0)])
def test_best_view_sees_the_long_side(size, best):
    v, f = box_mesh((0, 0, 0), size)
    azimuth, tried = best_view(v, f, elevation_deg=0, step_deg=15)
    assert azimuth == best
    assert len(tried) == 24 and tried[0][0] == 0.0 and tried[-1][0] == 345.0


def test_ring_directions():
    np.testing.assert_allclose(ring_direction(0, 0), [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(ring_direction(90, 0), [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(ring_direction(0, 30), [0, np.cos(np.pi / 6), -0.5], atol=1e-12)
