"""The three kinds of Furferi et al. (2014) from a real painting with default parameters, and the
guideline numbers measured on what they make.

The painting is Van Gogh's 1889 self-portrait with its hand-painted region map (neural-doodle,
../shared/data/edges/neural_doodle): the map's borders become the edge drawing, upsampled to
0.2 mm pixels. The swell-paper SVGs are rasterised with cairosvg at 0.1 mm per pixel.
"""

from __future__ import annotations

import io
import shutil
from pathlib import Path

import numpy as np
import pytest

from tactilemake.cli import main

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "edges" / "neural_doodle"
PAINTING, REGIONS = DATA / "Gogh.jpg", DATA / "Gogh_sem.png"
pytestmark = [
    pytest.mark.realdata,
    pytest.mark.slow,
    pytest.mark.skipif(not REGIONS.is_file(), reason=f"real data not found at {DATA}"),
]
PX_MM = 0.1  # raster of the SVG pages


def _edges_and_seeds(folder: Path) -> dict[str, tuple[int, int]]:
    """Write edges.png (the region map's borders, 2x upsampled) and return a seed per region."""
    from PIL import Image
    from scipy import ndimage

    rgb = np.asarray(Image.open(REGIONS).convert("RGB")).astype(int)
    colours = np.array([(255, 0, 0), (0, 0, 255), (0, 255, 0), (255, 255, 0), (191, 191, 191)])
    nearest = np.argmin(((rgb[:, :, None, :] - colours[None, None]) ** 2).sum(-1), axis=2)
    nearest = nearest.repeat(2, axis=0).repeat(2, axis=1)
    border = np.zeros(nearest.shape, bool)
    border[:, 1:] |= nearest[:, 1:] != nearest[:, :-1]
    border[1:, :] |= nearest[1:, :] != nearest[:-1, :]
    border[[0, -1], :] = border[:, [0, -1]] = True
    Image.fromarray(np.where(border, 0, 255).astype(np.uint8)).save(folder / "edges.png")
    seeds = {}
    parts, n = ndimage.label(~border, structure=ndimage.generate_binary_structure(2, 1))
    sizes = np.bincount(parts.ravel())
    for k in range(1, n + 1):
        if sizes[k] < 400:  # specks join a neighbour (merge_below_mm2)
            continue
        dist = ndimage.distance_transform_edt(parts == k)
        r, c = np.unravel_index(int(np.argmax(dist)), dist.shape)
        seeds[f"region_{len(seeds) + 1}"] = (int(c), int(r))
    return seeds


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("gogh") / "proj"
    specs = root / "specs"
    specs.mkdir(parents=True)
    shutil.copy(PAINTING, specs / "painting.jpg")
    seeds = _edges_and_seeds(specs)
    areas = "".join(f"  {name}: [{x}, {y}]\n" for name, (x, y) in seeds.items())
    (specs / "gogh.yaml").write_text(
        "title: Self-Portrait\nartist: Vincent van Gogh\nyear: 1889\npixel_mm: 0.2\n"
        "source:\n  edges: edges.png\n  image: painting.jpg\n"
        f"areas:\n{areas}"
        "outputs:\n  - kind: tactile-outline\n  - kind: texturised-pattern\n"
        "  - kind: flat-layered-bas-relief\n",
        encoding="utf-8",
    )
    assert main(["-C", str(root), "build"]) == 0
    return root / "out" / "gogh"


def _black(svg: Path, keep: str = "") -> np.ndarray:
    """The page rasterised, True where black; ``keep``: only the paths whose id starts with it."""
    import re

    import cairosvg
    from PIL import Image

    text = svg.read_text(encoding="utf-8")
    if keep:
        text = re.sub(r'<path id="(?!' + keep + r')[^"]*" d="[^"]*"/>', "", text)
    png = cairosvg.svg2png(bytestring=text.encode(), dpi=25.4 / PX_MM)
    return np.asarray(Image.open(io.BytesIO(png)).convert("L")) < 128


