# seamtrack default configuration. Every key is described in docs/config.md.
# The sensor is the one calibrated in the chapter's §6.3 (Xu, Tan, Li): a
# 768x576 camera looking at the laser stripe about 25 mm ahead of the torch.

sensor:
  image: {width: 768, height: 576}
  # Pinhole intrinsics M_in of eq. (1), pixels.
  intrinsics: {kx: 2663.8, ky: 2655.9, u0: 445.7, v0: 321.0}
  # OpenCV distortion k1 k2 p1 p2 k3 (the chapter's camera: none).
  distortion: [0, 0, 0, 0, 0]
  # Laser plane a x + b y + c z + 1 = 0 in the camera frame, mm (eq. 3).
  laser_plane: {a: -0.000862, b: 0.004382, c: -0.004470}
  # eTc: the camera in the end-effector frame, mm. As printed in §6.3 (4
  # decimals, so orthonormal to ~1e-4); re-orthonormalised on load.
  hand_eye:
    - [-0.1301, -0.6102, -0.7815,  54.5258]
    - [-0.0299,  0.7903, -0.6120, -87.5896]
    - [ 0.9911, -0.0562, -0.1210,  39.1279]
    - [ 0,       0,       0,        1     ]

log:
  level: info        # trace, debug, info, warn, error, critical, off
  sink: auto         # auto (journald under systemd, else terminal), terminal, journald, plain
