"""Raster toolpaths over a height field: roughing levels with a flat end, finishing with a ball.

Points are in the machine frame of :class:`~tactilemake.core.surface.ReliefSurface`
(``x = col * pixel_mm``, ``y = (rows - 1 - row) * pixel_mm``, ``z`` the tip height above the
bed), rounded to micrometres, ``z`` upwards. Each point says how the tool gets there: a rapid,
a feed move, or a plunge at the plunge feed. Every move is straight and clear of the target:

* along a raster line, no lower than the cutter locations of
  :func:`~tactilemake.stages.tooloffset.raster_heights` at the samples and on the moves;
* between lines and between cut runs, up to where no part of the target under the tool is
  higher (and, roughing, above the stock the earlier levels left), across, and down;
* in and out, vertically from and to the safe height (in at the plunge feed, since an earlier
  pass may have left stock there).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tactilemake.core.errors import InputProblem
from tactilemake.stages.cutter import Tool
from tactilemake.stages.tooloffset import both_ends, raster_heights

RAPID, FEED, PLUNGE = 0, 1, 2
DIRECTIONS = ("x", "y", "alternate")


@dataclass(frozen=True)
class Pass:
    """One tool's moves: ``points`` (n, 3) float mm, ``moves`` (n,) uint8 (RAPID, FEED, PLUNGE);
    ``clear``: for each raster direction, the (cl, seg) of :func:`raster_heights` that its lines
    keep above (with the roughing allowance added), for a check of the program."""

    name: str
    tool: Tool
    points: np.ndarray
    moves: np.ndarray
    clear: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)


class ToolProblem(InputProblem):
    """A tool cannot make a pass (too short for the depth...); ``tool`` names it, ``part`` its field."""

    def __init__(self, tool: str, part: str, message: str):
        self.tool = tool
        self.part = part
        super().__init__(message)


def _um(v: np.ndarray, up: bool = False) -> np.ndarray:
    """Round to micrometres; heights upwards, so a move never ends lower than computed."""
    return (np.ceil(v * 1000 - 1e-6) if up else np.round(v * 1000)) / 1000


def _lines(n: int, step: int) -> list[int]:
    out = list(range(0, n, step))
    if out[-1] != n - 1:
        out.append(n - 1)
    return out


class _Builder:
    """Collects points; knows the frame and how to move between two points without touching."""

    def __init__(self, z: np.ndarray, pixel_mm: float, reach_px: int, safe_z_mm: float):
        self.z, self.p, self.reach, self.safe = z, pixel_mm, reach_px, safe_z_mm
        self.rows = z.shape[0]
        self.parts: list[np.ndarray] = []
        self.kinds: list[np.ndarray] = []
        self.at: tuple[int, int, float] | None = None  # (row, col, z) of the last point

    def xy(self, r: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.asarray(c) * self.p, (self.rows - 1 - np.asarray(r)) * self.p

    def add(self, r, c, zz, kind: int) -> None:
        x, y = self.xy(r, c)
        pts = np.column_stack(np.broadcast_arrays(np.atleast_1d(x), np.atleast_1d(y), np.atleast_1d(zz)))
        self.parts.append(pts.astype(float))
        self.kinds.append(np.full(len(pts), kind, dtype=np.uint8))

    def clear_height(self, r0: int, c0: int, r1: int, c1: int, extra: int = 0) -> float:
        """The highest target under the tool anywhere on the straight move between two samples."""
        k = self.reach + extra
        ra, rb = max(0, min(r0, r1) - k), min(self.rows, max(r0, r1) + k + 1)
        ca, cb = max(0, min(c0, c1) - k), min(self.z.shape[1], max(c0, c1) + k + 1)
        return float(self.z[ra:rb, ca:cb].max())

    def go(self, r: int, c: int, zz: float, floor: float = -math.inf, extra: int = 0) -> None:
        """Move to above (r, c), then down to ``zz``: over the target (and ``floor``) if near."""
        if self.at is None:
            # whatever an earlier pass left there, the plunge cuts it at the plunge feed
            self.add(r, c, self.safe, RAPID)
            self.add(r, c, zz, PLUNGE)
        else:
            r0, c0, z0 = self.at
            lift = max(z0, zz, floor, self.clear_height(r0, c0, r, c, extra))
            lift = float(_um(np.array(lift), up=True))
            if lift > z0:
                self.add(r0, c0, lift, FEED)
            if r0 != r and c0 != c:
                self.add(r0, c, lift, FEED)  # along the grid: inside the same box, cheaper to check
            self.add(r, c, lift, FEED)
            if lift > zz:
                self.add(r, c, zz, PLUNGE)
        self.at = (r, c, zz)

    def line(self, r: np.ndarray, c: np.ndarray, zz: np.ndarray) -> None:
        self.add(r, c, zz, FEED)
        self.at = (int(r[-1]), int(c[-1]), float(zz[-1]))

    def finish(self, name: str, tool: Tool, clear: dict[str, tuple[np.ndarray, np.ndarray]]) -> Pass:
        if self.at is not None:
            r, c, _ = self.at
            self.add(r, c, self.safe, RAPID)
        pts = np.concatenate(self.parts) if self.parts else np.zeros((0, 3))
        kinds = np.concatenate(self.kinds) if self.kinds else np.zeros(0, dtype=np.uint8)
        pts[:, :2] = _um(pts[:, :2])
        pts[:, 2] = _um(pts[:, 2], up=True)
        return Pass(name, tool, *merge_collinear(pts, kinds), clear)


def merge_collinear(points: np.ndarray, moves: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Drop feed points that lie exactly (in whole micrometres) on the line through their
    neighbours, heading the same way: the path the tool follows is the same."""
    if len(points) < 3:
        return points, moves
    q = np.round(points * 1000).astype(np.int64)
    d0, d1 = q[1:-1] - q[:-2], q[2:] - q[1:-1]
    cross = np.cross(d0, d1)
    same = (cross == 0).all(axis=1) & ((d0 * d1).sum(axis=1) > 0)
    same &= (moves[1:-1] == FEED) & (moves[2:] == FEED)
    keep = np.ones(len(points), dtype=bool)
    keep[1:-1] = ~same
    return points[keep], moves[keep]


