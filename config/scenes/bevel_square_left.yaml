# Single bevel, 40 deg bevel on the right plate, square left side, closed root, 1 mm root face. Clean stripe, straight seam.
name: bevel_square_left
seed: 1
frames: 50
joint: {type: bevel, bevel_angle_deg: 40, square_side: left, depth: 8, root_gap: 0, root_face: 1}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
