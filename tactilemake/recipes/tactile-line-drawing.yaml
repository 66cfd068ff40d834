# Tactile line drawing of a part-segmented 3D object (Panotopoulou et al. 2020, section 4): every
# part from its own canonical view, composed at its connections as the master camera sees them,
# textured with its cross sections, outlined, the parts kept apart by a gap. For swell paper.
# See docs/line-drawings.md.
name: tactile-line-drawing
description: Multi-projection tactile line drawing with cross-section textures, for swell paper
sources: [mesh, cad]
stages:
  - stage: parts
    params:
      tolerance_mm: 0.05         # CAD tessellation: triangles within this of the true surface
      angular_tolerance_deg: 5
  - stage: labels               # the parts' label: texts in braille (docs/labels.md)
    params:
      show: both                 # braille, print (for a sighted helper) or both
  - stage: line-drawing
    params:
      page: a4                   # a4, letter or braille (11 x 11.5 in); landscape where larger
      margin_mm: 15
      outline_mm: 1.0            # raised outline around each part
      gap_mm: 3.0                # flat paper between parts (the part behind is cut back)
      line_mm: 0.5               # cross-section texture lines
      section_spacing_mm: 5.0    # between neighbouring sections along a skeleton (>= 2.5)
      texture_gap_mm: 2.5        # least free space between two texture lines (BANA 2-3 mm)
      label_clearance_mm: 3.0    # braille at least 3 mm from any line, else a key
      dot_base_mm: 1.44          # braille dot (printed disc) diameter
  - stage: drawing-paper
    format: svg+pdf
    params:
      preview_px: 1200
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
  - stage: description-parts
    format: md
    params:
      speak: true              # also description.wav, by espeak-ng when it is on PATH
