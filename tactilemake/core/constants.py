"""Conventions shared by the whole package: units, limits, file names and tolerances."""

from __future__ import annotations

#: All lengths are millimetres; images are indexed (row, col).
MM_PER_INCH = 25.4
#: SVG CSS pixels per inch, used when an SVG gives sizes in px.
SVG_PX_PER_INCH = 96.0

#: Peak memory of a build per pixel of its drawing, bytes: measured 1.74 GB for the 3000 x 4000
#: benchmark drawing with 20 bends (docs/benchmarks.md), rounded up.
BYTES_PER_PIXEL = 150
#: Largest drawing accepted, in pixels (rows * cols): 6000 x 5000 at 0.2 mm/pixel is a
#: 1.2 m x 1 m exhibit and needs about 4.5 GB; larger inputs are almost always a wrong
#: `pixel_mm`, and would exhaust the memory of a CI machine.
MAX_IMAGE_PIXELS = 30_000_000

#: Folder, under the project directory, that receives all build products.
OUT_DIR = "out"
#: Folder, under the project directory, holding a museum's own recipes.
RECIPES_DIR = "recipes"


#: Most layers a diagram may have, and the largest step one relation may ask for: a stack of
#: 200 sheets is already a sculpture; larger numbers are typing mistakes.
MAX_LAYERS = 200
MAX_STEP = 50

# -- tolerances (the stages that use them say why) ----------------------------------------------------

#: Heights (layers) within this of each other are equal when checking that pieces neither
#: overlap nor float in a re-stacked diagram.
STACK_EPS = 1e-4
#: Shortest contact (mm) between a bend and a flat area that makes them continuous: a stray
#: pixel where a red line overshoots does not join them.
MIN_CONTACT_MM = 2.0
