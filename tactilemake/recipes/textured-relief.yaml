# Textured relief (Reichinger et al. 2011, section 5): the layered depth diagram's height map as a
# free height field in millimetres (fractional steps allowed, optionally thinned toward the back),
# correction layers mixed in, the painting's brightness added as texture (8 height-guided DoG
# bands), then a watertight solid for a CNC mill or a printer and a shaded preview.
name: textured-relief
description: Relief of a painting for milling or casting, with the painting's texture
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
      label_clearance_mm: 3.0  # a label's braille keeps this far from lines, steps, textures (BANA)
      max_cells: 20            # cells per braille line before a label wraps
      bump_mm: 0.5             # ground whose heights span more than this within window_mm is not flat
      window_mm: 1.5
      lead_mm: 0.8             # a key's raised lead line to its area, width (>= 0.5)
  - stage: mesh
    format: stl+3mf
    params:
      max_error_mm: 0.05       # largest vertical distance of a sample from the mesh
  - stage: key-plate
    format: stl+3mf
    params:
      plate_mm: 2.0            # the key plate (printed separately): thickness under the dots
      plate_margin_mm: 6.0
  - stage: shade
    format: png
    params:
      preview_px: 2000         # long side of the shaded preview
  - stage: drc-relief             # design rules (docs/design-rules-solid.md): drc-relief.json, drc-relief.png
    params:
      min_step_mm: 0.25          # a step between plateaus lower than this is not felt (warning)
      min_feature_mm: 0.5        # ridges and peaks narrower than the nozzle or tool (warning)
      feature_height_mm: 0.3     # ... higher than this: texture bands are texture_mm (0.3) high,
                                 # brushwork felt as roughness, not formed as a shape
      wall_level: "off"          # walls steeper than wall_deg taller than max_wall_mm
      max_relief_mm: 30          # relief above its base (error beyond)
      bed_x_mm: 600              # the mill's bed (for milling or casting); larger: a warning
      bed_y_mm: 400
      bed_z_mm: 100
  - stage: description
    format: md
    params:
      speak: true              # also description.wav, by espeak-ng when it is on PATH
