"""Sheets, layers and assembly of bend groups (Reichinger et al. 2011, section 4.5, Algorithm 1).

plan_sheets on literal label grids (bend thickness by propagating the deltas of touching bend
offsets; base layer = candidate with the longest connection), then extract_layers and
plan_assembly on the straight bend of test_bends (flat ``left`` at 0 on cols 0-9, a 20-px bend
on cols 10-29, flat ``right`` at 2 on cols 30-39; relief 2 (c - 9) / 21 on the bend).
"""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.core.errors import RelationProblem
from tactilemake.stages.assembly import EPS, plan_assembly
from tactilemake.stages.bends import interpolate_bends
from tactilemake.stages.layers import SheetGroup, extract_layers, plan_sheets

P = 0.5  # pixel_mm


def grid(*text: str) -> np.ndarray:
    return np.array([[int(ch) for ch in line] for line in text], dtype=np.int32)


# -- plan_sheets --------------------------------------------------------------------------------------


def test_bend_thickness_propagates_through_the_network_of_flat_areas():
    """a | b0 b1 | b | c0 c2 | c: two bends, each with a discontinuity (offsets 0/1 and 0/2).

    Bend 1: a touches offset 0, b offset 1: delta 1 from a to b. Bend 2: b touches offset 0, c
    offset 2: delta 2 from b to c. So b_a = 0, b_b = 1, b_c = 1 + 2 = 3, and each bend area takes
    the thickness of the flat areas it touches.
    """
    labels = grid(*["11223344556677"] * 4)
    names = ("a", "b0", "b1", "b", "c0", "c2", "c")
    is_bend = np.array([0, 0, 1, 1, 0, 1, 1, 0], dtype=bool)
    group = np.array([0, 0, 1, 1, 0, 2, 2, 0])
    heights = np.array([0, 0, 0, 1, 1, 0, 2, 4])
    groups, thickness = plan_sheets(labels, heights, is_bend, group, names)
    assert thickness.tolist() == [0, 0, 0, 1, 1, 1, 3, 3]
    # One sheet for both bends (they share b); base candidates k = h - b: a 0, b 0, c 1.
    assert groups == [SheetGroup(labels=(1, 2, 3, 4, 5, 6, 7), base=0, candidates=(0, 1))]


def test_flat_areas_a_bend_offset_joins_equally_merge():
    """Fig. 2-like: l1, r1 touch the arm (offset 0); l2, r2 the cuff (offset 1)."""
    labels = grid(
        "1155553",
        "1155553",
        "2266664",
        "2266664",
    )
    is_bend = np.array([0, 0, 0, 0, 0, 1, 1], dtype=bool)
    group = np.array([0, 0, 0, 0, 0, 1, 1])
    heights = np.array([0, 0, 1, 2, 3, 0, 1])
    groups, thickness = plan_sheets(labels, heights, is_bend, group)
    assert thickness.tolist() == [0, 0, 1, 0, 1, 0, 1]
    assert groups == [SheetGroup(labels=(1, 2, 3, 4, 5, 6), base=0, candidates=(0, 2))]


def test_contradicting_discontinuities_name_the_areas():
    """Bend 1 puts b one layer above a, bend 2 puts a one layer above b."""
    labels = grid(
        "1234",
        "1234",
        "1564",
        "1564",
    )
    names = ("a", "p0", "p1", "b", "q1", "q0")
    is_bend = np.array([0, 0, 1, 1, 0, 1, 1], dtype=bool)
    group = np.array([0, 0, 1, 1, 0, 2, 2])
    heights = np.array([0, 0, 0, 1, 1, 1, 0])
    with pytest.raises(RelationProblem) as err:
        plan_sheets(labels, heights, is_bend, group, names)
    assert err.value.index is None
    assert str(err.value) == "discontinuities on bends contradict each other around b, a, b"


def straight(rows: int = 12, top: int | None = None) -> np.ndarray:
    """The straight bend (labels 1 left, 2 bend, 3 right), optionally under ``top`` rows of an
    area outside the group (label 4)."""
    labels = np.ones((rows, 40), dtype=np.int32)
    labels[:, 10:30] = 2
    labels[:, 30:] = 3
    if top:
        labels = np.vstack([np.full((top, 40), 4, dtype=np.int32), labels])
    return labels


IS_BEND = np.array([False, False, True, False, False])
GROUP = np.array([0, 0, 1, 0, 0])


