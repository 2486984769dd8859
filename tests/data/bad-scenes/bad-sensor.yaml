# error: {file}:4:20: sensor.intrinsics.kx: '-5': must be positive
joint: {type: flat}
sensor:
  intrinsics: {kx: -5, ky: 2655.9, u0: 445.7, v0: 321.0}
  image: {width: 768, height: 576}
  laser_plane: {a: -0.000862, b: 0.004382, c: -0.004470}
  hand_eye: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]
