# Flat plate, for laser-plane calibration. Clean stripe, straight seam.
name: flat
seed: 1
frames: 50
joint: {type: flat}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
