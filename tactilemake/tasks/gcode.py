"""Writer ``gcode``: toolpaths -> ``roughing.nc`` and ``finishing.nc``, checked for gouges.

The gouge check is always on: the programs are read back from their text, every tool is swept
along its moves over the relief's grid, and a program that leaves the block lower than the
target by more than :data:`GOUGE_MM` anywhere fails the task before any file is written.
"""

from __future__ import annotations

from typing import Annotated, Any

from tactilemake.core.errors import StageError
from tactilemake.core.surface import ReliefSurface
from tactilemake.core.toolpath import Toolpaths
from tactilemake.speclang.model import PositiveCount, StageParams, at_most
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "gcode"
DOC = "toolpaths -> G-code programs (LinuxCNC or GRBL), gouge-checked, and a simulated carve"
READS = (ReliefSurface, Toolpaths)
TARGETS = ("roughing.nc", "finishing.nc", "carve.png", "cam-report.json")
FORMATS = ("linuxcnc", "grbl")
#: The deepest the carved block may lie below the target anywhere (mm).
GOUGE_MM = 0.01


class Params(StageParams):
    #: Long side of the simulated-carve preview.
    preview_px: Annotated[PositiveCount, at_most(20000)] = 2000


values = identity_values


def _tool_numbers(paths: Toolpaths) -> dict[str, int]:
    numbers: dict[str, int] = {}
    for p in paths.passes:
        numbers.setdefault(p["tool"]["name"], len(numbers) + 1)
    return numbers


def _header(
    ctx: TaskContext, paths: Toolpaths, which: list[int], numbers: dict[str, int], dialect: str
) -> list[str]:
    meta = ctx.metadata()
    x, y, z = paths.stock_mm
    out = []
    if "title" in meta:
        out.append(
            f"{meta['title']}"
            + (f", {meta['artist']}" if "artist" in meta else "")
            + (f", {meta['year']}" if "year" in meta else "")
        )
    out += [
        f"made by {meta['generator']} for spec {meta['spec']} [task {meta['task']}]",
        f"inputs-sha256 {meta['inputs-sha256']}",
        f"dialect {dialect}; units mm [G21], absolute [G90]",
        f"stock {x:.3f} x {y:.3f} x {z:.3f} mm; "
        "X0 Y0 = front left corner of the relief, Z0 = top of the stock",
        f"safe height Z{paths.safe_z_mm - z:.3f}",
    ]
    total = 0.0
    for k in which:
        p = paths.passes[k]
        t = p["tool"]
        extra = (
            f", tip {t['tip_diameter_mm']:g} mm, taper {t['taper_deg']:g} deg"
            if t["shape"] == "tapered"
            else ""
        )
        out.append(
            f"T{numbers[t['name']]} {t['name']}: {t['shape']} end, diameter {t['diameter_mm']:g} mm{extra}, "
            f"flutes {t['flute_mm']:g} mm, feed {t['feed_mm_min']:g} mm/min, "
            f"plunge {t['plunge_mm_min']:g} mm/min, "
            f"{t['spindle_rpm']:g} rpm, stepover {t['stepover_mm']:g} mm, stepdown {t['stepdown_mm']:g} mm"
        )
        out.append(f"pass {p['name']} with T{numbers[t['name']]}: about {p['minutes']:.1f} min")
        total += p["minutes"]
    out.append(f"estimated machining time {total:.1f} min [{total / 60:.2f} h] at the programmed feeds")
    return out


