# Flat layered bas-relief (Furferi et al. 2014, section 3.3): every area a flat plane: front
# planes at one depth, horizontal planes (table tops, floors) ramping with the rows, side planes
# ramping with the columns; told apart by the painting's grey-level gradients, or as the spec's
# planes field says.
name: flat-layered-bas-relief
description: Bas-relief of flat planes at different depths, from the areas and the painting's grey levels
# From an edge drawing (areas) or from a painting alone (clusters, segment: section 3.1).
sources: [edges, image]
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
  - stage: planes
    params:
      relief_mm: 8.0           # depth of the ground from the horizon to the bottom edge
      step_mm: 1.5             # a front plane stands this far out from the plane it stands on
      base_mm: 3.0             # plate under the deepest point
      horizon: 0.5             # horizon height, fraction of the picture's height from the top
      vanishing: 0.5           # side planes recede towards this column (fraction of the width)
      min_change: 0.08         # less grey change across an area than this: a front plane
      min_fit: 0.6             # share of grey variance a ramp must explain (shading explains less)
      dominance: 2.0           # one direction's change this many times the other's
      border_mm: 1.0           # pixels this close to a border stay out of the fit
      blur_mm: 0.5             # smoothing of brush marks before the fit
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
