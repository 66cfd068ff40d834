"""G-code programs (RS-274, millimetres, absolute, straight moves only) and a reader for them.

Two dialects: ``linuxcnc`` (tool changes with ``T.. M6`` and tool length offsets ``G43 H..``,
path blending held to 1 micrometre with ``G64 P0.001``) and ``grbl`` (GRBL 1.1 has no tool
changer and no ``G64``: a change of tool is a ``M0`` pause with a comment saying what to put in
and to set Z zero again on the stock top). Work coordinates: X0 Y0 is the front left corner
of the relief, Z0 the top of the stock; Z is negative in the stock.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

DIALECTS = ("linuxcnc", "grbl")
RAPID, FEED, PLUNGE = 0, 1, 2


@dataclass(frozen=True)
class ProgramPass:
    """One pass as the writer needs it: tool number and fields, and its points (n, 3) in the
    work frame (Z relative to the stock top) with how each is reached (rapid, feed, plunge)."""

    number: int
    name: str
    tool: dict[str, Any]  # name, shape, diameter_mm, feed_mm_min, plunge_mm_min, spindle_rpm
    points: np.ndarray
    moves: np.ndarray


def comment(text: str) -> str:
    """A comment line; parentheses inside become brackets, and only printable ASCII is kept."""
    clean = "".join(ch if 32 <= ord(ch) < 127 else "?" for ch in text).replace("(", "[").replace(")", "]")
    return f"({clean})"


def _num(v: float) -> str:
    s = f"{v:.3f}"
    return "0.000" if s == "-0.000" else s


def _moves(points: np.ndarray, moves: np.ndarray, tool: dict[str, Any], state: dict[str, Any]) -> list[str]:
    """The motion lines, modal: a word only where it changes.

    Worked out on whole micrometres for all points at once; only the text is made point by
    point, and the common raster line (``X.. Z..``, nothing else new) with one format."""
    n = len(points)
    if n == 0:
        return []
    q = np.round(points * 1000).astype(np.int64)  # (n, 3) micrometres
    unset = np.iinfo(np.int64).min
    before = np.array(
        [unset if state[k] is None else round(float(state[k]) * 1000) for k in "xyz"], dtype=np.int64
    )
    prev = np.vstack([before[None, :], q[:-1]])
    keep = (q != prev).any(axis=1)  # a point where the tool already is says nothing
    q, kinds = q[keep], moves[keep]
    if len(q) == 0:
        return []
    prev = np.vstack([before[None, :], q[:-1]])
    changed = q != prev  # (m, 3)
    g = np.where(kinds == RAPID, 0, 1)
    g_before = {None: -1, "G0": 0, "G1": 1}[state["g"]]
    new_g = g != np.concatenate([[g_before], g[:-1]])
    fcode = np.where(kinds == RAPID, 0, np.where(kinds == PLUNGE, 2, 1))
    feed, plunge = _num(float(tool["feed_mm_min"])), _num(float(tool["plunge_mm_min"]))
    f_before = {None: 0, feed: 1, plunge: 2}.get(state["f"], -1)
    # the F in force before each point: the last feed move's, carried over rapids
    idx = np.where(fcode > 0, np.arange(len(fcode)), -1)
    last = np.maximum.accumulate(idx)
    f_prev = np.where(last >= 0, fcode[np.maximum(last, 0)], f_before)
    f_prev = np.concatenate([[f_before], f_prev[:-1]])
    new_f = (fcode > 0) & (fcode != f_prev)
    common = changed[:, 0] & ~changed[:, 1] & changed[:, 2] & ~new_g & ~new_f
    xs, ys, zs = (q[:, k].tolist() for k in range(3))
    out = []
    for i, (x, y, z) in enumerate(zip(xs, ys, zs, strict=True)):
        if common[i]:
            out.append(f"X{x / 1000:.3f} Z{z / 1000:.3f}")
            continue
        words = []
        if new_g[i]:
            words.append("G0" if g[i] == 0 else "G1")
        if changed[i, 0]:
            words.append(f"X{x / 1000:.3f}")
        if changed[i, 1]:
            words.append(f"Y{y / 1000:.3f}")
        if changed[i, 2]:
            words.append(f"Z{z / 1000:.3f}")
        if new_f[i]:
            words.append("F" + (plunge if fcode[i] == 2 else feed))
        out.append(" ".join(words))
    last_f = fcode[fcode > 0]
    state.update(
        g="G0" if g[-1] == 0 else "G1",
        x=_num(xs[-1] / 1000),
        y=_num(ys[-1] / 1000),
        z=_num(zs[-1] / 1000),
        f=state["f"] if len(last_f) == 0 else (plunge if last_f[-1] == 2 else feed),
    )
    return out


def gcode_program(
    passes: Sequence[ProgramPass], *, dialect: str, header: Sequence[str], safe_z_mm: float
) -> str:
    """The program for ``passes`` in order; ``header`` lines become comments at its top.
    ``safe_z_mm`` is the work Z of rapids above the stock."""
    if dialect not in DIALECTS:
        raise ValueError(f"dialect {dialect!r} is none of {', '.join(DIALECTS)}")
    lines = [comment(h) for h in header]
    lines.append("G21 G90 G17 G94 G40")  # millimetres, absolute, XY plane, feed per minute, no radius offset
    if dialect == "linuxcnc":
        lines.append("G49 G54 G64 P0.001")
    state: dict[str, Any] = {"g": None, "x": None, "y": None, "z": None, "f": None}
    safe = _num(safe_z_mm)
    for i, p in enumerate(passes):
        t = p.tool
        lines.append(
            comment(f"pass {p.name}: tool T{p.number} {t['name']}, {t['shape']} {t['diameter_mm']:g} mm")
        )
        if dialect == "linuxcnc":
            lines += [f"T{p.number} M6", f"G43 H{p.number}"]
        else:
            if i > 0:
                lines += [
                    "M5",
                    comment(f"change to T{p.number} {t['name']} and set Z0 on the stock top, then resume"),
                    "M0",
                ]
            lines.append(f"T{p.number}")
        lines.append(f"G0 Z{safe}")
        state.update(g="G0", z=safe)
        lines.append(f"S{round(t['spindle_rpm'])} M3")
        lines.append("G4 P3")  # let the spindle reach its speed
        lines += _moves(p.points, p.moves, t, state)
        if state["z"] != safe:
            lines.append(f"G0 Z{safe}")
            state.update(g="G0", z=safe)
    lines += ["M5", "M2", ""]
    return "\n".join(lines)


class GcodeError(ValueError):
    """A program that the reader does not accept: ``line`` (from 1) and what is wrong."""

    def __init__(self, line: int, message: str):
        self.line = line
        super().__init__(f"line {line}: {message}")


_ALLOWED_G = {0, 1, 4, 17, 21, 40, 43, 49, 54, 64, 90, 94}
_ALLOWED_M = {0, 2, 3, 5, 6, 30}


@dataclass(frozen=True)
class ToolMoves:
    """The moves made with one tool: ``points`` (n, 3) work coordinates, ``rapid`` (n,) bool
    (True: the move to that point is a rapid)."""

    tool: int
    points: np.ndarray
    rapid: np.ndarray


_last: list[Any] = [None, None]  # the text read last and what it gave (it is read twice: check, verify)


def parse_gcode(text: str) -> list[ToolMoves]:
    """Read a program back into its straight moves, grouped by tool (``T`` words). Accepts
    the words :func:`gcode_program` writes and the usual set-up codes; refuses arcs, inches,
    incremental moves and anything else, naming the line."""
    if _last[0] is not None and len(_last[0]) == len(text) and _last[0] == text:
        return list(_last[1])
    segments = _parse(text)
    _last[0], _last[1] = text, tuple(segments)
    return segments


def _parse(text: str) -> list[ToolMoves]:
    segments: list[ToolMoves] = []
    tool = 0
    pts: list[tuple[float, float, float]] = []
    rapid: list[bool] = []
    pos = [float("nan")] * 3
    motion = -1
    ended = False

    def flush() -> None:
        if pts:
            segments.append(ToolMoves(tool, np.array(pts, dtype=float), np.array(rapid, dtype=bool)))
            pts.clear()
            rapid.clear()

    axes = {"X": 0, "Y": 1, "Z": 2}
    fast = {"X", "Y", "Z"}
    for n, raw in enumerate(text.split("\n"), start=1):
        if raw and raw[0] in fast and not ended and motion >= 0:
            # the common line, modal coordinates only ("X1.200 Z-3.400"): no checks to make but
            # the numbers; anything else goes the long way
            try:
                for w in raw.split(" "):
                    pos[axes[w[0]]] = float(w[1:])
            except (KeyError, ValueError, IndexError):
                pass
            else:
                at = (pos[0], pos[1], pos[2])
                if at[0] == at[0] and at[1] == at[1] and at[2] == at[2] and (not pts or pts[-1] != at):
                    pts.append(at)
                    rapid.append(motion == 0)
                continue
        line = raw.strip()
        if not line or line == "%":
            continue
        if ended:
            raise GcodeError(n, "text after the program end (M2)")
        if "(" in line or ";" in line:
            line = _strip_comments(line, n)
            if not line:
                continue
        words = line.upper().split()
        moved = False
        for w in words:
            letter, value = w[0], w[1:]
            try:
                v = float(value)
            except ValueError:
                raise GcodeError(n, f"{w!r} is not a letter followed by a number") from None
            if letter in axes:
                pos[axes[letter]] = v
                moved = True
            elif letter == "G":
                code = int(v) if v == int(v) else -1
                if code in (0, 1):
                    motion = code
                elif code in (2, 3):
                    raise GcodeError(n, f"{w}: arcs are not used")
                elif code == 20:
                    raise GcodeError(n, "G20: inches; the programs are in millimetres (G21)")
                elif code == 91:
                    raise GcodeError(n, "G91: incremental moves; the programs are absolute (G90)")
                elif code not in _ALLOWED_G:
                    raise GcodeError(n, f"{w} is not a code these programs use")
            elif letter == "M":
                code = int(v) if v == int(v) else -1
                if code not in _ALLOWED_M:
                    raise GcodeError(n, f"{w} is not a code these programs use")
                if code in (2, 30):
                    ended = True
            elif letter == "T":
                flush()
                tool = int(v)
            elif letter not in "FSPH":
                raise GcodeError(n, f"{w!r}: unknown word")
        if moved:
            if motion < 0:
                raise GcodeError(n, "a move before any G0 or G1")
            at = (pos[0], pos[1], pos[2])
            if at[0] == at[0] and at[1] == at[1] and at[2] == at[2] and (not pts or pts[-1] != at):
                pts.append(at)  # known on every axis (not nan), and somewhere new
                rapid.append(motion == 0)
    if not ended:
        raise GcodeError(len(text.split("\n")), "the program has no end (M2)")
    flush()
    return segments


def _strip_comments(line: str, n: int) -> str:
    out, depth = [], 0
    for ch in line:
        if ch == ";" and depth == 0:
            break
        if ch == "(":
            if depth:
                raise GcodeError(n, "a comment inside a comment")
            depth = 1
        elif ch == ")":
            if not depth:
                raise GcodeError(n, "')' without '('")
            depth = 0
        elif not depth:
            out.append(ch)
    if depth:
        raise GcodeError(n, "a comment that is not closed")
    return "".join(out).strip()
