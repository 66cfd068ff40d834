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


MAKERS: dict[str, Callable[[str], list[tuple[str, bytes]]]] = {
    "swell-paper": swell_files,
}


def calibrate(medium: str, out_dir: Path, *, page: str = "a4") -> list[Path]:
    """Write the calibration sheet of ``medium`` into ``out_dir``; the paths written, in order."""
    from tactilemake.core.files import write_bytes
    from tactilemake.io.verify import check_file

    if medium not in MAKERS:
        raise TactileError(f"unknown medium {medium!r} (known: {', '.join(MEDIA)})")
    if page not in PAGE_CHOICES:
        raise TactileError(f"unknown page {page!r} (known: {', '.join(PAGE_CHOICES)})")
    files = MAKERS[medium](page)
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