def line_heights(cl: np.ndarray, seg: np.ndarray, raise_mm: float) -> tuple[np.ndarray, np.ndarray]:
    """The points of one raster line: (positions along it, tip heights), for cutter locations
    ``cl`` (n,) and the highest cutter location ``seg`` (n-1,) on each move between them.

    A move between two samples is safe when both its ends are at least as high as ``seg``.
    Each sample is raised to that where it takes ``raise_mm`` or less (a straight move); the
    other moves climb straight up at their lower end first (a step), so a sample next to a
    steep wall keeps its own cutter location instead of the wall's.
    """
    n = len(cl)
    if n == 1:
        return np.zeros(1, dtype=np.int64), cl.copy()
    ends = np.empty(n)
    ends[0], ends[-1] = seg[0], seg[-1]
    ends[1:-1] = np.maximum(seg[:-1], seg[1:])
    up = ends - cl
    h = np.where(up <= raise_mm, cl + np.maximum(up, 0.0), cl)
    i = np.arange(n - 1)
    after = h[:-1] < seg - 1e-12  # climb at the start of move i
    before = h[1:] < seg - 1e-12  # climb down at its end
    pos = np.concatenate([np.arange(n), i[after], i[before] + 1])
    zz = np.concatenate([h, seg[after], seg[before]])
    key = np.concatenate([3 * np.arange(n) + 1, 3 * i[after] + 2, 3 * (i[before] + 1)])
    order = np.argsort(key, kind="stable")
    return pos[order], zz[order]


def _step_px(tool: Tool, pixel_mm: float) -> int:
    return max(1, math.floor(tool.stepover_mm / pixel_mm + 1e-9))


