# Single bevel (half-V), 45 deg bevel on the left plate, square right side, 1.5 mm root opening and root face. Clean stripe, straight seam.
name: bevel
seed: 1
frames: 50
joint: {type: bevel, bevel_angle_deg: 45, square_side: right, depth: 8, root_gap: 1.5, root_face: 1.5}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
