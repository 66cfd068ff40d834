"""Benchmark the nest stage alone: sheets, utilisation and seconds on three fixed sets of pieces.

    python benchmarks/nesting.py [--work DIR] [--source DIR] [--cases madonna synthetic bsds500]
                                 [--runs 2] [--json-out FILE]

1. Prepares the pieces once per case and keeps them in ``--work`` (default
   ``/tmp/tactilemake-nesting``), so that every version measured nests the very same pieces:
   ``madonna`` (the repo's ``specs/madonna.yaml``), ``synthetic`` (the 3000 x 4000 project of
   ``benchmarks/make_synthetic.py`` with its default 20 bends, as ``benchmarks/run.py``
   builds it) and ``bsds500`` (the spec of ``tests/test_realdata.py``: BSDS500 image 24077
   from ``../shared/data``). A case is a full ``tactilemake build`` of its project with the
   repo's code; its ``layers`` artifact is copied to ``WORK/<case>/layers/``. Delete that
   folder to prepare it again.
2. Nests each case ``--runs`` times in a fresh interpreter, through the nest task's own
   ``run`` with the standard recipe's parameters, using the tactilemake in ``--source``
   (default: this checkout), e.g. an older commit::

       mkdir /tmp/tm-before && git archive main tactilemake | tar -x -C /tmp/tm-before
       python benchmarks/nesting.py --source /tmp/tm-before

3. Checks each layout exactly with shapely (every cut outline at least ``kerf_mm +
   spacing_mm`` from every other on its sheet, material at least ``margin_mm`` from the sheet
   edge, with the kerf counted), and that the runs gave byte-identical nestings.

Prints one row per case: standard and made-to-measure sheets, utilisation (piece area over
all sheet area, as the manifest reports it), utilisation with the offcut back (the strip of
the last standard sheet right of its pieces and margin returned to stock), the least gap and
margin measured, CPU and wall seconds of ``nest`` (median of the runs). Exits 1 if a layout is
invalid or runs differ.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
CASES = ("madonna", "synthetic", "bsds500")

#: Run in a fresh interpreter with the measured tactilemake first on sys.path. It prints one
#: JSON line. Works with versions whose nest Params lack ``offset_kerf`` (before issue 13).
MEASURE = r"""
import hashlib, json, math, sys, time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import yaml

import tactilemake
from tactilemake.core.artifacts import LayerSet, place
from tactilemake.tasks import nest

folder, runs = Path(sys.argv[1]), int(sys.argv[2])
layers = LayerSet.load(folder)
recipe = Path(tactilemake.__file__).parent / "recipes" / "layered-depth-diagram.yaml"
steps = yaml.safe_load(recipe.read_text())["stages"]
params = nest.Params(**next(s.get("params", {}) for s in steps if s["stage"] == "nest"))
warnings = []
ctx = SimpleNamespace(job=SimpleNamespace(task="bench:nest"), warn=warnings.append, note=warnings.append)
cpu, wall, digests = [], [], set()
for _ in range(runs):
    t0, c0 = time.perf_counter(), time.process_time()
    result = nest.run(ctx, params, layers)
    wall.append(time.perf_counter() - t0)
    cpu.append(time.process_time() - c0)
    digests.add(hashlib.sha256(json.dumps(result.to_json(), sort_keys=True).encode()).hexdigest())

import shapely
from shapely.geometry import Polygon

by_id = {p.id: p for p in layers.pieces}
gap = params.kerf_mm + params.spacing_mm
half = params.kerf_mm / 2
offset = getattr(params, "offset_kerf", False)
least_gap, least_margin = math.inf, math.inf
reach = {}  # standard sheet -> right-most x of its cut paths
for sheet in result.sheets:
    cuts = []  # per piece, the region inside its cut paths: outline and holes as the beam follows them
    for pl in sheet.placements:
        piece = by_id[pl.id]
        geom = shapely.make_valid(Polygon(place(piece.outer, pl), [place(h, pl) for h in piece.holes]))
        if offset:  # outlines half a kerf out, holes half a kerf in
            geom = geom.buffer(half, join_style="mitre")
        cuts.append(geom)
        if not sheet.oversized:
            minx, miny, maxx, maxy = geom.bounds
            # The sheet's frame ends half a kerf outside the outline's cut.
            edge = min(minx, miny, sheet.width_mm - maxx, sheet.height_mm - maxy)
            reach[sheet.index] = max(reach.get(sheet.index, 0.0), maxx)
            least_margin = min(least_margin, edge - half)
    tree = shapely.STRtree(cuts)
    for a, b in tree.query(cuts, predicate="dwithin", distance=gap + 5).T:
        if a < b:  # a piece in another's hole is measured to that hole's cut
            least_gap = min(least_gap, cuts[a].distance(cuts[b]))
standard = [s for s in result.sheets if not s.oversized]
# Material spent if the strip right of the last standard sheet's pieces (past the margin)
# goes back to stock: pieces pile up against the left edge, so that strip is whole.
spent = sum(s.width_mm * s.height_mm for s in result.sheets)
if standard:
    last = standard[-1]
    used = min(last.width_mm, reach[last.index] + half + params.margin_mm)
    spent -= (last.width_mm - used) * last.height_mm
