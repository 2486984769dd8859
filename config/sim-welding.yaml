# seamtrack simulation configuration: config/sim.yaml with the arc burning
# (config/scenes/weld_v_groove_welding.yaml: arc light, spatter, smoke,
# reflections, the realistic optics preset). Run one weld with
#   seamd --config config/sim-welding.yaml --report out/weld/welding.json
# (docs/weld.md). Keys: docs/config.md.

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

capture:
  source: sim
  fps: 25
  timeout_ms: 500
  sim: {scene: scenes/weld_v_groove_welding.yaml, pose: robot}

robot:
  transport: udp          # udp, tcp, serial or can: seamd starts up6-sim with the matching listener
  udp: {address: 127.0.0.1:10040}   # replaced by the spawned emulator's port

vision:
  # Arc light: the first frame after a reset has no temporal minimum to vet it.
  preprocess: {arc_light: true}
  # The stripe is a split Gaussian wider on the +v side: `centre: crossings` takes
  # its mode. skew measured on this scene's own frames, no ground truth (docs/vision.md):
  #   seam-render --scene config/scenes/weld_v_groove_welding.yaml --out F --frames 100
  #   seam-extract --config config/sim-welding.yaml --measure-profile F/frame_*.png
  # -> skew 1.658, spread 0.662 over 37980 columns of 100 frames.
  # Steger off: its symmetric ridge point takes a skewed stripe's tail, steep or not.
  # Crossings at 0.7 of the peak: on the saturated, speckled stripe the lower flanks
  # carry the ghost and the defocused tail (docs/weld.md: 0.065 mm RMS against 0.095 at 0.5).
  stripe: {centre: crossings, skew: 1.66, steger: false, crossing_level: 0.7}

control:
  mode: look_ahead      # image_space: the chapter's law only (biased on curves: docs/weld.md)
  speed_mm_s: 10
  # The torch tip in the end-effector frame: with the chapter's eTc and laser plane
  # the stripe crosses the image centre 254 mm from the end-effector origin; the
  # torch sits at the groove root (8 mm below the surface there), 25 mm behind the
  # stripe along the seam.
  torch_tcp: [-120.47, -199.95, 2.71]
  # The seam direction in the end-effector frame at the nominal pose (the laser
  # plane's normal, away from the camera): the fit's first guess.
  travel_direction: [-0.1475, -0.9851, 0.0886]
  # The realistic stripe's seam pixel jitters ~0.3 px RMS a frame (1 px: the default).
  teach_max_spread_px: 2.0

weld:
  emulator: spawn
  length_mm: 60
  approach_mm: 25       # the run-in: the stripe is 25 mm ahead of the torch
  max_torch_error_mm: 0.3
  max_torch_rms_mm: 0.1

rt: {enforce: false, lock_memory: false}

log:
  level: info        # trace, debug, info, warn, error, critical, off
  sink: auto         # auto (journald under systemd, else terminal), terminal, journald, plain
