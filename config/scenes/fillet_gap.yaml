# Fillet / T-joint, 90 deg, the web (left) standing 1.5 mm off the flange. Clean stripe, straight seam.
name: fillet_gap
seed: 1
frames: 50
joint: {type: fillet, included_angle_deg: 90, root_gap: 1.5, web_side: left}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
