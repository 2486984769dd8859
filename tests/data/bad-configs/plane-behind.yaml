# error: {file}:5:16: sensor.laser_plane: the plane lies behind the camera for every pixel of the image
sensor:
  image: {width: 768, height: 576}
  intrinsics: {kx: 2663.8, ky: 2655.9, u0: 445.7, v0: 321.0}
  laser_plane: {a: 0, b: 0, c: 0.005}
  hand_eye: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
