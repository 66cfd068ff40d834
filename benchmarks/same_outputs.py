"""Check that two versions of tactilemake build the same files (a refactoring changes no output).

    python benchmarks/same_outputs.py BASE [OTHER] [--synthetic] [--keep DIR]

BASE and OTHER are git revisions (OTHER defaults to the working tree). Each version builds, in a
temporary project of its own, the repo's ``specs/`` (madonna), the BSDS500 24077 spec of
``tests/test_realdata.py`` when ``../shared/data`` is there, and with ``--synthetic`` the
benchmark's 3000 x 4000 drawing with 20 bends. Every file of every output folder must be
byte-identical, apart from the inputs hash, which covers the code digest and so changes with
any code edit: 64-hex-digit runs are blanked before comparing, and PNGs are compared by pixels
and text chunks. Exits 1 on a difference, listing the files.
"""

from __future__ import annotations

import argparse
import io
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
BSDS = REPO.parent / "shared" / "data" / "edges" / "bsds500" / "24077_edges_annot1.png"
HEX = re.compile(rb"[0-9a-f]{64}")


def source_of(rev: str | None, into: Path) -> Path:
    """A folder holding the ``tactilemake`` package of ``rev`` (None: the working tree)."""
    if rev is None:
        return REPO
    into.mkdir(parents=True)
    archive = subprocess.run(
        ["git", "-C", str(REPO), "archive", rev, "tactilemake"], check=True, capture_output=True
    ).stdout
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive, check=True)
    return into


def bsds_spec(root: Path) -> None:
    """The spec of tests/test_realdata.py: seeds in the 25 largest areas, a DAG six layers deep."""
    sys.path.insert(0, str(REPO / "tests"))
    import test_realdata as t

    shutil.copy(BSDS, root / "specs" / BSDS.name)
    points, _, _ = t.seeds()
    areas = "".join(
        f"  {n}: {{seed: [{x}, {y}], min_layer: {t.FLOORS[n]}}}\n"
        if n in t.FLOORS
        else f"  {n}: [{x}, {y}]\n"
        for n, (x, y) in points.items()
    )
    depth = "".join(f'  - "{d}"\n' for d in t.DEPTH)
    (root / "specs" / "bsds.yaml").write_text(
        f"title: BSDS500 24077\npixel_mm: {t.PIXEL_MM}\nsource:\n  edges: {BSDS.name}\n"
        f"areas:\n{areas}depth:\n{depth}outputs:\n  - kind: layered-depth-diagram\n",
        encoding="utf-8",
    )


def project(root: Path, synthetic: bool) -> None:
    shutil.copytree(REPO / "specs", root / "specs")
    if (REPO / "recipes").is_dir():
        shutil.copytree(REPO / "recipes", root / "recipes")
    if BSDS.is_file():
        bsds_spec(root)
    if synthetic:
        sys.path.insert(0, str(HERE))
        from make_synthetic import write_project

        tmp = root.parent / "synthetic"
        write_project(tmp)
        for path in (tmp / "specs").iterdir():
            target = root / "specs" / path.name
            (shutil.copytree if path.is_dir() else shutil.copy)(path, target)


def build(source: Path, root: Path) -> None:
    env = {**os.environ, "PYTHONPATH": str(source)}
    done = subprocess.run(
        [sys.executable, "-m", "tactilemake", "-C", str(root), "build", "specs/"],
        env=env,
        cwd=root,  # not the repo: python -m puts the working directory first on sys.path
        capture_output=True,
        text=True,
    )
    if done.returncode:
        sys.exit(f"build with {source} failed:\n{done.stdout}\n{done.stderr}")


def outputs(root: Path) -> dict[str, Path]:
    """Every file of every output folder (out/<spec>/<output>/...), by relative path."""
    out = root / "out"
    return {
        str(p.relative_to(out)): p
        for p in sorted(out.rglob("*"))
        if p.is_file() and ".build" not in p.relative_to(out).parts and p.parent != out
    }


def normalised(path: Path) -> bytes:
    data = path.read_bytes()
    if path.suffix == ".png":
        from PIL import Image

        with Image.open(io.BytesIO(data)) as im:
            text = sorted((k, HEX.sub(b"#", str(v).encode())) for k, v in im.info.items())
            return repr((im.mode, im.size, im.tobytes(), text)).encode()
    return HEX.sub(b"#", data)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("base")
    p.add_argument("other", nargs="?")
    p.add_argument("--synthetic", action="store_true", help="also the 3000 x 4000 benchmark drawing")
    p.add_argument("--keep", type=Path, help="leave the two projects here")
    args = p.parse_args()
    work = Path(args.keep or tempfile.mkdtemp(prefix="tm-same-"))
    trees = []
    for label, rev in (("a", args.base), ("b", args.other)):
        root = work / label / "project"
        (root.parent).mkdir(parents=True, exist_ok=True)
        project(root, args.synthetic)
        build(source_of(rev, work / label / "src"), root)
        trees.append(outputs(root))
    a, b = trees
    differ = sorted(set(a) ^ set(b)) + [
        k for k in sorted(set(a) & set(b)) if normalised(a[k]) != normalised(b[k])
    ]
    specs = sorted({k.split("/")[0] for k in a})
    print(f"{len(a)} files of {len(specs)} specs ({', '.join(specs)}) compared; {len(differ)} differ")
    for name in differ:
        print(f"  differs: {name}")
    if not args.keep:
        shutil.rmtree(work)
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
