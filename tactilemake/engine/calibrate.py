"""``tactilemake calibrate``: test sheets a museum makes on its own swell-paper machine, 3D
printer or laser, to tune its recipes' numbers (docs/calibration.md).

The sheets come from :mod:`tactilemake.stages.calibration_swell`, ``calibration_relief`` and
``calibration_laser``; this module turns them into files through the project's writers, checks
each file parses as what its name says (:func:`tactilemake.io.verify.check_file`) and writes it
atomically. The same medium and page give the same bytes.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from tactilemake import __version__
from tactilemake.core.errors import TactileError

MEDIA = ("swell-paper", "relief", "laser")
PAGE_CHOICES = ("a4", "a3", "braille")


def _metadata(medium: str) -> dict[str, str]:
    return {
        "title": f"tactilemake calibration sheet: {medium}",
        "generator": f"tactilemake {__version__}",
        "medium": medium,
    }


def swell_files(page: str = "a4") -> list[tuple[str, bytes]]:
    """calibration-1.svg, calibration-2.svg, calibration.pdf (both pages) and calibration.md."""
    from tactilemake.io.pdf import pages_pdf
    from tactilemake.io.swell import swell_svg
    from tactilemake.stages.calibration_common import calibration_md
    from tactilemake.stages.calibration_swell import swell_sheet

    sheet = swell_sheet(page)
    meta = _metadata("swell-paper")
    svgs = [
        swell_svg(
            page_mm=p.page_mm,
            title=f"tactilemake calibration, swell paper, page {k + 1}",
            metadata={**meta, "page": page},
            shapes=p.shapes,
            texts=p.texts,
        )
        for k, p in enumerate(sheet.pages)
    ]
    names = [f"calibration-{k + 1}.svg" for k in range(len(svgs))]
    intro = (
        f"Print `calibration.pdf` (or the SVG pages) on swell paper at 100 % scale ({page} page), "
        "swell it as you would a diagram, then check each row. First measure the scale bar at "
        "the top of each page: its outer edges must be 100 mm apart, or the printer scaled the "
        "page and nothing else on it can be trusted. Change the recipe field a row names to the "
        "value of the sample you prefer (in a recipe of your own, or in a spec's `params:`)."
    )
    md = calibration_md("swell paper", intro, sheet.rows, [*names, "calibration.pdf"])
    return [
        *((n, s.encode("utf-8")) for n, s in zip(names, svgs, strict=True)),
        ("calibration.pdf", pages_pdf(svgs, title="tactilemake calibration, swell paper")),
        ("calibration.md", md.encode("utf-8")),
    ]


def _boxes(rows) -> list[tuple[str, tuple[float, float, float, float]]]:
    return [(f"{row.letter}{s.number}", s.box_mm) for row in rows for s in row.samples]


def _headings(rows, x_mm: float) -> list[tuple[float, float, str]]:
    """Each row's title, just above its first sample."""
    return [(x_mm, min(s.box_mm[1] for s in row.samples) - 2.6, f"{row.letter}: {row.title}") for row in rows]


#: The calibration plate's mesh: no sample farther than this from the solid (a tenth of the
#: smallest step on it).
RELIEF_MAX_ERROR_MM = 0.01


def relief_files(page: str = "a4") -> list[tuple[str, bytes]]:
    """calibration.stl and .3mf (the plate, checked watertight), legend.svg, legend.png, calibration.md."""
    from tactilemake.io.calibration import legend_picture, legend_svg
    from tactilemake.io.mesh import stl_bytes, threemf_bytes
    from tactilemake.io.png import png_bytes
    from tactilemake.stages.calibration_common import calibration_md, fmt_mm
    from tactilemake.stages.calibration_relief import relief_plate
    from tactilemake.stages.hillshade import hillshade
    from tactilemake.stages.relief_mesh import check_solid, mesh_surface

    plate = relief_plate()
    surface = plate.surface
    vertices, faces, _ = mesh_surface(surface.z_mm, surface.pixel_mm, RELIEF_MAX_ERROR_MM)
    try:
        check_solid(vertices, faces)
    except ValueError as exc:
        raise TactileError(f"calibrate: the relief plate is not watertight ({exc}); this is a bug") from None
    meta = _metadata("relief")
    w, d = surface.size_mm
    boxes = _boxes(plate.rows)
    legend = legend_svg(
        size_mm=(w, d),
        title=f"tactilemake calibration plate, {fmt_mm(w)} x {fmt_mm(d)} mm: legend (far edge at the top)",
        metadata=meta,
        boxes=boxes,
        headings=_headings(plate.rows, 14.0),
    )
    picture = legend_picture(hillshade(surface.z_mm, surface.pixel_mm), surface.pixel_mm, boxes)
    intro = (
        f"Print `calibration.stl` or `calibration.3mf` (a {fmt_mm(w)} x {fmt_mm(d)} mm plate, "
        f"{fmt_mm(surface.base_mm + 0.6)} mm thick, samples up to "
        f"{fmt_mm(float(surface.z_mm.max()))} mm) at 100 % scale, flat on the bed, with the "
        "settings you use for reliefs. `legend.svg` (true scale) and `legend.png` show what is "
        "where; rows run from the plate's far edge (row a) to its near edge, samples from left to "
        "right. Check first that the plate measures its size: a printer that shrinks it needs "
        "its own scale corrected before any other number here means anything."
    )
    files = ["calibration.stl", "calibration.3mf", "legend.svg", "legend.png"]
    md = calibration_md("relief (3D printer)", intro, plate.rows, files)
    return [
        ("calibration.stl", stl_bytes(vertices, faces, meta)),
        ("calibration.3mf", threemf_bytes(vertices, faces, meta, name="calibration plate")),
        ("legend.svg", legend.encode("utf-8")),
        ("legend.png", png_bytes(picture, meta, description="the calibration plate, shaded, samples boxed")),
        ("calibration.md", md.encode("utf-8")),
    ]


