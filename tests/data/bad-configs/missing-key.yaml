# error: {file}:3:3: sensor.intrinsics: required key is missing
sensor:
  image: {width: 768, height: 576}
  laser_plane: {a: -0.000862, b: 0.004382, c: -0.004470}
  hand_eye: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
