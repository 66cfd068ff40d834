"""G-code programs: what the writer says in each dialect, and the reader that checks them."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.io.gcode import FEED, PLUNGE, RAPID, GcodeError, ProgramPass, gcode_program, parse_gcode
from tactilemake.io.verify import check_file

TOOL = {
    "name": "ball3",
    "shape": "ball",
    "diameter_mm": 3.0,
    "feed_mm_min": 1500.0,
    "plunge_mm_min": 400.0,
    "spindle_rpm": 18000.0,
}
FLAT = {**TOOL, "name": "flat6", "shape": "flat", "diameter_mm": 6.0, "feed_mm_min": 1800.0}


def one_pass(number: int = 1, tool: dict | None = None) -> ProgramPass:
    pts = np.array([[0, 10, 5], [0, 10, -1.25], [0.2, 10, -1.25], [0.4, 10, -1.3], [0.4, 10, 5]], dtype=float)
    moves = np.array([RAPID, PLUNGE, FEED, FEED, RAPID], dtype=np.uint8)
    return ProgramPass(number, "finishing", tool or TOOL, pts, moves)


def test_linuxcnc_program_text():
    text = gcode_program(
        [one_pass(2)], dialect="linuxcnc", header=["Madonna (study)", "stock 10 x 10 x 5 mm"], safe_z_mm=5.0
    )
    assert text.splitlines() == [
        "(Madonna [study])",
        "(stock 10 x 10 x 5 mm)",
        "G21 G90 G17 G94 G40",
        "G49 G54 G64 P0.001",
        "(pass finishing: tool T2 ball3, ball 3 mm)",
        "T2 M6",
        "G43 H2",
        "G0 Z5.000",
        "S18000 M3",
        "G4 P3",
        "X0.000 Y10.000",
        "G1 Z-1.250 F400.000",
        "X0.200 F1500.000",
        "X0.400 Z-1.300",
        "G0 Z5.000",
        "M5",
        "M2",
    ]


def test_grbl_changes_tools_with_a_pause_and_has_no_g64():
    text = gcode_program([one_pass(1, FLAT), one_pass(2)], dialect="grbl", header=[], safe_z_mm=5.0)
    lines = text.splitlines()
    assert "G49 G54 G64 P0.001" not in lines and "M6" not in text
    i = lines.index("(change to T2 ball3 and set Z0 on the stock top, then resume)")
    assert lines[i - 1 : i + 3] == ["M5", lines[i], "M0", "T2"]


def test_the_reader_gets_back_every_point_by_tool():
    text = gcode_program([one_pass(1, FLAT), one_pass(2)], dialect="linuxcnc", header=["x"], safe_z_mm=5.0)
    segs = parse_gcode(text)
    assert [s.tool for s in segs] == [1, 2]
    first = segs[0]
    assert first.points.tolist() == [
        [0, 10, 5],
        [0, 10, -1.25],
        [0.2, 10, -1.25],
        [0.4, 10, -1.3],
        [0.4, 10, 5],
    ]
    assert first.rapid.tolist() == [True, False, False, False, True]
    # the second tool starts where the first one left the spindle, at the safe height
    assert segs[1].points[0].tolist() == [0.4, 10, 5]
    assert np.array_equal(segs[1].points[1:], first.points)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("G21 G90\nG0 X1 Y1 Z1\nG2 X2 Y2 I1 J0\nM2\n", "line 3: G2: arcs are not used"),
        ("G20\nM2\n", "line 1: G20: inches; the programs are in millimetres (G21)"),
        ("G91\nM2\n", "line 1: G91: incremental moves; the programs are absolute (G90)"),
        ("G0 X1 (no end\nM2\n", "line 1: a comment that is not closed"),
        ("X1 Y2\nM2\n", "line 1: a move before any G0 or G1"),
        ("G0 X1 Y2 Z3\n", "line 2: the program has no end (M2)"),
        ("G0 X1 Y2 Z3\nM2\nG0 X2\n", "line 3: text after the program end (M2)"),
        ("G0 X1 Q4\nM2\n", "line 1: 'Q4': unknown word"),
        ("G0 XX\nM2\n", "line 1: 'XX' is not a letter followed by a number"),
        ("G81 X1\nM2\n", "line 1: G81 is not a code these programs use"),
    ],
)
def test_the_reader_names_the_line_of_what_it_refuses(text, message):
    with pytest.raises(GcodeError) as err:
        parse_gcode(text)
    assert str(err.value) == message


def test_check_file_reads_nc_files():
    check_file("finishing.nc", gcode_program([one_pass()], dialect="grbl", header=[], safe_z_mm=5.0).encode())
    with pytest.raises(ValueError) as err:
        check_file("roughing.nc", b"G0 X1 Y1 Z1\nG3 X1 Y2 R1\nM2\n")
    assert (
        str(err.value)
        == "roughing.nc is not a G-code program these tools read (line 2: G3: arcs are not used)"
    )
    with pytest.raises(ValueError) as err:
        check_file("roughing.nc", "(Madonna – study)\nM2\n".encode())
    assert "is not a G-code program these tools read" in str(err.value)
