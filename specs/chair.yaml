# A chair as a CAD scene of named parts (seat, back, four legs, two rails), built with build123d
# and shown as a bas-relief. Lengths are the real chair's, in mm; size_mm scales the relief.
# Primitives are centred on the origin; at_mm moves them, rotate_deg turns them first.
name: chair
title: Chair (CAD study)
source:
  cad:
    seat:
      label: "Seat"
      box: {size_mm: [420, 400, 30]}
      at_mm: [0, 0, 445]
      fillet_mm: 4
    back:
      label: "Back rest"
      box: {size_mm: [400, 24, 380]}
      rotate_deg: [-8, 0, 0]
      at_mm: [0, 200, 660]
      union: [back_top]
    back_top:
      cylinder: {radius_mm: 18, height_mm: 440}
      rotate_deg: [0, 90, 0]
      at_mm: [0, 227, 850]
      tool: true
    leg_front_left:
      label: "Leg"
      cylinder: {radius_mm: 16, height_mm: 430}
      at_mm: [-180, -170, 215]
    leg_front_right:
      label: "Leg"
      cylinder: {radius_mm: 16, height_mm: 430}
      at_mm: [180, -170, 215]
    leg_back_left:
      label: "Leg"
      cylinder: {radius_mm: 16, height_mm: 430}
      at_mm: [-180, 170, 215]
    leg_back_right:
      label: "Leg"
      cylinder: {radius_mm: 16, height_mm: 430}
      at_mm: [180, 170, 215]
    rail_left:
      label: "Rail"
      box: {size_mm: [20, 320, 25]}
      at_mm: [-180, 0, 150]
    rail_right:
      label: "Rail"
      box: {size_mm: [20, 320, 25]}
      at_mm: [180, 0, 150]
  size_mm: 200
outputs:
  - kind: bas-relief
  - kind: tactile-line-drawing
  - kind: bana-views
