# Fillet, 120 deg, web on the right 1 mm off the flange, the joint turned 15 deg (sensor off the bisector). Clean stripe, straight seam.
name: fillet_skewed
seed: 1
frames: 50
joint: {type: fillet, included_angle_deg: 120, root_gap: 1, web_side: right, rotation_deg: 15}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
