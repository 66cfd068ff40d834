# Bas-relief of a 3D object (a mesh file or a CAD scene): an orthographic view (the side with the
# longest silhouette unless the spec says), its depth compressed in the gradient domain into a
# low relief over a base (Weyrich et al. 2007, Kerber et al. 2009), then a watertight solid
# (STL + 3MF) and a shaded picture. See docs/objects.md.
name: bas-relief
description: Low relief of a 3D object, depth compressed, over a base
sources: [mesh, cad]
stages:
  - stage: parts
    params:
      tolerance_mm: 0.05         # CAD tessellation: triangles within this of the true surface
      angular_tolerance_deg: 5   # ... and at most this angle apart on curved faces
  - stage: view
    params:
      view: auto                 # auto (longest silhouette), front, back, left, right, top, bottom or [x, y, z]
      elevation_deg: 0           # ring of the automatic view: 0 level, 30 looking down
      azimuth_step_deg: 15
      pixel_mm: 0.2              # grid of the relief
      margin_mm: 10              # flat border around the object
  - stage: bas-relief
    params:
      relief_mm: 6               # highest point above the background
      base_mm: 3                 # flat base under it
      wall_mm: 0.8               # highest step at the outline (no cliffs)
      outline_slope: 1.0         # steepest rise inside the outline beyond wall_mm
      method: gradient           # or linear (plain scale, for comparison)
      compression: 5             # attenuation of steep slopes
      max_slope: 5               # steeper slopes are occluding contours
      detail_gain: 2             # boost of fine detail
      detail_mm: 3               # what counts as fine detail
  - stage: labels
    params:
      show: both               # braille for the finger, print for a sighted helper, or both
  - stage: braille-relief-parts
    params:
      label_clearance_mm: 3.0  # a label's braille keeps this far from lines, steps, textures (BANA)
      max_cells: 20            # cells per braille line before a label wraps
      bump_mm: 0.5             # ground whose heights span more than this within window_mm is not flat
      window_mm: 1.5
      lead_mm: 0.8             # a key's raised lead line to its area, width (>= 0.5)
  - stage: mesh
    format: stl+3mf
    params:
      max_error_mm: 0.05         # no sample farther than this from the solid's top
  - stage: key-plate
    format: stl+3mf
    params:
      plate_mm: 2.0            # the key plate (printed separately): thickness under the dots
      plate_margin_mm: 6.0
  - stage: shade
    format: png
    params:
      preview_px: 2000           # long side of the shaded picture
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
  - stage: description-parts
    format: md
    params:
      speak: true              # also description.wav, by espeak-ng when it is on PATH
