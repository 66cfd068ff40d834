"""The relief mesher: closed, consistently wound, within its vertical error, far below the full grid."""

import numpy as np
import pytest

from tactilemake.stages.relief_mesh import check_solid, close_top, grid_mesh, mesh_surface, surface_error


def terrain(rows=120, cols=160, ripple_mm=0.2):
    r, c = np.mgrid[0:rows, 0:cols]
    z = 5 + 2 * np.sin(c / 9.0) * np.cos(r / 13.0) + 1.5 * (c > cols // 2) + ripple_mm * np.sin(c / 2.0)
    return z.astype(np.float32)


def edges_of(faces):
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    return e


def test_every_directed_edge_once_and_its_reverse_once():
    _v, f, _ = mesh_surface(terrain(), 0.2, 0.05)
    directed = edges_of(f)
    as_set = {tuple(e) for e in directed.tolist()}
    assert len(as_set) == len(directed)  # no edge used twice in one direction
    assert all((b, a) in as_set for a, b in as_set)  # closed and consistently wound


def test_volume_equals_the_integral_under_the_surface():
    z = terrain()
    v, f, _ = mesh_surface(z, 0.2, 0.01)
    exact = grid_mesh(z, 0.2)
    # The grid solid's volume is the trapezoid integral of its triangles; the adaptive one is close.
    vol_grid = check_solid(*exact)
    assert vol_grid == pytest.approx(check_solid(v, f), rel=2e-4)
    # A flat slab is exact: 1 x 2 mm of 3 mm.
    flat = np.full((11, 6), 3.0, np.float32)
    sv, sf, err = mesh_surface(flat, 0.2, 0.05)
    assert err < 1e-6  # pydelatin computes in float32
    assert check_solid(sv, sf) == pytest.approx(1.0 * 2.0 * 3.0, rel=1e-6)
    assert len(sf) == 2 + 2 * 4 + 4  # two top triangles, two per wall, a fan of four below


def test_bounds_in_millimetres():
    z = terrain(50, 70)
    v, _, _ = mesh_surface(z, 0.25, 0.05)
    assert v.min(axis=0).tolist() == [0.0, 0.0, 0.0]
    assert v.max(axis=0).tolist() == pytest.approx([69 * 0.25, 49 * 0.25, float(z.max())])


def test_row_zero_is_the_far_edge():
    z = np.ones((4, 5), np.float32)
    z[0, 4] = 2.0  # far right corner
    v, _, _ = mesh_surface(z, 1.0, 0.001)
    assert v[v[:, 2] == 2.0].tolist() == [[4.0, 3.0, 2.0]]


def test_vertical_error_checked_at_every_sample():
    z = terrain()
    v, f, reported = mesh_surface(z, 0.2, 0.05)
    measured = surface_error(z, v, f, 0.2)
    assert measured <= 0.05 + 1e-6
    assert measured == pytest.approx(reported, abs=1e-5)


def test_smooth_relief_takes_a_small_share_of_the_grid_triangles():
    z = terrain(240, 320, ripple_mm=0.0)
    _, f, _ = mesh_surface(z, 0.2, 0.05)
    assert len(f) * 10 <= 2 * 239 * 319


def test_the_error_check_sees_a_moved_vertex():
    z = terrain()
    v, f, _ = mesh_surface(z, 0.2, 0.05)
    top = np.flatnonzero(v[:, 2] > 0)
    v = v.copy()
    v[top[len(top) // 2], 2] += 0.3
    assert surface_error(z, v, f, 0.2) >= 0.3 - 0.05


def test_full_grid_mesh_is_exact():
    z = terrain(30, 40)
    v, f = grid_mesh(z, 0.2)
    assert len(f) == 2 * 29 * 39 + 2 * 2 * (29 + 39) + 2 * (29 + 39)
    assert surface_error(z, v, f, 0.2) == 0.0


def test_a_broken_top_is_refused_by_manifold3d():
    z = terrain(20, 20)
    v, f, _ = mesh_surface(z, 0.2, 0.05)
    with pytest.raises(ValueError, match="not a valid closed manifold"):
        check_solid(v, f[1:])


def test_bad_heights_are_refused():
    with pytest.raises(ValueError, match="above the bed"):
        mesh_surface(np.zeros((3, 3), np.float32), 0.2)
    with pytest.raises(ValueError, match="at least 2 x 2"):
        mesh_surface(np.ones((1, 3), np.float32), 0.2)
    grid = np.array([[0, 0], [1, 0], [2, 0]])
    with pytest.raises(ValueError, match="degenerate"):
        close_top(grid, np.ones(3), np.array([[0, 1, 2]]), (1, 3), 1.0)
