# error: {file}:6:13: sensor.hand_eye: rotation is not orthonormal: max |R^T R - I| = 0.0201 exceeds 1e-03
sensor:
  image: {width: 768, height: 576}
  intrinsics: {kx: 2663.8, ky: 2655.9, u0: 445.7, v0: 321.0}
  laser_plane: {a: -0.000862, b: 0.004382, c: -0.004470}
  hand_eye: [[1.01, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
