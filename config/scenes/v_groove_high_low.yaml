# V-groove with high-low: the right plate 1.2 mm lower, 1.5 mm root opening, 1 mm root face. Clean stripe, straight seam.
name: v_groove_high_low
seed: 1
frames: 50
joint: {type: v_groove, included_angle_deg: 60, depth: 8, root_gap: 1.5, root_face: 1, mismatch: 1.2}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
