# The automatic segmentation of a painting alone (Furferi et al. 2014, section 3.1), to look at
# before choosing an output kind and to write corrections against: segments.png prints each
# area's number over the painting, contours.png is the contour image as an edge drawing and
# labels.png the label image.
name: segmentation
description: Automatic segmentation of a painting, with its preview
source: image
stages:
  - stage: clusters
    params:
      beta_fraction: 0.02      # disk radius of the opening and closing / shorter side (eq. 1)
      marker_gradient: 20      # watershed markers: where the Prewitt gradient is at most this
      merge_below_beta2: 0.0625  # clusters under (beta / 4)² pixels join their nearest neighbour
  - stage: segment
    params:
      merge_below_mm2: 2.0     # unnamed specks smaller than this join their neighbour
  - stage: segment-preview
    format: png
    params:
      overlay_px: 1600         # long side of segments.png
  - stage: description-areas
    format: md
    params:
      speak: true              # also description.wav, by espeak-ng when it is on PATH
