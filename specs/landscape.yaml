# A layered depth diagram from a painting alone: specs/landscape/landscape.png, painted by
# specs/landscape/paint.py. The areas are found automatically (stages clusters and segment:
# Furferi et al. 2014, 3.1); the seeds below name them, as segments.png numbers them. The
# corrections join the cloud's three puffs into one area and cut each tree's trunk from its
# crown, which the watershed sees as one cluster.
title: A landscape
artist: tactilemake (procedural painting)
year: 2026
width_mm: 360                 # 720 pixels: 0.5 mm per pixel
source:
  image: landscape/landscape.png
  merge:
    - [[236, 111], [291, 95], [351, 113]]   # the cloud
  contours:
    - [[118, 301], [162, 301]]  # left trunk | crown
    - [[628, 325], [670, 325]]  # right trunk | crown
areas:
  sky: [100, 50]
  sun: [590, 80]
  cloud: [291, 95]
  far_hills: [388, 232]
  far_hills_left: [6, 254]
  far_hills_right: [706, 281]
  near_hill: [244, 307]
  near_hill_left: [48, 328]
  near_hill_mid: [567, 332]
  near_hill_right: [698, 341]
  meadow: [252, 421]
  tree_left: [140, 250]
  trunk_left: [140, 340]
  tree_right: [649, 289]
  trunk_right: [649, 360]
  roof: [469, 272]
  wall: [425, 319]
  door: [439, 360]
  window: [502, 342]
depth:
  - "sun > sky"
  - "cloud > sky"
  - "far_hills > sky"
  - "far_hills_left = far_hills"
  - "far_hills_right = far_hills"
  - "near_hill > far_hills"
  - "near_hill_left = near_hill"
  - "near_hill_mid = near_hill"
  - "near_hill_right = near_hill"
  - "meadow > near_hill"
  - "trunk_left > near_hill"
  - "tree_left > trunk_left"
  - "trunk_right > near_hill"
  - "tree_right > trunk_right"
  - "wall > near_hill"
  - "roof > wall"
  - "door > wall"
  - "window > wall"
# Braille labels (UEB grade 1): a tag on each area's top piece where it fits with 3 mm
# clearance, else a key letter there and the text on the key plate.
language: en
labels:
  sky: Sky
  sun: Sun
  cloud: Cloud
  far_hills: Far hills
  near_hill: Near hill
  meadow: Meadow
  tree_left: Tree
  tree_right: Tree
  trunk_left: Trunk
  roof: Roof
  wall: House
  door: Door
  window: Window
outputs:
  - kind: layered-depth-diagram
