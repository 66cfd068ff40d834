# Still life with bottles, a jar, a bowl and a box: a Morandi-like painting made by
# stilllife/paint.py (run it to make stilllife/painting.png and stilllife/edges.png again, byte
# for byte). The three tactile models of Furferi et al. (2014), section 3, from one set of areas:
# the tactile outline, the texturised pattern and the flat layered bas-relief.
# The areas come from the edge drawing the script writes beside the painting (the objects'
# outlines); the bas-relief reads the painting's grey levels to tell front, horizontal and side
# planes apart.
name: stilllife
title: Still life with bottles and a box (tactile study)
artist: the tactilemake team, after Giorgio Morandi
year: 2026
source:
  edges: stilllife/edges.png
  image: stilllife/painting.png
width_mm: 240
areas:
  # name: [x, y]   seed point in the edge drawing's pixels
  wall: {seed: [697, 233], label: "Wall"}
  table: {seed: [131, 621], label: "Table"}
  table_edge: {seed: [62, 837], label: "Table edge"}
  bottle: {seed: [323, 437], label: "Bottle"}
  jar: {seed: [473, 471], label: "Jar"}
  bowl: {seed: [577, 615], label: "Bowl"}
  box_front: {seed: [840, 562], label: "Box"}
  box_top: {seed: [770, 423], label: "Box top"}
  box_side: {seed: [984, 535], label: "Box side"}
# Textures the museum chose; the other areas get one automatically, never one a neighbour has.
textures:
  wall: dots
  bottle: lines_45
planes:
  table_edge: front   # the table's front edge faces the viewer
outputs:
  - kind: tactile-outline
  - kind: texturised-pattern
  - kind: flat-layered-bas-relief
