# V-groove along a circular arc (R 250 mm, 90 deg) after a straight run-in; the taught
# path is the straight line, so the seam drifts off in the image (closed-loop test).
name: v_groove_arc_path
seed: 4
frames: 200
joint: {type: v_groove, included_angle_deg: 60, depth: 8}
path:
  start: [0, 0, 0]
  heading_deg: 0
  segments: [{line: 30}, {arc: {radius: 250, angle_deg: 90}}, {line: 50}]
motion: {speed: 10, fps: 25, start: 20, taught: straight}
optics: {fwhm_px: 3.0, peak: 200}