def topped() -> tuple[np.ndarray, np.ndarray]:
    """(16, 60) labels: 'top' (4) on rows 0-3 over the straight bend (rows 4-15) whose right area
    is 30 px wide (cols 30-59); and the black border between the bend and top (row 4)."""
    labels = straight(top=4)
    labels = np.hstack([labels, np.repeat(labels[:, -1:], 20, axis=1)])
    cut = np.zeros(labels.shape, dtype=bool)
    cut[4, 10:30] = True
    return labels, cut


@pytest.mark.parametrize(("h_top", "base"), [(1, 0), (2, 2)])
def test_base_layer_is_the_candidate_with_the_longest_connection(h_top, base):
    """A flat area 'top' over the whole group (cut from the bend by a black border) touches left
    (at 0) along 10 pixels and right (at 2) along 30. At 2 it is present on layer 2: right's 30
    pixels win and the sheet lies on layer 2, bending down to left. At 1 it is not there on
    layer 2 (no connection): left's 10 pixels on layer 0 win."""
    labels, cut = topped()
    heights = np.array([0, 0, 0, 2, h_top])
    groups, thickness = plan_sheets(labels, heights, IS_BEND, GROUP, cut=cut)
    assert groups == [SheetGroup(labels=(1, 2, 3), base=base, candidates=(0, 2))]
    assert thickness.tolist() == [0, 0, 0, 0, 0]


def test_a_black_border_keeps_a_flat_area_out_of_the_sheet():
    labels = straight()
    cut = np.zeros(labels.shape, dtype=bool)
    cut[:, 29] = True  # the bend meets right across a black border only
    groups, _ = plan_sheets(labels, np.array([0, 0, 0, 2]), IS_BEND[:4], GROUP[:4], cut=cut)
    assert groups == [SheetGroup(labels=(1, 2), base=0, candidates=(0,))]


def test_a_short_contact_keeps_a_flat_area_out_of_the_sheet():
    labels = straight()
    labels[:9, 30:] = 4  # right (label 3) now touches the bend along rows 9-11 only: 3 px
    heights = np.array([0, 0, 0, 2, 2])
    groups, _ = plan_sheets(labels, heights, IS_BEND, GROUP, min_contact_px=4)
    # Outside the sheet, right borders area 4 (both at 2) along 10 px: the sheet goes on layer 2.
    assert groups == [SheetGroup(labels=(1, 2, 4), base=2, candidates=(0, 2))]
    groups, _ = plan_sheets(labels, heights, IS_BEND, GROUP, min_contact_px=3)
    # Inside it, no area has an outside connection: the lowest candidate.
    assert groups == [SheetGroup(labels=(1, 2, 3, 4), base=0, candidates=(0, 2))]


# -- extract_layers and plan_assembly ------------------------------------------------------------------


def build(labels, heights, is_bend, group, cut=None):
    relief = interpolate_bends(labels, heights, is_bend, group, cut=cut)
    result = extract_layers(labels, relief, heights, is_bend=is_bend, group=group, cut=cut, pixel_mm=P)
    return relief, result, plan_assembly(result.pieces, result.stacks)


def summary(pieces):
    return [(p.id, p.role, p.bent, tuple(map(int, p.areas)), p.area_mm2) for p in pieces]


def test_a_raised_sheet_rests_on_support_pieces():
    """Base layer 0: the sheet runs from left (local 0) up to right (local 2). Under it, the
    support layer 0s holds every pixel at 1 or more (right, and the bend from col 20), and
    layer 1 the flat part of right."""
    labels = straight()
    heights = np.array([0, 0, 0, 2])
    relief, result, asm = build(labels, heights, IS_BEND[:4], GROUP[:4])
    assert result.groups == (SheetGroup(labels=(1, 2, 3), base=0, candidates=(0, 2)),)
    assert summary(result.pieces) == [
        ("0.1", "main", True, (1, 2, 3), 12 * 40 * P * P),
        ("0s.1", "support", False, (2, 3), 12 * 20 * P * P),  # cols 20-39
        ("1.1", "main", False, (3,), 12 * 10 * P * P),
    ]
    sheet = result.pieces[0]
    assert sheet.local_range == pytest.approx((0.0, 2.0), abs=1e-6)
    assert all(p.slits == () for p in result.pieces)
    # Re-stacked, the layers give back the relief, one layer above each pixel's height.
    assert np.abs(result.top - (relief + 1)).max() < 1e-6
    flat = ~IS_BEND[labels]
    assert (result.top[flat] == relief[flat] + 1).all()
    # Gluing: the support first, then layer 1's piece on it, then the bent sheet over both.
    assert asm.order == ("0s.1", "1.1", "0.1")
    assert asm.supports == {"0.1": ("0s.1", "1.1")}
    # The largest gap under the sheet: at col 19 (height 20/21) nothing is under it.
    assert asm.max_gap == pytest.approx(20 / 21, abs=1e-6)
    assert asm.max_overlap == 0.0


