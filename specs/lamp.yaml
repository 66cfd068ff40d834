# A table lamp as a CAD scene: a lofted base, a pole, a bulb and a revolved conical shade.
name: lamp
title: Table lamp (CAD study)
source:
  cad:
    base:
      label: "Base"
      loft:
        sections:
          - {z_mm: 0, circle_mm: 80}
          - {z_mm: 30, circle_mm: 55}
    pole:
      label: "Pole"
      cylinder: {radius_mm: 8, height_mm: 320}
      at_mm: [0, 0, 190]
    bulb:
      label: "Bulb"
      sphere: {radius_mm: 28}
      at_mm: [0, 0, 372]
    shade:
      label: "Lampshade"
      revolve:
        profile_mm: [[136, 300], [140, 300], [74, 420], [70, 420]]   # (r, z): a thin conical wall
  size_mm: 180
outputs:
  - kind: bas-relief
    view: front
  - kind: bana-views
  - kind: tactile-line-drawing
