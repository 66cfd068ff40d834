import dataclasses
import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

from tactilemake.core.artifacts import Piece, Placement, place
from tactilemake.stages.nesting import nest_pieces


def rect(w, h, x=0.0, y=0.0):
    return np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]], dtype=float)


def placed_polygon(piece, p):
    # Random blobs can cross themselves; nesting repairs them the same way.
    return shapely.make_valid(Polygon(place(piece.outer, p), [place(h, p) for h in piece.holes]))


def random_pieces(seed, n):
    """Star-shaped blobs 10-60 mm, some with a hole, a few 200 x 300 frames; anywhere."""
    rng = np.random.default_rng(seed)
    pieces = []
    for k in range(n):
        if k % 25 == 0:
            outer = rect(300, 200, *rng.uniform(-500, 500, 2))
            pieces.append(Piece(f"big{k}", outer, (rect(80, 80, *(outer[0] + 40)),)))
            continue
        r = rng.uniform(5, 30)
        m = int(rng.integers(5, 24))
        a = np.sort(rng.uniform(0, 2 * np.pi, m))
        rr = r * rng.uniform(0.5, 1.0, m)
        centre = rng.uniform(-500, 500, 2)
        outer = np.column_stack([rr * np.cos(a), rr * np.sin(a)]) + centre
        holes = ()
        if k % 3 == 0 and Polygon(outer).buffer(-4).contains(shapely.Point(centre).buffer(2.1)):
            t = np.linspace(0, 2 * np.pi, 12, endpoint=False)
            holes = (np.column_stack([2 * np.cos(t), 2 * np.sin(t)]) + centre,)
        pieces.append(Piece(f"p{k}", outer, holes))
    return pieces


def assert_valid_layout(pieces, nesting, *, gap, margin):
    by_id = {p.id: p for p in pieces}
    ids = [p.id for s in nesting.sheets for p in s.placements]
    assert sorted(ids) == sorted(by_id)  # every piece placed exactly once
    for s in nesting.sheets:
        polys = [placed_polygon(by_id[p.id], p) for p in s.placements]
        for p, poly in zip(s.placements, polys, strict=True):
            assert p.sheet == s.index
            minx, miny, maxx, maxy = poly.bounds
            assert minx >= margin - 1e-6 and miny >= margin - 1e-6
            assert maxx <= s.width_mm - margin + 1e-6 and maxy <= s.height_mm - margin + 1e-6
        for i in range(len(polys)):
            for j in range(i + 1, len(polys)):
                assert polys[i].distance(polys[j]) >= gap - 1e-6, (s.placements[i].id, s.placements[j].id)
        area = sum(poly.area for poly in polys)
        assert s.utilisation == pytest.approx(area / (s.width_mm * s.height_mm), rel=1e-9)


def test_four_squares_fill_one_sheet_column_by_column():
    square = rect(100, 100)
    nesting = nest_pieces([Piece(f"s{k}", square) for k in range(4)], sheet_width_mm=250, sheet_height_mm=250)
    assert len(nesting.sheets) == 1
    # Grown by half the 3 mm gap, a square is exactly 103 cells: neighbours are exactly 3 mm
    # apart and the first touches the 5 mm margin. Left column first, then down.
    assert nesting.sheets[0].placements == (
        Placement("s0", 0, 0.0, 5.0, 5.0),
        Placement("s1", 0, 0.0, 5.0, 108.0),
        Placement("s2", 0, 0.0, 108.0, 5.0),
        Placement("s3", 0, 0.0, 108.0, 108.0),
    )
    assert nesting.utilisation == pytest.approx(40000 / 62500)
    assert nesting.oversized == ()


def test_a_fifth_square_opens_a_second_sheet():
    pieces = [Piece(f"s{k}", rect(100, 100, 7 * k, -3 * k)) for k in range(5)]
    nesting = nest_pieces(pieces, sheet_width_mm=250, sheet_height_mm=250)
    assert [len(s.placements) for s in nesting.sheets] == [4, 1]
    assert nesting.placement("s4") == Placement("s4", 1, 0.0, 5.0 - 28, 5.0 + 12)
    assert nesting.sheets[1].utilisation == pytest.approx(0.16)
    assert nesting.utilisation == pytest.approx(50000 / 125000)


