# Layered depth diagram (Reichinger et al. 2011, section 4): areas cut from sheets of
# constant thickness on a laser and glued on top of each other, one layer per height step;
# bend areas bend a sheet over support pieces.
name: layered-depth-diagram
description: Laser-cut layers glued into a tactile depth diagram
# From an edge drawing (areas) or from a painting alone (clusters, segment: Furferi et al. 2014).
sources: [edges, image]
# One name a spec can override that sets the parameter of several stages.
aliases:
  cut_stroke_mm: [sheets.cut_stroke_mm, layer-svgs.cut_stroke_mm, tag-files.cut_stroke_mm]
  engrave_stroke_mm: [sheets.engrave_stroke_mm, layer-svgs.engrave_stroke_mm]
  layer_mm: [layers.layer_mm, manifest.layer_mm]
  spacing_mm: [nest.spacing_mm, drc-laser.spacing_mm]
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
  - stage: heights
  - stage: relief
  - stage: layers
    params:
      simplify_mm: 0.05        # cut paths stay within this of the smoothed outline
      label_mm: 4.0            # height of engraved piece numbers (smaller in narrow pieces)
      layer_mm: 1.0            # sheet thickness = height of one layer
      # min_feature_mm: parts of pieces narrower than this are cut off (default: the larger
      # of 1.5 mm and layer_mm)
  - stage: nest
    params:
      sheet_width_mm: 600      # the laser's sheet of material
      sheet_height_mm: 400
      kerf_mm: 0.2             # width the beam burns away
      spacing_mm: 2.0          # material left between two pieces, on top of the kerf
      margin_mm: 5.0           # free border around each sheet, to where the beam burns
      rotate: true             # turn pieces where that saves sheets ...
      rotation_step_deg: 90    # ... by multiples of this angle (45, 30, 15: more tries, slower)
      offset_kerf: false       # true: cut half the kerf outside outlines so pieces keep their drawn size
      resolution_mm: 1.0       # grid of the nesting search (the result is checked exactly)
  - stage: sheets
    format: svg+dxf
    params:
      cut_stroke_mm: 0.01      # hairline: lasers read it as a vector cut
      engrave_stroke_mm: 0.2
  - stage: layer-svgs
    format: svg
    params:
      cut_stroke_mm: 0.01
      engrave_stroke_mm: 0.2
  - stage: guide
    format: pdf
    params:
      page_width_mm: 297       # A4 landscape
      page_height_mm: 210
  - stage: labels
    params:
      show: both               # braille on the tags, print text in tags.pdf
  - stage: label-tags
    params:
      clearance_mm: 3.0        # a tag >= 3 mm from its piece's edges, the pieces above, other tags
      pad_mm: 2.0              # plate edge to the braille block
      corner_mm: 1.5           # rounded plate corners
      plate_mm: 1.5            # printed plate thickness under the dots
      max_cells: 16            # longest braille line on a tag
  - stage: tag-files
    format: svg+stl
  - stage: drc-laser
    format: json
    params:
      min_feature_mm: 1.5      # no part of a piece narrower (the layers stage trims at this too)
      min_piece_mm2: 4.0       # smallest piece worth cutting and gluing (a warning) ...
      min_piece_width_mm: 1.5  # ... and its width across
      engrave_margin_mm: 0.3   # engraved numbers and tags stay this far inside their piece
      engrave_stroke_mm: 0.2
      spacing_mm: 2.0          # the nest's spacing: cuts at least kerf + this apart
  - stage: preview
    format: png
    params:
      preview_px: 2000         # long side of the preview image
  - stage: manifest
    format: json
    params:
      layer_mm: 1.0            # sheet thickness = height of one layer
  - stage: description
    format: md
    params:
      speak: true              # also description.wav, by espeak-ng when it is on PATH
