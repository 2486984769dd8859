# Shallow wide V-groove, 80 deg included, 6 mm deep. Clean stripe, straight seam.
name: v_groove_shallow
seed: 1
frames: 50
joint: {type: v_groove, included_angle_deg: 80, depth: 6}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
