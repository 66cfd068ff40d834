# A mug as a CAD scene: the body is a revolved U-shaped profile (wall and bottom), the handle a
# torus standing upright, cut back where it would enter the body by a tool cylinder.
name: mug
title: Mug (CAD study)
source:
  cad:
    body:
      label: "Mug"
      revolve:
        profile_mm: [[0, 0], [40, 0], [40, 95], [36, 95], [36, 6], [0, 6]]   # (r, z)
    handle:
      label: "Handle"
      torus: {major_radius_mm: 28, minor_radius_mm: 6}
      rotate_deg: [90, 0, 0]
      at_mm: [46, 0, 50]
      subtract: [inside]
    inside:
      cylinder: {radius_mm: 39, height_mm: 95}
      at_mm: [0, 0, 47.5]
      tool: true
  size_mm: 140
outputs:
  - kind: bas-relief
    view: front
  - kind: bana-views
  - kind: tactile-line-drawing
