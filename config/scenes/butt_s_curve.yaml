# Butt joint on an S-curve (two opposite arcs) rising 20 mm per m and twisting 5 deg
# per m, with the gap opening from 1 to 3 mm and a growing mismatch.
name: butt_s_curve
seed: 5
frames: 250
joint: {type: butt, gap: 1.0, thickness: 6, gap_change_per_m: 10, mismatch_change_per_m: 4}
path:
  start: [0, 0, 0]
  segments: [{line: 20}, {arc: {radius: 150, angle_deg: 30}}, {arc: {radius: 150, angle_deg: -30}}, {line: 100}]
  rise_per_m: 20
  twist_deg_per_m: 5
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
