"""Height-guided DoG texture (Reichinger et al. 2011, 5.1)."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.stages.texture import (
    BANDS,
    band_sigmas_px,
    dog_bands,
    find_levels,
    guided_gaussians,
    soft_clip,
    texture_mm,
)

SIGMA_R = 0.5  # mm: half of 1 mm layers


def step_scene(right: float, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(48, 64) luminance and guide: left half at 0 mm with noise, right half 2 mm up (4 sigma_r,
    past the range kernel's 3 sigma_r) painted with ``right``."""
    rng = np.random.default_rng(seed)
    image = rng.random((48, 64)).astype(np.float32)
    image[:, 32:] = right
    guide = np.zeros((48, 64), dtype=np.float32)
    guide[:, 32:] = 2.0
    return image, guide


@pytest.mark.parametrize("sigmas", [[1.0, 2.0], [4.0, 8.0, 16.0, 32.0]])
def test_brightness_does_not_bleed_across_a_height_step(sigmas):
    dark, guide = step_scene(0.0)
    bright, _ = step_scene(1.0)
    lows, highs = dog_bands(dark, guide, sigmas, SIGMA_R), dog_bands(bright, guide, sigmas, SIGMA_R)
    pairs = zip(lows, highs, strict=True)
    for a, b in pairs:
        assert np.array_equal(a[:, :32], b[:, :32])  # bit for bit: nothing of the right side reaches
        assert np.abs(a[:, 32:]).max() < 1e-6  # the right side is flat: no band there
    # Without the step the right side's brightness does reach the left.
    flat = np.zeros_like(guide)
    a = dog_bands(dark, flat, sigmas, SIGMA_R)[-1]
    b = dog_bands(bright, flat, sigmas, SIGMA_R)[-1]
    assert np.abs(a[:, :32] - b[:, :32]).max() > 0.01


def test_direct_scale_is_the_joint_bilateral_on_a_flat_guide():
    from scipy import ndimage

    image = np.random.default_rng(1).random((30, 40)).astype(np.float32)
    got = guided_gaussians(image, np.zeros_like(image), [1.5], SIGMA_R)[0]
    ones = np.ones_like(image)
    want = ndimage.gaussian_filter(image, 1.5, mode="constant", truncate=3) / ndimage.gaussian_filter(
        ones, 1.5, mode="constant", truncate=3
    )
    assert np.abs(got - want).max() < 1e-5


def test_coarse_scale_is_close_to_a_gaussian_on_a_flat_guide():
    from scipy import ndimage

    rng = np.random.default_rng(2)
    image = ndimage.zoom(rng.random((16, 16)), 8, order=1).astype(np.float32)  # (128, 128), smooth
    got = guided_gaussians(image, np.zeros_like(image), [6.0], SIGMA_R)[0]
    want = ndimage.gaussian_filter(image, 6.0, mode="nearest", truncate=4)
    inner = (slice(20, -20), slice(20, -20))
    assert np.abs(got - want)[inner].max() < 0.01


def test_band_sigmas_are_log_spaced():
    sigmas = band_sigmas_px(0.2, 0.25)
    assert len(sigmas) == BANDS == 8
    assert sigmas[0] == pytest.approx(1.25)
    assert np.allclose(np.array(sigmas[1:]) / np.array(sigmas[:-1]), 2.0)


def test_the_bands_sum_back_to_the_image_less_its_coarsest_blur():
    image = np.random.default_rng(3).random((40, 50)).astype(np.float32)
    guide = np.zeros_like(image)
    guide[10:30, 10:30] = 1.0
    sigmas = band_sigmas_px(1.0, 1.0)
    bands = dog_bands(image, guide, sigmas, SIGMA_R)
    coarsest = guided_gaussians(image, guide, sigmas, SIGMA_R)[-1]
    assert np.abs(sum(bands) - (image - coarsest)).max() < 1e-5


def test_levels_are_the_flat_heights_and_fill_slopes():
    guide = np.zeros((40, 40), dtype=np.float32)
    guide[:, 20:] = 3.0
    guide[30:, :20] = np.linspace(0.0, 3.0, 20, dtype=np.float32)[None, :]  # a slope (a bend)
    levels = find_levels(guide, 0.5)
    assert levels.values[0] == 0.0 and levels.values[-1] == 3.0
    assert np.all(np.diff(levels.values) <= 0.5 + 1e-9)  # a slope lies between: filled
    rebuilt = (
        levels.values[levels.index]
        + levels.frac * np.diff(levels.values, append=levels.values[-1])[levels.index]
    )
    assert np.abs(rebuilt - guide).max() < 1e-5
    assert not levels.frac[:30].any()  # flat pixels sit on a level exactly


def test_soft_clip():
    x = np.array([-10.0, -0.01, 0.0, 0.01, 10.0], dtype=np.float32)
    y = soft_clip(x, 0.1)
    assert np.all(np.abs(y) <= np.float32(0.1)) and abs(y[0]) > 0.0999
    assert y[2] == 0 and y[3] == pytest.approx(0.1 * np.tanh(0.1), rel=1e-6)


def test_texture_is_bounded_by_gains_times_amplitude_and_brighter_is_higher():
    image = np.zeros((40, 40), dtype=np.float32)
    image[18:22, 18:22] = 1.0  # a bright spot
    gains = (1, 1, 1, 1, 0, 0, 0, 0)
    t = texture_mm(
        image, np.zeros_like(image), pixel_mm=1.0, sigma_r_mm=0.5, finest_mm=1.0, gains=gains, clip=0.1,
        amplitude_mm=0.5,
    )  # fmt: skip
    assert np.abs(t).max() <= 4 * 0.5
    r, c = np.unravel_index(np.argmax(t), t.shape)
    assert 18 <= r < 22 and 18 <= c < 22 and t[r, c] > 0.5


def test_texture_checks_its_gains():
    with pytest.raises(ValueError, match="gains must hold 8 values, got 2"):
        texture_mm(
            np.zeros((4, 4)), np.zeros((4, 4)), pixel_mm=1, sigma_r_mm=1, finest_mm=1, gains=(1, 1), clip=0.1,
            amplitude_mm=1,
        )  # fmt: skip
