# Madonna of the Meadow (Madonna del Prato), Raphael, 1506 - tactile study.
# A layered depth diagram after Reichinger et al. (2011): the hand-drawn outline drawing
# madonna/edges.svg splits the picture into closed areas; each area below is named by one seed
# point, and the depth relations stack the areas into layers (sky at the bottom, the children and
# Mary's hands on top). The drawing is a simplified study by the tactilemake team, not a tracing.
# Left/right are as seen by the viewer: mary_arm_left is the arm on the viewer's left.
name: madonna
title: Madonna of the Meadow (tactile study)
artist: after Raphael (drawing by the tactilemake team)
year: 1506
source:
  edges: madonna/edges.svg
# The textured relief's texture comes from this picture's brightness: a stand-in painted by
# madonna/make_painting.py in the drawing's frame (300 x 400 px; resampled onto the 0.2 mm grid).
painting: madonna/painting.png
width_mm: 300
pixel_mm: 0.2
areas:
  # name: [x, y]   seed point in SVG user units (x right, y down), strictly inside the region, >= 8 units from any line
  # name: {seed: [x, y], label: "..."}   the same, with the label a tactile graphic gives it (braille, print)
  # sky, clouds and the distant landscape
  sky: {seed: [999, 375], label: "Sky"}
  cloud_left: [522, 136]
  cloud_right: [1075, 173]
  town: [1095, 657]  # no label: on the laser diagram its key tag finds no room on its piece
  hills_far_left: {seed: [108, 700], label: "Distant hills"}
  hills_far_right: [1399, 700]
  tree_left_trunk: [233, 821]
  tree_left_crown: {seed: [232, 372], label: "Tree"}
  tree_right_trunk: [1284, 826]
  tree_right_crown: {seed: [1286, 421], label: "Tree"}
  lake: {seed: [372, 858], label: "Lake"}
  # near hills, meadow, stream and foreground
  hills_near_left: [441, 943]
  hills_near_right: [1158, 941]
  meadow: {seed: [1266, 1158], label: "Meadow"}
  stream: {seed: [810, 1819], bend: {planar: true}, label: "Stream"}
  bank: [965, 1918]
  flower_1: [110, 1420]
  flower_2: [1390, 1300]
  flower_3: [1080, 1926]
  rock: {seed: [1373, 1658], label: "Rock"}
  # the Madonna (mary_lap = upper part of the blue cloak, over her knees; mary_cloak = the part falling to the ground)
  mary_veil: [826, 549]
  mary_hair: [650, 412]
  mary_face: {seed: [723, 464], label: "Mary's face"}
  mary_neck: [736, 573]
  mary_dress: {seed: [747, 812], label: "Mary"}
  mary_lap: {seed: [664, 1066], label: "Mary's lap"}
  mary_cloak: {seed: [1069, 1545], label: "Mary's blue cloak"}
  mary_foot: [778, 1703]
  mary_arm_left: [601, 695]
  mary_hand_left: [425, 1136]
  # bends: the right arm bends down from the shoulder to the child (t: 2, C1 seams) and carries a
  # cuff, a discontinuity on the bend; the stream is a planar ramp from the meadow up to the bank
  mary_arm_right: {seed: [893, 699], bend: {t: 2}}
  mary_cuff_right: {seed: [995, 1220], bend: true}
  mary_hand_right: [998, 1293]
  # the young St John, kneeling at left with his reed cross
  john_head: [394, 1213]
  john_hair: [359, 1164]
  john_body: {seed: [393, 1561], label: "St John"}
  john_arm: [296, 1334]
  john_leg: [597, 1514]
  john_cross: {seed: [241, 1131], label: "Reed cross"}
  # the infant Christ, standing on the cloak
  christ_head: [849, 1123]
  christ_hair: [883, 1073]
  christ_body: {seed: [887, 1346], label: "Christ child"}
  christ_arm: [825, 1233]
  christ_leg_left: [847, 1567]
  christ_leg_right: [908, 1508]
depth:
  # one relation per line, names must be areas above:
  #   "a > b"   a at least 1 layer above b (push-up)
  #   "a >2 b"  a at least 2 layers above b
  #   "a <1 b"  a exactly/at most 1 layer below b (pull-up, e.g. eyes below face)
  #   "a = b"   same height
  # the layer each area is solved to: "heights" in out/madonna/layered-depth-diagram/manifest.json
  # background: sky at the bottom, then the far hills, the near hills and the meadow
  - cloud_left > sky
  - cloud_right = cloud_left
  - hills_far_left > sky
  - hills_far_right = hills_far_left
  - town > hills_far_right
  - tree_left_trunk > hills_far_left
  - tree_left_crown > tree_left_trunk
  - tree_right_trunk > hills_far_right
  - tree_right_crown > tree_right_trunk
  - hills_near_left > hills_far_left
  - hills_near_right > hills_far_right
  - lake <1 hills_near_left
  - meadow > hills_near_left
  - meadow > hills_near_right
  - bank > meadow
  - flower_1 > meadow
  - flower_2 > meadow
  - flower_3 > bank
  - rock > meadow
  # the Madonna
  - mary_cloak > meadow
  - mary_foot > meadow
  - mary_lap > mary_cloak
  - mary_dress = mary_cloak
  - mary_veil <1 mary_dress
  - mary_hair > mary_veil
  - mary_face > mary_hair
  - mary_neck <1 mary_face
  - mary_arm_left > mary_lap
  - mary_cuff_right > mary_arm_right
  # St John, kneeling in front of the lap
  - john_body > mary_lap
  - john_leg > john_body
  - john_head > mary_lap
  - john_hair > john_head
  - john_arm > john_body
  - john_cross >2 meadow
  # the Christ child, standing on the cloak
  - christ_body > mary_lap
  - christ_head = christ_body
  - christ_hair > christ_head
  - christ_arm > christ_body
  - christ_leg_right = christ_body
  - christ_leg_left <1 christ_leg_right
  - christ_leg_left > mary_cloak
  # Mary's hands rest on the children
  - mary_hand_left > john_hair
  - mary_hand_left > mary_arm_left
  - mary_hand_right > christ_body
# Braille labels of a few areas (the laser tags, issue 14); an area's own label: would give
# the same, this table wins over it.
labels:
  sky: Sky
  lake: Lake
  meadow: Meadow
  hills_near_right: Hills
  rock: Rock
  mary_face: Face of Mary
  mary_dress: Red dress
  mary_cloak: Blue cloak
  mary_veil: Veil

outputs:
  - kind: layered-depth-diagram
  # A relief to mill in Corian or cast (Reichinger et al. 2011, section 5): the same depth
  # relations as free heights, the back layers a little thinner (gamma), the painting's texture on
  # top; relief.stl / relief.3mf and a shaded preview in out/madonna/textured-relief/.
  - kind: textured-relief
    gamma: 1.5
  # The same relief as G-code for a CNC mill (docs/cnc-relief.md): roughing.nc (6 mm flat end),
  # finishing.nc (3 mm ball, then a long-neck 1 mm ball into the wedge-shaped pockets the 3 mm ball cannot
  # enter: drc-cnc's concave-radius rule), checked for gouges; a simulated carve in carve.png.
  - kind: cnc-relief
    gamma: 1.5
    finishing:
      - {tool: ball3, direction: x}
      - {tool: ball1long, direction: x}
