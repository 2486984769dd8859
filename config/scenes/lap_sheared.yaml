# Lap joint, 3 mm upper plate on the right, sheared edge (face 15 deg from the vertical, top set back). Clean stripe, straight seam.
name: lap_sheared
seed: 1
frames: 50
joint: {type: lap, thickness: 3, upper_side: right, edge: {type: sheared, angle_deg: 15}}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
