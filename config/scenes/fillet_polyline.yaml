# Fillet along a polyline: straight legs joined by tight 40 mm blends (a polyline
# corner as a robot would weld it), with the sensor offset 1.5 mm left and 2 mm high.
name: fillet_polyline
seed: 6
frames: 200
joint: {type: fillet, included_angle_deg: 90}
path:
  segments: [{line: 40}, {arc: {radius: 40, angle_deg: 30}}, {line: 40}, {arc: {radius: 40, angle_deg: -45}}, {line: 100}]
motion: {speed: 10, fps: 25, start: 20, offset: [0, 1.5, 2]}
optics: {fwhm_px: 3.0, peak: 200}