def test_a_sheet_whose_base_is_higher_bends_down_and_needs_no_support():
    labels, cut = topped()
    heights = np.array([0, 0, 0, 2, 2])
    relief, result, asm = build(labels, heights, IS_BEND, GROUP, cut)
    assert result.groups[0].base == 2
    sheet = next(p for p in result.pieces if p.bent)
    assert (sheet.id, sheet.areas) == ("2.1", ("1", "2", "3", "4"))
    assert sheet.local_range == pytest.approx((-2.0, 0.0), abs=1e-6)
    assert {p.role for p in result.pieces} == {"main"}
    assert np.abs(result.top - (relief + 1)).max() < 1e-6
    assert asm.order[-1] == "2.1"
    assert asm.max_gap < 1 and asm.max_overlap <= EPS


def test_pieces_never_interlock_when_an_outside_area_borders_both_ends_of_a_sheet():
    """'top' (at 1, outside the group) borders left (0) and right (2). On layer 0 it joins the
    sheet (same local height as left, cut from right by a slit); on layer 1 it must not join the
    support under right, or that piece would lie under the sheet at right and on it at top."""
    labels, cut = topped()
    heights = np.array([0, 0, 0, 2, 1])
    relief, result, asm = build(labels, heights, IS_BEND, GROUP, cut)
    assert result.groups[0].base == 0
    assert summary(result.pieces) == [
        ("0.1", "main", True, (1, 2, 3, 4), 16 * 60 * P * P),
        ("0s.1", "support", False, (2, 3), 12 * 40 * P * P),
        ("1.1", "main", False, (4,), 4 * 60 * P * P),  # top, on the sheet
        ("1.2", "main", False, (3,), 12 * 30 * P * P),  # under the sheet at right
    ]
    assert asm.order == ("0s.1", "1.2", "0.1", "1.1")
    assert np.abs(result.top - (relief + 1)).max() < 1e-6
    assert asm.max_gap == pytest.approx(20 / 21, abs=1e-6)
    assert asm.max_overlap == 0.0


def test_discontinuity_on_the_bend_adds_a_bent_layer():
    """Fig. 2-like: the arm (offset 0) between l1 at 0 and r1 at 2, the cuff (offset 1) between
    l2 at 1 and r2 at 3: the cuff side has bend thickness 1, a second bent sheet on layer 1."""
    labels = np.ones((20, 40), dtype=np.int32)
    labels[10:, :10], labels[:10, 30:], labels[10:, 30:] = 2, 3, 4
    labels[:10, 10:30], labels[10:, 10:30] = 5, 6
    is_bend = np.arange(7) >= 5
    group = is_bend.astype(np.int32)
    heights = np.array([0, 0, 1, 2, 3, 0, 1])
    relief, result, asm = build(labels, heights, is_bend, group)
    assert result.thickness.tolist() == [0, 0, 1, 0, 1, 0, 1]
    assert summary(result.pieces) == [
        ("0.1", "main", True, (1, 2, 3, 4, 5, 6), 20 * 40 * P * P),  # the ground layer
        ("0s.1", "support", False, (3, 4, 5, 6), 20 * 20 * P * P),
        ("1.1", "main", False, (3,), 10 * 10 * P * P),
        ("1.2", "main", True, (2, 4, 6), 10 * 40 * P * P),  # the second bent sheet
        ("1s.1", "support", False, (4,), 10 * 10 * P * P),
    ]
    assert result.pieces[3].local_range == pytest.approx((0.0, 2.0), abs=1e-6)
    # Top: relief + 1 on flat areas exactly, and on the bend to float precision.
    flat = ~is_bend[labels]
    assert (result.top[flat] == relief[flat] + 1).all()
    assert np.abs(result.top - (relief + 1))[~flat].max() < 1e-6
    # Supports before the sheets that rest on them; the second bent sheet lies on the first.
    assert asm.order == ("0s.1", "1s.1", "1.1", "0.1", "1.2")
    assert asm.supports == {"0.1": ("0s.1", "1.1", "1s.1"), "1.2": ()}
    assert asm.max_gap < 1 and asm.max_overlap == 0.0


