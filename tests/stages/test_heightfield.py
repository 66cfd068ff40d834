"""Relief height field: scaling, biased gamma and correction layers (Reichinger et al. 2011, 5, 5.2)."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.stages.heightfield import Correction, biased_gamma, correction_layer, scale_layers


def test_scale_layers_without_gamma_is_linear():
    layers = np.array([[0, 1, 2, 4]], dtype=np.float32)
    height, layer_mm = scale_layers(layers, relief_mm=10.0)
    assert height.tolist() == [[0.0, 2.5, 5.0, 10.0]]
    assert layer_mm == 2.5


def test_biased_gamma_thins_the_back_layers_and_keeps_the_ends():
    u = np.linspace(0, 1, 5)
    v = biased_gamma(u, 2.0, 0.25)
    assert v[0] == 0 and v[-1] == pytest.approx(1.0)
    steps = np.diff(v)
    assert np.all(np.diff(steps) > 0)  # each layer thicker than the one behind it
    assert steps[0] > 0.1  # the bias keeps the backmost layer from vanishing
    assert biased_gamma(u, 1.0, 0.25).tolist() == u.tolist()


def test_a_flat_map_has_no_height():
    height, layer_mm = scale_layers(np.zeros((2, 3)), relief_mm=10.0)
    assert not height.any() and layer_mm == 10.0


def test_correction_lands_in_its_box_with_depth_and_weight():
    depth = np.full((4, 4), 0.5)
    corr = Correction(depth, None, (2.0, 3.0, 4.0, 4.0), depth_mm=2.0, weight=0.5)
    layer = correction_layer(corr, (10, 10))
    assert layer[2:6, 3:7].tolist() == [[0.5] * 4] * 4
    layer[2:6, 3:7] = 0
    assert not layer.any()


def test_correction_mask_and_seam_blend():
    depth = np.ones((20, 20))
    mask = np.zeros((20, 20))
    mask[4:16, 4:16] = 1.0
    corr = Correction(depth, mask, (0.0, 0.0, 20.0, 20.0), 1.0, 1.0, blend_px=4.0)
    layer = correction_layer(corr, (20, 20))
    assert not layer[:4].any() and not layer[:, :4].any()  # outside the mask
    assert layer[10, 10] == pytest.approx(1.0)  # deep inside: the full depth
    row = layer[10, 4:11]
    assert np.all(np.diff(row) >= 0) and 0 < row[0] < 0.2  # fades in over the seam


def test_correction_resamples_a_map_over_a_larger_box():
    depth = np.array([[0.0, 1.0]])
    layer = correction_layer(Correction(depth, None, (0.0, 0.0, 1.0, 8.0), 1.0), (1, 8))
    assert layer[0, 0] == 0 and layer[0, -1] == 1 and np.all(np.diff(layer[0]) >= 0)