#: The laser sheet's strokes, as the layered-depth-diagram recipe's ``sheets`` stage draws them.
CUT_STROKE_MM = 0.01
ENGRAVE_STROKE_MM = 0.2


def laser_files(page: str = "a4", layer_mm: float = 1.0) -> list[tuple[str, bytes]]:
    """calibration.svg and calibration.dxf (one sheet, cut and engrave layers), calibration.md."""
    from tactilemake.io.sheets import sheet_dxf, sheet_svg
    from tactilemake.stages.calibration_common import calibration_md, fmt_mm
    from tactilemake.stages.calibration_laser import SHEET_MM, laser_sheet

    sheet = laser_sheet(thickness_mm=layer_mm, hatch_mm=ENGRAVE_STROKE_MM)
    meta = {**_metadata("laser"), "layer-mm": fmt_mm(layer_mm)}
    svg = sheet_svg(
        sheet.drawing,
        title=f"tactilemake calibration sheet, laser, {fmt_mm(layer_mm)} mm material",
        metadata=meta,
        cut_stroke_mm=CUT_STROKE_MM,
        engrave_stroke_mm=ENGRAVE_STROKE_MM,
    )
    intro = (
        f"Cut `calibration.svg` or `calibration.dxf` ({fmt_mm(SHEET_MM[0])} x {fmt_mm(SHEET_MM[1])} mm, "
        f"drawn for {fmt_mm(layer_mm)} mm material: `tactilemake calibrate --medium laser --layer-mm T` "
        "draws it for another) with the settings you use for diagrams: red hairlines "
        f"({fmt_mm(CUT_STROKE_MM)} mm) are cuts, blue strokes ({fmt_mm(ENGRAVE_STROKE_MM)} mm) "
        "engraving, engraving first. In the DXF the cuts of a piece are on layer `CUT_<piece>` and "
        "its engraving on `ENGRAVE_<piece>`, in the SVG in groups `piece-<piece>`: a piece is a "
        "sample (`a2`, `f3`) or a row's strip (`b` the comb, `c` the strip of sizes, `d` the bar "
        "of fingers, `e` the plate of numbers). Rows "
        "run from the top of the sheet; each row's letter is engraved at its left."
    )
    labels = (
        "Every row has its letter engraved at its left, every sample its value engraved beside it "
        "(braille is on the tags of row f only: each engraved label costs laser time). `b4` is row "
        "b, sample 4, counted from the left."
    )
    md = calibration_md("laser", intro, sheet.rows, ["calibration.svg", "calibration.dxf"], labels)
    return [
        ("calibration.svg", svg.encode("utf-8")),
        ("calibration.dxf", sheet_dxf(sheet.drawing, metadata=meta)),
        ("calibration.md", md.encode("utf-8")),
    ]


MAKERS: dict[str, Callable[..., list[tuple[str, bytes]]]] = {
    "swell-paper": swell_files,
    "relief": relief_files,
    "laser": laser_files,
}


def calibrate(medium: str, out_dir: Path, *, page: str = "a4", layer_mm: float = 1.0) -> list[Path]:
    """Write the calibration sheet of ``medium`` into ``out_dir``; the paths written, in order.
    ``page`` is swell paper's page, ``layer_mm`` the laser's material thickness."""
    from tactilemake.core.files import write_bytes
    from tactilemake.io.verify import check_file

    if medium not in MAKERS:
        raise TactileError(f"unknown medium {medium!r} (known: {', '.join(MEDIA)})")
    if page not in PAGE_CHOICES:
        raise TactileError(f"unknown page {page!r} (known: {', '.join(PAGE_CHOICES)})")
    if not 0.3 <= layer_mm <= 6.0:  # the comb's slots are 14 mm apart
        raise TactileError(
            f"--layer-mm must be between 0.3 and 6 mm (the material's thickness), got {layer_mm:g}"
        )
    files = laser_files(page, layer_mm) if medium == "laser" else MAKERS[medium](page)
    for name, data in files:  # every file checked before any is written
        try:
            check_file(name, data)
        except ValueError as exc:
            raise TactileError(f"calibrate: {exc}; not written. This is a bug, please report it") from None
    written = []
    for name, data in files:
        write_bytes(out_dir / name, data)
        written.append(out_dir / name)
    return written