def test_place_rotates_about_the_origin_then_translates():
    pts = np.array([[1.0, 0.0], [0.0, 2.0]])
    assert place(pts, Placement("a", 0, 90.0, 10.0, 20.0)).tolist() == [[10.0, 21.0], [8.0, 20.0]]
    assert place(pts, Placement("a", 0, -90.0, 0.0, 0.0)).tolist() == [[0.0, -1.0], [2.0, 0.0]]
    assert place(pts, Placement("a", 0, 540.0, 0.0, 0.0)).tolist() == [[-1.0, 0.0], [0.0, -2.0]]
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    np.testing.assert_allclose(
        place(pts, Placement("a", 0, 30.0, 1.0, 1.0)), [[c + 1, s + 1], [-2 * s + 1, 2 * c + 1]]
    )


def test_rotation_saves_a_sheet():
    pieces = [Piece(f"r{k}", rect(350, 150)) for k in range(3)]
    upright = nest_pieces(pieces, rotations=(0,))
    assert [len(s.placements) for s in upright.sheets] == [2, 1]
    turned = nest_pieces(pieces)
    assert len(turned.sheets) == 1
    # Turned a quarter, each is 150 wide: three side by side, 3 mm apart.
    assert turned.sheets[0].placements == tuple(
        Placement(f"r{k}", 0, 90.0, 155.0 + 153 * k, 5.0) for k in range(3)
    )
    assert_valid_layout(pieces, turned, gap=3.0, margin=5.0)


def test_a_piece_that_fits_only_turned_is_turned_not_oversized():
    piece = Piece("long", rect(350, 150))
    nesting = nest_pieces([piece], sheet_width_mm=200, sheet_height_mm=400)
    assert nesting.oversized == ()
    assert nesting.sheets[0].placements == (Placement("long", 0, 90.0, 155.0, 5.0),)
    stuck = nest_pieces([piece], sheet_width_mm=200, sheet_height_mm=400, rotations=(0,))
    assert stuck.oversized == ("long",)
    (sheet,) = stuck.sheets
    assert (sheet.width_mm, sheet.height_mm, sheet.oversized) == (360.0, 160.0, True)
    assert sheet.placements == (Placement("long", 0, 0.0, 5.0, 5.0),)
    assert sheet.utilisation == pytest.approx(52500 / 57600)


def test_oversized_pieces_get_their_own_sheets_after_the_standard_ones():
    pieces = [
        Piece("huge", rect(700, 100, 10, 10)),
        Piece("small", rect(50, 50)),
        Piece("tall", rect(100, 650, -20, 0)),  # too tall upright, too wide turned
    ]
    nesting = nest_pieces(pieces)
    assert nesting.oversized == ("huge", "tall")
    assert [(s.width_mm, s.height_mm, s.oversized) for s in nesting.sheets] == [
        (600.0, 400.0, False),
        (710.0, 110.0, True),
        (110.0, 660.0, True),
    ]
    assert nesting.placement("huge") == Placement("huge", 1, 0.0, -5.0, -5.0)
    assert nesting.placement("tall") == Placement("tall", 2, 0.0, 25.0, 5.0)
    assert nesting.utilisation == pytest.approx((70000 + 2500 + 65000) / (240000 + 78100 + 72600))
    assert_valid_layout(pieces, nesting, gap=3.0, margin=5.0)


def test_a_piece_whose_cells_overflow_but_which_fits_exactly_gets_a_standard_sheet():
    # A 64-gon of diameter 390 fits the 390 mm usable height exactly, but its grown cells
    # (mitred corners reach past 196.5 mm) are 394 rows for a 393-row grid.
    t = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    disc = Piece("disc", np.column_stack([195 * np.cos(t), 195 * np.sin(t)]))
    small = Piece("small", rect(50, 50))
    nesting = nest_pieces([disc, small])
    assert nesting.oversized == ()
    assert len(nesting.sheets) == 1
    assert nesting.placement("disc") == Placement("disc", 0, 0.0, 200.0, 200.0)
    assert_valid_layout([disc, small], nesting, gap=3.0, margin=5.0)


