# Layered depth diagram (Reichinger et al. 2011, section 4): areas cut from sheets of
# constant thickness and glued on top of each other, one layer per height step.
name: layered-depth-diagram
description: Laser-cut layers glued into a tactile depth diagram
source: edges
stages:
  - stage: areas
    params:
      merge_below_mm2: 2.0     # unnamed specks smaller than this join their neighbour
  - stage: heights
  - stage: relief
  - stage: layers
    params:
      simplify_mm: 0.05        # cut path tolerance, well under a laser's 0.1-0.2 mm kerf
      label_mm: 4.0            # height of engraved layer/piece numbers
  - stage: layer-svgs
    format: svg
    params:
      cut_stroke_mm: 0.01      # hairline: lasers read it as a vector cut
      engrave_stroke_mm: 0.2
  - stage: guide
    format: pdf
    params:
      page_width_mm: 297       # A4 landscape
      page_height_mm: 210
  - stage: preview
    format: png
    params:
      preview_px: 2000         # long side of the preview image
  - stage: manifest
    format: json
    params:
      layer_mm: 1.0            # sheet thickness = height of one layer
      sheet_width_mm: 600
      sheet_height_mm: 400