def test_cuff_inside_a_bend_is_its_own_bent_piece_on_supports():
    labels = straight()
    labels[4:8, 14:26] = 4  # the cuff, offset 1
    is_bend = np.array([False, False, True, False, True])
    group = np.array([0, 0, 1, 0, 1])
    heights = np.array([0, 0, 0, 2, 1])
    relief, result, asm = build(labels, heights, is_bend, group)
    assert summary(result.pieces) == [
        ("0.1", "main", True, (1, 2, 3), (12 * 40 - 48) * P * P),
        ("0.2", "main", True, (4,), 48 * P * P),
        ("0s.1", "support", False, (2, 3, 4), (12 * 20 + 4 * 6) * P * P),
        ("1.1", "main", False, (3,), 12 * 10 * P * P),
        ("1.2", "main", False, (4,), 4 * 6 * P * P),
    ]
    cuff = result.pieces[1]
    assert cuff.local_range == pytest.approx((1 + 10 / 21, 1 + 32 / 21), abs=1e-6)
    assert np.abs(result.top - (relief + 1)).max() < 1e-6
    assert asm.order.index("1.2") < asm.order.index("0.2")
    assert asm.supports["0.2"] == ("0s.1", "1.2")
    assert asm.max_gap == pytest.approx(20 / 21, abs=1e-6) and asm.max_overlap == 0.0


def test_a_step_that_does_not_split_the_sheet_is_cut_as_a_slit():
    """left (at 0, rows 0-9, cols 0-19) and right (at 2, cols 20-39) share a border above a bend
    (rows 10-19) that joins them: one sheet, with a 10-px slit along x = 10 mm, y = 0-5 mm."""
    labels = np.ones((20, 40), dtype=np.int32)
    labels[:10, 20:] = 3
    labels[10:] = 2
    heights = np.array([0, 0, 0, 2])
    relief, result, asm = build(labels, heights, IS_BEND[:4], GROUP[:4])
    sheet = result.pieces[0]
    assert (sheet.id, sheet.bent, sheet.areas) == ("0.1", True, ("1", "2", "3"))
    assert len(sheet.slits) == 1
    np.testing.assert_allclose(sheet.slits[0], [[10.0, 0.0], [10.0, 5.0]], atol=1e-9)
    assert [p.id for p in result.pieces] == ["0.1", "0s.1", "1.1"]
    assert np.abs(result.top - (relief + 1)).max() < 1e-6
    assert asm.max_gap < 1 and asm.max_overlap == 0.0


def step_that_ends_inside() -> np.ndarray:
    """(6, 8) local heights: rows 0-2 step from 0 (cols 0-3) to 1 (cols 4-7); rows 3-5 rise by 1/7
    a column, so the step ends at row 3, inside the piece."""
    local = np.zeros((6, 8), dtype=np.float32)
    local[:3, 4:] = 1
    local[3:] = np.arange(8) / 7
    return local


