# Texturised pattern (Furferi et al. 2014, section 3.2, eq. 2): raised outlines, and a texture in
# every area, touching areas never alike; textures 0.6 mm high, outlines 30% higher (0.78 mm),
# elements >= 0.5 mm wide and >= 2 mm apart, each texture >= 2 mm clear of the outlines.
name: texturised-pattern
description: Outlines and a different texture per area, as a relief and swell-paper pages with a key
# From an edge drawing (areas) or from a painting alone (clusters, segment: section 3.1).
sources: [edges, image]
aliases:
  line_mm: [pattern-relief.line_mm, pattern-paper.line_mm]
  gap_mm: [pattern-relief.gap_mm, pattern-paper.gap_mm]
  frame: [pattern-relief.frame, pattern-paper.frame]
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
  - stage: textures
    params:
      max_textures: 5          # distinct textures at most (more: a warning names the guideline)
      min_contact_mm: 0.0      # areas sharing less border than this may share a texture
  - stage: pattern-relief
    params:
      line_mm: 1.0
      gap_mm: 2.0              # free distance between a texture and the outlines
      outline_mm: 0.78         # outline height above the plate
      texture_mm: 0.6          # texture height above the plate
      base_mm: 2.0
      smooth_mm: 0.15
      frame: true
  - stage: pattern-paper
    format: svg+pdf
    params:
      page: a4
      margin_mm: 15.0
      line_mm: 1.0
      gap_mm: 2.0
      min_width_mm: 0.5        # texture elements an edge cuts thinner than this are left out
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