def test_small_pieces_go_into_holes_unless_told_not_to():
    frame = Piece("frame", rect(200, 200), (rect(150, 150, 25, 25),))
    small = Piece("small", rect(100, 100))
    nesting = nest_pieces([frame, small], sheet_width_mm=250, sheet_height_mm=250)
    assert len(nesting.sheets) == 1
    hole = Polygon(place(frame.holes[0], nesting.placement("frame")))
    inner = placed_polygon(small, nesting.placement("small"))
    assert inner.within(hole) and hole.exterior.distance(inner) >= 3.0 - 1e-9
    apart = nest_pieces([frame, small], sheet_width_mm=250, sheet_height_mm=250, fill_holes=False)
    assert len(apart.sheets) == 2


@pytest.mark.parametrize("seed", [1, 2])
def test_random_layouts_keep_gaps_and_margins(seed):
    pieces = random_pieces(seed, 80)
    nesting = nest_pieces(pieces, gap_mm=2.5, margin_mm=8.0)
    assert nesting.oversized == ()
    assert_valid_layout(pieces, nesting, gap=2.5, margin=8.0)
    # Largest first: two frames per sheet, then every blob fits the first sheet.
    assert [len(s.placements) for s in nesting.sheets] == [78, 2]
    total = sum(shapely.make_valid(Polygon(p.outer, p.holes)).area for p in pieces)
    assert nesting.utilisation == pytest.approx(total / (2 * 240000))
    assert nesting.sheets[0].utilisation > 0.58


def test_deterministic_and_independent_of_input_order():
    pieces = random_pieces(3, 40)
    first = nest_pieces(pieces)
    assert nest_pieces(pieces) == first
    shuffled = [pieces[i] for i in np.random.default_rng(0).permutation(len(pieces))]
    assert nest_pieces(shuffled) == first


def test_any_angle_works():
    pieces = random_pieces(4, 30)
    nesting = nest_pieces(pieces, rotations=(0, 45, 90, 135, 180, 225, 270, 315), resolution_mm=2.0)
    assert_valid_layout(pieces, nesting, gap=3.0, margin=5.0)
    assert {p.rotation_deg for s in nesting.sheets for p in s.placements} - {
        0,
        45,
        90,
        135,
        180,
        225,
        270,
        315,
    } == set()


def test_no_gap_allows_touching_only():
    pieces = [Piece(f"s{k}", rect(50, 50)) for k in range(4)]
    nesting = nest_pieces(pieces, sheet_width_mm=100, sheet_height_mm=100, gap_mm=0.0, margin_mm=0.0)
    assert [(p.dx_mm, p.dy_mm) for p in nesting.sheets[0].placements] == [(0, 0), (0, 50), (50, 0), (50, 50)]
    assert nesting.utilisation == 1.0


def test_self_touching_outline_is_repaired():
    bowtie_ish = Piece("b", np.array([[0, 0], [10, 0], [10, 10], [5, 0.0], [0, 10]]))
    nesting = nest_pieces([bowtie_ish])
    assert len(nesting.sheets) == 1


def test_empty_input_gives_no_sheets():
    assert nest_pieces([]).sheets == ()
    assert nest_pieces([]).utilisation == 0.0


@pytest.mark.parametrize(
    ("pieces", "kwargs", "message"),
    [
        ([], {"gap_mm": -1.0}, "gap_mm must be >= 0, got -1.0"),
        ([], {"resolution_mm": 0.0}, "resolution_mm must be positive, got 0.0"),
        ([], {"resolution_mm": 1e3}, "resolution_mm 1000.0 is coarser than the usable part of the sheet"),
        ([], {"margin_mm": 200.0}, "margin_mm 200.0 leaves no room on a 600.0 x 400.0 mm sheet"),
        ([], {"rotations": ()}, "rotations must name at least one angle, got ()"),
        ([], {"rotations": (0, float("nan"))}, "rotations must be finite angles in degrees, got (0, nan)"),
        ([Piece("a", rect(1, 1)), Piece("a", rect(1, 1))], {}, "pieces[1]: id 'a' repeats pieces[0]"),
        ([Piece("", rect(1, 1))], {}, "pieces[0]: id must be a non-empty string, got ''"),
        ([Piece("a", np.zeros((2, 2)))], {}, "pieces[0] ('a'): outer must be (n >= 3, 2), got (2, 2)"),
        ([Piece("a", np.zeros((4, 2)))], {}, "pieces[0] ('a'): outline has no area"),
        (
            [Piece("a", rect(1, 1), (np.array([[0, 0], [1, np.inf], [1, 1.0]]),))],
            {},
            "pieces[0] ('a'): holes[0] has non-finite coordinates",
        ),
    ],
)
def test_bad_arguments_are_named(pieces, kwargs, message):
    with pytest.raises(ValueError) as err:
        nest_pieces(pieces, **kwargs)
    assert str(err.value) == message


