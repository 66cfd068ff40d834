# A table as a CAD scene: an octagonal top (an extruded polygon) on four tapered legs (cones).
# Real lengths in mm; size_mm scales the relief. See docs/objects.md.
name: table
title: Table (CAD study)
source:
  cad:
    top:
      label: "Table top"
      extrude:
        polygon_mm: [[-340, -250], [340, -250], [400, -190], [400, 190], [340, 250], [-340, 250], [-400, 190], [-400, -190]]
        height_mm: 30
      at_mm: [0, 0, 720]
    leg_front_left:
      label: "Leg"
      cone: {bottom_radius_mm: 18, top_radius_mm: 25, height_mm: 720}
      at_mm: [-330, -180, 360]
    leg_front_right:
      label: "Leg"
      cone: {bottom_radius_mm: 18, top_radius_mm: 25, height_mm: 720}
      at_mm: [330, -180, 360]
    leg_back_left:
      label: "Leg"
      cone: {bottom_radius_mm: 18, top_radius_mm: 25, height_mm: 720}
      at_mm: [-330, 180, 360]
    leg_back_right:
      label: "Leg"
      cone: {bottom_radius_mm: 18, top_radius_mm: 25, height_mm: 720}
      at_mm: [330, 180, 360]
  size_mm: 200
outputs:
  - kind: bas-relief
  - kind: bana-views
  - kind: tactile-line-drawing
