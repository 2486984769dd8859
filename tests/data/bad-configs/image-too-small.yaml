# error: {file}:3:18: sensor.image.width: '8': image size must be in [16, 16384] pixels
sensor:
  image: {width: 8, height: 576}
  intrinsics: {kx: 2663.8, ky: 2655.9, u0: 4, v0: 321.0}
  laser_plane: {a: -0.000862, b: 0.004382, c: -0.004470}
  hand_eye: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
