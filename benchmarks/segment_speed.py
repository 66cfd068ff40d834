"""CPU seconds and peak memory of the automatic segmentation of a 2000 x 3000 painting.

    python benchmarks/segment_speed.py [--painting FILE] [--rows 2000] [--cols 3000]

The painting (default: Vermeer's Girl with a Pearl Earring from ../shared/data/paintings, or
the example landscape when that is absent) is resized to rows x cols once, before the clock
starts. Each measurement runs in a fresh interpreter, with its imports done before the clock:

- ``clusters``: ``segment_painting`` with the clusters stage's defaults (grey, median,
  opening and closing with the disk of eq. 1, Prewitt, watershed, small clusters merged);
- ``segment``: the segment stage's work on those clusters (contour image, label_areas with
  a 2 mm² speck threshold at 0.1 mm per pixel);
- ``morphology``: the opening and closing alone by row chords, against the full disk footprint
  (``scipy.ndimage.grey_erosion``/``grey_dilation``) on a 500 x 750 crop with the same radius,
  both in one process, so their ratio holds on a noisy machine.

Prints CPU seconds (user + system, ``resource.getrusage``) and the peak RSS of each process.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
VERMEER = ROOT.parent / "shared" / "data" / "paintings" / "vermeer_girl_with_a_pearl_earring.jpg"
LANDSCAPE = ROOT / "specs" / "landscape" / "landscape.png"

CHILD = r"""
import json, resource, sys
import numpy as np
from PIL import Image
sys.path.insert(0, sys.argv[1])
from tactilemake.stages import segment as s
from tactilemake.stages.areas import label_areas
import scipy.ndimage, skimage.segmentation, scipy.spatial  # imported before the clock
what, path, rows, cols = sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
Image.MAX_IMAGE_PIXELS = None
rgb = np.asarray(Image.open(path).convert("RGB").resize((cols, rows), Image.Resampling.BILINEAR))

def cpu():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime

out = {}
if what == "clusters":
    t = cpu(); found = s.segment_painting(rgb); out["cpu_s"] = round(cpu() - t, 2)
    out["clusters"], out["raw_clusters"] = int(found.labels.max()), found.raw_count
    out["beta_px"] = found.beta_px
elif what == "segment":
    found = s.segment_painting(rgb)
    t = cpu()
    border = s.corrected_border(found.labels)
    result = label_areas(border, {}, merge_below_px=200)
    out["cpu_s"] = round(cpu() - t, 2)
    out["areas"] = len(result.unnamed)
else:
    g = s.median3(s.grey(rgb))[:500, :750]
    beta = 0.02 * min(rows, cols)
    t = cpu(); fast = s.open_close(g, beta); out["chords_cpu_s"] = round(cpu() - t, 3)
    fp = s.disk_footprint(beta)
    from scipy import ndimage
    t = cpu()
    e = ndimage.grey_erosion(g, footprint=fp, mode="constant", cval=255)
    o = ndimage.grey_dilation(e, footprint=fp, mode="constant", cval=0)
    d = ndimage.grey_dilation(o, footprint=fp, mode="constant", cval=0)
    slow = ndimage.grey_erosion(d, footprint=fp, mode="constant", cval=255)
    out["footprint_cpu_s"] = round(cpu() - t, 3)
    out["identical"] = bool(np.array_equal(fast, slow))
    out["ratio"] = round(out["footprint_cpu_s"] / max(out["chords_cpu_s"], 1e-9), 1)
out["peak_mib"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024
print(json.dumps(out))
"""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--painting", type=Path, default=VERMEER if VERMEER.is_file() else LANDSCAPE)
    parser.add_argument("--rows", type=int, default=2000)
    parser.add_argument("--cols", type=int, default=3000)
    args = parser.parse_args(argv)
    print(f"painting {args.painting.name} resized to {args.rows} x {args.cols}")
    for what in ("clusters", "segment", "morphology"):
        size = [str(args.rows), str(args.cols)]
        cmd = [sys.executable, "-c", CHILD, str(ROOT), what, str(args.painting), *size]
        done = subprocess.run(cmd, capture_output=True, text=True, check=True)
        print(what, json.dumps(json.loads(done.stdout)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
