"""The automatic segmentation of paintings (stages/segment.py): exact morphology, the watershed
on images with known regions, the small-cluster merge and the corrections."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage

from tactilemake.stages import segment as s
from tactilemake.stages.segment import CorrectionProblem


@pytest.mark.parametrize("shape", [(1, 1), (3, 2), (7, 9), (30, 41), (64, 17)])
def test_median3_is_scipys_median_filter(shape):
    image = np.random.default_rng(sum(shape)).integers(0, 256, shape).astype(np.uint8)
    assert np.array_equal(s.median3(image), ndimage.median_filter(image, size=3, mode="reflect"))


def test_median3_removes_a_speck_and_keeps_a_step():
    image = np.zeros((5, 6), dtype=np.uint8)
    image[:, 3:] = 200
    image[1, 1] = 255  # a speck
    assert s.median3(image).tolist() == [[0, 0, 0, 200, 200, 200]] * 5


def test_disk_chords_and_footprint():
    assert s.disk_chords(2.5).tolist() == [1, 2, 2, 2, 1]  # dx² + dy² <= 6.25
    assert s.disk_chords(2).tolist() == [0, 1, 2, 1, 0]
    assert s.disk_footprint(1).astype(int).tolist() == [[0, 1, 0], [1, 1, 1], [0, 1, 0]]
    assert s.disk_chords(0.5).tolist() == [0]


def test_disk_is_skimages_disk_for_whole_radii():
    from skimage.morphology import disk

    for r in (1, 3, 7, 12):
        assert np.array_equal(s.disk_footprint(r), disk(r).astype(bool))


@pytest.mark.parametrize("radius", [0, 1, 1.5, 2.9, 3, 4.2, 6.42, 10, 16])
@pytest.mark.parametrize("shape", [(7, 9), (30, 41), (5, 3), (64, 64)])
def test_chord_morphology_equals_the_full_footprint(shape, radius):
    image = np.random.default_rng(7).integers(0, 256, shape).astype(np.uint8)
    fp = s.disk_footprint(radius)
    erode = ndimage.grey_erosion(image, footprint=fp, mode="constant", cval=255)
    dilate = ndimage.grey_dilation(image, footprint=fp, mode="constant", cval=0)
    assert np.array_equal(s.erode_disk(image, radius), erode)
    assert np.array_equal(s.dilate_disk(image, radius), dilate)
    opened = ndimage.grey_dilation(erode, footprint=fp, mode="constant", cval=0)
    expected = ndimage.grey_erosion(
        ndimage.grey_dilation(opened, footprint=fp, mode="constant", cval=0),
        footprint=fp,
        mode="constant",
        cval=255,
    )
    assert np.array_equal(s.open_close(image, radius), expected)


def test_open_close_exact_small_array():
    # Radius 1 (a cross): the opening removes the bright speck, the closing fills the dark pit.
    image = np.full((5, 7), 100, dtype=np.uint8)
    image[2, 1] = 250  # bright speck, narrower than the cross
    image[2, 5] = 0  # dark pit
    assert s.open_close(image, 1).tolist() == [[100] * 7] * 5
    # A bright bar 3 pixels wide survives the opening with the cross.
    image = np.full((5, 7), 100, dtype=np.uint8)
    image[1:4, 2:5] = 200
    out = s.open_close(image, 1)
    assert out.tolist() == [
        [100, 100, 100, 100, 100, 100, 100],
        [100, 100, 100, 200, 100, 100, 100],
        [100, 100, 200, 200, 200, 100, 100],
        [100, 100, 100, 200, 100, 100, 100],
        [100, 100, 100, 100, 100, 100, 100],
    ]


def test_grey_weights():
    rgb = np.array([[[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 255], [10, 10, 10]]], dtype=np.uint8)
    assert s.grey(rgb).tolist() == [[76, 150, 29, 255, 10]]


def test_prewitt_of_a_step():
    image = np.zeros((4, 6), dtype=np.uint8)
    image[:, 3:] = 10
    g = s.prewitt_magnitude(image)
    assert g[:, [0, 1, 4, 5]].tolist() == [[0.0] * 4] * 4
    assert g[:, 2].tolist() == [30.0] * 4 and g[:, 3].tolist() == [30.0] * 4  # 3 rows x step 10


def test_contour_image_separates_4_neighbours():
    labels = np.array([[1, 1, 2], [1, 3, 2], [3, 3, 3]])
    assert s.contour_image(labels).astype(int).tolist() == [[0, 1, 0], [1, 1, 1], [0, 0, 0]]


def test_renumber_by_first_pixel():
    assert s.renumber(np.array([[7, 7, 3], [9, 3, 3]])).tolist() == [[1, 1, 2], [3, 2, 2]]


def test_merge_small_joins_the_touching_cluster_with_the_nearest_centroid():
    # Cluster 3 (one pixel at (1, 3)) touches 1 and 2; 2's centroid is nearer (1.1 against 2).
    labels = np.array(
        [
            [1, 1, 1, 2, 2, 2],
            [1, 1, 1, 3, 2, 2],
            [1, 1, 1, 2, 2, 2],
            [4, 4, 4, 4, 4, 4],
        ]
    )
    out = s.merge_small(labels, 2)
    assert out.tolist() == [
        [1, 1, 1, 2, 2, 2],
        [1, 1, 1, 2, 2, 2],
        [1, 1, 1, 2, 2, 2],
        [3, 3, 3, 3, 3, 3],
    ]
    # Moved one column left, it is nearer to 1's centroid (1.1 against 2).
    labels[1, 2:4] = [3, 2]
    assert s.merge_small(labels, 2)[1].tolist() == [1, 1, 1, 2, 2, 2]
    # A far cluster never takes a small one it does not touch: 5 touches only 1.
    labels = np.array([[1, 1, 1, 2], [5, 1, 1, 2]])
    assert s.merge_small(labels, 2).tolist() == [[1, 1, 1, 2], [1, 1, 1, 2]]


def test_merge_small_chains_until_none_is_small():
    labels = np.array([[1, 2, 3, 4, 5, 5, 5, 5]])
    # All of 1..4 are small: 1 -> 2, 2 -> 1 (a tie with 3: the lower label), 3 -> 2 (tie), 4 -> 3
    # (centroid 1 away, 5's 2.5): one chain, of 4 pixels, in one round.
    assert s.merge_small(labels, 3).tolist() == [[1, 1, 1, 1, 2, 2, 2, 2]]
    # Two rounds: after the first, the pair 1-2 (2 pixels) is still small and joins 3-4-5.
    labels = np.array([[1, 2, 3, 3, 3, 3]])
    assert s.merge_small(labels, 3).tolist() == [[1, 1, 1, 1, 1, 1]]
    assert s.merge_small(labels, 2).tolist() == [[1, 1, 2, 2, 2, 2]]  # the pair is large enough


def test_merge_groups_and_its_errors():
    labels = np.array([[1, 1, 2, 2], [3, 3, 4, 4]])
    assert s.merge_groups(labels, [[(0, 0), (1, 3)]]).tolist() == [[1, 1, 2, 2], [3, 3, 1, 1]]
    assert s.merge_groups(labels, [[(0, 0), (0, 2)], [(0, 3), (1, 0)]]).max() == 2
    with pytest.raises(CorrectionProblem) as info:
        s.merge_groups(labels, [[(0, 0), (0, 1)], [(0, 0), (2, 1)]])
    assert (info.value.where, info.value.message) == (
        "merge[1][1]",
        "seed lies outside the painting (4 x 2 pixels); move it inside",
    )


def test_corrected_border_merges_and_adds_contours():
    labels = np.array([[1, 1, 2, 2], [1, 1, 2, 2], [3, 3, 3, 3]])
    extra = np.zeros(labels.shape, dtype=bool)
    extra[0, 0] = True
    border = s.corrected_border(labels, merge=[[(0, 0), (0, 3)]], extra=extra)
    assert border.astype(int).tolist() == [[1, 0, 0, 0], [1, 1, 1, 1], [0, 0, 0, 0]]


def three_regions(rows: int = 90, cols: int = 120, noise: float = 6.0) -> tuple[np.ndarray, np.ndarray]:
    """An RGB painting with three flat regions and brush noise, and its true (H, W) regions 1..3."""
    rng = np.random.default_rng(3)
    truth = np.ones((rows, cols), dtype=np.int32)
    truth[:, cols // 2 :] = 2
    rr, cc = np.mgrid[0:rows, 0:cols]
    truth[(rr - 45) ** 2 + (cc - 30) ** 2 < 20**2] = 3
    level = np.array([0, 60, 190, 120])[truth].astype(float)
    grey = np.clip(np.round(level + rng.normal(0, noise, truth.shape)), 0, 255).astype(np.uint8)
    return np.repeat(grey[:, :, None], 3, axis=2), truth


def test_watershed_finds_known_regions():
    painting, truth = three_regions()
    found = s.segment_painting(painting)
    assert found.beta_px == pytest.approx(0.02 * 90)
    assert found.labels.max() == 3
    # Each cluster is one true region, up to a pixel along the borders.
    for k in (1, 2, 3):
        true_k = np.bincount(truth[found.labels == k]).argmax()
        agree = (found.labels == k) == (truth == true_k)
        assert agree.mean() > 0.99
    inner = ndimage.binary_erosion(truth == 3, iterations=2)
    assert (found.labels[inner] == found.labels[45, 30]).all()


def test_segmentation_is_deterministic_and_rgb_equals_grey():
    painting, _ = three_regions()
    a = s.segment_painting(painting).labels
    b = s.segment_painting(painting[:, :, 0]).labels
    assert np.array_equal(a, b)


def test_merge_below_takes_small_clusters():
    painting, _ = three_regions()
    # beta = 1.8 px, beta² = 3.24 pixels. The disk (1257 pixels) goes under 400 beta² (1296), into
    # the half it lies in; the halves (4143 and 5400 pixels) go under 2000 beta² (6480).
    two = s.segment_painting(painting, merge_below=400).labels
    assert two.max() == 2 and (two[45, 30] == two[45, 5]) and two[45, 5] != two[45, 100]
    assert s.segment_painting(painting, merge_below=2000).labels.max() == 1


def test_segment_painting_checks_its_arguments():
    with pytest.raises(ValueError, match=r"image must be an \(H, W\[, 3\]\) uint8 array, got float64"):
        s.segment_painting(np.zeros((4, 4)))
    with pytest.raises(ValueError, match=r"beta_fraction must be in \(0, 0.5\], got 0.7"):
        s.segment_painting(np.zeros((4, 4), dtype=np.uint8), beta_fraction=0.7)