def test_the_full_sheet_shortcut_finds_the_same_spot_as_the_fft(monkeypatch):
    from tactilemake.stages import nesting as nz

    monkeypatch.setattr(nz, "DIRECT_CELLS", 10**12)  # never fall back to the FFT
    rng = np.random.default_rng(5)
    rows, cols = 120, 180
    occ = np.zeros((rows, cols), dtype=bool)
    for _ in range(60):  # a sheet cluttered with rectangles, pockets between them
        r, c = rng.integers(0, rows), rng.integers(0, cols)
        occ[r : r + rng.integers(3, 25), c : c + rng.integers(3, 25)] = True
    checked = 0
    for k, piece in enumerate(random_pieces(6, 40)[1:]):
        grown = nz._geometry(piece, k).buffer(1.5, join_style="mitre", mitre_limit=1.0)
        for shape in nz._shapes(grown, (0, 90, 180, 270), 1.0):
            by_fft = nz._fit(nz._Bin(600, 400, occ, (120, 180)), shape)
            shortcut = nz._Bin(600, 400, occ, (120, 180), room=nz._room(occ))
            assert nz._fit(shortcut, shape) == by_fft
            checked += by_fft is not None
    assert checked > 20  # both outcomes were exercised


def test_scanline_raster_marks_exactly_the_cells_a_shape_reaches():
    from tactilemake.stages import nesting as nz

    # Oracle: every cell of the window tested with shapely, as the raster's docstring says.
    for k, piece in enumerate(random_pieces(8, 12)):
        geom = nz._move(nz._geometry(piece, k).buffer(1.1, join_style="mitre", mitre_limit=1.0), 17.0)
        for res in (1.0, 0.7):
            mask, i0, j0 = nz._raster(geom, res)
            h, w = mask.shape
            jj, ii = np.meshgrid(np.arange(-2, w + 2) + j0, np.arange(-2, h + 2) + i0)
            x0, y0 = jj * res, ii * res
            e = nz.EPS_MM
            boxes = shapely.box(x0 + e, y0 + e, x0 + res - e, y0 + res - e)
            want = shapely.intersects(geom, boxes) | shapely.contains_xy(geom, x0 + res / 2, y0 + res / 2)
            got = np.zeros_like(want)
            got[2 : 2 + h, 2 : 2 + w] = mask
            np.testing.assert_array_equal(got, want)


def test_a_new_sheet_turns_its_first_piece_so_the_next_one_fits_beside_it():
    # Two combs 300 wide whose teeth interlock only when both lie on their sides: upright,
    # each needs 300 of the 290 left beside the other. First fit puts the first one upright
    # (least far right) and the second on a sheet of its own; looking ahead turns the first.
    def comb(x_teeth):
        pts = [[0, 0], [300, 0], [300, 200]]
        for x in sorted(x_teeth, reverse=True):
            pts += [[x + 30, 200], [x + 30, 330], [x, 330], [x, 200]]
        return np.array([*pts, [0, 200]], dtype=float)

    pieces = [Piece("a", comb([40, 160])), Piece("b", comb([100, 220]))]
    nesting = nest_pieces(pieces)
    assert len(nesting.sheets) == 1
    assert nesting.placement("a").rotation_deg in (90.0, 270.0)
    assert_valid_layout(pieces, nesting, gap=3.0, margin=5.0)
    from tactilemake.stages import nesting as nz

    old = nz.LOOKAHEAD
    try:
        nz.LOOKAHEAD = 0
        assert len(nest_pieces(pieces).sheets) == 2
    finally:
        nz.LOOKAHEAD = old


