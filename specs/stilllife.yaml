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
  wall: [697, 233]
  table: [131, 621]
  table_edge: [62, 837]
  bottle: [323, 437]
  jar: [473, 471]
  bowl: [577, 615]
  box_front: [840, 562]
  box_top: [770, 423]
  box_side: [984, 535]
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
