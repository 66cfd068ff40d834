"""Boundary precision, recall and F-measure of the default segmentation on the BSDS500 images.

    python benchmarks/bsds_segmentation.py [--data ../shared/data/edges/bsds500] [--json]
                                           [--beta-fraction 0.02] [--marker-gradient 20]
                                           [--merge-below-beta2 0.0625]

Each photo is segmented by ``segment_painting`` with the ``clusters`` stage's defaults (or the
values given) and its boundary map is the contour image C (``contour_image``: pixels whose right
or lower neighbour has another label, one pixel wide). It is compared with every human
annotation's ``Boundaries`` in the image's .mat file, as the BSDS boundary benchmark does
(Martin, Fowlkes and Malik 2004; Arbeláez et al. 2011):

- Matching: the machine and human boundary pixels within a distance of 0.0075 of the image
  diagonal (4.3 pixels on 481 x 321) are paired one to one by a maximum bipartite matching
  (Hopcroft-Karp, ``scipy.sparse.csgraph.maximum_bipartite_matching``). BSDS's correspondPixels
  solves a minimum-cost assignment with outlier edges instead; the number of matched pixels,
  which is all the measure uses, can only be the same or larger with a maximum matching.
- Precision: machine boundary pixels matched by at least one human (the union over humans),
  over all machine boundary pixels.
- Recall: human boundary pixels matched, summed over the humans, over all human boundary pixels
  summed over the humans.
- F = 2PR / (P + R), per image; the mean of the per-image F; and the dataset F of the summed
  counts (BSDS's "ODS" at this one parameter setting). No thinning: C is one pixel wide already.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
DATA = ROOT.parent / "shared" / "data" / "edges" / "bsds500"
TOLERANCE = 0.0075  # of the image diagonal


def match(machine: np.ndarray, human: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """(matched machine pixels, matched human pixels) as bool vectors in np.nonzero order."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import maximum_bipartite_matching
    from scipy.spatial import cKDTree

    ay, ax = np.nonzero(machine)
    by, bx = np.nonzero(human)
    if len(ay) == 0 or len(by) == 0:
        return np.zeros(len(ay), bool), np.zeros(len(by), bool)
    pairs = cKDTree(np.c_[by, bx]).query_ball_point(np.c_[ay, ax], tol)
    rows = np.repeat(np.arange(len(ay)), [len(p) for p in pairs])
    cols = np.concatenate([np.asarray(p, dtype=np.int64) for p in pairs])
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(ay), len(by))).tocsr()
    m = maximum_bipartite_matching(graph, perm_type="column")
    got_a = m >= 0
    got_b = np.zeros(len(by), bool)
    got_b[m[got_a]] = True
    return got_a, got_b


def evaluate(machine: np.ndarray, humans: list[np.ndarray]) -> tuple[int, int, int, int]:
    """(matched machine, machine, matched human, human) pixel counts over all humans."""
    tol = TOLERANCE * float(np.hypot(*machine.shape))
    union = np.zeros(int(machine.sum()), bool)
    cnt_r = sum_r = 0
    for h in humans:
        got_a, got_b = match(machine, h, tol)
        union |= got_a
        cnt_r += int(got_b.sum())
        sum_r += int(h.sum())
    return int(union.sum()), int(machine.sum()), cnt_r, sum_r


def f_measure(p: float, r: float) -> float:
    return 2 * p * r / (p + r) if p + r > 0 else 0.0


def main(argv: list[str] | None = None) -> int:
    import scipy.io
    from PIL import Image

    from tactilemake.stages.segment import contour_image, segment_painting
    from tactilemake.tasks.clusters import Params

    defaults = Params()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=DATA)
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    parser.add_argument("--beta-fraction", type=float, default=defaults.beta_fraction)
    parser.add_argument("--marker-gradient", type=float, default=defaults.marker_gradient)
    parser.add_argument("--merge-below-beta2", type=float, default=defaults.merge_below_beta2)
    args = parser.parse_args(argv)
    ids = sorted(p.stem for p in args.data.glob("*.mat"))
    if not ids:
        print(f"no BSDS .mat files in {args.data}", file=sys.stderr)
        return 1
    rows = []
    for i in ids:
        photo = np.asarray(Image.open(args.data / f"{i}.jpg").convert("RGB"))
        gt = scipy.io.loadmat(args.data / f"{i}.mat")["groundTruth"]
        humans = [gt[0, k]["Boundaries"][0, 0].astype(bool) for k in range(gt.shape[1])]
        t0 = time.process_time()
        found = segment_painting(
            photo,
            beta_fraction=args.beta_fraction,
            marker_level=args.marker_gradient,
            merge_below=args.merge_below_beta2,
        )
        cpu = time.process_time() - t0
        counts = evaluate(contour_image(found.labels), humans)
        p, r = counts[0] / max(counts[1], 1), counts[2] / max(counts[3], 1)
        rows.append(
            {
                "image": i,
                "humans": len(humans),
                "clusters": int(found.labels.max()),
                "precision": round(p, 3),
                "recall": round(r, 3),
                "f": round(f_measure(p, r), 3),
                "cpu_s": round(cpu, 2),
                "counts": counts,
            }
        )
    total = np.sum([row["counts"] for row in rows], axis=0)
    dp, dr = total[0] / total[1], total[2] / total[3]
    summary = {
        "parameters": {
            "beta_fraction": args.beta_fraction,
            "marker_gradient": args.marker_gradient,
            "merge_below_beta2": args.merge_below_beta2,
        },
        "images": rows,
        "mean_f": round(float(np.mean([row["f"] for row in rows])), 3),
        "dataset": {"precision": round(dp, 3), "recall": round(dr, 3), "f": round(f_measure(dp, dr), 3)},
    }
    if args.json:
        print(json.dumps(summary, indent=1))
        return 0
    print(f"{'image':>8} {'humans':>6} {'clusters':>8} {'P':>6} {'R':>6} {'F':>6} {'cpu s':>6}")
    for row in rows:
        print(
            f"{row['image']:>8} {row['humans']:>6} {row['clusters']:>8} {row['precision']:6.3f} "
            f"{row['recall']:6.3f} {row['f']:6.3f} {row['cpu_s']:6.2f}"
        )
    d = summary["dataset"]
    print(f"mean F {summary['mean_f']:.3f}; ", end="")
    print(f"dataset P {d['precision']:.3f} R {d['recall']:.3f} F {d['f']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
