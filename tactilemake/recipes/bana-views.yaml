# The BANA-style baseline of Panotopoulou et al. (2020, 3.2 and 5): the object in its front and
# side views on one page, each part filled with one of five standard textures, outlined, the parts
# apart by a gap, the views labelled in print and braille. See docs/line-drawings.md.
name: bana-views
description: Front and side views with a standard texture per part (BANA-style), for swell paper
sources: [mesh, cad]
stages:
  - stage: parts
    params:
      tolerance_mm: 0.05
      angular_tolerance_deg: 5
  - stage: bana-views
    params:
      page: a4                   # a4, letter or braille (11 x 11.5 in)
      margin_mm: 15
      outline_mm: 1.0
      gap_mm: 3.2                # >= 1/8 in: drc-paper warns below it
      textures: [dots, lines_45, grid, basket, waves]
      texture_clearance_mm: 1.5  # free space between a part's outline and its texture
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