def _thinnest_mm(black: np.ndarray) -> float:
    """Width of the thinnest part: the least 2 x inscribed radius along the ridges (medial axis)."""
    from scipy import ndimage
    from skimage.morphology import skeletonize

    inside = ndimage.distance_transform_edt(black)
    ridge = skeletonize(black) & (inside >= 2)  # the skeleton's tips run out to a corner
    return 2 * float(np.percentile(inside[ridge], 0.5)) * PX_MM


def _closest_mm(black: np.ndarray) -> float:
    """Least gap between two separate raised shapes, mm (the shapes grown until they meet)."""
    from scipy import ndimage

    labels, _ = ndimage.label(black, structure=np.ones((3, 3)))
    dist, (ri, ci) = ndimage.distance_transform_edt(~black, return_indices=True)
    owner = labels[ri, ci]
    best = np.inf
    for a, b, da, db in (
        (owner[:, 1:], owner[:, :-1], dist[:, 1:], dist[:, :-1]),
        (owner[1:, :], owner[:-1, :], dist[1:, :], dist[:-1, :]),
    ):
        meet = a != b
        if meet.any():
            best = min(best, float((da[meet] + db[meet]).min()) + 1)
    return best * PX_MM


def test_outline_lines_on_the_page_are_at_least_the_guideline_width(built):
    black = _black(built / "tactile-outline" / "outline.svg")
    assert black.mean() > 0.005
    assert _thinnest_mm(black) >= 0.5
    from scipy import ndimage
    from skimage.morphology import skeletonize

    inside = ndimage.distance_transform_edt(black)
    assert 2 * float(np.median(inside[skeletonize(black)])) * PX_MM == pytest.approx(1.0, abs=0.15)


def test_pattern_elements_are_wide_and_two_mm_apart_on_the_page(built):
    from scipy import ndimage

    page = built / "texturised-pattern" / "pattern.svg"
    assert _thinnest_mm(_black(page)) >= 0.5 - PX_MM
    textures, outline = _black(page, keep="texture:"), _black(page, keep="outline")
    assert textures.mean() > 0.05
    # Texture elements at least 2 mm apart, and at least 2 mm from the outlines (less the raster's
    # rounding on either side). Outlines may come closer to each other where the areas do.
    assert _closest_mm(textures) >= 2.0 - 2 * PX_MM
    to_outline = ndimage.distance_transform_edt(~outline)[textures]
    assert (float(to_outline.min()) + 1) * PX_MM >= 2.0 - 2 * PX_MM


def test_relief_heights_follow_the_guidelines(built):
    from tactilemake.core.artifacts import AreaMap
    from tactilemake.core.surface import ReliefSurface
    from tactilemake.stages.boundaries import border_distance

    cache = built / ".build"
    areas = AreaMap.load(cache / "areas")
    dist = border_distance(areas.labels, areas.pixel_mm, frame_mm=0.5)  # the frame runs 0.5 mm inside
    outline = ReliefSurface.load(cache / "outline-relief")
    raised = outline.z_mm - outline.base_mm
    assert raised[dist <= 0.1].min() >= 0.78  # every border's crest: 0.8 mm (smoothed at junctions), >= 0.6
    assert raised[dist >= 1.0].max() <= 0.02  # nothing else rises (a Gaussian tail, 3 sigma away)
    pattern = ReliefSurface.load(cache / "pattern-relief")
    raised = pattern.z_mm - pattern.base_mm
    assert raised[dist <= 0.1].min() >= 0.76  # outlines 0.78 mm: 30% above the textures
    inner = raised[dist >= 3.0]
    assert 0.59 <= inner.max() <= 0.6 + 1e-6
    assert pattern.base_mm == 2.0


def test_every_solid_is_watertight(built):
    import trimesh

    for kind in ("tactile-outline", "texturised-pattern", "flat-layered-bas-relief"):
        mesh = trimesh.load(built / kind / "relief.stl")
        assert mesh.is_watertight and mesh.is_winding_consistent
        assert mesh.bounds[0, 2] == pytest.approx(0.0)
    planes = trimesh.load(built / "flat-layered-bas-relief" / "relief.stl")
    assert planes.bounds[1, 2] > 3.0 + 1.0  # the planes stand apart in depth over the 3 mm plate
