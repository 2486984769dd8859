# V-groove, 60 deg included angle, 8 mm deep. Clean stripe, straight seam.
name: v_groove
seed: 1
frames: 50
joint: {type: v_groove, included_angle_deg: 60, depth: 8, root_gap: 0, root_face: 0}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