def finishing_pass(
    z: np.ndarray,
    pixel_mm: float,
    tool: Tool,
    *,
    direction: str = "x",
    safe_z_mm: float,
    name: str = "finishing",
    diagonal: str = "upper",
    raise_mm: float = 0.05,
) -> Pass:
    """A raster over the whole surface, lines ``tool.stepover_mm`` apart (rounded down to whole
    samples), back and forth along ``direction``: ``x``, ``y``, or ``alternate`` (along x, then
    across it along y, which halves the scallops between lines). ``raise_mm``: see
    :func:`line_heights`."""
    if direction not in DIRECTIONS:
        raise ValueError(f"direction {direction!r} is none of {', '.join(DIRECTIONS)}")
    reach = math.ceil(tool.radius_mm / pixel_mm) + 1
    b = _Builder(z, pixel_mm, reach, safe_z_mm)
    step = _step_px(tool, pixel_mm)
    clear = {}
    for along in ("x", "y") if direction == "alternate" else (direction,):
        cl, seg = raster_heights(z, pixel_mm, tool, diagonal=diagonal, along=along)
        clear[along] = (cl, seg)
        if along == "y":
            cl, seg = cl.T, seg.T
        n_lines = cl.shape[0]
        for k, line in enumerate(_lines(n_lines, step)):
            f, m = cl[line], seg[line]
            if k % 2:
                f, m = f[::-1], m[::-1]
            pos, zz = line_heights(f, m, raise_mm)
            if k % 2:
                pos = len(f) - 1 - pos
            zz = _um(zz, up=True)
            r, c = (np.full(len(pos), line), pos) if along == "x" else (pos, np.full(len(pos), line))
            b.go(int(r[0]), int(c[0]), float(zz[0]))
            b.line(r, c, zz)
    return b.finish(name, tool, clear)


def roughing_pass(
    z: np.ndarray,
    pixel_mm: float,
    tool: Tool,
    *,
    allowance_mm: float,
    top_mm: float,
    safe_z_mm: float,
    name: str = "roughing",
    diagonal: str = "upper",
) -> Pass:
    """Levels ``tool.stepdown_mm`` apart from ``top_mm`` down; on each, raster lines along x
    ``tool.stepover_mm`` apart over the part of each line where material is left, at the
    level or at ``allowance_mm`` (vertically and sideways) above the target, whichever is higher."""
    if tool.shape != "flat":
        raise ToolProblem(
            tool.name, "shape", f"roughing needs a flat end mill, and {tool.name!r} is a {tool.shape}"
        )
    wide = tool.widened(allowance_mm)
    cl, seg = raster_heights(z, pixel_mm, wide, diagonal=diagonal, along="x")
    floor_mm = both_ends(cl, seg) + allowance_mm
    lowest = float(floor_mm.min())
    reach = math.ceil(tool.radius_mm / pixel_mm) + 1
    extra = math.ceil((wide.radius_mm + pixel_mm) / pixel_mm) + 1
    b = _Builder(z + allowance_mm, pixel_mm, reach, safe_z_mm)
    step = _step_px(tool, pixel_mm)
    levels = []
    level = top_mm
    while level > lowest + 1e-9:
        levels.append((level, max(level - tool.stepdown_mm, lowest)))
        level = levels[-1][1]
    k = 0
    cols = np.arange(z.shape[1])
    for above, level in levels:
        for row in _lines(z.shape[0], step):
            left = np.flatnonzero(floor_mm[row] < above - 1e-9)
            if len(left) == 0:
                continue
            c = cols[left[0] : left[-1] + 1]
            if k % 2:
                c = c[::-1]
            k += 1
            zz = _um(np.maximum(level, floor_mm[row, c]), up=True)
            b.go(row, int(c[0]), float(zz[0]), floor=above, extra=extra)
            b.line(np.full(len(c), row), c, zz)
    return b.finish(name, tool, {"x": (cl + allowance_mm, seg + allowance_mm)})


def check_reach(p: Pass, top_mm: float) -> None:
    """The pass must not cut deeper below the stock top than the tool's flutes are long."""
    if len(p.points) == 0:
        return
    depth = top_mm - float(p.points[:, 2].min())
    if depth > p.tool.flute_mm + 1e-9:
        raise ToolProblem(
            p.tool.name,
            "flute_mm",
            f"the {p.name} pass cuts {depth:.2f} mm below the top of the stock, deeper than the "
            f"{p.tool.flute_mm:g} mm flutes of {p.tool.name!r}; "
            "use a tool with longer flutes or a shallower relief",
        )


def machining_minutes(p: Pass, rapid_mm_min: float) -> float:
    """Time the moves take at their feeds (no acceleration), minutes."""
    if len(p.points) < 2:
        return 0.0
    lengths = np.linalg.norm(np.diff(p.points, axis=0), axis=1)
    kinds = p.moves[1:]
    speed = np.where(
        kinds == RAPID, rapid_mm_min, np.where(kinds == PLUNGE, p.tool.plunge_mm_min, p.tool.feed_mm_min)
    )
    return float((lengths / speed).sum())