def test_small_pieces_fill_the_sheet_made_for_an_oversized_one():
    # An oversized frame with a large hole: the small squares go into its hole, beside
    # nothing else, and no standard sheet is opened.
    frame = Piece("frame", rect(700, 300), (rect(600, 200, 50, 50),))
    squares = [Piece(f"s{k}", rect(90, 90)) for k in range(6)]
    nesting = nest_pieces([frame, *squares])
    assert nesting.oversized == ("frame",)
    (sheet,) = nesting.sheets
    assert sheet.oversized and (sheet.width_mm, sheet.height_mm) == (710.0, 310.0)
    assert [p.id for p in sheet.placements] == ["frame", *(f"s{k}" for k in range(6))]
    hole = Polygon(place(frame.holes[0], nesting.placement("frame")))
    for k in range(6):
        inner = placed_polygon(squares[k], nesting.placement(f"s{k}"))
        assert inner.within(hole) and hole.exterior.distance(inner) >= 3.0 - 1e-9
    assert_valid_layout([frame, *squares], nesting, gap=3.0, margin=5.0)
    assert sheet.utilisation == pytest.approx((210000 - 120000 + 6 * 8100) / (710 * 310))


def test_pieces_numbered_underneath_are_nested_mirrored_and_keep_their_gaps():
    from tactilemake.core.artifacts import Label

    pieces = random_pieces(9, 40)
    pieces = [
        dataclasses.replace(p, label=Label(p.id, *p.outer[0], 3.0, underside=k % 2 == 0))
        for k, p in enumerate(pieces)
    ]
    nesting = nest_pieces(pieces, gap_mm=2.2, margin_mm=5.1)
    for k, p in enumerate(pieces):
        assert nesting.placement(p.id).mirrored == (k % 2 == 0)
    assert_valid_layout(pieces, nesting, gap=2.2, margin=5.1)


def test_the_nest_task_keeps_material_margin_mm_from_the_edge_and_gaps_between_cuts():
    from types import SimpleNamespace

    from tactilemake.core.artifacts import LayerSet
    from tactilemake.stages.cutorder import offset_cuts
    from tactilemake.tasks import nest

    pieces = tuple(Piece(f"s{k}", rect(100, 100)) for k in range(4))
    layers = LayerSet(300, 300, pieces, tuple(p.id for p in pieces))
    ctx = SimpleNamespace(job=SimpleNamespace(task="t:nest"), warn=print)
    for offset_kerf in (False, True):
        params = nest.Params(kerf_mm=0.2, spacing_mm=2.0, margin_mm=5.0, offset_kerf=offset_kerf)
        nesting = nest.run(ctx, params, layers)
        assert (nesting.kerf_mm, nesting.cut_offset_mm) == (0.2, 0.1 if offset_kerf else 0.0)
        cut = [offset_cuts(p, nesting.cut_offset_mm) for p in pieces]
        polys = [placed_polygon(c, nesting.placement(c.id)) for c in cut]
        # The burn reaches half a kerf beyond the cut path: it ends exactly 5 mm from the edge.
        assert min(min(p.bounds[:2]) for p in polys) - 0.1 == pytest.approx(5.0, abs=1e-9)
        gaps = [a.distance(b) for i, a in enumerate(polys) for b in polys[i + 1 :]]
        assert min(gaps) == pytest.approx(2.2, abs=1e-9)  # squares on the grid: exactly kerf + spacing
        # With offset_kerf the cut squares are 100.2 wide: the pieces come out 100 wide.
        assert polys[0].bounds[2] - polys[0].bounds[0] == pytest.approx(100.2 if offset_kerf else 100.0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"rotation_step_deg": 70.0}, "rotation_step_deg 70 does not divide 360; use e.g. 90, 45, 30 or 15"),
        ({"rotation_step_deg": 0.0}, "greater than 0"),
    ],
)
def test_nest_params_reject_a_step_that_does_not_divide_a_turn(kwargs, message):
    from pydantic import ValidationError

    from tactilemake.tasks import nest

    with pytest.raises(ValidationError, match=message):
        nest.Params(**kwargs)


def test_rotation_steps_give_the_angles_tried():
    from tactilemake.tasks import nest

    assert nest.rotations(nest.Params()) == (0.0, 90.0, 180.0, 270.0)
    assert nest.rotations(nest.Params(rotation_step_deg=45.0)) == tuple(45.0 * k for k in range(8))
    assert nest.rotations(nest.Params(rotate=False, rotation_step_deg=45.0)) == (0.0,)
