# Lap joint, 4 mm upper plate on the left, its top corner rounded (1.5 mm radius). Clean stripe, straight seam.
name: lap_rounded
seed: 1
frames: 50
joint: {type: lap, thickness: 4, edge: {type: rounded, radius: 1.5}}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
