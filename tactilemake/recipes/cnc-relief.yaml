# CNC relief (Reichinger et al. 2011, section 5.3): the textured relief milled out of a block,
# roughing with a flat end, finishing with a ball; the G-code is read back and checked for
# gouges against the surface before it is written (docs/cnc-relief.md).
name: cnc-relief
description: Textured relief milled from a block, roughing and finishing G-code, gouge-checked
source: edges
stages:
  - stage: areas
    params:
      merge_below_mm2: 2.0     # unnamed specks smaller than this join their neighbour
  - stage: heights
  - stage: relief
  - stage: heightfield
    params:
      relief_mm: 10.0          # height of the highest layer above the base
      base_mm: 5.0             # flat base under the relief
      gamma: 1.0               # > 1 thins the layers toward the back (perspective)
      gamma_bias: 0.25         # the larger, the less the backmost layers thin
  - stage: texture
    params:
      texture_mm: 0.3          # height of one band at its clip level, gain 1
      finest_mm: 0.25          # sigma of the finest band; each band doubles it
      gains: [0.25, 0.5, 1.0, 1.0, 1.0, 0.75, 0.5, 0.25]   # finest band first
      clip: 0.1                # luminance contrast at which each band is soft-clipped
      range_layers: 0.5        # range sigma of the height-guided blur, layers
  - stage: labels
    params:
      show: both               # braille for the finger, print for a sighted helper, or both
  - stage: braille-relief
    params:
      dots: false              # a 3 mm ball cannot mill 1.44 mm dots: every label on the key plate
  - stage: cam
    params:
      tools:                   # for Corian, at 18000 rpm
        flat6: {shape: flat, diameter_mm: 6.0, flute_mm: 22.0, stepover_mm: 2.4, stepdown_mm: 2.0,
                feed_mm_min: 1800.0, plunge_mm_min: 500.0, spindle_rpm: 18000.0}
        ball3: {shape: ball, diameter_mm: 3.0, flute_mm: 15.0, stepover_mm: 0.4, stepdown_mm: 1.0,
                feed_mm_min: 1500.0, plunge_mm_min: 400.0, spindle_rpm: 18000.0}
        ball1: {shape: ball, diameter_mm: 1.0, flute_mm: 6.0, stepover_mm: 0.12, stepdown_mm: 0.5,
                feed_mm_min: 1000.0, plunge_mm_min: 300.0, spindle_rpm: 18000.0}
        # a long-neck 1 mm ball (12 mm reach) to finish the pockets ball3 cannot enter
        ball1long: {shape: ball, diameter_mm: 1.0, flute_mm: 12.0, stepover_mm: 0.4, stepdown_mm: 0.5,
                    feed_mm_min: 800.0, plunge_mm_min: 250.0, spindle_rpm: 18000.0}
        taper: {shape: tapered, diameter_mm: 3.175, tip_diameter_mm: 0.5, taper_deg: 5.0,
                flute_mm: 15.0, stepover_mm: 0.06, stepdown_mm: 0.5,
                feed_mm_min: 1000.0, plunge_mm_min: 300.0, spindle_rpm: 18000.0}
      roughing: {tool: flat6, allowance_mm: 0.5}
      finishing:
        - {tool: ball3, direction: x}
      clearance_mm: 5.0        # rapids this far above the stock top
      rapid_mm_min: 5000.0     # the machine's rapid rate (for the time estimate)
  - stage: key-plate
    format: stl+3mf
    params:
      plate_mm: 2.0            # the key plate (printed separately): thickness under the dots
      plate_margin_mm: 6.0
  - stage: gcode
    format: linuxcnc           # or grbl
    params:
      preview_px: 2000         # long side of carve.png
  - stage: drc-cnc                # design rules (docs/design-rules-solid.md): drc-cnc.json, drc-cnc.png
    params:
      concave_height_mm: 0.25    # material left beyond the smallest ball's fillet (warning)
      concave_area_mm2: 1.0      # ... over at least this area
      max_scallop_mm: 0.05       # cusp between finishing raster lines (warning)
  - stage: description
    format: md
    params:
      speak: true              # also description.wav, by espeak-ng when it is on PATH
