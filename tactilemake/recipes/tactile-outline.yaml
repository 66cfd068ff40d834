# Tactile outline (Furferi et al. 2014, section 3.1): the borders between areas as raised lines,
# at least 0.5 mm wide and 0.6 mm high, as a printable relief and as a swell-paper page.
name: tactile-outline
description: Raised-line drawing of the area outlines, as a relief and a swell-paper page
# From an edge drawing (areas) or from a painting alone (clusters, segment: section 3.1).
sources: [edges, image]
aliases:
  line_mm: [outline-relief.line_mm, outline-paper.line_mm]
  frame: [outline-relief.frame, outline-paper.frame]
stages:
  - stage: areas
    source: edges
    params:
      merge_below_mm2: 2.0     # unnamed specks smaller than this join their neighbour
  - stage: clusters
    source: image
    params:
      beta_fraction: 0.02      # disk radius of the opening and closing / shorter side (eq. 1)
      marker_gradient: 20      # watershed markers: where the Prewitt gradient is at most this
      merge_below_beta2: 0.0625  # clusters under (beta / 4)² pixels join their nearest neighbour
  - stage: segment
    source: image
    params:
      merge_below_mm2: 2.0     # unnamed specks smaller than this join their neighbour
  - stage: segment-preview
    source: image
    format: png
    params:
      overlay_px: 1600         # long side of segments.png
  - stage: outline-relief
    params:
      line_mm: 1.0             # width of a raised line at half its height (guideline: >= 0.5)
      relief_mm: 0.8           # height of the lines above the plate (guideline: >= 0.6)
      base_mm: 2.0             # thickness of the plate
      smooth_mm: 0.15          # Gaussian sigma that rounds the lines' edges
      frame: true              # a raised frame along the inside of the picture's edge
  - stage: outline-paper
    format: svg+pdf
    params:
      page: a4                 # a4, a3 or braille (11 x 11.5 in); landscape where that fits larger
      margin_mm: 15.0
      line_mm: 1.0             # on the page: the picture is scaled to fit, the lines are not
      frame: true
  - stage: mesh
    format: stl+3mf
    params:
      max_error_mm: 0.05       # no sample of the height map farther than this from the solid
  - stage: shade
    format: png
    params:
      preview_px: 2000         # long side of the shaded preview
  - stage: description-areas
    format: md
    params:
      speak: true              # also description.wav, by espeak-ng when it is on PATH
