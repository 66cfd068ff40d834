"""CPU seconds of the description and build-report steps, on a project already built.

    python benchmarks/report.py [PROJECT]     (default: the current directory; build it first)

Measures, in one process (user + system CPU, ``resource.getrusage``): the description text of
every area output of the project from its saved areas and heights; espeak-ng speaking the
madonna's description (if madonna is built and espeak-ng is installed; that is a child process,
counted with RUSAGE_CHILDREN); and writing out/index.html (scanning out/, the receipts, the
PNG text chunks), with the page's size. Nothing but out/index.html and its record is written.
"""

from __future__ import annotations

import resource
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def cpu(who: int = resource.RUSAGE_SELF) -> float:
    r = resource.getrusage(who)
    return r.ru_utime + r.ru_stime


def main() -> None:
    from tactilemake import api
    from tactilemake.core.artifacts import AreaMap, Heights
    from tactilemake.engine.site import write_site
    from tactilemake.io.speech import espeak_version, speak_wav
    from tactilemake.stages.description import AreaWords, area_centroids, describe_areas, speech_text

    project = Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    specs, _ = api.load(project)
    words = 0
    t0 = cpu()
    texts = {}
    for spec in specs:
        build = project / "out" / spec.name / ".build"
        if not (build / "areas" / "areas.json").is_file():
            continue
        areas = AreaMap.load(build / "areas")
        heights = Heights.load(build / "heights") if (build / "heights" / "heights.json").is_file() else None
        at = area_centroids(areas.labels)
        named = [
            AreaWords(a.name, at[k], a.area_mm2, a.bend) for k, a in enumerate(areas.table, 1) if a.named
        ]
        text = describe_areas(
            title=spec.model.title, artist=spec.model.artist, year=spec.model.year,
            kind="layered-depth-diagram",
            width_mm=areas.width_mm, height_mm=areas.height_mm, areas=named,
            heights=None if heights is None else heights.heights,
        )  # fmt: skip
        texts[spec.name] = text
        words += len(text.split())
        print(
            f"{spec.name}: {areas.shape[1]} x {areas.shape[0]} px, {len(named)} named areas, "
            f"{len(text.split())} words"
        )
    t1 = cpu()
    print(f"description text of {len(texts)} exhibits ({words} words): {t1 - t0:.3f} s CPU")
    if "madonna" in texts and espeak_version() is not None:
        c0 = cpu(resource.RUSAGE_CHILDREN)
        wav = speak_wav(speech_text(texts["madonna"]))
        c1 = cpu(resource.RUSAGE_CHILDREN)
        print(f"espeak-ng, madonna: {c1 - c0:.3f} s CPU (child), {len(wav)} bytes")
    t2 = cpu()
    path = write_site(project, specs)
    t3 = cpu()
    print(f"out/index.html: {t3 - t2:.3f} s CPU, {path.stat().st_size} bytes")


if __name__ == "__main__":
    main()
