# Tactile outline (Furferi et al. 2014, section 3.1): the borders between areas as raised lines,
# at least 0.5 mm wide and 0.6 mm high, as a printable relief and as a swell-paper page.
name: tactile-outline
description: Raised-line drawing of the area outlines, as a relief and a swell-paper page
# From an edge drawing (areas) or from a painting alone (clusters, segment: section 3.1).
sources: [edges, image]
aliases:
  line_mm: [outline-relief.line_mm, outline-page.line_mm]
  frame: [outline-relief.frame, outline-page.frame]
  label_clearance_mm: [outline-page.label_clearance_mm, braille-relief.label_clearance_mm]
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
  - stage: labels
    params:
      show: both               # braille for the finger, print for a sighted helper, or both
      table: null              # braille table: by the spec's language (en: ueb-grade1, built in)
  - stage: outline-page
    params:
      page: a4                 # a4, a3 or braille (11 x 11.5 in); landscape where that fits larger
      margin_mm: 15.0
      line_mm: 1.0             # on the page: the picture is scaled to fit, the lines are not
      frame: true
      label_clearance_mm: 3.0  # free paper around a label's braille (BANA: >= 3 mm from any line)
      lead_mm: 0.75            # width of the raised lead line from a key to its area
  - stage: outline-paper
    format: svg+pdf
  - stage: drc-paper             # design rules of the page (docs/design-rules-paper.md)
    params:
      min_line_mm: 0.5           # BANA: raised lines at least 0.5 mm wide
      min_gap_mm: 3.0            # error below 3 mm of free paper between separate lines...
      preferred_gap_mm: 3.175    # ...a warning below 1/8 in
      max_textures: 5            # distinct area textures per page
      min_texture_spacing_mm: 1.5
      min_label_clearance_mm: 3.0  # braille at least 3 mm from any line
      min_feature_mm: 3.0        # a separate raised shape at least 3 mm across
      min_margin_mm: 10.0        # raised shapes and dots inside the page's margins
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
      max_error_mm: 0.05       # no sample of the height map farther than this from the solid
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
      feature_height_mm: 0.25    # ... where they stand higher than this above what it can form
      wall_level: "off"          # walls steeper than wall_deg taller than max_wall_mm
      max_relief_mm: 30          # relief above its base (error beyond)
      bed_x_mm: 250              # the printer's bed; a larger solid is a warning
      bed_y_mm: 210
      bed_z_mm: 210
  - stage: description-areas
    format: md
    params:
      speak: true              # also description.wav, by espeak-ng when it is on PATH
