"""CPU seconds of the painting page stages (outline-page, pattern-page) on the shipped still life,
without labels and with its nine, in one process (resource.getrusage, user + system).

    python benchmarks/page_labels.py [--repeat N]

Builds the still life's areas and textures first (not timed), from specs/stilllife.yaml.
"""

from __future__ import annotations

import argparse
import resource
import shutil
import statistics
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    from tactilemake.cli import main as cli
    from tactilemake.core.artifacts import AreaMap
    from tactilemake.core.labelset import LabelSet
    from tactilemake.core.texturemap import TextureMap
    from tactilemake.tasks import outline_page, pattern_page

    with tempfile.TemporaryDirectory() as tmp:
        specs = Path(tmp) / "specs"
        specs.mkdir()
        shutil.copy(ROOT / "specs" / "stilllife.yaml", specs)
        shutil.copytree(ROOT / "specs" / "stilllife", specs / "stilllife")
        tasks = ["stilllife:areas", "stilllife:textures", "stilllife:labels"]
        assert cli(["-C", tmp, "build", "--no-cache", *tasks]) == 0
        build = Path(tmp) / "out" / "stilllife" / ".build"
        areas, textures = AreaMap.load(build / "areas"), TextureMap.load(build / "textures")
        labels = LabelSet.load(build / "labels")
    bare = LabelSet((), labels.show, labels.table, labels.language)

    class Ctx:
        values = {"title": "Still life"}  # noqa: RUF012

        def note(self, text: str) -> None:
            pass

        def warn(self, text: str) -> None:
            pass

    runs = {
        "outline-page": lambda ls: outline_page.run(Ctx(), outline_page.Params(), areas, ls),
        "pattern-page": lambda ls: pattern_page.run(Ctx(), pattern_page.Params(), areas, textures, ls),
    }
    print("| stage | no labels, CPU s | 9 labels, CPU s | ratio |")
    print("|---|---|---|---|")
    for name, run in runs.items():
        run(bare)  # warm up imports
        times: dict[str, list[float]] = {"bare": [], "labelled": []}
        for _ in range(args.repeat):
            for kind, ls in (("bare", bare), ("labelled", labels)):
                start = _cpu()
                run(ls)
                times[kind].append(_cpu() - start)
        a, b = statistics.median(times["bare"]), statistics.median(times["labelled"])
        print(f"| {name} | {a:.2f} | {b:.2f} | {b / a:.2f} |")


if __name__ == "__main__":
    main()
