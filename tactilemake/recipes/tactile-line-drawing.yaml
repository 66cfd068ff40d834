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
  - stage: line-drawing
    params:
      page: a4                   # a4, letter or braille (11 x 11.5 in); landscape where larger
      margin_mm: 15
      outline_mm: 1.0            # raised outline around each part
      gap_mm: 3.0                # flat paper between parts (the part behind is cut back)
      line_mm: 0.5               # cross-section texture lines
      section_spacing_mm: 5.0    # between neighbouring sections along a skeleton (>= 2.5)
      texture_gap_mm: 2.5        # least free space between two texture lines (BANA 2-3 mm)
  - stage: drawing-paper
    format: svg+pdf
    params:
      preview_px: 1200
  - stage: description-parts
    format: md
    params:
      speak: true              # also description.wav, by espeak-ng when it is on PATH