area = sum(s.utilisation * s.width_mm * s.height_mm for s in result.sheets)
print(json.dumps({
    "pieces": len(layers.pieces),
    "sheets": len(standard),
    "oversized_sheets": len(result.sheets) - len(standard),
    "utilisation": result.utilisation,
    "utilisation_offcut_back": area / spent,
    "gap_mm": gap,
    "least_gap_mm": least_gap,
    "least_margin_mm": least_margin,
    "margin_mm": params.margin_mm,
    "cpu_s": cpu,
    "wall_s": wall,
    "identical": len(digests) == 1,
    "sha256": sorted(digests)[0][:16],
    "warnings": warnings,
}))
"""


def _build(project: Path) -> Path:
    """Full build of a project with this checkout's code; its layers artifact folder."""
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(REPO), *filter(None, [os.environ.get("PYTHONPATH")])]),
    }
    proc = subprocess.run(
        [sys.executable, "-m", "tactilemake", "-C", str(project), "build"],
        env=env,
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        raise SystemExit(f"building {project} failed ({proc.returncode}):\n{proc.stdout}{proc.stderr}")
    found = sorted(project.glob("out/*/.build/layers/layers.json"))
    if len(found) != 1:
        raise SystemExit(f"{project}: expected one layers artifact, found {found}")
    return found[0].parent


def _madonna(project: Path) -> None:
    shutil.copytree(REPO / "specs", project / "specs")
    shutil.copytree(REPO / "recipes", project / "recipes")


def _synthetic(project: Path) -> None:
    sys.path.insert(0, str(HERE))
    from make_synthetic import write_project

    write_project(project)


def _bsds500(project: Path) -> None:
    # The spec of tests/test_realdata.py, built from its own constants and seed picking.
    sys.path.insert(0, str(REPO / "tests"))
    import test_realdata as rd

    if not rd.EDGES.is_file():
        raise SystemExit(f"BSDS500 image not found at {rd.EDGES}")
    (project / "specs").mkdir(parents=True)
    shutil.copy(rd.EDGES, project / "specs" / rd.EDGES.name)
    points, _, _ = rd.seeds()
    areas = "".join(
        f"  {n}: {{seed: [{x}, {y}], min_layer: {rd.FLOORS[n]}}}\n"
        if n in rd.FLOORS
        else f"  {n}: [{x}, {y}]\n"
        for n, (x, y) in points.items()
    )
    depth = "".join(f'  - "{d}"\n' for d in rd.DEPTH)
    (project / "specs" / "t.yaml").write_text(
        f"title: Two statues (BSDS500 24077)\npixel_mm: {rd.PIXEL_MM}\nsource:\n  edges: {rd.EDGES.name}\n"
        f"areas:\n{areas}depth:\n{depth}outputs:\n  - kind: layered-depth-diagram\n"
    )


MAKERS = {"madonna": _madonna, "synthetic": _synthetic, "bsds500": _bsds500}


def prepare(case: str, work: Path) -> Path:
    """WORK/<case>/layers/, built if missing."""
    target = work / case / "layers"
    if (target / "layers.json").is_file():
        return target
    with tempfile.TemporaryDirectory(prefix=f"nest-{case}-") as tmp:
        project = Path(tmp)
        MAKERS[case](project)
        print(f"preparing {case}: building {project} ...", file=sys.stderr, flush=True)
        built = _build(project)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copytree(built, target)
    return target


def measure(layers: Path, source: Path, runs: int) -> dict:
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(source), *filter(None, [os.environ.get("PYTHONPATH")])]),
    }
    proc = subprocess.run(
        [sys.executable, "-c", MEASURE, str(layers), str(runs)],
        env=env,
        capture_output=True,
        text=True,
        cwd=layers,  # not a checkout: python -c puts the working directory first on sys.path
    )
    if proc.returncode != 0:
        raise SystemExit(f"nesting {layers} failed ({proc.returncode}):\n{proc.stderr}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--work", type=Path, default=Path(tempfile.gettempdir()) / "tactilemake-nesting")
    p.add_argument(
        "--source", type=Path, default=REPO, help="measure DIR/tactilemake (default: this checkout)"
    )
    p.add_argument("--cases", nargs="+", choices=CASES, default=list(CASES))
    p.add_argument("--runs", type=int, default=2, help="nestings per case (median time; default 2)")
    p.add_argument("--json-out", type=Path, help="also write the figures here as JSON")
    args = p.parse_args(argv)
    source = args.source.resolve()
    if not (source / "tactilemake" / "__init__.py").is_file():
        p.error(f"{source}/tactilemake/__init__.py not found")
    results = {}
    for case in args.cases:
        results[case] = measure(prepare(case, args.work), source, args.runs)
    head = (
        "case",
        "pieces",
        "sheets",
        "+own",
        "utilisation",
        "offcut back",
        "least gap",
        "least margin",
        "cpu s",
        "wall s",
        "same",
    )
    rows = [head]
    failed = False
    for case, r in results.items():
        ok = (
            r["least_gap_mm"] >= r["gap_mm"] - 1e-6
            and r["least_margin_mm"] >= r["margin_mm"] - 1e-6
            and r["identical"]
        )
        failed |= not ok
        rows.append(
            (
                case,
                str(r["pieces"]),
                str(r["sheets"]),
                str(r["oversized_sheets"]),
                f"{100 * r['utilisation']:.1f} %",
                f"{100 * r['utilisation_offcut_back']:.1f} %",
                f"{r['least_gap_mm']:.3f} mm",
                f"{r['least_margin_mm']:.3f} mm",
                f"{statistics.median(r['cpu_s']):.2f}",
                f"{statistics.median(r['wall_s']):.2f}",
                "yes" if r["identical"] else "NO",
            )
        )
    widths = [max(len(row[i]) for row in rows) for i in range(len(head))]
    print(f"tactilemake from {source}")
    for row in rows:
        print("  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip())
    if args.json_out:
        args.json_out.write_text(json.dumps({"source": str(source), "cases": results}, indent=2) + "\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
