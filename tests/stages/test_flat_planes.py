"""Flat layered bas-relief: planes from grey-level gradients, and their depths."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.stages.flat_planes import classify_planes, fit_planes, plane_depths


def test_gradients_tell_the_three_planes_apart():
    rng = np.random.default_rng(0)
    labels = np.repeat(np.array([[1, 2, 3, 4]]), 50, axis=1).repeat(60, axis=0).astype(np.int32)
    rows, cols = np.indices(labels.shape)
    grey = np.full(labels.shape, 0.5)
    grey[labels == 1] += 0.004 * rows[labels == 1]  # darkening downwards: a horizontal plane
    grey[labels == 2] -= 0.006 * (cols[labels == 2] - 50)  # across: a side plane
    x = (cols[labels == 4] - 175) / 25.0  # a lit cylinder: shading, not a gradient
    grey[labels == 4] = 0.3 + 0.5 * np.sqrt(np.clip(1 - (x + 0.2) ** 2, 0, 1))
    grey += rng.normal(0, 0.01, grey.shape)  # brush marks; area 3 stays flat: a front plane
    kinds, fits = classify_planes(grey, labels, 0.2)
    assert kinds == ["horizontal", "side", "front", "front"]
    assert fits[0].gy == pytest.approx(0.004 / 0.2, rel=0.02) and abs(fits[0].gx) < 1e-3
    assert fits[1].change_x == pytest.approx(0.006 * 49, rel=0.05)
    assert fits[3].fit < 0.6 < fits[0].fit


def test_the_spec_s_planes_win():
    labels = np.ones((10, 10), np.int32)
    kinds, _ = classify_planes(np.zeros((10, 10)), labels, 1.0, given={1: "side"})
    assert kinds == ["side"]


def test_a_plane_fit_is_exact_on_a_plane():
    labels = np.ones((5, 8), np.int32)
    r, c = np.indices(labels.shape)
    (f,) = fit_planes(0.1 + 0.02 * c - 0.03 * r, labels, 1.0)
    assert (f.gx, f.gy, f.fit) == pytest.approx((0.02, -0.03, 1.0))
    assert f.change_x == pytest.approx(0.14) and f.change_y == pytest.approx(0.12)


def test_depths_ground_ramps_and_front_planes_stand_on_it():
    # 11 rows: wall (front) rows 0-4, floor (horizontal) rows 5-10, a box (front) on the floor.
    labels = np.ones((11, 6), np.int32)
    labels[5:, :] = 2
    labels[6:9, 2:4] = 3
    z = plane_depths(labels, ["front", "horizontal", "front"], relief_mm=5.0, step_mm=1.0, horizon=0.5)
    # Floor: 0 at the horizon (row 5), 5 mm at the bottom edge, by rows.
    assert z[:, 0].tolist() == pytest.approx([1.0] * 5 + [0.0, 1.0, 2.0, 3.0, 4.0, 5.0])
    # The box stands on the floor at row 9 (4 mm) and steps 1 mm out; the wall on the floor's far edge.
    assert np.allclose(z[6:9, 2:4], 5.0)
    assert np.allclose(z[:5], 1.0)
