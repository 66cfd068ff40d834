"""CPU seconds of ``tactilemake calibrate`` per medium, by step, in one process.

    python benchmarks/calibrate.py [--repeat 1]

For each medium: the sheet's geometry (the stage), then the files (writers, meshing, checks);
CPU seconds of this process (user + system, ``resource.getrusage``), and the bytes written.
Nothing is written to disk: the files are built in memory, as ``calibrate`` builds them before
checking and writing them.
"""

from __future__ import annotations

import argparse
import resource
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()

    from tactilemake.engine import calibrate as cal
    from tactilemake.io.verify import check_file
    from tactilemake.stages.calibration_laser import laser_sheet
    from tactilemake.stages.calibration_relief import relief_plate
    from tactilemake.stages.calibration_swell import swell_sheet

    cpu()  # imports above are part of no medium
    stages = {"swell-paper": lambda: swell_sheet("a4"), "relief": relief_plate, "laser": laser_sheet}
    files = {"swell-paper": cal.swell_files, "relief": cal.relief_files, "laser": cal.laser_files}
    print("| medium | sheet (stage) | files (incl. the stage) | checks | files, bytes |")
    print("|---|---|---|---|---|")
    for medium in cal.MEDIA:
        for _ in range(args.repeat):
            t0 = cpu()
            stages[medium]()
            t1 = cpu()
            made = files[medium]()
            t2 = cpu()
            for name, data in made:
                check_file(name, data)
            t3 = cpu()
            size = sum(len(d) for _, d in made)
            times = f"{t1 - t0:.2f} s | {t2 - t1:.2f} s | {t3 - t2:.2f} s"
            print(f"| {medium} | {times} | {len(made)}, {size:,} |")


if __name__ == "__main__":
    main()
