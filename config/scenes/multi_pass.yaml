# Multi-pass V-groove after the root pass: two beads side by side (chapter Fig. 7b). Clean stripe, straight seam.
name: multi_pass
seed: 1
frames: 50
joint: {type: multi_pass, included_angle_deg: 60, depth: 10, root_face: 1, beads: {count: 2, fill: 4, crown: 0.8}}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
