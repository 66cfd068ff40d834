"""interpolate_bends (Reichinger et al. 2011, sections 4.3-4.4) on small literal bends.

The interpolant is h(p) = sum_j h_j f_j(p)^-t / sum_j f_j(p)^-t, with f_j(p) the distance, measured
inside the bend, from p to the surrounding pixels of height h_j. In the straight bend used here
(flat ``left`` on cols 0-9, bend on cols 10-29, flat ``right`` on cols 30-39) every bend pixel in
column c is f_0 = c - 9 from the left seam pixels (col 9) and f_2 = 30 - c from the right ones
(col 30), so for heights 0 and 2:

    t = 1: h = 2 f_0 / (f_0 + f_2) = 2 (c - 9) / 21        (col 10: 2/21, col 19: 20/21)
    t = 2: h = 2 f_0^2 / (f_0^2 + f_2^2)                   (col 10: 2/401, col 19: 200/221)
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import states

from tactilemake.core.errors import AreaProblem
from tactilemake.core.pixels import BEND, BEND_BORDER, BORDER, FLAT
from tactilemake.stages.areas import FOUR, label_areas
from tactilemake.stages.bends import BendSetting, interpolate_bends

LEFT, RIGHT, BENDL = 1, 2, 3  # labels of the straight bend
COLS = np.arange(10, 30)  # the bend's columns
F0, F2 = COLS - 9.0, 30.0 - COLS  # distances to the two seams


def straight(rows: int = 8) -> np.ndarray:
    """(rows, 40) labels: left flat on cols 0-9, a 20-px bend on cols 10-29, right flat on 30-39."""
    labels = np.full((rows, 40), LEFT, dtype=np.int32)
    labels[:, 10:30] = BENDL
    labels[:, 30:] = RIGHT
    return labels


def ramp(labels: np.ndarray, left: int = 0, right: int = 2, **kw) -> np.ndarray:
    heights = np.array([0, left, right, 0])
    is_bend = np.array([False, False, False, True])
    group = np.array([0, 0, 0, 1])
    return interpolate_bends(labels, heights, is_bend, group, **kw)


def seam_pairs(labels: np.ndarray, is_bend: np.ndarray, cut: np.ndarray | None = None):
    """(a, b) index pairs of 4-adjacent pixels, one in a bend and one flat, neither a black border."""
    cut = np.zeros(labels.shape, dtype=bool) if cut is None else cut
    bend = is_bend[labels]
    out = []
    for a, b in (
        ((slice(None), slice(None, -1)), (slice(None), slice(1, None))),
        ((slice(None, -1), slice(None)), (slice(1, None), slice(None))),
    ):
        out.append(((bend[a] != bend[b]) & ~cut[a] & ~cut[b], a, b))
    return out


def max_step(relief, pairs) -> float:
    return max(float(np.abs(relief[a] - relief[b])[pick].max(initial=0.0)) for pick, a, b in pairs)


# -- the interpolant -----------------------------------------------------------------------------------


def test_t1_is_the_linear_ramp():
    relief = ramp(straight())
    assert relief.dtype == np.float32
    expected = 2 * F0 / (F0 + F2)  # = 2 (c - 9) / 21
    assert expected[[0, 9, 10, 19]] == pytest.approx([2 / 21, 20 / 21, 22 / 21, 40 / 21])
    for row in relief:
        np.testing.assert_allclose(row[10:30], expected, rtol=0, atol=1e-6)
    # The flat areas keep their heights exactly.
    assert (relief[:, :10] == 0).all() and (relief[:, 30:] == 2).all()


def test_t2_follows_the_formula():
    relief = ramp(straight(), settings={1: BendSetting(t=2)})
    expected = 2 * F0**2 / (F0**2 + F2**2)
    assert expected[[0, 1, 9, 10]] == pytest.approx([2 / 401, 8 / 365, 200 / 221, 242 / 221])
    for row in relief:
        np.testing.assert_allclose(row[10:30], expected, rtol=0, atol=1e-6)


def test_t2_is_steeper_in_the_middle_and_flatter_at_the_seams():
    labels = straight()
    linear, smooth = ramp(labels)[0], ramp(labels, settings={1: BendSetting(t=2)})[0]
    # Seam: the step from the flat area into the bend is 2/401 layers for t = 2, against one
    # ramp step 2/21 for t = 1, on both sides.
    assert smooth[10] - smooth[9] == pytest.approx(2 / 401, abs=1e-6)
    assert smooth[30] - smooth[29] == pytest.approx(2 / 401, abs=1e-6)
    assert smooth[10] - smooth[9] < 0.06 * (linear[10] - linear[9])
    # Middle (cols 19 -> 20): 42/221 = 0.190 layers per pixel, about twice the linear slope.
    assert smooth[20] - smooth[19] == pytest.approx(42 / 221, abs=1e-6)
    assert linear[20] - linear[19] == pytest.approx(2 / 21, abs=1e-6)
    # Both are point-symmetric about the middle: h(c) + h(39 - c) = 2.
    for row in (linear, smooth):
        np.testing.assert_allclose(row + row[::-1], 2.0, rtol=0, atol=1e-6)


def test_seams_are_c0_the_jump_into_the_bend_is_one_pixels_rise():
    labels = straight()
    is_bend = np.array([False, False, False, True])
    pairs = seam_pairs(labels, is_bend)
    # A 20-px bend between layers 0 and 2: a jump of 2/21 = 0.095 layers at the seams for
    # t = 1 (one pixel of the ramp) and 2/401 = 0.005 for t = 2.
    assert max_step(ramp(labels), pairs) == pytest.approx(2 / 21, abs=1e-6)
    assert max_step(ramp(labels, settings={1: BendSetting(t=2)}), pairs) == pytest.approx(2 / 401, abs=1e-6)


@pytest.mark.parametrize(("t", "far_jump"), [(1, 0.29), (2, 0.032)])
def test_a_round_bend_has_c0_seams(t, far_jump):
    """A disc of radius 12 bending between a flat area at 0 (left half) and one at 3 (right half).

    A bend pixel q beside a seam pixel of height h_j is 1 from it and at least e(q), its
    straight-line distance to the other seam, from the other height: so the jump there is at most
    3 / (1 + e(q)^t). It is large only where the two seams meet (top and bottom of the disc).
    """
    from scipy import ndimage

    yy, xx = np.mgrid[:40, :40]
    labels = np.where(xx < 20, LEFT, RIGHT).astype(np.int32)
    labels[(yy - 19.5) ** 2 + (xx - 19.5) ** 2 < 12**2] = BENDL
    relief = ramp(labels, right=3, settings={1: BendSetting(t=t)})
    bend = relief[labels == BENDL]
    assert bend.min() > 0 and bend.max() < 3
    near = ndimage.binary_dilation(labels == BENDL, FOUR)
    e_left = ndimage.distance_transform_edt(~(near & (labels == LEFT)))
    e_right = ndimage.distance_transform_edt(~(near & (labels == RIGHT)))
    jumps, other = [], []
    for pick, a, b in seam_pairs(labels, np.array([False, False, False, True])):
        for flat, inner in ((a, b), (b, a)):
            here = pick & (labels[inner] == BENDL)
            jumps.append(np.abs(relief[flat] - relief[inner])[here])
            other.append(np.where(labels[flat] == LEFT, e_right[inner], e_left[inner])[here])
    jump, e = np.concatenate(jumps), np.concatenate(other)
    assert len(jump) > 80
    assert (jump <= 3 / (1 + e**t) + 1e-5).all()
    # 8 or more pixels from where the seams meet: under 0.29 layers (t = 1), 0.032 (t = 2).
    assert jump[e >= 8].max() < far_jump


# -- geodesic distances ----------------------------------------------------------------------------------


def u_bend() -> np.ndarray:
    """(40, 40) pixel states: a U-shaped bend (rows 5-34, cols 5-34) whose arms a black slot
    (cols 19-20, rows 1-28) keeps apart. Flat ``a`` (rows 1-3, cols 1-18) meets the top of the
    left arm across a red seam, flat ``b`` (cols 21-38) the right arm; a black outline cuts the U
    from the flat ``bg`` around it.
    """
    s = np.full((40, 40), FLAT, dtype=np.uint8)
    s[[0, -1], :] = s[:, [0, -1]] = BORDER
    s[4, :] = BORDER
    s[4:36, [4, 35]] = BORDER
    s[35, 4:36] = BORDER
    s[5:35, 5:35] = BEND
    s[1:29, 19:21] = BORDER
    s[4, 5:19] = s[4, 21:35] = BEND_BORDER
    return s


U_SEEDS = {"a": (2, 2), "b": (2, 37), "u": (10, 10), "bg": (37, 2)}
U_HEIGHTS = np.array([0, 0, 4, 0, 9])  # bg at 9: were the outline not a cut, the U would rise to it


def euclidean_blend(labels: np.ndarray, cut: np.ndarray, t: float) -> np.ndarray:
    """What the blend would give with straight-line distances instead of distances inside the bend."""
    from scipy import ndimage

    near = ndimage.binary_dilation(labels == 3, FOUR) & ~cut
    fa = ndimage.distance_transform_edt(~(near & (labels == 1)))
    fb = ndimage.distance_transform_edt(~(near & (labels == 2)))
    return 4 * fa**t / (fa**t + fb**t)


@pytest.mark.parametrize("t", [1, 2])
def test_a_u_shaped_bend_climbs_along_the_u_not_across_it(t):
    areas = label_areas(u_bend(), U_SEEDS)
    assert (areas.names, areas.unnamed) == (("a", "b", "u", "bg"), ())
    relief = interpolate_bends(
        areas.labels, U_HEIGHTS, areas.bend, areas.group, cut=areas.cut, settings={1: BendSetting(t=t)}
    )
    # Along the middle of the U (down the left arm, across the bottom, up the right arm) the
    # height rises at every pixel.
    path = (
        [(r, 12) for r in range(5, 32)]
        + [(31, c) for c in range(13, 28)]
        + [(r, 27) for r in range(30, 4, -1)]
    )
    along = np.array([relief[p] for p in path])
    assert np.diff(along).min() > 0
    # Across an arm, near the top, it hardly changes ...
    assert np.ptp(relief[5:16, 5:19], axis=1).max() < 0.1
    assert np.ptp(relief[5:16, 21:35], axis=1).max() < 0.1
    # ... while the slot separates heights near 0 from heights near 4, where straight-line
    # distances would give 1.66 and 2.34 (for t = 1).
    assert relief[6, 18] < 0.25 and relief[6, 21] > 3.75
    straight_line = euclidean_blend(areas.labels, areas.cut, t)
    assert straight_line[6, 18] > 1.3 and straight_line[6, 21] < 2.7
    # The U is mirror-symmetric with a at 0 and b at 4: h(r, c) + h(r, 39 - c) = 4.
    open_u = (areas.labels == 3) & ~areas.cut
    both = open_u & open_u[:, ::-1]
    np.testing.assert_allclose((relief + relief[:, ::-1])[both], 4.0, rtol=0, atol=1e-5)
    # Nothing leaks from bg (at 9) through the black outline.
    assert relief[areas.labels == 3].max() < 4


# -- planar bends ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("transpose", [False, True], ids=["along-x", "along-y"])
def test_planar_bend_reproduces_the_plane_of_its_surroundings(transpose):
    """A bend from layer 1 to 3 with a black slot (rows 0-9, cols 19-20) that a blend goes around."""
    labels = straight(16)
    cut = np.zeros(labels.shape, dtype=bool)
    cut[:10, 19:21] = True
    if transpose:
        labels, cut = labels.T.copy(), cut.T.copy()
    kw = {"left": 1, "right": 3, "cut": cut}
    planar = ramp(labels, settings={1: BendSetting(planar=True)}, **kw)
    blended = ramp(labels, **kw)
    plane = np.broadcast_to(1 + 2 * (np.arange(40) - 9) / 21, (16, 40))  # col 9 at 1, col 30 at 3
    plane = plane.T if transpose else plane
    bend = labels == BENDL
    np.testing.assert_allclose(planar[bend], plane[bend], rtol=0, atol=1e-6)
    # The blend is not planar round the slot: the difference is what the setting changes.
    assert np.abs(blended - plane)[bend].max() > 0.05


def saddle() -> tuple[np.ndarray, np.ndarray]:
    """(40, 40) labels: a 20 x 20 bend (label 5) with top (1) and bottom (2) flat areas at 2 and
    left (3) and right (4) ones at 0, each touching one side along 20 pixels; and the heights."""
    labels = np.zeros((40, 40), dtype=np.int32)
    labels[:10], labels[30:] = 1, 2
    labels[10:30, :10], labels[10:30, 30:] = 3, 4
    labels[10:30, 10:30] = 5
    return labels, np.array([0, 2, 2, 0, 0, 0])


SADDLE_NAMES = ("top", "bottom", "left", "right", "saddle")


def test_planar_bend_that_fits_no_plane_names_the_bend_and_the_misfit():
    labels, heights = saddle()
    is_bend = np.arange(6) == 5
    group = is_bend.astype(np.int32)
    with pytest.raises(AreaProblem) as err:
        interpolate_bends(
            labels, heights, is_bend, group, settings={1: BendSetting(planar=True)}, names=SADDLE_NAMES
        )
    # By symmetry the best plane is h = 1 and every surrounding pixel lies 1 layer off it.
    assert err.value.area == "saddle"
    assert err.value.message == (
        "planar bend of saddle: no plane fits its surroundings (they stray up to 1.00 layers from "
        "the best plane, over the 0.5 allowed); use 't' instead of 'planar', or change the "
        "neighbours' heights"
    )
    # The same bend with t: a smooth saddle between 0 and 2, exactly 1 in the centre by symmetry.
    relief = interpolate_bends(labels, heights, is_bend, group, names=SADDLE_NAMES)
    assert relief[labels == 5].min() > 0 and relief[labels == 5].max() < 2
    assert relief[19:21, 19:21] == pytest.approx(np.ones((2, 2)), abs=1e-6)


def test_planar_bend_whose_surroundings_lie_on_a_line_is_refused():
    labels = straight()[:, :30]  # no right flat area: only the left seam (col 9) remains
    with pytest.raises(AreaProblem) as err:
        ramp(labels, settings={1: BendSetting(planar=True)}, names=("meadow", "unused", "stream"))
    assert err.value.area == "stream"
    assert str(err.value) == (
        "planar bend of stream: its surroundings lie on one line, so no plane is "
        "determined; use 't' instead of 'planar'"
    )


# -- contact: black borders cut, red seams join ---------------------------------------------------------


def test_bend_inside_a_black_outline_touches_no_flat_area():
    s = states(
        "..........",
        ".########.",
        ".#cccccc#.",
        ".#cccccc#.",
        ".########.",
        "..........",
    )
    areas = label_areas(s, {"bg": (0, 0), "island": (2, 3)})
    with pytest.raises(AreaProblem) as err:
        interpolate_bends(
            areas.labels, np.array([0, 0, 0]), areas.bend, areas.group, cut=areas.cut, names=areas.names
        )
    assert err.value.area == "island"
    assert str(err.value) == (
        "the bend of island touches no flat area directly; a bend bends between the "
        "flat areas it meets without a black border (cyan against white, or across a red line)"
    )


def test_bend_error_names_every_area_of_the_bend():
    s = states(
        "............",
        ".##########.",
        ".#cccrrccc#.",
        ".#cccrrccc#.",
        ".##########.",
        "............",
    )
    areas = label_areas(s, {"bg": (0, 0), "arm": (2, 2), "cuff": (2, 8)})
    assert list(areas.group) == [0, 0, 1, 1]
    with pytest.raises(AreaProblem) as err:
        interpolate_bends(
            areas.labels, np.array([0, 0, 0, 1]), areas.bend, areas.group, cut=areas.cut, names=areas.names
        )
    assert err.value.area == "arm"
    assert str(err.value) == (
        "the bend of arm, cuff touches no flat area directly; a bend bends between the "
        "flat areas it meets without a black border (cyan against white, or across a red line)"
    )


def seamed(left: str, right: str) -> np.ndarray:
    """(6, 40) states: flat cols 0-9, seam col 10 (``left``), bend cols 11-28, seam col 29
    (``right``), flat cols 30-39; a seam is 'r' (red) or '#' (black)."""
    return states(*["." * 10 + left + "c" * 18 + right + "." * 10] * 6)


SEAM_SEEDS = {"low": (0, 0), "high": (0, 39), "ramp": (0, 15)}
SEAM_HEIGHTS = np.array([0, 0, 2, 0])


@pytest.mark.parametrize(
    ("left", "right", "expected"),
    [
        ("r", "r", "ramp"),  # red on both sides: bends from 0 to 2
        ("#", "r", 2.0),  # cut from low: takes high's height
        ("r", "#", 0.0),  # cut from high: takes low's height
    ],
    ids=["red-red", "black-red", "red-black"],
)
def test_black_border_cuts_a_bend_off_and_a_red_seam_joins_it(left, right, expected):
    areas = label_areas(seamed(left, right), SEAM_SEEDS)
    relief = interpolate_bends(
        areas.labels, SEAM_HEIGHTS, areas.bend, areas.group, cut=areas.cut, names=areas.names
    )
    assert (areas.labels[:, 11:29] == 3).all()
    if expected == "ramp":
        # Red seam pixels belong to the bend: the ramp spans cols 10-29, as in the straight bend.
        assert (areas.labels[:, [10, 29]] == 3).all()
        for row in relief:
            np.testing.assert_allclose(row[10:30], 2 * F0 / (F0 + F2), rtol=0, atol=1e-6)
    else:
        assert (relief[:, 11:29] == expected).all()


def test_short_contact_does_not_join_a_bend_to_a_flat_area():
    """A flat area touching the bend along 3 pixels is no neighbour when 4 are needed."""
    labels = straight()
    labels[:5, 30:] = 4  # rows 0-4 of the right side: another flat area, at 2
    labels[5:, 30:] = RIGHT  # rows 5-7: 3 pixels of contact, at 3 (ignored)
    heights = np.array([0, 0, 3, 0, 2])
    is_bend = np.array([False, False, False, True, False])
    group = np.array([0, 0, 0, 1, 0])
    relief = interpolate_bends(labels, heights, is_bend, group, min_contact_px=4)
    # Surroundings: left at 0 (8 px), area 4 at 2 (5 px). Row 0 is 20 px straight from area 4's
    # seam pixels, as in the straight bend, so it follows the ramp to 2.
    np.testing.assert_allclose(relief[0, 10:30], 2 * F0 / (F0 + F2), rtol=0, atol=1e-6)
    assert relief[labels == BENDL].max() < 2
    # With a 3-px minimum the 3-px contact counts and the bend rises towards 3 there.
    joined = interpolate_bends(labels, heights, is_bend, group, min_contact_px=3)
    assert joined[7, 29] > 2.5


# -- discontinuities on a bend ---------------------------------------------------------------------------


def split_bend() -> np.ndarray:
    """(20, 40) states: the straight bend cut in two by a red line on row 10 (cols 10-29), which a
    black line continues through the flat areas, so that four flat areas surround it:
    l1 (rows 0-9) and l2 (rows 11-19) on the left, r1 and r2 on the right."""
    s = np.full((20, 40), FLAT, dtype=np.uint8)
    s[:, 11:29] = BEND
    s[:, [10, 29]] = BEND_BORDER
    s[10, :] = BORDER
    s[10, 10:30] = BEND_BORDER
    return s


SPLIT_SEEDS = {"l1": (0, 0), "l2": (19, 0), "r1": (0, 39), "r2": (19, 39), "arm": (0, 15), "cuff": (19, 15)}


def test_discontinuity_on_a_bend_is_interpolated_on_the_ground_layer():
    """arm (offset 0) between l1 at 0 and r1 at 2; cuff (offset 1) between l2 at 1 and r2 at 3.

    Ground-layer heights of the surroundings: l1 0 - 0, l2 1 - 1, r1 2 - 0, r2 3 - 1: one ramp
    from 0 to 2 under both, and the cuff one layer above the arm.
    """
    areas = label_areas(split_bend(), SPLIT_SEEDS)
    assert list(areas.bend) == [False] * 5 + [True] * 2
    assert list(areas.group) == [0, 0, 0, 0, 0, 1, 1]
    heights = np.array([0, 0, 1, 2, 3, 0, 1])
    relief = interpolate_bends(
        areas.labels, heights, areas.bend, areas.group, cut=areas.cut, names=areas.names
    )
    ramp_ = 2 * F0 / (F0 + F2)
    for r in [*range(10), *range(11, 20)]:
        offset = 0 if r < 10 else 1
        np.testing.assert_allclose(relief[r, 10:30], ramp_ + offset, rtol=0, atol=1e-6)
    # Across the red line the heights differ by exactly 1 ...
    np.testing.assert_allclose(relief[11, 10:30] - relief[9, 10:30], 1.0, rtol=0, atol=1e-6)
    # ... and the ground layer is continuous over the whole bend: no step between 4-adjacent
    # bend pixels exceeds one pixel of the ramp (2/21 layers; 0.034 across the red line).
    ground = np.where(areas.bend[areas.labels], relief - heights[areas.labels], np.nan)
    steps = [np.abs(np.diff(ground, axis=k)) for k in (0, 1)]
    assert max(float(np.nanmax(s)) for s in steps) == pytest.approx(2 / 21, abs=1e-6)
    assert float(np.nanmax(steps[0])) < 0.04
    # The seams stay C0 on both levels: l2 at 1 meets the cuff at 1 + 2/21.
    assert relief[15, 10] - relief[15, 9] == pytest.approx(2 / 21, abs=1e-6)


def test_cuff_inside_a_bend_rides_one_layer_above_it():
    """A cuff (offset 1) in the middle of the straight bend, touching no flat area."""
    labels = straight(12)
    labels[4:8, 14:26] = 4
    heights = np.array([0, 0, 2, 0, 1])
    is_bend = np.array([False, False, False, True, True])
    group = np.array([0, 0, 0, 1, 1])
    relief = interpolate_bends(labels, heights, is_bend, group)
    ramp_ = 2 * F0 / (F0 + F2)
    expected = np.broadcast_to(ramp_, (12, 20)).copy()
    expected[4:8, 4:16] += 1
    np.testing.assert_allclose(relief[:, 10:30], expected, rtol=0, atol=1e-6)


# -- arguments ---------------------------------------------------------------------------------------------


def test_labels_must_be_2d():
    with pytest.raises(ValueError, match=r"labels must be 2-D, got shape \(3,\)"):
        interpolate_bends(np.ones(3, dtype=np.int32), np.zeros(2), np.zeros(2, bool), np.zeros(2))


def test_flat_image_is_returned_as_heights():
    labels = np.array([[1, 1, 2], [1, 2, 2]], dtype=np.int32)
    relief = interpolate_bends(labels, np.array([0, 3, 5]), np.zeros(3, bool), np.zeros(3, np.int32))
    assert relief.tolist() == [[3, 3, 5], [3, 5, 5]]
