# For the real pre-arc frames of ../shared/data/real-stripes (1536x1024). No calibration is
# known for them: the intrinsics and laser plane below are plausible placeholders, so every
# mm value seam-extract prints with this file is nominal. Frames are unrelated stills:
# no temporal minimum, no ROI tracking, no gating.
sensor:
  image: {width: 1536, height: 1024}
  intrinsics: {kx: 2400, ky: 2400, u0: 767.5, v0: 511.5}
  laser_plane: {a: 0, b: 0.004, c: -0.005}
  hand_eye:
    - [1, 0, 0, 0]
    - [0, 1, 0, 0]
    - [0, 0, 1, 0]
    - [0, 0, 0, 1]
vision:
  joint: v-groove
  preprocess: {temporal_min: false, seam_area: false, t1: 30}
  roi: {enabled: false}
  gating: {enabled: false}
  # Twice the simulator's image size and 5-17 px wide speckled stripes: the second
  # difference over twice the arm (6 px would follow the speckle).
  # max_gap_px: test103's stripe fades over a 245 px dark band; a butt gap is a few px.
  features: {d2_step_px: 12, max_gap_px: 60}