def jumps(local: np.ndarray, step: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
    return np.abs(np.diff(local, axis=1)) >= step, np.abs(np.diff(local, axis=0)) >= step


def test_trace_slits_cuts_a_step_that_ends_inside_the_piece():
    from tactilemake.stages.outlines import trace_slits

    (slit,) = trace_slits(*jumps(step_that_ends_inside()), pixel_mm=1.0, origin=(10, 20))
    np.testing.assert_allclose(slit, [[24.0, 10.0], [24.0, 13.0]])  # x = col 4, y = rows 0-3
    # Shorter than min_mm (2 mm), it is a corner, not a step to cut ...
    assert trace_slits(*jumps(step_that_ends_inside()), pixel_mm=0.5) == []
    # ... unless it runs along a black border.
    cut_h, cut_v = jumps(step_that_ends_inside())
    (slit,) = trace_slits(cut_h, cut_v, keep_h=cut_h, keep_v=cut_v, pixel_mm=0.5)
    np.testing.assert_allclose(slit, [[2.0, 0.0], [2.0, 1.5]])
    assert trace_slits(*jumps(np.zeros((6, 8))), pixel_mm=1.0) == []


def test_a_staircase_slit_is_smoothed_like_an_outline():
    """A step along a 1:3 diagonal, drawn in pixel stair-steps: the slit follows the line
    within the tolerance in a handful of points, not 2 segments per pixel row."""
    from tactilemake.stages.outlines import trace_slits

    rows, cols = np.mgrid[0:60, 0:20]
    local = (cols * 3 >= rows).astype(np.float32)  # the step runs from (0, 0) to (60, 20)
    (slit,) = trace_slits(*jumps(local), pixel_mm=0.2, tolerance_mm=0.05)
    assert len(slit) <= 4
    # Every point within 0.15 mm (0.75 px) of the line x = y / 3 (in mm), ends included.
    x, y = slit[:, 0], slit[:, 1]
    assert np.abs(x - y / 3).max() * 3 / np.sqrt(10) < 0.15


def test_a_sliver_split_off_by_a_jump_stays_with_its_piece():
    from tactilemake.stages.layers import _pieces_of

    present = np.ones((6, 12), dtype=bool)
    local = np.zeros((6, 12), dtype=np.float32)
    local[:, 6:] = 1.0  # a real step: two pieces
    local[0, 0] = 0.9  # a 1-pixel part cut off by a jump: too small to be a piece
    labels, count = _pieces_of(present, local, min_part_px=3)
    assert count == 2
    np.testing.assert_array_equal(labels, np.repeat([[1] * 6 + [2] * 6], 6, axis=0))
    labels, count = _pieces_of(present, local, min_part_px=1)
    assert count == 3 and labels[0, 0] == 1 and labels[0, 1] == 2


def test_a_black_border_around_a_bend_is_cut_even_where_heights_nearly_agree():
    # A (0) | bend B | C (2), seams open; D (0) sits in a pocket of the bend behind a black
    # border. Near A the sheet is barely raised over D (< 0.5 layer), yet D must be cut free.
    labels = np.full((20, 40), 2)
    labels[:, :10], labels[:, 30:] = 1, 3
    labels[15:, 12:28] = 4
    heights = np.array([0, 0, 0, 2, 0])
    is_bend = np.array([False, False, True, False, False])
    group = np.array([0, 0, 1, 0, 0])
    cut = np.zeros(labels.shape, dtype=bool)
    cut[14:16, 11:29] = True
    cut[14:, [11, 12, 27, 28]] = True
    relief = interpolate_bends(labels, heights, is_bend, group, cut=cut)
    assert 0 < relief[14, 13] < 0.5  # the sheet just above D's left end
    result = extract_layers(labels, relief, heights, is_bend=is_bend, group=group, cut=cut, pixel_mm=1.0)
    layer0 = [p for p in result.pieces if p.layer == 0 and p.role == "main"]
    assert sorted(p.areas for p in layer0) == [("1", "2", "3"), ("4",)]


def test_no_support_stands_into_a_sheet_a_hair_more_than_the_tolerance_under_a_layer():
    """Issue 13: 100 bends on 6000 x 8000 failed the re-stacking check. The straight bend from
    left (0) up to right (6), with one bend pixel at 5.99989986 (float32), 1.0014e-4 under
    layer 6, and the one below it a float32 step higher, 9.966e-5 under it. In float32,
    5.99989986 - 1 + LIFT_EPS rounds to 5.0, so a support on layer 5 reached 6.0, 1.0014e-4
    into the sheet: over STACK_EPS (1e-4); the message read "overlap 0.000, gap 1.000" (0.9999,
    rounded). That pixel lacks 1.0014e-4 of reaching layer 5's top, so layer 5 leaves it out,
    and the largest overlap is the other pixel's, within the tolerance."""
    labels = straight()
    heights = np.array([0, 0, 0, 6])
    relief = interpolate_bends(labels, heights, IS_BEND[:4], GROUP[:4])
    short = np.float32(6 - 1.0014e-4)
    relief[5, 28] = short
    relief[6, 28] = np.nextafter(short, np.float32(7))
    assert 6 - float(relief[5, 28]) > EPS > 6 - float(relief[6, 28])
    result = extract_layers(labels, relief, heights, is_bend=IS_BEND[:4], group=GROUP[:4], pixel_mm=P)
    layer5 = next(plab for level, role, plab, _ in result.stacks if (level, role) == (5, "main"))
    assert layer5[5, 28] == 0 and layer5[6, 28] > 0
    assert (layer5[:, 30:] > 0).all() and not layer5[:, :28].any()
    asm = plan_assembly(result.pieces, result.stacks)
    assert asm.max_overlap == pytest.approx(6 - float(relief[6, 28]), abs=1e-9)
    assert asm.max_overlap <= EPS and asm.max_gap < 1
