# Square butt joint, 1 mm gap, the right plate 1.5 mm lower (high-low). Clean stripe, straight seam.
name: butt_high_low
seed: 1
frames: 50
joint: {type: butt, gap: 1, thickness: 6, mismatch: 1.5}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
