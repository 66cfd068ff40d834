"""Paint a stand-in for the Madonna of the Meadow in the frame of specs/madonna/edges.svg, for
the textured-relief output of specs/madonna.yaml (the team has no licensed scan of Raphael's
painting; this is our own procedural picture, not a copy of it).

Run from the repository root: ``python specs/madonna/make_painting.py``. It rasterises the edge
drawing with tactilemake's own reader, labels the areas from the spec's seeds, fills each area
with a colour of its own, shades it (lighter toward its middle and toward the upper left, as if
lit from there) and adds brush-like strokes (smoothed noise, stretched along a diagonal, from a
fixed seed), then writes ``specs/madonna/painting.png``: byte for byte the same on every run.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

HERE = Path(__file__).resolve().parent
SEED = 1506
#: The areas are labelled at this pixel size, and the painting written at twice it (300 x 400 px).
LABEL_MM, DOWN = 0.5, 2

COLOURS = {  # RGB, as a painter's palette: sky and distance cool, figures warm
    "sky": (150, 180, 210),
    "cloud_left": (232, 232, 226),
    "cloud_right": (232, 232, 226),
    "town": (190, 170, 140),
    "hills_far_left": (120, 150, 170),
    "hills_far_right": (120, 150, 170),
    "tree_left_trunk": (90, 70, 50),
    "tree_left_crown": (60, 90, 55),
    "tree_right_trunk": (90, 70, 50),
    "tree_right_crown": (60, 90, 55),
    "lake": (110, 150, 180),
    "hills_near_left": (100, 130, 80),
    "hills_near_right": (100, 130, 80),
    "meadow": (120, 140, 70),
    "stream": (100, 140, 160),
    "bank": (160, 140, 90),
    "flower_1": (220, 200, 90),
    "flower_2": (210, 110, 90),
    "flower_3": (230, 220, 200),
    "rock": (130, 125, 115),
    "mary_veil": (200, 190, 150),
    "mary_hair": (110, 75, 45),
    "mary_face": (228, 190, 160),
    "mary_neck": (220, 180, 150),
    "mary_dress": (170, 40, 40),
    "mary_lap": (40, 60, 120),
    "mary_cloak": (45, 65, 125),
    "mary_foot": (220, 180, 150),
    "mary_arm_left": (165, 45, 45),
    "mary_hand_left": (225, 185, 155),
    "mary_arm_right": (165, 45, 45),
    "mary_cuff_right": (200, 170, 90),
    "mary_hand_right": (225, 185, 155),
    "john_head": (220, 175, 140),
    "john_hair": (140, 95, 50),
    "john_body": (215, 170, 135),
    "john_arm": (215, 170, 135),
    "john_leg": (210, 165, 130),
    "john_cross": (95, 70, 40),
    "christ_head": (232, 195, 165),
    "christ_hair": (200, 160, 90),
    "christ_body": (230, 192, 162),
    "christ_arm": (230, 192, 162),
    "christ_leg_left": (225, 188, 158),
    "christ_leg_right": (225, 188, 158),
}


def labels() -> tuple[np.ndarray, list[str]]:
    """(H, W) area label per pixel (borders filled) at LABEL_MM, and the names of labels 1.."""
    from tactilemake.io.edges import read_edges
    from tactilemake.stages.areas import label_areas

    spec = yaml.safe_load((HERE.parent / "madonna.yaml").read_text(encoding="utf-8"))
    drawing = read_edges(HERE / "edges.svg", "edges.svg", width_mm=spec["width_mm"], pixel_mm=LABEL_MM)
    seeds = {}
    for name, area in spec["areas"].items():
        x, y = area["seed"] if isinstance(area, dict) else area
        seeds[name] = drawing.seed_pixel(x, y)
    result = label_areas(drawing.state, seeds, merge_below_px=8)
    return result.labels, list(result.names)


def paint() -> np.ndarray:
    from scipy import ndimage

    lab, names = labels()
    rows, cols = lab.shape
    palette = np.array([(128, 128, 128)] + [COLOURS.get(n, (128, 128, 128)) for n in names], dtype=np.float64)
    if lab.max() >= len(palette):  # unnamed areas: grey
        palette = np.vstack([palette, np.full((lab.max() + 1 - len(palette), 3), 128.0)])
    rgb = palette[lab]  # (H, W, 3)
    # Shading: lighter toward each area's middle (its distance from its border) and the upper left.
    edge = np.zeros(lab.shape, dtype=bool)
    edge[:-1] |= lab[:-1] != lab[1:]
    edge[:, :-1] |= lab[:, :-1] != lab[:, 1:]
    inside = ndimage.distance_transform_edt(~edge)
    yy, xx = np.mgrid[0:rows, 0:cols]
    light = 0.78 + 0.22 * np.tanh(inside / 12.0) + 0.10 * (1 - (yy / rows + xx / cols) / 2)
    rgb *= light[..., None]
    # Brush strokes: noise smoothed along a diagonal, a few pixels wide and long.
    rng = np.random.default_rng(SEED)
    noise = rng.standard_normal((rows, cols))
    strokes = ndimage.gaussian_filter(ndimage.rotate(noise, 35, reshape=False, mode="reflect"), (1.0, 5.0))
    strokes = ndimage.rotate(strokes, -35, reshape=False, mode="reflect")
    strokes /= strokes.std()
    rgb *= (1 + 0.07 * strokes)[..., None]
    rgb += 6 * ndimage.gaussian_filter(rng.standard_normal((rows, cols, 3)), (0.7, 0.7, 0))
    small = rgb.reshape(rows // DOWN, DOWN, cols // DOWN, DOWN, 3).mean(axis=(1, 3))
    return np.clip(np.round(small), 0, 255).astype(np.uint8)


def main() -> None:
    from PIL import Image

    Image.fromarray(paint()).save(HERE / "painting.png", optimize=True)
    print(f"wrote {HERE / 'painting.png'}")


if __name__ == "__main__":
    main()
