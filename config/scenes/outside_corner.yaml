# Outside corner joint, 90 deg, convex towards the sensor. Clean stripe, straight seam.
name: outside_corner
seed: 1
frames: 50
joint: {type: outside_corner, included_angle_deg: 90}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
