# Step block of known height (6 mm) on a plate (chapter Fig. 3). Clean stripe, straight seam.
name: step
seed: 1
frames: 50
joint: {type: step, height: 6, width: 16}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