def run(ctx: TaskContext, params: Params, surface: ReliefSurface, paths: Toolpaths) -> None:
    import numpy as np

    from tactilemake.core.digest import digest
    from tactilemake.io.gcode import ProgramPass, gcode_program, parse_gcode
    from tactilemake.io.png import png_bytes
    from tactilemake.stages.carve import carve, compare, deepest_entry
    from tactilemake.stages.hillshade import hillshade
    from tactilemake.tasks.cam import ToolParams, make_tool

    dialect = ctx.job.format or FORMATS[0]
    top = paths.stock_mm[2]
    numbers = _tool_numbers(paths)
    tools = {
        p["tool"]["name"]: make_tool(
            p["tool"]["name"], ToolParams.model_validate({k: v for k, v in p["tool"].items() if k != "name"})
        )
        for p in paths.passes
    }
    by_number = {numbers[n]: t for n, t in tools.items()}
    programs = {"roughing.nc": [0], "finishing.nc": list(range(1, len(paths.passes)))}
    texts = {}
    for file, which in programs.items():
        passes = []
        for k in which:
            pts, moves = paths.pass_points(k)
            work = pts.copy()
            work[:, 2] -= top
            meta = paths.passes[k]
            passes.append(ProgramPass(numbers[meta["tool"]["name"]], meta["name"], meta["tool"], work, moves))
        header = _header(ctx, paths, which, numbers, dialect)
        texts[file] = gcode_program(passes, dialect=dialect, header=header, safe_z_mm=paths.safe_z_mm - top)

    # The gouge check: read the programs back and carve them, in machining order.
    z = surface.z_mm.astype(np.float64)
    step = surface.pixel_mm / 2
    carved = np.full(z.shape, top)
    report: dict[str, Any] = {"programs": [], "gouge_limit_mm": GOUGE_MM, "check_step_mm": step}
    for file, which in programs.items():
        cuts = []
        for seg in parse_gcode(texts[file]):
            if seg.tool not in by_number:
                raise StageError(
                    ctx.job.task,
                    f"{file} uses tool T{seg.tool}, which no pass has. This is a bug, please report it",
                )
            pts = seg.points.copy()
            pts[:, 2] += top
            tool = by_number[seg.tool]
            cuts.append((tool, pts))
            clear = paths.clear[paths.clear_tools.index(tool.name)]
            depth, (x, y) = deepest_entry(pts, clear, surface.pixel_mm, step_mm=step)
            if depth > GOUGE_MM:
                raise StageError(
                    ctx.job.task,
                    f"{file} gouges the relief: with {tool.name} at x {x:.3f} mm, y {y:.3f} mm the tool cuts "
                    f"{depth:.3f} mm into the surface (at most {GOUGE_MM} mm is allowed); no program was "
                    "written. This is a bug, please report it",
                )
        carved = carve(carved, surface.pixel_mm, cuts, step_mm=step)
        found = compare(z, carved, surface.pixel_mm)
        if found.gouge_mm > GOUGE_MM:
            x, y = found.gouge_at
            raise StageError(
                ctx.job.task,
                f"{file} gouges the relief: at x {x:.3f} mm, y {y:.3f} mm the carve lies "
                f"{found.gouge_mm:.3f} mm "
                f"below the surface (at most {GOUGE_MM} mm is allowed); no program was written. "
                "This is a bug, please report it",
            )
        report["programs"].append(
            {
                "file": file,
                "passes": [
                    paths.passes[k] | {"tool_number": numbers[paths.passes[k]["tool"]["name"]]} for k in which
                ],
                "minutes": round(sum(paths.passes[k]["minutes"] for k in which), 2),
                "lines": texts[file].count("\n"),
                "sha256": digest(texts[file]),
                "deepest_below_target_mm": round(found.gouge_mm, 4),
                "most_left_above_target_mm": round(found.excess_mm, 4),
            }
        )
    report["carved"] = {
        "deepest_below_target_mm": round(found.gouge_mm, 4),
        "deepest_at_mm": list(found.gouge_at),
        "largest_scallop_mm": round(found.excess_mm, 4),
        "largest_scallop_at_mm": list(found.excess_at),
        "scallop_p99_mm": round(found.excess_p99_mm, 4),
    }
    ctx.note(
        f"gouge check passed: the carve lies nowhere more than {GOUGE_MM} mm below the relief (deepest "
        f"{found.gouge_mm:.3f} mm); most material left {found.excess_mm:.3f} mm "
        f"at x {found.excess_at[0]:.1f}, "
        f"y {found.excess_at[1]:.1f} mm, 99 % of the surface within {found.excess_p99_mm:.3f} mm"
    )
    for file, text in texts.items():
        ctx.write_text(file, text)
    image = np.round(30 + 225 * hillshade(carved, surface.pixel_mm, 315.0, 45.0)).astype(np.uint8)  # as shade
    longest = max(image.shape)
    if longest > params.preview_px:
        from PIL import Image

        f = params.preview_px / longest
        size = (max(1, round(image.shape[1] * f)), max(1, round(image.shape[0] * f)))
        image = np.asarray(Image.fromarray(image).resize(size, Image.Resampling.BOX))
    what = "simulated carve of the G-code programs, hillshaded (light from the upper left)"
    ctx.write_bytes("carve.png", png_bytes(image, ctx.metadata(), description=what))
    import json

    ctx.write_text("cam-report.json", json.dumps(report, indent=2, sort_keys=True) + "\n")
