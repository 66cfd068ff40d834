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
  - stage: mesh
    format: stl+3mf
    params:
      max_error_mm: 0.05       # largest vertical distance of a sample from the mesh
  - stage: shade
    format: png
    params:
      preview_px: 2000         # long side of the shaded preview
  - stage: description
    format: md
    params:
      speak: true              # also description.wav, by espeak-ng when it is on PATH
